#version 460
// Material-depth shading strategy (the material-depth passes of Nanite 5.0
// and Bevy, drawn over each material's worklist tiles only): per material one
// indirect draw of its tiles at the material's depth, tested for equality
// against the material depth, early: only fragments with a sample of the
// material run, and they write only those samples. A fragment shades its
// pixel's records of the material (paper §3.3's unique samples) and writes
// their sample-weighted mean; the multisample resolve then averages the
// pixel's samples, which is the paper's weighted sum. Samples of different
// materials are disjoint, so nothing blends and no barrier orders materials.
#include "common.glsl"
#include "vis_sampling.glsl"

layout(early_fragment_tests) in;
layout(constant_id = kSpecSurfaceShader) const uint SURFACE_SHADER = 0;
layout(constant_id = kSpecVertexShader) const uint VERTEX_SHADER = 0;
layout(constant_id = kSpecSamples) const uint SAMPLES = 1;
#include "unique_samples.glsl"

layout(set = kSetPass, binding = kBindRasterIds) uniform VB_USAMPLER visIds;
layout(set = kSetPass, binding = kBindRasterTileLights, scalar) readonly buffer TileLights { uint tileLights[]; };
layout(set = kSetPass, binding = kBindRasterCounts, scalar) buffer ShadingCounts { uint shadingCounts[]; };
layout(set = kSetPass, binding = kBindRasterBarycentrics, scalar) writeonly buffer Barycentrics { vec2 barycentrics[]; };
layout(push_constant, scalar) uniform Push { ShadingPush pc; };
layout(location = 0) out vec4 outColor;

#include "tile_list_lights.glsl"
#include "shade_record.glsl"

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    uvec2 tile = uvec2(pixel) / uvec2(kTileWidth, kTileHeight);
    useTileLights(tile.y * frame.tilesX + tile.x);

    // The samples this fragment's primitive covers: at more than 1 sample a
    // pixel on the tile's diagonal gets a fragment from each of its two
    // triangles, each writing the samples it covers. A record is weighted by
    // its covered samples and counted by the fragment covering its first one.
#if MS
    uint covered = uint(gl_SampleMaskIn[0]);
#else
    uint covered = 1u;
#endif
    uvec2 raw[kMaxSamples];
    uint weight[kMaxSamples];
    for (uint s = 0; s < SAMPLES; ++s) raw[s] = VB_FETCH(visIds, pixel, s).xy;
    uniqueSamples(raw, weight);
    vec3 sum = vec3(0.0);
    uint recordCount = 0u, samples = 0u;
    for (uint s = 0; s < SAMPLES; ++s) {
        if (weight[s] == 0u) continue;
        uint mine = 0u;
        for (uint t = s; t < SAMPLES; ++t) mine += sameVisId(raw[t], raw[s]) && ((covered >> t) & 1u) != 0u ? 1u : 0u;
        if (mine == 0u) continue;
        uvec2 id = decodeSample(raw[s]);
        if (id.x == kBackgroundId || instances[id.x].material != pc.material) continue;  // another draw's samples
        vec3 c = shadeRecord(id, raw[s].y, pixel);
        // Rounded as the paper strategy's group-shared half4 rounds it, so the strategies agree.
        c = vec3(unpackHalf2x16(packHalf2x16(c.rg)), unpackHalf2x16(packHalf2x16(vec2(c.b, 0.0))).x);
        sum += float(mine) * c;
        samples += mine;
        recordCount += (covered >> s) & 1u;
    }
    if (samples == 0u) discard;  // the depth test let no sample of the material through
    outColor = vec4(sum / float(samples), 1.0);
    // Storage writes of different draws are unordered: count atomically.
    if ((frame.flags & kFlagShadingStats) != 0u && recordCount > 0u)
        atomicAdd(shadingCounts[pixel.y * frame.width + pixel.x], recordCount);
}
