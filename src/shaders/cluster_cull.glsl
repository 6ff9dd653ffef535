// What the cluster step (cluster_cull.comp.glsl) and the triangle step
// (triangle_cull.comp.glsl) of culling share: the pass's buffers, the
// screen rectangle of a box or a triangle, the depth pyramid's test and
// the compute rasterizer's list. LATE=1: the late phase's variant, which
// reads the depth pyramid and writes the history.
#ifndef VB_CLUSTER_CULL_GLSL
#define VB_CLUSTER_CULL_GLSL
#include "common.glsl"
#include "shared/cluster.h"

layout(set = kSetPass, binding = kBindClusterClusters, scalar) readonly buffer Clusters { Cluster clusters[]; };
layout(set = kSetPass, binding = kBindClusterSlots, scalar) readonly buffer Slots { ClusterSlot slots[]; };
layout(set = kSetPass, binding = kBindClusterVisible, scalar) buffer Visible { uint visible[]; };
layout(set = kSetPass, binding = kBindClusterStats, scalar) buffer Stats { CullStats stats; };
#if LATE
layout(set = kSetPass, binding = kBindClusterPyramid, scalar) readonly buffer Pyramid { float pyramid[]; };
layout(set = kSetPass, binding = kBindClusterHistory, scalar) buffer History { uint history[]; };
// The late triangle test's list: a triangle (slot * kClusterTriangles + its
// index) an entry, stats.listedTriangles of them; per slot, what it found visible.
layout(set = kSetPass, binding = kBindClusterTriangleItems, scalar) buffer TriangleTests { uint triangleTests[]; };
layout(set = kSetPass, binding = kBindClusterTriangleSeen, scalar) buffer TriangleSeen { uint triangleSeen[]; };
#else
layout(set = kSetPass, binding = kBindClusterHistory, scalar) readonly buffer History { uint history[]; };
#endif
// Occlusion: the slots each phase's triangle step takes (slotCount a phase).
layout(set = kSetPass, binding = kBindClusterTriangleList, scalar) buffer TriangleList { uint triangleList[]; };
layout(set = kSetPass, binding = kBindClusterComputeList, scalar) writeonly buffer ComputeList { uint computeList[]; };
layout(set = kSetPass, binding = kBindClusterComputeArgs, scalar) buffer ComputeArgs { uint computeArgs[]; };
layout(push_constant, scalar) uniform Push { ClusterCullPush p; };

// A cluster's triangles as bits (bit i: its triangle i).
uint allTriangles(Cluster c) { return c.triangleCount >= 32u ? 0xFFFFFFFFu : (1u << c.triangleCount) - 1u; }

// The pixels a..b whose samples a screen-space box lo..hi (NDC) may cover,
// clamped to the frame: a sample lies in [0, 1) of its pixel, and the
// rasterizer's vertex snapping moves an edge by up to the push's margin.
void pixelRect(vec2 lo, vec2 hi, out ivec2 a, out ivec2 b) {
    vec2 size = vec2(frame.width, frame.height);
    ivec2 last = ivec2(frame.width, frame.height) - 1;
    a = clamp(ivec2(floor(clamp((lo * 0.5 + 0.5) * size - p.snapMargin, vec2(-1.0), size))), ivec2(0), last);
    b = clamp(ivec2(floor(clamp((hi * 0.5 + 0.5) * size + p.snapMargin, vec2(-1.0), size))), ivec2(0), last);
}

// Where a world-space box (centre + the sum of +-axes[i]) holding the
// cluster lands on screen: the pixels a..b, and the box's nearest and
// farthest depth. The corners bound it: depth (z/w) is linear-fractional,
// so its least and greatest over the box are at corners. Not valid where a
// corner lies in front of the near plane (or behind the eye).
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
    r.extent = (hi - lo) * 0.5 * vec2(frame.width, frame.height) + 2.0;
    pixelRect(lo, hi, r.a, r.b);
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
// The triangles of a slot (its word v in "cluster visibility") the early
// phase drew: the history's, or every one where the compute rasterizer drew it.
uint earlyTriangles(uint slot, uint v, Cluster c) {
    if ((v & kSlotDrawnEarly) == 0u) return 0u;
    return (v & kSlotCompute) != 0u ? allTriangles(c) : history[slot] & allTriangles(c);
}

// Depth a triangle may come out nearer than its vertices after the
// rasterizer's interpolation (a few ulp near 1).
const float kDepthMargin = 1e-6;

// Whether the pyramid may show depth `nearest` somewhere over pixels a..b
// (inclusive): whether some texel there is not nearer, at the finest level
// where they span at most 4x4 texels (a coarser level's texel reaches past
// the rectangle, where the background behind a gap is far). The first such
// texel ends the search: most of what is tested is seen.
bool pyramidShows(ivec2 a, ivec2 b, float nearest) {
    uint level = 0u;
    ivec2 ta, tb;
    for (;; ++level) {
        ta = a >> int(level + 1u);
        tb = b >> int(level + 1u);
        if ((tb.x - ta.x <= 3 && tb.y - ta.y <= 3) || level + 1u >= p.pyramidLevels) break;
    }
    uint w = depthPyramidSize(p.pyramidWidth, level);
    uint base = depthPyramidOffset(p.pyramidWidth, p.pyramidHeight, level);
    for (int y = ta.y; y <= tb.y; ++y)
        for (int x = ta.x; x <= tb.x; ++x)
            if (nearest <= pyramid[base + uint(y) * w + uint(x)] + kDepthMargin) return true;
    return false;
}

#endif
#endif
