#version 460
// Lighting pass of the reference G-buffer pipeline (paper §3.1, §3.3): one
// compute kernel over all 16x8 tiles. Anti-aliasing as in the visibility
// pipeline: one record per unique ID among a pixel's samples, weighted by
// its sample count, packed in group-shared memory and shaded once from the
// G-buffer sample that holds it.
#include "common.glsl"
#include "vis_sampling.glsl"
#include "gbuffer_layout.glsl"
#include "fragments/vertex.glsl"
#define VB_SURFACE_STRUCT_ONLY
#include "fragments/surface.glsl"
#include "fragments/light.glsl"
#include "fragments/brdf.glsl"

layout(local_size_x = 16, local_size_y = 8) in;
layout(constant_id = kSpecSamples) const uint SAMPLES = 1;
layout(constant_id = kSpecEmissiveTarget) const bool EMISSIVE_TARGET = false;  // the G-buffer has the emissive texel target
#include "unique_samples.glsl"

layout(set = kSetPass, binding = kBindLightingIds) uniform VB_USAMPLER gbufferIds;
layout(set = kSetPass, binding = kBindLightingPosition) uniform VB_SAMPLER gbufferPosition;
layout(set = kSetPass, binding = kBindLightingNormal) uniform VB_SAMPLER gbufferNormal;
layout(set = kSetPass, binding = kBindLightingDiffuse) uniform VB_SAMPLER gbufferDiffuse;
layout(set = kSetPass, binding = kBindLightingSpecular) uniform VB_SAMPLER gbufferSpecular;
layout(set = kSetPass, binding = kBindLightingTileLights, scalar) readonly buffer TileLights { uint tileLights[]; };
layout(set = kSetPass, binding = kBindLightingColor, rgba16f) uniform writeonly image2D colorImage;
layout(set = kSetPass, binding = kBindLightingCounts, scalar) writeonly buffer ShadingCounts { uint shadingCounts[]; };
layout(set = kSetPass, binding = kBindLightingEmissive) uniform VB_SAMPLER gbufferEmissive;  // a stand-in without EMISSIVE_TARGET

shared uint sRecordCount;
#include "tile_lights.glsl"
shared uvec2 sRecordColor[kTilePixels * SAMPLES];  // shaded color (half4)
shared uint sRecordPixel[kTilePixels * SAMPLES];   // local pixel | sample << 8 | weight << 16

vec3 shadeSample(ivec2 pixel, uint s) {
    Surface surf;
    // Emission is a material constant the 24-byte layout has no room for; the
    // G-buffer's visibility ID (kept for anti-aliasing) names the material.
    uvec2 id = decodeSample(VB_FETCH(gbufferIds, pixel, s).xy);
    surf.emissive = id.x == kBackgroundId ? vec3(0.0) : materials[instances[id.x].material].emissive;
    if (EMISSIVE_TARGET) surf.emissive *= VB_FETCH(gbufferEmissive, pixel, s).rgb;
    surf.position = decodePosition(VB_FETCH(gbufferPosition, pixel, s), frame.cameraPos,
                                   normalize(primaryRay(vec2(pixel) + 0.5)));
    surf.normal = normalize(decodeNormal(VB_FETCH(gbufferNormal, pixel, s).xy));
    vec4 diffuse = VB_FETCH(gbufferDiffuse, pixel, s);
    surf.diffuse = diffuse.rgb;
    surf.occlusion = diffuse.w;
    vec4 spec = VB_FETCH(gbufferSpecular, pixel, s);
    surf.specular = spec.rgb;
    surf.exponent = decodeExponent(spec.w);
    vec3 viewDir = normalize(frame.cameraPos - surf.position);
    vec3 color = ShadeAmbient(surf);
#define SHARED_LIGHT(i) sLights[i]
    VB_ADD_TILE_LIGHTS(color, surf, viewDir, sLightCount, sPointLights, sSpotLights, SHARED_LIGHT)
    return color;
}

// The sample's fragment, by its position and normal: one fragment wrote
// the same bits to all its samples; two fragments share a key by chance
// only (a 32-bit hash).
uint fragmentKey(ivec2 pixel, uint s) {
    vec4 p = VB_FETCH(gbufferPosition, pixel, s);
    uint h = packHalf2x16(p.xy) * 0x9E3779B1u;
    h = (h ^ packHalf2x16(p.zw)) * 0x85EBCA77u;
    h = (h ^ packHalf2x16(VB_FETCH(gbufferNormal, pixel, s).xy)) * 0xC2B2AE35u;
    return h ^ (h >> 16u);
}

void main() {
    uint local = gl_LocalInvocationIndex;
    uint tile = gl_WorkGroupID.y * frame.tilesX + gl_WorkGroupID.x;
    if (local == 0) sRecordCount = 0u;
    loadTileLights(tile);
    barrier();

    uvec2 tileOrigin = gl_WorkGroupID.xy * uvec2(kTileWidth, kTileHeight);
    ivec2 pixel = ivec2(tileOrigin + gl_LocalInvocationID.xy);
    bool inside = all(lessThan(pixel, ivec2(frame.width, frame.height)));

    // The same records as the visibility pipeline's shading pass; each is shaded
    // from the G-buffer sample that first holds its ID.
    uvec2 raw[kMaxSamples];
    uint weight[kMaxSamples], slot[kMaxSamples];
    for (uint s = 0; s < SAMPLES; ++s) raw[s] = inside ? VB_FETCH(gbufferIds, pixel, s).xy : uvec2(kBackgroundId);
    // Patches (paper §5.1): the ID names the patch, which may cover a pixel
    // with several generated triangles, each a fragment a raster pass shades
    // once; a fragment is told by what it wrote, as the visibility buffer's
    // second word tells it (id_encoding.h).
    if (frame.wideIds == kIdsPatch)
        for (uint s = 0; s < SAMPLES; ++s)
            if (raw[s].x != kBackgroundId) raw[s].y = fragmentKey(pixel, s);
    uniqueSamples(raw, weight);
    uint recordCount = 0u;
    for (uint s = 0; s < SAMPLES; ++s) {
        slot[s] = kBackgroundId;
        if (weight[s] == 0u || decodeSample(raw[s]).x == kBackgroundId) continue;
        slot[s] = atomicAdd(sRecordCount, 1u);
        sRecordPixel[slot[s]] = local | (s << 8u) | (weight[s] << 16u);
        recordCount++;
    }
    barrier();

    uint n = sRecordCount;
    for (uint r = local; r < n; r += kTilePixels) {
        uint packed = sRecordPixel[r];
        uint lp = packed & 0xFFu;
        ivec2 p = ivec2(tileOrigin + uvec2(lp % kTileWidth, lp / kTileWidth));
        vec3 c = shadeSample(p, (packed >> 8u) & 0xFFu);
        sRecordColor[r] = uvec2(packHalf2x16(c.rg), packHalf2x16(vec2(c.b, 0.0)));
    }
    barrier();

    if (!inside) return;
    vec3 sum = vec3(0.0);
    uint covered = 0u;
    for (uint s = 0; s < SAMPLES; ++s) {
        if (slot[s] == kBackgroundId) continue;
        uvec2 packed = sRecordColor[slot[s]];
        sum += float(weight[s]) * vec3(unpackHalf2x16(packed.x), unpackHalf2x16(packed.y).x);
        covered += weight[s];
    }
    vec3 color = (sum + float(SAMPLES - covered) * frame.clearColor.rgb) / float(SAMPLES);
    imageStore(colorImage, pixel, vec4(color, 1.0));
    if ((frame.flags & kFlagShadingStats) != 0u) shadingCounts[pixel.y * frame.width + pixel.x] = recordCount;
}
