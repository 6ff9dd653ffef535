#version 460
// Cluster culling, shared by every raster pass (visibility, depth prepass,
// G-buffer, forward): one invocation per draw slot (an instance's cluster)
// decides whether the cluster is drawn: not where its bounding sphere lies
// outside the view frustum or its normal cone faces away from the camera
// (meshopt_computeMeshletBounds; the test as in zeux's niagara and
// meshoptimizer's documentation). cluster_runs.comp.glsl then turns each
// instance's kept clusters into draws.
//
// Occlusion culling runs it twice a frame, as niagara and Bevy do. The early
// phase draws what passes the frustum and cone tests and was visible the
// frame before ("cluster history"). The late phase tests every cluster in
// view against the depth pyramid of what the early phase drew
// (depth_pyramid.comp.glsl), draws those in front of it that the early
// phase did not draw, and keeps which are visible for the next frame. What
// the early phase drew is nearer than or as near as the frame's final depth
// everywhere, so a cluster behind the pyramid is behind the final depth:
// culling never removes a visible triangle.
//
// Occlusion culling goes on to the triangles of the clusters it keeps
// (triangle_cull.comp.glsl): the history holds a bit per triangle, the
// early phase lists its drawn clusters for the early triangle step, which
// draws only the triangles visible the frame before, and the late phase
// lists every cluster in view that is not behind the pyramid as a whole for
// the late triangle steps, and its triangles for their test against the
// early phase's depth.
#include "cluster_cull.glsl"
#include "shared/foliage.h"

layout(local_size_x = kClusterCullGroup) in;

// A cosine margin on the cone test: a triangle almost edge-on to the camera
// may still come out front-facing once the rasterizer snaps its vertices.
const float kConeMargin = 1e-3;

// Outside one of the clip volume's planes (Vulkan: -w <= x, y <= w, 0 <= z <= w),
// by the sphere's radius (Gribb and Hartmann's planes from the matrix rows).
bool outsideFrustum(vec3 centre, float radius) {
    mat4 m = transpose(frame.viewProj);
    vec4 planes[6] = vec4[6](m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1], m[2], m[3] - m[2]);
    bool outside = false;
    for (int i = 0; i < 6; ++i)
        outside = outside || dot(planes[i].xyz, centre) + planes[i].w < -radius * length(planes[i].xyz);
    return outside;
}

#if LATE
// Behind the pyramid: the nearest depth of the cluster's screen rectangle
// is farther than the pyramid's farthest over it. A cube crossing the near
// plane is never occluded.
bool behindPyramid(ScreenRect r) {
    return r.valid && !pyramidShows(r.a, r.b, r.nearest);
}
#endif

void main() {
    uint slot = gl_GlobalInvocationID.x;
    if (slot >= p.slotCount) return;
    ClusterSlot s = slots[slot];
    Cluster c = clusters[s.cluster];
    GpuInstance inst = instances[s.instance];
    GpuMaterial mat = materials[inst.material];
    mat3 linear = mat3(inst.objectToWorld);
    vec3 centre = linear * c.center + inst.objectToWorld[3];
    float scale = max(max(length(linear[0]), length(linear[1])), length(linear[2]));
    float radius = c.radius * scale;
    if (mat.vertexShader == kVertexFoliage) {
        // foliageOffset's largest displacement at the cluster's highest point.
        float sway = max(c.center.y + c.radius, 0.0);
        radius += abs(mat.vertexParams.x) * sway * sway * 1.17;  // |(1, 0.6)| < 1.17
    }
#if !LATE  // the late phase reads the early one's tests from the slot's word
    bool frustum = outsideFrustum(centre, radius);
    // The cone in object space, with the camera taken there: a triangle's
    // facing is the sign of a triple product, which an invertible linear map
    // keeps (or flips for all alike, as the pipeline's front face does).
    vec3 eye = transpose(inst.normalToWorld) * (frame.cameraPos - inst.objectToWorld[3]);
    bool cone = !frustum && (s.flags & kSlotConeTest) != 0u && c.coneCutoff < 1.0 &&
                dot(normalize(c.coneApex - eye), c.coneAxis) >= c.coneCutoff + kConeMargin;
    bool inView = !frustum && !cone;
#endif
    // The box the screen rectangle comes from: the vertices' box for a static
    // instance, the sphere's cube grown by the sway for foliage.
    vec3 boxCentre = centre;
    mat3 boxAxes = mat3(radius);
    if (mat.vertexShader != kVertexFoliage) {
        boxCentre = linear * (0.5 * (c.boxMin + c.boxMax)) + inst.objectToWorld[3];
        vec3 extent = 0.5 * (c.boxMax - c.boxMin);
        boxAxes = mat3(linear[0] * extent.x, linear[1] * extent.y, linear[2] * extent.z);
    }
#if LATE
    uint v = visible[slot];
    if ((v & kSlotInView) == 0u) {
        history[slot] = 0u;
        return;
    }
    ScreenRect rect = screenRect(boxCentre, boxAxes);
    if (behindPyramid(rect)) {
        history[slot] = 0u;
        if ((v & kSlotDrawnEarly) == 0u) {
            atomicAdd(stats.occlusionClusters, 1u);
            atomicAdd(stats.occlusionTriangles, c.triangleCount);
        }
        return;
    }
    // Not behind it as a whole: the late triangle step tests its triangles,
    // draws those found visible that the early phase did not draw, and
    // keeps which are visible (triangle_cull.comp.glsl).
    if (p.triangles != 0u) {
        if ((v & kSlotDrawnEarly) == 0u && computeRaster(s, c, rect)) visible[slot] = v | kSlotComputeLate;
        triangleList[p.slotCount + atomicAdd(stats.listedClusters[1], 1u)] = slot;
        // Its triangles go to the late test, but those the early phase drew
        // stay visible untested save on the slot's refresh turn.
        uint all = allTriangles(c);
        uint early = earlyTriangles(slot, v, c);
        bool refresh = (v & kSlotRetest) != 0u || (slot + stats.frame) % kHistoryRefreshFrames == 0u;
        uint untested = refresh ? 0u : early;
        triangleSeen[slot] = untested;
        uint todo = all & ~untested;
        uint at = atomicAdd(stats.listedTriangles, uint(bitCount(todo)));
        for (; todo != 0u; todo &= todo - 1u) triangleTests[at++] = slot * kClusterTriangles + uint(findLSB(todo));
        return;
    }
    // Without the triangle steps: the cluster is visible, all its triangles.
    history[slot] = allTriangles(c);
    if ((v & kSlotDrawnEarly) != 0u) return;  // drawn and counted
    bool compute = computeRaster(s, c, rect);
    if (compute) addToComputeList(slot, 1u, c);
    visible[slot] = v | kSlotDrawnLate | (compute ? kSlotCompute : 0u);
    atomicMax(stats.lateRankBound, p.slotCount - s.rank);
    atomicAdd(stats.drawnClusters, 1u);
    atomicAdd(stats.drawnTriangles, c.triangleCount);
    atomicAdd(stats.lateClusters, 1u);
    atomicAdd(stats.lateTriangles, c.triangleCount);
#else
    // The frustum phase draws all in view, the early phase those with a
    // triangle visible the frame before: with the triangle steps only those
    // triangles (the early triangle step), unless the compute rasterizer
    // draws the cluster (all of its triangles).
    uint triangles = p.phase == kCullPhaseFrustum ? allTriangles(c) : history[slot] & allTriangles(c);
    if (p.triangles == 0u && triangles != 0u) triangles = allTriangles(c);
    bool drawn = inView && triangles != 0u;
    bool compute = false;
    if (drawn && p.raster != 0u) compute = computeRaster(s, c, screenRect(boxCentre, boxAxes));
    if (compute) {
        addToComputeList(slot, 0u, c);
        triangles = allTriangles(c);
    }
    if (drawn && !compute && p.phase == kCullPhaseEarly && p.triangles != 0u)
        triangleList[atomicAdd(stats.listedClusters[0], 1u)] = slot;
    // Drawn late the frame before: the late phase tests its triangles again.
    bool retest = p.phase == kCullPhaseEarly && (visible[slot] & kSlotDrawnLate) != 0u;
    visible[slot] = (inView ? kSlotInView : 0u) | (drawn ? kSlotDrawnEarly : 0u) | (compute ? kSlotCompute : 0u) |
                    (retest ? kSlotRetest : 0u);
    if (frustum) {
        atomicAdd(stats.frustumClusters, 1u);
        atomicAdd(stats.frustumTriangles, c.triangleCount);
    } else if (cone) {
        atomicAdd(stats.coneClusters, 1u);
        atomicAdd(stats.coneTriangles, c.triangleCount);
    } else if (drawn) {
        atomicAdd(stats.drawnClusters, 1u);
        atomicAdd(stats.drawnTriangles, bitCount(triangles));
        if (c.triangleCount > uint(bitCount(triangles)))
            atomicAdd(stats.hiddenTriangles, c.triangleCount - uint(bitCount(triangles)));
    }
#endif
}
