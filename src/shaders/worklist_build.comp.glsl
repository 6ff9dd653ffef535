#version 460
// Worklist pass, phase 1 (paper §3.2): one workgroup per 16x8 tile reads the
// visibility buffer and emits one (tile, material) record, eight bytes, for
// every material with at least one sample in the tile.
#include "common.glsl"
#include "vis_sampling.glsl"

layout(local_size_x = 16, local_size_y = 8) in;
layout(set = kSetPass, binding = kBindWorklistIds) uniform VB_USAMPLER visIds;
layout(set = kSetPass, binding = kBindWorklistWork, scalar) buffer Work { WorklistHeader header; MaterialWork work[]; };
layout(set = kSetPass, binding = kBindWorklistRecords, scalar) writeonly buffer Records { uvec2 records[]; };
layout(push_constant, scalar) uniform Push { WorklistPush pc; };

shared uint sMask[kMaxMaterials / 32];
shared uint sTileRecords, sTileBase;

void main() {
    uint local = gl_LocalInvocationIndex;
    for (uint w = local; w < kMaxMaterials / 32; w += kTilePixels) sMask[w] = 0u;
    if (local == 0) sTileRecords = 0u;
    barrier();
    ivec2 pixel = ivec2(gl_WorkGroupID.xy * uvec2(kTileWidth, kTileHeight) + gl_LocalInvocationID.xy);
    if (all(lessThan(pixel, ivec2(frame.width, frame.height)))) {
        // Neighbouring samples mostly repeat an ID: decode (and look up) changes only.
        uvec2 last = uvec2(0u);
        for (uint s = 0; s < frame.samples; ++s) {
            uvec2 raw = VB_FETCH(visIds, pixel, s).xy;
            if (s > 0u && raw == last) continue;
            last = raw;
            uvec2 id = decodeSample(raw);
            if (id.x == kBackgroundId) continue;
            uint m = instances[id.x].material;
            atomicOr(sMask[m >> 5], 1u << (m & 31u));
        }
    }
    barrier();
    // One global atomic per tile reserves its records; the sort counts them
    // per material, so no two tiles contend on a material's counter.
    uint tile = gl_WorkGroupID.y * frame.tilesX + gl_WorkGroupID.x;
    uint words = (frame.materialCount + 31u) / 32u;
    uint localOffset = 0u;
    if (local < words) localOffset = atomicAdd(sTileRecords, bitCount(sMask[local]));
    barrier();
    if (local == 0) sTileBase = atomicAdd(header.recordCount, sTileRecords);
    barrier();
    if (local < words) {  // words <= kMaxMaterials / 32 < kTilePixels
        uint bits = sMask[local];
        uint slot = sTileBase + localOffset;
        while (bits != 0u) {
            uint m = local * 32u + uint(findLSB(bits));
            bits &= bits - 1u;
            if (slot < pc.recordCapacity) records[slot] = uvec2(tile, m);  // capacity is the worst case: never taken
            slot++;
        }
    }
}
