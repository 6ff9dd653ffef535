#version 460
// Occlusion culling's triangle steps: within the clusters the cluster step
// (cluster_cull.comp.glsl) keeps, only the triangles that may be seen are
// drawn. A cluster with one visible triangle would otherwise draw all of
// them, and those hidden triangles are most of what a culled raster pass
// pays for (docs/results/llvmpipe-2core/culling/README.md). Per-triangle
// culling in compute before the draw, as in Wihlidal, "Optimizing the
// Graphics Pipeline with Compute" (GDC 2016), and niagara's and Nanite's
// visibility of the previous frame.
//
// Each slot owns a region of the culled index buffer holding its cluster's
// triangles in mesh order (ClusterSlot::indexBase); a triangle left out is
// written degenerate (its three indices alike), which no rasterizer draws.
// gl_PrimitiveID still counts it, so the visibility ID stays (instance,
// triangle) and the draw order stays the mesh's.
//
// LATE=0, the early step: for each cluster the early phase draws, its
// region holds the triangles visible the frame before (the history's bits).
// LATE=1, the late step: for each cluster in view not behind the depth
// pyramid as a whole, every triangle is tested against the pyramid (with
// the frustum), exactly as the cluster step tests a box; the visible ones
// are the history for the next frame, and where some of them the early
// phase did not draw, the cluster is drawn late with its region holding
// them all, which the late draws and the forward colour pass's draws of
// both phases read. The same argument as for clusters keeps every visible
// triangle: one the early phase drew that the test leaves out is behind
// the final depth (by the margin, so never tied nearest) and needs no
// second draw.
//
// One invocation per cluster of the phase's list, walking its triangles: a
// CPU device runs an invocation per SIMD lane, and a workgroup per cluster
// would load the cluster's records once per triangle and wait at barriers
// (measured on lavapipe: the late step 2.4x slower on the ecosystem); a GPU
// has enough clusters in view to stay busy.
#include "cluster_cull.glsl"
#include "fragments/vertex.glsl"

layout(local_size_x = kClusterCullGroup) in;
layout(set = kSetPass, binding = kBindClusterIndices, scalar) buffer Culled { uint culled[]; };
layout(set = kSetPass, binding = kBindClusterMasks, scalar) buffer Masks { uint masks[]; };

// Writes the slot's region: triangle t's indices where bit t of `keep`,
// else degenerate on the cluster's first vertex (one vertex to shade).
// The region outlives the frame, and its mask says what it holds: a
// cluster whose triangles stay the same is not written again.
void writeTriangles(uint slot, ClusterSlot s, Cluster c, GpuInstance inst, uint keep) {
    if (masks[slot] == keep) return;
    masks[slot] = keep;
    uint src = inst.indexBase + 3u * c.firstTriangle;
    uint first = sceneIndex(src);
    for (uint t = 0u; t < c.triangleCount; ++t) {
        bool kept = ((keep >> t) & 1u) != 0u;
        for (uint k = 0u; k < 3u; ++k) culled[s.indexBase + 3u * t + k] = kept ? sceneIndex(src + 3u * t + k) : first;
    }
}

#if LATE
// Whether triangle t may own a sample: not when its three vertices lie
// outside one clip plane, or when its nearest depth is behind the pyramid's
// farthest over its pixels. A triangle with a vertex behind the eye is not
// tested (one in front of the near plane has a negative nearest depth,
// which no pyramid hides). The vertices are placed as the raster passes' vertex stage
// places them (the material's vertex shader: foliage moves).
bool mayBeSeen(Cluster c, GpuInstance inst, GpuMaterial mat, uint t) {
    uint base = inst.indexBase + 3u * (c.firstTriangle + t);
    mat3 linear = mat3(inst.objectToWorld);
    vec3 origin = inst.objectToWorld[3];
    vec4 clip[3];
    for (uint k = 0u; k < 3u; ++k) {
        vec3 pos = sceneVertex(inst.vertexBase + sceneIndex(base + k)).position;
        precise vec3 world = ShadeVertexLocal(mat.vertexShader, linear, origin, mat.vertexParams, pos) + origin;
        precise vec4 cl = frame.viewProj * vec4(world, 1.0);
        clip[k] = cl;
    }
    // All three outside one plane of the clip volume (Vulkan: -w <= x, y <= w, 0 <= z <= w): clipped away.
    vec3 x = vec3(clip[0].x, clip[1].x, clip[2].x), y = vec3(clip[0].y, clip[1].y, clip[2].y);
    vec3 z = vec3(clip[0].z, clip[1].z, clip[2].z), w = vec3(clip[0].w, clip[1].w, clip[2].w);
    if (all(lessThan(x, -w)) || all(greaterThan(x, w)) || all(lessThan(y, -w)) || all(greaterThan(y, w)) ||
        all(lessThan(z, vec3(0.0))) || all(greaterThan(z, w)))
        return false;
    vec2 lo = vec2(1e30), hi = vec2(-1e30);
    float nearest = 1.0;
    for (uint k = 0u; k < 3u; ++k) {
        if (clip[k].w <= 0.0) return true;
        vec3 ndc = clip[k].xyz / clip[k].w;
        lo = min(lo, ndc.xy);
        hi = max(hi, ndc.xy);
        nearest = min(nearest, ndc.z);
    }
    ivec2 a, b;
    pixelRect(lo, hi, a, b);
    return nearest <= pyramidDepth(a, b) + kDepthMargin;
}
#endif

void main() {
    const uint phase = LATE != 0 ? 1u : 0u;
    uint count = stats.listedClusters[phase];
    for (uint k = gl_GlobalInvocationID.x; k < count; k += gl_NumWorkGroups.x * gl_WorkGroupSize.x) {
        uint slot = triangleList[phase * p.slotCount + k];
        ClusterSlot s = slots[slot];
        Cluster c = clusters[s.cluster];
        GpuInstance inst = instances[s.instance];
        uint all = allTriangles(c);
#if !LATE
        uint keep = history[slot] & all;
        writeTriangles(slot, s, c, inst, keep);
#else
        GpuMaterial mat = materials[inst.material];
        uint v = visible[slot];
        uint seen = 0u;
        for (uint t = 0u; t < c.triangleCount; ++t)
            if (mayBeSeen(c, inst, mat, t)) seen |= 1u << t;
        // What the early phase drew: the compute rasterizer draws whole clusters.
        uint early = (v & kSlotDrawnEarly) == 0u ? 0u : (v & kSlotCompute) != 0u ? all : history[slot] & all;
        uint fresh = seen & ~early;
        history[slot] = seen;
        if (fresh == 0u) {
            if (early == 0u) {  // behind the pyramid triangle by triangle
                atomicAdd(stats.occlusionClusters, 1u);
                atomicAdd(stats.occlusionTriangles, c.triangleCount);
            }
            continue;
        }
        bool compute = early == 0u && (v & kSlotComputeLate) != 0u;
        if (compute) {
            addToComputeList(slot, 1u, c);
        } else {
            writeTriangles(slot, s, c, inst, seen);
        }
        visible[slot] = v | kSlotDrawnLate | (compute ? kSlotCompute : 0u);
        atomicMax(stats.lateRankBound, p.slotCount - s.rank);
        uint n = compute ? c.triangleCount : uint(bitCount(fresh));
        if (early == 0u) {
            atomicAdd(stats.drawnClusters, 1u);
            if (c.triangleCount > n) atomicAdd(stats.hiddenTriangles, c.triangleCount - n);
        } else {  // the early phase counted it, and its other triangles as hidden
            atomicAdd(stats.hiddenTriangles, uint(-int(n)));
        }
        atomicAdd(stats.drawnTriangles, n);
        atomicAdd(stats.lateClusters, 1u);
        atomicAdd(stats.lateTriangles, n);
#endif
    }
}
