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
// culling never removes a visible triangle. The late phase also records
// the least draw-order rank it draws (CullStats::lateRankBound), from which
// its draws repeat the early ones (cluster_runs.comp.glsl).
#include "common.glsl"
#include "shared/cluster.h"
#include "shared/foliage.h"

layout(local_size_x = kClusterCullGroup) in;
layout(set = kSetPass, binding = kBindClusterClusters, scalar) readonly buffer Clusters { Cluster clusters[]; };
layout(set = kSetPass, binding = kBindClusterSlots, scalar) readonly buffer Slots { ClusterSlot slots[]; };
layout(set = kSetPass, binding = kBindClusterVisible, scalar) buffer Visible { uint visible[]; };
layout(set = kSetPass, binding = kBindClusterStats, scalar) buffer Stats { CullStats stats; };
// Two variants: LATE=1 the late phase, which reads the pyramid and writes
// the history; LATE=0 frustum culling and the early phase, which touch
// neither but the early phase's read of the history.
#if LATE
layout(set = kSetPass, binding = kBindClusterPyramid, scalar) readonly buffer Pyramid { float pyramid[]; };
layout(set = kSetPass, binding = kBindClusterHistory, scalar) buffer History { uint history[]; };
#else
layout(set = kSetPass, binding = kBindClusterHistory, scalar) readonly buffer History { uint history[]; };
#endif
layout(set = kSetPass, binding = kBindClusterComputeList, scalar) writeonly buffer ComputeList { uint computeList[]; };
layout(set = kSetPass, binding = kBindClusterComputeArgs, scalar) buffer ComputeArgs { uint computeArgs[]; };
layout(push_constant, scalar) uniform Push { ClusterCullPush p; };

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

// Where a world-space box (centre + the sum of +-axes[i]) holding the
// cluster lands on screen: the pixels a..b (clamped to the frame, a pixel's
// margin each side for the rasterizer's vertex snapping), and the box's
// nearest and farthest depth. The corners bound it: depth (z/w) is
// linear-fractional, so its least and greatest over the box are at corners.
// Not valid where a corner lies in front of the near plane (or behind the eye).
struct ScreenRect {
    bool valid;
    ivec2 a, b;
    vec2 extent;  // the unclamped rectangle's size in pixels
    float nearest, farthest;
};
ScreenRect screenRect(vec3 centre, mat3 axes) {
    ScreenRect r;
    r.valid = true;
    vec2 lo = vec2(1e30), hi = vec2(-1e30);
    r.nearest = 1.0;
    r.farthest = 0.0;
    for (uint i = 0u; i < 8u; ++i) {
        vec3 corner = centre + axes * vec3((i & 1u) != 0u ? 1.0 : -1.0, (i & 2u) != 0u ? 1.0 : -1.0,
                                           (i & 4u) != 0u ? 1.0 : -1.0);
        vec4 c = frame.viewProj * vec4(corner, 1.0);
        r.valid = r.valid && c.z > 0.0 && c.w > 0.0;
        vec3 ndc = c.xyz / c.w;
        lo = min(lo, ndc.xy);
        hi = max(hi, ndc.xy);
        r.nearest = min(r.nearest, ndc.z);
        r.farthest = max(r.farthest, ndc.z);
    }
    vec2 size = vec2(frame.width, frame.height);
    ivec2 last = ivec2(frame.width, frame.height) - 1;
    r.extent = (hi - lo) * 0.5 * size + 2.0;
    r.a = clamp(ivec2(floor((lo * 0.5 + 0.5) * size)) - 1, ivec2(0), last);
    r.b = clamp(ivec2(floor((hi * 0.5 + 0.5) * size)) + 1, ivec2(0), last);
    return r;
}

// The compute rasterizer takes a drawn cluster (compute_raster.comp.glsl)
// that is opaque and untextured, lies between the near and far planes, and
// spans at most kComputeRasterMaxExtent pixels each way; in hybrid mode,
// only where its rectangle per triangle is at most computeArea pixels.
bool computeRaster(ClusterSlot s, Cluster c, ScreenRect r) {
    if (p.raster == 0u || (s.flags & kSlotComputeRaster) == 0u || !r.valid || r.farthest > 1.0) return false;
    if (r.extent.x > float(kComputeRasterMaxExtent) || r.extent.y > float(kComputeRasterMaxExtent)) return false;
    return p.raster == 1u || r.extent.x * r.extent.y <= p.computeArea * float(c.triangleCount);
}

// Adds a drawn cluster to the compute rasterizer's list of this phase.
void addToComputeList(uint slot, uint phase, Cluster c) {
    uint k = atomicAdd(computeArgs[phase * kComputeRasterArgsStride], 1u);
    computeList[phase * p.slotCount + k] = slot;
    atomicAdd(stats.computeClusters, 1u);
    atomicAdd(stats.computeTriangles, c.triangleCount);
}

#if LATE
// Depth a triangle may come out nearer than its vertices after the
// rasterizer's interpolation (a few ulp near 1).
const float kDepthMargin = 1e-6;

// The largest depth in the pyramid over pixels a..b (inclusive): at the
// finest level where they span at most 4x4 texels, every one of those (a
// coarser level's texel reaches past the rectangle, where the background
// behind a gap is far).
float pyramidDepth(ivec2 a, ivec2 b) {
    uint level = 0u;
    ivec2 ta, tb;
    for (;; ++level) {
        ta = a >> int(level + 1u);
        tb = b >> int(level + 1u);
        if ((tb.x - ta.x <= 3 && tb.y - ta.y <= 3) || level + 1u >= p.pyramidLevels) break;
    }
    uint w = depthPyramidSize(p.pyramidWidth, level);
    uint base = depthPyramidOffset(p.pyramidWidth, p.pyramidHeight, level);
    float d = 0.0;
    for (int y = ta.y; y <= tb.y; ++y)
        for (int x = ta.x; x <= tb.x; ++x) d = max(d, pyramid[base + uint(y) * w + uint(x)]);
    return d;
}

// Behind the pyramid: the nearest depth of the cluster's screen rectangle
// is farther than the pyramid's farthest over it. A cube crossing the near
// plane is never occluded.
bool behindPyramid(ScreenRect r) {
    return r.valid && r.nearest > pyramidDepth(r.a, r.b) + kDepthMargin;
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
    bool occluded = behindPyramid(rect);
    history[slot] = occluded ? 0u : 1u;
    if ((v & kSlotDrawnEarly) != 0u) return;  // drawn and counted
    if (occluded) {
        atomicAdd(stats.occlusionClusters, 1u);
        atomicAdd(stats.occlusionTriangles, c.triangleCount);
        return;
    }
    bool compute = computeRaster(s, c, rect);
    if (compute) addToComputeList(slot, 1u, c);
    visible[slot] = v | kSlotDrawnLate | (compute ? kSlotCompute : 0u);
    atomicMax(stats.lateRankBound, p.slotCount - s.rank);
    atomicAdd(stats.drawnClusters, 1u);
    atomicAdd(stats.drawnTriangles, c.triangleCount);
    atomicAdd(stats.lateClusters, 1u);
    atomicAdd(stats.lateTriangles, c.triangleCount);
#else
    // The frustum phase draws all in view, the early phase those visible the frame before.
    bool drawn = inView && (p.phase == kCullPhaseFrustum || history[slot] != 0u);
    bool compute = false;
    if (drawn && p.raster != 0u) compute = computeRaster(s, c, screenRect(boxCentre, boxAxes));
    if (compute) addToComputeList(slot, 0u, c);
    visible[slot] = (inView ? kSlotInView : 0u) | (drawn ? kSlotDrawnEarly : 0u) | (compute ? kSlotCompute : 0u);
    atomicAdd(stats.clusters, 1u);
    atomicAdd(stats.triangles, c.triangleCount);
    if (frustum) {
        atomicAdd(stats.frustumClusters, 1u);
        atomicAdd(stats.frustumTriangles, c.triangleCount);
    } else if (cone) {
        atomicAdd(stats.coneClusters, 1u);
        atomicAdd(stats.coneTriangles, c.triangleCount);
    } else if (drawn) {
        atomicAdd(stats.drawnClusters, 1u);
        atomicAdd(stats.drawnTriangles, c.triangleCount);
    }
#endif
}
