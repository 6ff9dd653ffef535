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
// LATE=1, the late steps, for each cluster in view not behind the depth
// pyramid as a whole: TEST=1, the test: an invocation per triangle of the
// cluster step's list (every triangle of those clusters but those the early
// phase drew that are not on their refresh turn, kHistoryRefreshFrames)
// tests it against the early phase's depth, with the frustum, and marks it
// seen; then TEST=0: the seen triangles are the history for the next frame,
// and where some of them the early phase did not draw, the cluster is drawn
// late with its region holding them all, which the late draws and the
// forward colour pass's draws of both phases read. The same argument as for
// clusters keeps every visible triangle: one the early phase drew that the
// test leaves out is behind the final depth (by the margin, so never tied
// nearest) and needs no second draw; one it leaves untested stays drawn.
//
// The test takes a triangle an invocation, not a cluster: walking a
// cluster's triangles, a SIMD lane skipping one waits for those testing
// theirs (measured on lavapipe, the ecosystem: the late step took 1.2x as
// long with the refresh turns, which then saved nothing).
#include "cluster_cull.glsl"
#include "fragments/vertex.glsl"
#include "shared/sample_locations.h"
#include "vis_sampling.glsl"

layout(local_size_x = kClusterCullGroup) in;
// The late step's samples per pixel: its loops over a pixel's samples unroll.
layout(constant_id = kSpecSamples) const uint SAMPLES = 1;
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

#if TEST
layout(set = kSetPass, binding = kBindClusterDepth) uniform VB_SAMPLER depthTex;

// Whether a triangle whose vertices land at q[0..2] (pixels; twice its
// signed area `area`, as compute_raster.comp.glsl computes it) may own a
// sample: not a back face where the draw culls them, nor where every texel
// it may reach holds depth nearer than its nearest (the early phase's,
// which the late phase only brings nearer), nor where it reaches none of
// the frame's sample locations (most of a far field's grass blades:
// Wihlidal's small-primitive culling). The texels are those of the finest
// of the pixels (each pixel's farthest sample) and the pyramid's levels
// where the triangle's box spans at most kTriangleTestTexels each way; a
// texel counts where the triangle reaches the box of its samples' locations
// (atLo..atHi in each of its pixels); in a pixel, above 1 spp, then each
// sample. Every bound is widened by how far the rasterizer's snapping may
// move a vertex (m: the push's margin), so whatever the snapped triangle
// owns, this one keeps.
bool texelTest(vec2 q[3], float area, float nearest, uint flags, vec2 atLo, vec2 atHi, uint pixels) {
    float m = p.snapMargin;
    // How far snapping may change the area: a vertex's move times its opposite edge.
    float lengths = distance(q[0], q[1]) + distance(q[1], q[2]) + distance(q[2], q[0]);
    float areaSlack = 2.0 * m * lengths + 8.0 * m * m;
    bool front = (flags & kSlotMirrored) != 0u ? area > 0.0 : area < 0.0;
    if ((flags & kSlotBackfaceCull) != 0u && !front && abs(area) > areaSlack) return false;
    vec2 lo = min(min(q[0], q[1]), q[2]) - m, hi = max(max(q[0], q[1]), q[2]) + m;
    // Texel x of a level whose texels are s pixels wide holds the samples
    // in [x s + atLo, x s + s - 1 + atHi]: those that reach lo..hi are a..b.
    int level = -1;
    float side = 1.0;
    ivec2 a, b;
    for (;;) {
        a = ivec2(ceil((lo - atHi - (side - 1.0)) / side));
        b = ivec2(floor((hi - atLo) / side));
        if (all(lessThan(b - a, ivec2(kTriangleTestTexels))) || level + 1 >= int(p.pyramidLevels)) break;
        ++level;
        side *= 2.0;
    }
    uvec2 size = level < 0 ? uvec2(frame.width, frame.height)
                           : uvec2(depthPyramidSize(p.pyramidWidth, uint(level)), depthPyramidSize(p.pyramidHeight, uint(level)));
    a = max(a, ivec2(0));
    b = min(b, ivec2(size) - 1);
    uint base = level < 0 ? pixels : depthPyramidOffset(p.pyramidWidth, p.pyramidHeight, uint(level));
    bool standard = (frame.flags & kFlagStandardSamples) != 0u;
    // The edge functions, positive inside, relative to lo: e(s) = nx s.x +
    // ny s.y + c. Where the area is within snapping of zero the winding is
    // not known, and where the box is large the functions are not exact
    // enough: the box decides.
    bool wound = abs(area) > areaSlack && all(lessThan(hi - lo, vec2(kTriangleEdgeTestExtent)));
    float sign = area < 0.0 ? -1.0 : 1.0;
    vec3 nx, ny, c;
    for (uint e = 0u; e < 3u; ++e) {
        vec2 u = q[e] - lo, v = q[(e + 1u) % 3u] - lo;
        nx[e] = -sign * (v.y - u.y);
        ny[e] = sign * (v.x - u.x);
        c[e] = -(nx[e] * u.x + ny[e] * u.y);
    }
    // Moving its vertices u, v by d moves the edge function at s by up to
    // |d| (|s - u| + |s - v|) + |d|^2; s lies in the box grown by a texel's
    // span of sample locations, and snapping moves a vertex by at most
    // m / 4 each way, so 2m times the grown box's diagonal is ample.
    vec2 span = vec2(side - 1.0) + atHi - atLo;
    float slack = 2.0 * m * (length(hi - lo) + 2.0 * length(span)) + 8.0 * m * m;
    // Per edge, the corner of a texel's sample box where its function is largest.
    vec3 cornerX = mix(vec3(atLo.x), vec3(atLo.x + span.x), greaterThan(nx, vec3(0.0)));
    vec3 cornerY = mix(vec3(atLo.y), vec3(atLo.y + span.y), greaterThan(ny, vec3(0.0)));
    for (int y = a.y; y <= b.y; ++y)
        for (int x = a.x; x <= b.x; ++x) {
            vec2 o = vec2(x, y) * side - lo;
            vec3 f = nx * (o.x + cornerX) + ny * (o.y + cornerY) + c;
            if (wound && any(lessThan(f, vec3(-slack)))) continue;
            // At 1 spp a pixel's farthest sample is the depth itself (not in the pyramid's buffer).
            float far;
            if (SAMPLES == 1u && level < 0) far = VB_FETCH(depthTex, ivec2(x, y), 0u).r;
            else far = pyramid[base + uint(y) * size.x + uint(x)];
            if (nearest > far + kDepthMargin) continue;  // every sample nearer
            if (SAMPLES == 1u || level >= 0) return true;
            // Then the pixel's samples one by one (where the device says where they are).
            for (uint k = 0u; k < SAMPLES; ++k) {
                vec2 at = standard ? standardSampleLocation(SAMPLES, k) : vec2(0.5);
                f = nx * (o.x + at.x) + ny * (o.y + at.y) + c;
                if ((!standard || !wound || all(greaterThanEqual(f, vec3(-slack)))) &&
                    nearest <= VB_FETCH(depthTex, ivec2(x, y), k).r + kDepthMargin)
                    return true;
            }
        }
    return false;
}

// Whether triangle t may own a sample: not when its three vertices lie
// outside one clip plane, or when the texels it may reach say so (above).
// A triangle with a vertex behind the eye is not tested (one in front of
// the near plane has a negative nearest depth, which no depth hides). The
// vertices are placed as the raster passes' vertex stage places them (the
// material's vertex shader: foliage moves).
bool mayBeSeen(ClusterSlot s, Cluster c, GpuInstance inst, GpuMaterial mat, uint t, vec2 atLo, vec2 atHi, uint pixels) {
    uint base = inst.indexBase + 3u * (c.firstTriangle + t);
    mat3 linear = mat3(inst.objectToWorld);
    vec3 origin = inst.objectToWorld[3];
    vec4 clip[3];
    for (uint k = 0u; k < 3u; ++k) {
        vec3 pos = scenePosition(inst.vertexBase + sceneIndex(base + k));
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
    if (any(lessThanEqual(w, vec3(0.0)))) return true;
    vec2 size = vec2(frame.width, frame.height);
    vec2 q[3];
    float nearest = 1.0;
    for (uint k = 0u; k < 3u; ++k) {
        vec3 ndc = clip[k].xyz / clip[k].w;
        // The viewport transform of the draws (the whole frame).
        q[k] = ndc.xy * (0.5 * size) + 0.5 * size;
        nearest = min(nearest, ndc.z);
    }
    vec2 d1 = q[1] - q[0], d2 = q[2] - q[0];
    return texelTest(q, d1.x * d2.y - d1.y * d2.x, nearest, s.flags, atLo, atHi, pixels);
}

// The box of the frame's sample locations within a pixel (the whole pixel
// where the device does not say).
void sampleBox(out vec2 atLo, out vec2 atHi) {
    atLo = vec2(0.0);
    atHi = vec2(1.0);
    if ((frame.flags & kFlagStandardSamples) == 0u) return;
    atLo = vec2(1.0);
    atHi = vec2(0.0);
    for (uint k = 0u; k < SAMPLES; ++k) {
        atLo = min(atLo, standardSampleLocation(SAMPLES, k));
        atHi = max(atHi, standardSampleLocation(SAMPLES, k));
    }
}

void main() {
    vec2 atLo, atHi;
    sampleBox(atLo, atHi);
    uint pixels = depthPyramidPixels(p.pyramidWidth, p.pyramidHeight);
    uint count = stats.listedTriangles;
    for (uint k = gl_GlobalInvocationID.x; k < count; k += gl_NumWorkGroups.x * gl_WorkGroupSize.x) {
        uint item = triangleTests[k];
        uint slot = item / kClusterTriangles, t = item % kClusterTriangles;
        ClusterSlot s = slots[slot];
        Cluster c = clusters[s.cluster];
        GpuInstance inst = instances[s.instance];
        if (mayBeSeen(s, c, inst, materials[inst.material], t, atLo, atHi, pixels)) atomicOr(triangleSeen[slot], 1u << t);
    }
}
#else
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
        uint v = visible[slot];
        uint early = earlyTriangles(slot, v, c);
        uint seen = triangleSeen[slot];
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
#endif
