#version 460
// Worklist pass, phase 2 (paper §3.2): a counting sort of the records by
// material into one packed tile list, the per-material offsets into it, and
// the indirect dispatch (and draw) arguments of the shading pass. One workgroup; the
// histogram and the scatter cursors live in shared memory. No CPU readback.
// BINS builds also lay the shading bins out one after another (offsets and
// scatter cursors) and give each its dispatch arguments.
#include "common.glsl"

layout(local_size_x = 256) in;
layout(set = kSetPass, binding = kBindWorklistWork, scalar) buffer Work { WorklistHeader header; MaterialWork work[]; };
layout(set = kSetPass, binding = kBindWorklistRecords, scalar) readonly buffer Records { uvec2 records[]; };
layout(set = kSetPass, binding = kBindWorklistTileList, scalar) writeonly buffer TileList { uint tileList[]; };
layout(set = kSetPass, binding = kBindWorklistDispatch, scalar) writeonly buffer Dispatch { DispatchArgs dispatchArgs[]; };
layout(set = kSetPass, binding = kBindWorklistDraws, scalar) writeonly buffer Draws { MaterialDraw draws[]; };
layout(push_constant, scalar) uniform Push { WorklistPush pc; };
#if BINS
layout(set = kSetPass, binding = kBindWorklistBinWork, scalar) buffer Bins { BinWork bins[]; };
layout(set = kSetPass, binding = kBindWorklistBinDispatch, scalar) writeonly buffer BinDispatch { DispatchArgs binDispatch[]; };
#endif

shared uint sCount[kMaxMaterials];   // tiles per material, then the scatter cursor
shared uint sPartial[256];

// The workgroup's exclusive prefix sum of each thread's `sum`.
uint exclusivePrefix(uint sum) {
    uint t = gl_LocalInvocationIndex;
    sPartial[t] = sum;
    barrier();
    for (uint stride = 1u; stride < 256u; stride <<= 1u) {
        uint v = t >= stride ? sPartial[t - stride] : 0u;
        barrier();
        sPartial[t] += v;
        barrier();
    }
    uint prefix = sPartial[t] - sum;
    barrier();
    return prefix;
}

// Two-dimensional when there are more groups than one dimension of a
// dispatch may hold (maxComputeWorkGroupCount[0], 65535 at least): the
// fewest rows, each as short as they allow, so fewer than a row's worth idle.
DispatchArgs dispatchOf(uint groups) {
    uint rows = (groups + pc.maxGroupsX - 1u) / pc.maxGroupsX;
    return DispatchArgs(rows == 0u ? 0u : (groups + rows - 1u) / rows, rows, 1u);
}

void main() {
    uint t = gl_LocalInvocationIndex;
    uint materials = frame.materialCount;
    for (uint m = t; m < materials; m += 256u) sCount[m] = 0u;
    barrier();
    uint n = min(header.recordCount, pc.recordCapacity);
    for (uint i = t; i < n; i += 256u) atomicAdd(sCount[records[i].y], 1u);
    barrier();

    // Exclusive prefix sum: each thread sums a contiguous run of materials,
    // then the 256 partial sums are scanned.
    uint perThread = (materials + 255u) / 256u;
    uint first = t * perThread, end = min(first + perThread, materials);
    uint sum = 0;
    for (uint m = first; m < end; ++m) sum += sCount[m];
    uint running = exclusivePrefix(sum);
    for (uint m = first; m < end; ++m) {
        uint count = sCount[m];
        work[m].tileCount = count;
        work[m].tileOffset = running;
        dispatchArgs[m] = dispatchOf(count);
        // A rectangle per tile; gl_InstanceIndex indexes the tile list.
        draws[m] = MaterialDraw(DrawArgs(6u, count, 0u, running), count > 0u ? 1u : 0u);
        sCount[m] = running;  // becomes the material's scatter cursor
        running += count;
    }
    barrier();
    for (uint i = t; i < n; i += 256u) {
        uvec2 r = records[i];
        tileList[atomicAdd(sCount[r.y], 1u)] = r.x;
    }

#if BINS
    // The bins, rank-major: each thread lays out a contiguous run of them.
    uint binCount = materials * frame.samples;
    uint binsPerThread = (binCount + 255u) / 256u;
    uint b0 = t * binsPerThread, b1 = min(b0 + binsPerThread, binCount);
    uint binned = 0u;
    for (uint b = b0; b < b1; ++b) binned += bins[b].count;
    uint offset = exclusivePrefix(binned);
    for (uint b = b0; b < b1; ++b) {
        uint c = bins[b].count;
        bins[b].offset = offset;
        bins[b].cursor = offset;
        binDispatch[b] = dispatchOf((c + kBinGroupSize - 1u) / kBinGroupSize);
        offset += c;
    }
#endif
}
