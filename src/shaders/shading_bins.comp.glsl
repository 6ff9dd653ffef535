#version 460
// Shading strategy "bins" (compacted per-material shading bins, as in
// Nanite's shading bins, UE 5.4): the worklist pass sorted every shading
// record of §3.3 into a bin per (rank, material) (bin_scatter.comp.glsl), so
// one indirect dispatch per material and rank shades exactly its records,
// one invocation each: no tile re-read per material, no idle invocations
// but a dispatch's last group. A pixel has at most one record of each rank,
// so the dispatches of one rank write disjoint pixels and need no barrier
// between them; later ranks (edges only) add to what rank 0 left.
#include "shading_bindings.glsl"

layout(local_size_x = kBinGroupSize) in;
layout(set = kSetPass, binding = kBindShadingBinWork, scalar) readonly buffer BinWorkBuf { BinWork bins[]; };
layout(set = kSetPass, binding = kBindShadingBinRecords, scalar) readonly buffer BinRecords { uint binRecords[]; };

#include "tile_list_lights.glsl"
#include "shade_record.glsl"

void main() {
    uint bin = pc.round * frame.materialCount + pc.material;
    uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    // A loop of one trip rather than an early return: devices that run
    // invocations in lock step (llvmpipe) skip a loop no lane enters, but
    // not the code after a return.
    for (uint i = group * kBinGroupSize + gl_LocalInvocationIndex; i < bins[bin].count; i = ~0u) {
        uint record = binRecords[bins[bin].offset + i];
        uint tile = binRecordTile(record), local = binRecordPixel(record), first = binRecordSample(record);
        ivec2 pixel = ivec2(uvec2(tile % frame.tilesX, tile / frame.tilesX) * uvec2(kTileWidth, kTileHeight) +
                            uvec2(local % kTileWidth, local / kTileWidth));
        useTileLights(tile);

        // The record's weight: the samples holding its ID.
        uvec2 raw = VB_FETCH(visIds, pixel, first).xy;
        uint weight = 0u;
        for (uint s = 0; s < SAMPLES; ++s) weight += sameVisId(VB_FETCH(visIds, pixel, s).xy, raw) ? 1u : 0u;
        vec3 c = shadeRecord(decodeSample(raw), raw.y, pixel);
        // Rounded as the paper strategy's group-shared half4 rounds it, so the strategies agree.
        c = vec3(unpackHalf2x16(packHalf2x16(c.rg)), unpackHalf2x16(packHalf2x16(vec2(c.b, 0.0))).x);
        // The target starts as the clear color (every sample background);
        // the record replaces its share of it, as in the other strategies.
        vec3 share = float(weight) * (c - frame.clearColor.rgb) / float(SAMPLES);
        addToPixel(pixel, share, weight == SAMPLES);
        if ((frame.flags & kFlagShadingStats) != 0u) shadingCounts[pixel.y * frame.width + pixel.x] += 1u;
    }
}
