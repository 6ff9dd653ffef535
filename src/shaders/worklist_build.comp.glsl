#version 460
// Worklist pass, phase 1 (paper §3.2): each 16x8 tile of the visibility
// buffer emits one (tile, material) record, eight bytes, for every material
// with at least one sample in the tile, in ascending material order.
// One invocation per tile (kCullTilesPerGroup tiles a workgroup; background
// tiles, by the light lists' tile coverage, stop at once), each with
// its own material bitmask in group-shared memory: no barriers, and one
// global atomic per tile, so the fixed cost of a workgroup is paid once for
// many tiles and a tile costs what its samples cost.
// OIT builds read the transparent layers' per-pixel lists instead
// (oit_visibility.frag.glsl): a tile's records are the materials of its
// layers that the resolve gave a weight. BINS builds (the bins shading
// strategy) also count every shading record (§3.3: a unique ID of a pixel)
// into its bin, rank * materials + material (rank: its place among the
// pixel's records), one global atomic per run along the tile's scan, and
// stage the runs in the tile's own slots for the scatter.
#include "common.glsl"
#include "vis_sampling.glsl"

layout(local_size_x = kCullTilesPerGroup) in;
#if OIT
layout(set = kSetPass, binding = kBindWorklistOitHeads, scalar) readonly buffer Heads { uint heads[]; };
layout(set = kSetPass, binding = kBindWorklistOitNodes, scalar) readonly buffer Nodes { OitNode nodes[]; };
#else
layout(set = kSetPass, binding = kBindWorklistIds) uniform VB_USAMPLER visIds;
layout(set = kSetPass, binding = kBindWorklistTileCoverage, scalar) readonly buffer TileCoverage { uint tileCoverage[]; };
#endif
#if BINS
layout(constant_id = kSpecSamples) const uint SAMPLES = 1;
layout(set = kSetPass, binding = kBindWorklistBinWork, scalar) buffer Bins { BinWork bins[]; };
layout(set = kSetPass, binding = kBindWorklistBinStaging, scalar) writeonly buffer Staging { uint binStaging[]; };
layout(set = kSetPass, binding = kBindWorklistBinTileRecords, scalar) writeonly buffer TileRecords { uint binTileRecords[]; };
#include "unique_samples.glsl"
const uint kNoBin = 0xFFFFFFFFu;
#endif
layout(set = kSetPass, binding = kBindWorklistWork, scalar) buffer Work { WorklistHeader header; MaterialWork work[]; };
layout(set = kSetPass, binding = kBindWorklistRecords, scalar) writeonly buffer Records { uvec2 records[]; };
layout(push_constant, scalar) uniform Push { WorklistPush pc; };

const uint kMaskWords = kMaxMaterials / 32u;
shared uint sMask[kCullTilesPerGroup * kMaskWords];  // invocation i owns words [i * kMaskWords, +kMaskWords)

#if BINS
// Staging: a run's entry, one atomic for its bin's count.
void stageRun(uint slot, uint bin, uint first, uint s, uint n) {
    binStaging[slot] = binRun(bin, first, s, n);
    atomicAdd(bins[bin].count, n);
}
#endif

void main() {
    uint tile = gl_GlobalInvocationID.x;
    if (tile >= frame.tilesX * frame.tilesY) return;
#if !OIT
    // A background tile (the light lists read its depths) has no records:
    // the build costs what the covered tiles hold, not the screen.
    if (tileCoverage[tile] == 0u) {
#if BINS
        binTileRecords[tile] = 0u;
#endif
        return;
    }
#endif
    uint mask0 = gl_LocalInvocationIndex * kMaskWords;
    uint words = (frame.materialCount + 31u) / 32u;
    for (uint w = 0u; w < words; ++w) sMask[mask0 + w] = 0u;

    ivec2 q0 = ivec2(uvec2(tile % frame.tilesX, tile / frame.tilesX) * uvec2(kTileWidth, kTileHeight));
    ivec2 q1 = min(q0 + ivec2(kTileWidth, kTileHeight), ivec2(frame.width, frame.height));
    uint count = 0u;
#if BINS
    // Records (bin, pixel, first sample) staged in the tile's own slots for
    // the scatter and counted into their bins: a pixel's first records in
    // runs of consecutive pixels of one bin and first sample, from the
    // front; its further ones (edges only) one by one from the back, so
    // they do not break the runs.
    uint stage0 = tile * kTilePixels * SAMPLES, stageEnd = stage0 + kTilePixels * SAMPLES - 1u;
    uint runBin = kNoBin, runFirst = 0u, runSample = 0u, runCount = 0u, staged = 0u, further = 0u;
    uvec2 lastRaw = uvec2(kBackgroundId);
    uint lastMaterial = kBackgroundId, lastMasked = kBackgroundId;
    for (int y = q0.y; y < q1.y; ++y)
        for (int x = q0.x; x < q1.x; ++x) {
            ivec2 p = ivec2(x, y);
            uint local = uint(y - q0.y) * kTileWidth + uint(x - q0.x);
            // §3.3's records: the samples that start a unique ID. A loop over
            // them, not over the samples, ends as soon as no lane has another
            // (most pixels have one).
            uvec2 raw[kMaxSamples];
            for (uint s = 0; s < SAMPLES; ++s) raw[s] = VB_FETCH(visIds, p, s).xy;
            uint rank = 0u;
            for (uint starts = uniqueStarts(raw); starts != 0u; starts &= starts - 1u) {
                uint s = uint(findLSB(starts));
                uvec2 id = raw[0];
                for (uint t = 1; t < SAMPLES; ++t) id = t == s ? raw[t] : id;  // static indices: registers
                if (id != lastRaw) {
                    lastRaw = id;
                    uvec2 decoded = decodeSample(id);
                    lastMaterial = decoded.x == kBackgroundId ? kBackgroundId : instances[decoded.x].material;
                }
                uint m = lastMaterial;
                if (m == kBackgroundId) continue;
                if (m != lastMasked) {
                    uint bit = 1u << (m & 31u);
                    if ((sMask[mask0 + (m >> 5)] & bit) == 0u) count++;
                    sMask[mask0 + (m >> 5)] |= bit;
                    lastMasked = m;
                }
                uint bin = rank * frame.materialCount + m;
                if (rank++ > 0u) {
                    stageRun(stageEnd - further++, bin, local, s, 1u);  // edges: a run each
                } else if (bin == runBin && s == runSample && local == runFirst + runCount) {
                    runCount++;
                } else {
                    if (runCount > 0u) stageRun(stage0 + staged++, runBin, runFirst, runSample, runCount);
                    runBin = bin, runFirst = local, runSample = s, runCount = 1u;
                }
            }
        }
    if (runCount > 0u) stageRun(stage0 + staged++, runBin, runFirst, runSample, runCount);
    binTileRecords[tile] = staged | (further << 16u);
#else
    // Neighbouring samples mostly repeat an ID and neighbouring IDs a
    // material: decode and look up changes only.
    uvec2 last = uvec2(kBackgroundId);
    uint lastMaterial = kBackgroundId;
    for (int y = q0.y; y < q1.y; ++y)
        for (int x = q0.x; x < q1.x; ++x) {
#if OIT
            uint n = heads[y * frame.width + x];
            for (uint prev = n + 1u; n != kOitEnd && n < prev; prev = n, n = nodes[n].next) {
                if ((nodes[n].cover >> 16) == 0u) continue;  // weighs nothing: not shaded
                uvec2 raw = uvec2(nodes[n].id, kBackgroundId);
#else
            for (uint s = 0; s < frame.samples; ++s) {
                uvec2 raw = VB_FETCH(visIds, ivec2(x, y), s).xy;
#endif
                if (raw == last) continue;
                last = raw;
                uvec2 id = decodeSample(raw);
                if (id.x == kBackgroundId) continue;
                uint m = instances[id.x].material;
                if (m == lastMaterial) continue;
                lastMaterial = m;
                uint bit = 1u << (m & 31u);
                if ((sMask[mask0 + (m >> 5)] & bit) == 0u) count++;
                sMask[mask0 + (m >> 5)] |= bit;
            }
        }
#endif
    if (count == 0u) return;  // background tile: no records

    // The sort counts records per material, so no two tiles contend on a material's counter.
    uint slot = atomicAdd(header.recordCount, count);
    for (uint w = 0u; w < words; ++w) {
        uint bits = sMask[mask0 + w];
        while (bits != 0u) {
            uint m = w * 32u + uint(findLSB(bits));
            bits &= bits - 1u;
            if (slot < pc.recordCapacity) records[slot] = uvec2(tile, m);  // capacity is the worst case: never taken
            slot++;
        }
    }
}
