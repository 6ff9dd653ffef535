// Patches (paper §5.1): the domain stage's surface, one definition for the
// raster passes' tessellation evaluation shaders, the visibility buffer's
// deferred shading (which reruns it at each shading sample) and the CPU
// oracle. A patch is one triangle of a patch mesh; its three vertices are
// the control points.
//
// The domain: Phong tessellation of the corners' positions and normals
// (Boubekeur & Alexa, "Phong Tessellation", SIGGRAPH Asia 2008): shape 0
// keeps the flat triangle, 3/4 bulges it into the surface the normals
// describe, so a coarse mesh gets round silhouettes. Then the point moves
// along its interpolated normal by the material's height map times its
// displacement. Normal and texture coordinates are the corners'
// interpolated linearly, so a raster pass's interpolation across the
// generated triangles gives what the deferred pass evaluates at the UV.
#ifndef VB_PATCH_H
#define VB_PATCH_H
#include "prelude.h"

VB_NAMESPACE_BEGIN

struct PatchPoint {
    vec3 position;  // object space
    vec3 normal;    // object space, unnormalized (linear in the weights)
    vec2 uv;        // the mesh's texture coordinates
};

// Projection of p onto the tangent plane through `corner` with unit normal n.
VB_INLINE vec3 phongProject(vec3 p, vec3 corner, vec3 n) { return p - dot(p - corner, n) * n; }

// The undisplaced surface at barycentric weights b of corners 0, 1, 2.
VB_INLINE PatchPoint patchBase(vec3 p0, vec3 p1, vec3 p2, vec3 n0, vec3 n1, vec3 n2, vec2 t0, vec2 t1, vec2 t2,
                               vec3 b, float shape) {
    vec3 planar = b.x * p0 + b.y * p1 + b.z * p2;
    vec3 phong = b.x * phongProject(planar, p0, normalize(n0)) + b.y * phongProject(planar, p1, normalize(n1)) +
                 b.z * phongProject(planar, p2, normalize(n2));
    PatchPoint o;
    o.position = planar + shape * (phong - planar);
    o.normal = b.x * n0 + b.y * n1 + b.z * n2;
    o.uv = b.x * t0 + b.y * t1 + b.z * t2;
    return o;
}

// The displaced point: `height` is the height map's R at o.uv, level 0.
VB_INLINE vec3 patchDisplaced(PatchPoint o, float height, float displacement) {
    return o.position + normalize(o.normal) * (displacement * height);
}

// A stored patch UV (id_encoding.h: the weights of corners 0 and 1) as the
// three weights. At more than one sample per pixel the UV is the pixel
// centre's, which lies outside the patch where the centre does, far out
// where a generated triangle smaller than a pixel is seen at a grazing angle
// (as a raster pass extrapolates its attributes there: measured past 10); a
// corrupted word may be anything, or NaN: it is clamped to kPatchUvRange,
// never NaN.
VB_CONST float kPatchUvRange = 1024.0f;
VB_INLINE vec3 patchWeights(vec2 uv) {
    float u = uv.x >= -kPatchUvRange ? min(uv.x, kPatchUvRange) : -kPatchUvRange;  // NaN compares false
    float v = uv.y >= -kPatchUvRange ? min(uv.y, kPatchUvRange) : -kPatchUvRange;
    return vec3(u, v, 1.0f - u - v);
}

// The generated triangle a sample lies on (the deferred pass shades it as
// the raster passes do; tests/gpu/test_tessellation.cpp checks it against
// the hardware). With equal spacing the Vulkan spec ("Triangle
// Tessellation") fixes the generated vertices: concentric rings, ring k's
// corners at weight 2k/(3n) of the two far corners, its sides cut into
// n - 2k equal segments (the outer ring's into the outer levels), the centre
// a point where n is even. Which triangles fill the strip between two rings
// the spec leaves to the implementation. Between uniform rows the strip is a
// row of quads bounded by the lines perpendicular to the sides (along which
// w[s + 1] - w[s] is constant), each cut along one diagonal or the other.
// patchCell gives the quad around weights w; the sample's triangle is three
// of its corners, the cut the deferred pass picks by the pixel. Where the
// outer levels differ from the inner one, the outer strip's stitching is the
// implementation's own: the quad of the outer and inner segments beside w
// holds the usual triangulations' triangle, not every conceivable one.

// A requested level as the tessellator spaces it (equal spacing): clamped to
// [1, maxLevel], rounded up.
VB_INLINE float patchSpacedLevel(float level, float maxLevel) { return ceil(clamp(level, 1.0f, maxLevel)); }

// Weights of generated vertices: a quad a, b, c, d in order around it
// (corners 4), or the one triangle a, b, c the spec fixes (corners 3).
struct PatchCell {
    vec3 a;
    vec3 b;
    vec3 c;
    vec3 d;
    uint corners;
};

VB_INLINE vec3 patchCorner(uint i) {
    vec3 e = vec3(0.0f);
    e[i] = 1.0f;
    return e;
}

// Point t (of m segments) of side s (corner s to s + 1) of ring k at inner level n.
VB_INLINE vec3 patchRingPoint(float n, float k, uint s, float t, float m) {
    float w = 2.0f * k / (3.0f * n);
    return vec3(w) + (1.0f - 3.0f * w) * mix(patchCorner(s), patchCorner((s + 1u) % 3u), t / m);
}

VB_INLINE PatchCell patchQuad(vec3 a, vec3 b, vec3 c, vec3 d) {
    PatchCell q;
    q.a = a;
    q.b = b;
    q.c = c;
    q.d = d;
    q.corners = 4u;
    return q;
}

VB_INLINE PatchCell patchTriangle(vec3 a, vec3 b, vec3 c) {
    PatchCell q = patchQuad(a, b, c, c);
    q.corners = 3u;
    return q;
}

// The segments of side s of ring k: the outer level of the edge where
// weight s + 2 is zero (gl_TessLevelOuter[s + 2]) on the outer ring.
VB_INLINE float patchSideSegments(vec3 outer, float n, float k, uint s) {
    return k == 0.0f ? outer[(s + 2u) % 3u] : n - 2.0f * k;
}

// The quad of ring k's corner q: the last point of the side before it, the
// corner, the first point of the side after, ring k + 1's corner; the spec's
// usual cut joins the two corners (b-d).
VB_INLINE PatchCell patchCornerQuad(vec3 outer, float n, float k, uint q) {
    uint before = (q + 2u) % 3u;
    float mb = patchSideSegments(outer, n, k, before), mq = patchSideSegments(outer, n, k, q);
    return patchQuad(patchRingPoint(n, k, before, mb - 1.0f, mb), patchRingPoint(n, k, q, 0.0f, mq),
                     patchRingPoint(n, k, q, 1.0f, mq), patchRingPoint(n, k + 1.0f, q, 0.0f, n - 2.0f * k - 2.0f));
}

// The cell around weights w of a patch tessellated at spaced levels `outer`
// (gl_TessLevelOuter) and `inner`.
VB_INLINE PatchCell patchCell(vec3 w, vec3 outer, float inner) {
    if (inner == 1.0f && outer.x == 1.0f && outer.y == 1.0f && outer.z == 1.0f)
        return patchTriangle(patchCorner(0u), patchCorner(1u), patchCorner(2u));
    float n = max(inner, 2.0f);  // an inner 1 under a greater outer level tessellates as 2
    // The side nearest w: the one where the smallest weight is constant.
    uint low = w.x <= w.y && w.x <= w.z ? 0u : (w.y <= w.z ? 1u : 2u);
    uint s = (low + 1u) % 3u;
    float innermost = floor((n - 1.0f) * 0.5f);
    float k = clamp(floor(w[low] * 1.5f * n), 0.0f, innermost);
    float m = n - 2.0f * k;                          // segments of ring k's sides
    float segments = patchSideSegments(outer, n, k, s);  // of this side
    float along = w[(s + 1u) % 3u] - w[s];           // constant across the strip, -m/n..m/n on ring k
    float a = clamp(floor((along * n / m + 1.0f) * 0.5f * segments), 0.0f, segments - 1.0f);
    if (m == 1.0f) return patchTriangle(patchRingPoint(n, k, 0u, 0.0f, 1.0f), patchRingPoint(n, k, 1u, 0.0f, 1.0f),
                                        patchRingPoint(n, k, 2u, 0.0f, 1.0f));
    if (m == 2.0f)  // a fan around the centre
        return patchTriangle(patchRingPoint(n, k, s, a, segments), patchRingPoint(n, k, s, a + 1.0f, segments), vec3(1.0f / 3.0f));
    // Ring k + 1's point j sits at along = (2j + 2 - m) / n.
    float b = floor((along * n + m - 2.0f) * 0.5f);
    if (b < 0.0f && a == 0.0f) return patchCornerQuad(outer, n, k, s);
    if (b > m - 3.0f && a == segments - 1.0f) return patchCornerQuad(outer, n, k, (s + 1u) % 3u);
    b = clamp(b, 0.0f, m - 3.0f);
    return patchQuad(patchRingPoint(n, k, s, a, segments), patchRingPoint(n, k, s, a + 1.0f, segments),
                     patchRingPoint(n, k + 1.0f, s, b + 1.0f, m - 2.0f), patchRingPoint(n, k + 1.0f, s, b, m - 2.0f));
}

// The triangle holding w when the cell is cut along a-c (cut 0: a, b, c or
// a, c, d) or b-d (cut 1: a, b, d or b, c, d): patchCutFirst says whether it
// is the first of the two; patchCutTriangle names its corners (of a, b, c,
// d: 0-3). patchTriangleWeights gives w's weights in a triangle.
VB_INLINE float patchCross(vec3 o, vec3 p, vec3 q) { return (p.x - o.x) * (q.y - o.y) - (p.y - o.y) * (q.x - o.x); }
VB_INLINE bool patchCutFirst(PatchCell q, vec3 w, uint cut) {
    if (cut == 0u) return patchCross(q.a, q.c, w) * patchCross(q.a, q.c, q.b) >= 0.0f;
    return patchCross(q.b, q.d, w) * patchCross(q.b, q.d, q.a) >= 0.0f;
}
VB_INLINE uvec3 patchCutTriangle(PatchCell q, vec3 w, uint cut) {
    if (q.corners == 3u) return uvec3(0u, 1u, 2u);
    bool first = patchCutFirst(q, w, cut);
    if (cut == 0u) return first ? uvec3(0u, 1u, 2u) : uvec3(0u, 2u, 3u);
    return first ? uvec3(0u, 1u, 3u) : uvec3(1u, 2u, 3u);
}
VB_INLINE vec3 patchCellCorner(PatchCell q, uint i) { return i == 0u ? q.a : (i == 1u ? q.b : (i == 2u ? q.c : q.d)); }
VB_INLINE vec3 patchTriangleWeights(vec3 p0, vec3 p1, vec3 p2, vec3 w) {
    float area = patchCross(p0, p1, p2);
    float l1 = patchCross(p0, w, p2) / area, l2 = patchCross(p0, p1, w) / area;
    return vec3(1.0f - l1 - l2, l1, l2);
}

VB_NAMESPACE_END
#endif
