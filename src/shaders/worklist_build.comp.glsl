#version 460
// Worklist pass, phase 1 (paper §3.2): each 16x8 tile of the visibility
// buffer emits one (tile, material) record, eight bytes, for every material
// with at least one sample in the tile, in ascending material order.
// One invocation per tile (kCullTilesPerGroup tiles a workgroup), each with
// its own material bitmask in group-shared memory: no barriers, and one
// global atomic per tile, so the fixed cost of a workgroup is paid once for
// many tiles and a tile costs what its samples cost.
// OIT builds read the transparent layers' per-pixel lists instead
// (oit_visibility.frag.glsl): a tile's records are the materials of its
// layers that the resolve gave a weight.
#include "common.glsl"
#include "vis_sampling.glsl"

layout(local_size_x = kCullTilesPerGroup) in;
#if OIT
layout(set = kSetPass, binding = kBindWorklistOitHeads, scalar) readonly buffer Heads { uint heads[]; };
layout(set = kSetPass, binding = kBindWorklistOitNodes, scalar) readonly buffer Nodes { OitNode nodes[]; };
#else
layout(set = kSetPass, binding = kBindWorklistIds) uniform VB_USAMPLER visIds;
#endif
layout(set = kSetPass, binding = kBindWorklistWork, scalar) buffer Work { WorklistHeader header; MaterialWork work[]; };
layout(set = kSetPass, binding = kBindWorklistRecords, scalar) writeonly buffer Records { uvec2 records[]; };
layout(push_constant, scalar) uniform Push { WorklistPush pc; };

const uint kMaskWords = kMaxMaterials / 32u;
shared uint sMask[kCullTilesPerGroup * kMaskWords];  // invocation i owns words [i * kMaskWords, +kMaskWords)

void main() {
    uint tile = gl_GlobalInvocationID.x;
    if (tile >= frame.tilesX * frame.tilesY) return;
    uint mask0 = gl_LocalInvocationIndex * kMaskWords;
    uint words = (frame.materialCount + 31u) / 32u;
    for (uint w = 0u; w < words; ++w) sMask[mask0 + w] = 0u;

    ivec2 q0 = ivec2(uvec2(tile % frame.tilesX, tile / frame.tilesX) * uvec2(kTileWidth, kTileHeight));
    ivec2 q1 = min(q0 + ivec2(kTileWidth, kTileHeight), ivec2(frame.width, frame.height));
    // Neighbouring samples mostly repeat an ID and neighbouring IDs a
    // material: decode and look up changes only.
    uvec2 last = uvec2(kBackgroundId);
    uint lastMaterial = kBackgroundId, count = 0u;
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
