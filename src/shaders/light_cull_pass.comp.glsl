#version 460
// Per-tile light lists (Forward+ style culling, paper §3): one workgroup per
// 16x8 tile finds the tile's depth bounds and a 32-cell mask of the depths its
// samples occupy (Harada 2012, "2.5D culling"), tests every light's sphere
// against the tile frustum and the occupied cells, and writes the surviving
// indices in ascending order (a bitmask, so lists and images are deterministic).
#include "common.glsl"
#include "vis_sampling.glsl"

layout(local_size_x = 16, local_size_y = 8) in;
layout(set = kSetPass, binding = kBindCullDepth) uniform VB_SAMPLER depthTex;
layout(set = kSetPass, binding = kBindCullStats, scalar) buffer LightStats { uint droppedLights; };
layout(set = kSetPass, binding = kBindCullTileLights, scalar) writeonly buffer TileLights { uint tileLights[]; };

shared uint sMinDepth, sMaxDepth, sDepthMask;
shared uint sMask[kMaxLights / 32];

float linearDepth(float d) {
    return frame.nearPlane * frame.farPlane / (frame.farPlane - d * (frame.farPlane - frame.nearPlane));
}

void main() {
    uint local = gl_LocalInvocationIndex;
    if (local == 0) { sMinDepth = floatBitsToUint(1.0); sMaxDepth = 0u; sDepthMask = 0u; }
    for (uint w = local; w < kMaxLights / 32; w += kTilePixels) sMask[w] = 0u;
    barrier();

    ivec2 pixel = ivec2(gl_WorkGroupID.xy * uvec2(kTileWidth, kTileHeight) + gl_LocalInvocationID.xy);
    bool inside = all(lessThan(pixel, ivec2(frame.width, frame.height)));
    // Reduce this pixel's samples first: one shared atomic per thread, not per sample.
    float depths[kMaxSamples];
    float dMin = 1.0, dMax = 0.0;
    for (uint s = 0; s < frame.samples; ++s) {
        depths[s] = inside ? VB_FETCH(depthTex, pixel, s).r : 1.0;
        if (depths[s] < 1.0) { dMin = min(dMin, depths[s]); dMax = max(dMax, depths[s]); }
    }
    if (dMin < 1.0) {  // non-negative floats order like their bit patterns
        atomicMin(sMinDepth, floatBitsToUint(dMin));
        atomicMax(sMaxDepth, floatBitsToUint(dMax));
    }
    barrier();
    float zMin = linearDepth(uintBitsToFloat(sMinDepth));
    float zMax = linearDepth(uintBitsToFloat(sMaxDepth));
    float cellsPerUnit = 32.0 / max(zMax - zMin, 1e-6);
    uint mask = 0u;
    for (uint s = 0; s < frame.samples; ++s)
        if (depths[s] < 1.0) mask |= 1u << uint(clamp((linearDepth(depths[s]) - zMin) * cellsPerUnit, 0.0, 31.0));
    if (mask != 0u) atomicOr(sDepthMask, mask);
    barrier();
    uint tile = gl_WorkGroupID.y * frame.tilesX + gl_WorkGroupID.x;
    uint base = tile * kTileLightStride;
    bool covered = sMaxDepth != 0u;
    if (covered) {
        uint tileMask = sDepthMask;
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
        // The tile's view-space box between zMin and zMax: tiles are thin, and
        // a plane test alone accepts spheres near the frustum's edges that
        // miss it (about 1.7x too many lights in the warehouse).
        float tanX = length(frame.cameraRight), tanY = length(frame.cameraDown);
        vec3 axisX = frame.cameraRight / tanX, axisY = frame.cameraDown / tanY;
        vec3 forward = normalize(frame.cameraForward);
        vec2 ndc0 = p0 / vec2(frame.width, frame.height) * 2.0 - 1.0;
        vec2 ndc1 = p1 / vec2(frame.width, frame.height) * 2.0 - 1.0;
        vec2 tan2 = vec2(tanX, tanY);
        vec2 a = ndc0 * tan2 * zMin, b = ndc0 * tan2 * zMax, c = ndc1 * tan2 * zMin, d = ndc1 * tan2 * zMax;
        vec3 boxMin = vec3(min(min(a, b), min(c, d)), zMin);
        vec3 boxMax = vec3(max(max(a, b), max(c, d)), zMax);
        for (uint l = local; l < frame.lightCount; l += kTilePixels) {
            vec3 cw = lights[l].position - frame.cameraPos;
            float r = lights[l].radius;
            vec3 cv = vec3(dot(cw, axisX), dot(cw, axisY), dot(cw, forward));
            vec3 nearest = clamp(cv, boxMin, boxMax);
            bool hit = dot(cv - nearest, cv - nearest) <= r * r;
            for (int i = 0; i < 4; ++i) hit = hit && dot(planes[i], cw) >= -r;
            float z = cv.z;
            if (hit) {
                // Cells the sphere's depth range spans must hold a sample.
                uint c0 = uint(clamp((z - r - zMin) * cellsPerUnit, 0.0, 31.0));
                uint c1 = uint(clamp((z + r - zMin) * cellsPerUnit, 0.0, 31.0));
                uint span = (c1 - c0 == 31u) ? 0xFFFFFFFFu : ((1u << (c1 - c0 + 1u)) - 1u) << c0;
                hit = (span & tileMask) != 0u;
            }
            if (hit) atomicOr(sMask[l >> 5], 1u << (l & 31u));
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
