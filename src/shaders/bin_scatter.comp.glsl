#version 460
// Worklist pass, phase 3 of the bins shading strategy (Nanite's shading
// bins): every shading record is written into its bin, laid out by the sort,
// so each material's records of each rank lie packed and a dispatch shades
// them with no idle invocation. One invocation per tile reads the runs of
// records the build staged for it and reserves each run in its bin with one
// atomic, so each run's records lie side by side in the bin (they share the
// tile's light list).
#include "common.glsl"

layout(local_size_x = kCullTilesPerGroup) in;
layout(constant_id = kSpecSamples) const uint SAMPLES = 1;
layout(set = kSetPass, binding = kBindWorklistBinWork, scalar) buffer Bins { BinWork bins[]; };
layout(set = kSetPass, binding = kBindWorklistBinRecords, scalar) writeonly buffer BinRecords { uint binRecords[]; };
layout(set = kSetPass, binding = kBindWorklistBinStaging, scalar) readonly buffer Staging { uint binStaging[]; };
layout(set = kSetPass, binding = kBindWorklistBinTileRecords, scalar) readonly buffer TileRecords { uint binTileRecords[]; };

// Scatters the runs staged at [i, end) of the tile.
void scatter(uint tile, uint i, uint end) {
    uint capacity = uint(binRecords.length());  // the sort's layout fits the records exactly: a guard only
    for (; i < end; ++i) {
        uint run = binStaging[i], n = binRunPixels(run), pixel = binRecordPixel(run), s = binRecordSample(run);
        uint first = atomicAdd(bins[binRunBin(run)].cursor, n);
        for (uint j = 0u; j < n; ++j)
            if (first + j < capacity) binRecords[first + j] = binRecord(tile, pixel + j, s);
    }
}

void main() {
    uint tile = gl_GlobalInvocationID.x;
    if (tile >= frame.tilesX * frame.tilesY) return;
    // First records' runs at the front of the tile's slots, further ones' at the back.
    uint stage0 = tile * kTilePixels * SAMPLES, stageEnd = stage0 + kTilePixels * SAMPLES;
    uint counts = binTileRecords[tile];
    scatter(tile, stage0, stage0 + (counts & 0xFFFFu));
    scatter(tile, stageEnd - (counts >> 16u), stageEnd);
}
