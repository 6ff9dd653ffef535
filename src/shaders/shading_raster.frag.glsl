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

layout(set = kSetPass, binding = kBindRasterIds) uniform VB_USAMPLER visIds;
layout(set = kSetPass, binding = kBindRasterTileLights, scalar) readonly buffer TileLights { uint tileLights[]; };
layout(set = kSetPass, binding = kBindRasterCounts, scalar) buffer ShadingCounts { uint shadingCounts[]; };
layout(set = kSetPass, binding = kBindRasterBarycentrics, scalar) writeonly buffer Barycentrics { vec2 barycentrics[]; };
layout(push_constant, scalar) uniform Push { ShadingPush pc; };
layout(location = 0) out vec4 outColor;

#include "tile_list_lights.glsl"
#include "shade_record.glsl"
#include "pixel_records.glsl"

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
    PixelRecords r = shadePixelRecords(pixel, covered, vec3(0.0));
    if (r.samples == 0u) discard;  // the depth test let no sample of the material through
    outColor = vec4(r.sum / float(r.samples), 1.0);
    // Storage writes of different draws are unordered: count atomically.
    if ((frame.flags & kFlagShadingStats) != 0u && r.records > 0u)
        atomicAdd(shadingCounts[pixel.y * frame.width + pixel.x], r.records);
}
