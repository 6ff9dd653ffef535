#version 460
// Cluster culling's second step (cluster_cull.comp.glsl decided which
// clusters are drawn): one invocation per span of an instance's draw slots
// (ClusterSpan, at most kClusterSpanSlots) walks them in order and writes
// one indexed draw per run of consecutive kept clusters, which are
// consecutive triangles of its mesh, packed from the span's first slot, and
// the number of draws. The raster passes draw them with an indirect
// count, so a frame pays per run, not per cluster, and the kept triangles
// draw in the mesh's order: the depth test resolves ties as without culling.
//
// Occlusion culling's late draws come after every early one, and the depth
// test (LESS_OR_EQUAL) gives a sample whose nearest depth two triangles
// share to the one drawn last. Without culling that is the later in the draw
// order. So the late draws also repeat every early-drawn cluster from the
// least rank the late phase draws on, in the draw order: among the
// triangles tied nearest at a sample, the last in the draw order is then
// drawn last (a repeated one changes only samples where it is tied nearest).
// A frame that finds nothing new (a still camera) repeats nothing.
//
// Under occlusion culling the draws index the culled index buffer
// (triangle_cull.comp.glsl), whose regions hold each slot's triangles in
// mesh order with the hidden ones degenerate: a run's indices are
// consecutive there as in the mesh.
#include "common.glsl"
#include "shared/cluster.h"

layout(local_size_x = kClusterCullGroup) in;
layout(set = kSetPass, binding = kBindClusterClusters, scalar) readonly buffer Clusters { Cluster clusters[]; };
layout(set = kSetPass, binding = kBindClusterSlots, scalar) readonly buffer Slots { ClusterSlot slots[]; };
layout(set = kSetPass, binding = kBindClusterDraws, scalar) writeonly buffer Draws { ClusterDrawArgs draws[]; };
layout(set = kSetPass, binding = kBindClusterVisible, scalar) readonly buffer Visible { uint visible[]; };
layout(set = kSetPass, binding = kBindClusterSpans, scalar) readonly buffer Spans { ClusterSpan spans[]; };
layout(set = kSetPass, binding = kBindClusterCounts, scalar) writeonly buffer Counts { uint counts[]; };
layout(set = kSetPass, binding = kBindClusterStats, scalar) buffer Stats { CullStats stats; };
layout(set = kSetPass, binding = kBindClusterMasks, scalar) readonly buffer Masks { uint masks[]; };
// Which slots to draw: those with a bit of `mask` (kSlotDrawn*): one phase's
// or both; with `repeat` (the late draws), also the early ones from the late
// phase's least rank on.
layout(push_constant, scalar) uniform Push {
    uint spanCount;
    uint mask;
    uint repeat;
    uint slotCount;
    uint culledIndices;  // 1: occlusion culling's culled index buffer (ClusterSlot::indexBase)
};

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= spanCount) return;
    ClusterSpan span = spans[i];
    GpuInstance inst = instances[span.instance];
    // An instance's slots are its mesh's clusters in order, each cluster's
    // triangles following the one before's: a run is [first, first + count).
    uint n = 0u, first = 0u, firstIndex = 0u, count = 0u;
    uint end = span.firstSlot + span.slotCount;
    // Nothing drawn late (a still camera): no late draw, none repeated either.
    if (repeat != 0u && stats.lateRankBound == 0u) {
        counts[i] = 0u;
        return;
    }
    uint repeatFrom = repeat != 0u ? slotCount - stats.lateRankBound : 0xFFFFFFFFu;
    for (uint s = span.firstSlot; s <= end; ++s) {
        bool kept = false, repeated = false;
        if (s < end) {
            uint v = visible[s];
            // The compute rasterizer draws its clusters itself (compute_raster.comp.glsl).
            bool hardware = (v & kSlotCompute) == 0u;
            kept = hardware && (v & mask) != 0u;
            repeated = !kept && hardware && (v & kSlotDrawnEarly) != 0u && slots[s].rank >= repeatFrom;
            kept = kept || repeated;
        }
        if (kept) {
            Cluster c = clusters[slots[s].cluster];
            if (repeated) {
                atomicAdd(stats.redrawnClusters, 1u);
                atomicAdd(stats.redrawnTriangles, culledIndices != 0u ? uint(bitCount(masks[s])) : c.triangleCount);
            }
            if (count == 0u) {
                first = c.firstTriangle;
                firstIndex = culledIndices != 0u ? slots[s].indexBase : inst.indexBase + 3u * first;
            }
            count += c.triangleCount;
        } else if (count > 0u) {  // the run ends: one draw
            draws[span.firstSlot + n] = ClusterDrawArgs(3u * count, 1u, firstIndex, int(inst.vertexBase), first);
            n++;
            count = 0u;
        }
    }
    counts[i] = n;
}
