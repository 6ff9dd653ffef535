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
// centre's, which may lie a little outside the patch (as a raster pass
// extrapolates its attributes there); only a corrupted word lies far out, or
// is NaN: it is clamped near the patch, never NaN.
VB_INLINE vec3 patchWeights(vec2 uv) {
    float u = uv.x >= -1.0f ? min(uv.x, 2.0f) : -1.0f;  // NaN compares false: -1
    float v = uv.y >= -1.0f ? min(uv.y, 2.0f) : -1.0f;
    return vec3(u, v, 1.0f - u - v);
}

VB_NAMESPACE_END
#endif
