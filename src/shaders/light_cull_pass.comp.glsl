#version 460
// Per-tile light lists (Forward+ style culling, paper §3): one workgroup per
// 16x8 tile finds the tile's depth bounds, tests every light's sphere against
// the tile frustum and writes the surviving indices in ascending order (a
// bitmask, so the list and every image are deterministic).
#include "common.glsl"
#include "vis_sampling.glsl"

layout(local_size_x = 16, local_size_y = 8) in;
layout(set = 1, binding = 0) uniform VB_SAMPLER depthTex;
layout(set = 1, binding = 1, scalar) buffer LightStats { uint droppedLights; };
layout(set = 1, binding = 2, scalar) writeonly buffer TileLights { uint tileLights[]; };

shared uint sMinDepth, sMaxDepth;
shared uint sMask[kMaxLights / 32];

float linearDepth(float d) {
    return frame.nearPlane * frame.farPlane / (frame.farPlane - d * (frame.farPlane - frame.nearPlane));
}

void main() {
    uint local = gl_LocalInvocationIndex;
    if (local == 0) { sMinDepth = floatBitsToUint(1.0); sMaxDepth = 0u; }
    for (uint w = local; w < kMaxLights / 32; w += kTilePixels) sMask[w] = 0u;
    barrier();

    ivec2 pixel = ivec2(gl_WorkGroupID.xy * uvec2(kTileWidth, kTileHeight) + gl_LocalInvocationID.xy);
    if (all(lessThan(pixel, ivec2(frame.width, frame.height)))) {
        for (uint s = 0; s < frame.samples; ++s) {
            float d = VB_FETCH(depthTex, pixel, s).r;
            if (d < 1.0) {  // non-negative floats order like their bit patterns
                atomicMin(sMinDepth, floatBitsToUint(d));
                atomicMax(sMaxDepth, floatBitsToUint(d));
            }
        }
    }
    barrier();
    uint tile = gl_WorkGroupID.y * frame.tilesX + gl_WorkGroupID.x;
    uint base = tile * (kMaxTileLights + 1u);
    bool covered = sMaxDepth != 0u;
    if (covered) {
        float zMin = linearDepth(uintBitsToFloat(sMinDepth));
        float zMax = linearDepth(uintBitsToFloat(sMaxDepth));
        // Side planes through the eye and the tile's edges, normals pointing inwards.
        vec2 p0 = vec2(gl_WorkGroupID.xy * uvec2(kTileWidth, kTileHeight));
        vec2 p1 = min(p0 + vec2(kTileWidth, kTileHeight), vec2(frame.width, frame.height));
        vec3 c00 = primaryRay(p0), c10 = primaryRay(vec2(p1.x, p0.y));
        vec3 c01 = primaryRay(vec2(p0.x, p1.y)), c11 = primaryRay(p1);
        vec3 centre = primaryRay(0.5 * (p0 + p1));
        vec3 planes[4] = vec3[](normalize(cross(c00, c01)), normalize(cross(c10, c00)),
                                normalize(cross(c11, c10)), normalize(cross(c01, c11)));
        for (int i = 0; i < 4; ++i)
            if (dot(planes[i], centre) < 0.0) planes[i] = -planes[i];
        vec3 forward = normalize(frame.cameraForward);
        for (uint l = local; l < frame.lightCount; l += kTilePixels) {
            vec3 c = lights[l].position - frame.cameraPos;
            float r = lights[l].radius;
            float z = dot(c, forward);
            bool inside = z + r >= zMin && z - r <= zMax;
            for (int i = 0; i < 4; ++i) inside = inside && dot(planes[i], c) >= -r;
            if (inside) atomicOr(sMask[l >> 5], 1u << (l & 31u));
        }
    }
    barrier();
    if (local == 0) {
        uint count = 0, dropped = 0;
        if (covered) {
            for (uint w = 0; w < (frame.lightCount + 31u) / 32u; ++w) {
                uint bits = sMask[w];
                while (bits != 0u) {
                    uint l = w * 32u + uint(findLSB(bits));
                    bits &= bits - 1u;
                    if (count < kMaxTileLights) tileLights[base + 1u + count++] = l;
                    else dropped++;
                }
            }
        }
        tileLights[base] = count;
        if (dropped > 0u) atomicAdd(droppedLights, dropped);
    }
}
