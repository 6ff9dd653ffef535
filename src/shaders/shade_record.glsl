// One shading record (paper Figure 3, §3.3), shared by every shading
// strategy: the visibility ID's triangle is reloaded and its corners run
// through the vertex shader, the pixel centre's ray intersects it for the
// barycentrics and uv differentials, and the material's surface shader and
// the tile's lights give the color. The includer defines SURFACE_SHADER,
// VERTEX_SHADER, TILE_LIGHT_COUNT, TILE_POINT_LIGHTS, TILE_SPOT_LIGHTS (the
// list's counts, gpu_types.h) and TILE_LIGHT(i) (the i-th light of the
// tile's list: group-shared or straight from the list) and SAMPLES (the
// specialization constant of the sample count) and binds the
// barycentrics buffer, unless it defines NO_BARYCENTRICS (the record is not
// the pixel's opaque surface).
//
// A patch's record (paper §5.1; materials with kMapPatches) reruns the
// domain stage instead: the patch's control points are loaded, and the
// domain at the generated vertices around the stored UV (shared/patch.h
// patchCell) gives back the generated triangle the sample lies on, which is
// then shaded as the raster passes shade it.
#ifndef VB_SHADE_RECORD_GLSL
#define VB_SHADE_RECORD_GLSL
#include "intersect.glsl"
#include "fragments/vertex.glsl"
#include "fragments/surface.glsl"
#include "fragments/light.glsl"
#include "fragments/brdf.glsl"
#include "fragments/patch.glsl"
#include "shared/sample_locations.h"

uint vertexIndex(GpuInstance inst, uint corner, uint triangle) {
    return inst.vertexBase + sceneIndex(inst.indexBase + 3u * triangle + corner);
}

vec3 shadeSurface(ShadedVertex v, Footprint f, vec3 origin, GpuMaterial mat) {
    vec3 viewDir = normalize(origin - v.local);
    Surface s = ShadeSurface(SURFACE_SHADER, mat, v, viewDir, f);
    vec3 color = ShadeAmbient(s);
    VB_ADD_TILE_LIGHTS(color, s, viewDir, TILE_LIGHT_COUNT, TILE_POINT_LIGHTS, TILE_SPOT_LIGHTS, TILE_LIGHT)
    return color;
}

// The triangle v0 v1 v2 (instance-relative) at barycentrics b, with bx and
// by those of the neighbouring pixel centres on its plane for the
// differentials: what a 2x2 quad's finite differences see.
vec3 shadeTriangleAt(GpuInstance inst, GpuMaterial mat, ShadedVertex v0, ShadedVertex v1, ShadedVertex v2, vec3 b,
                     vec3 bx, vec3 by) {
    vec3 instanceOrigin = inst.objectToWorld[3];
    vec3 origin = frame.cameraPos - instanceOrigin;  // the camera in the vertices' instance-relative frame
    ShadedVertex v;
    v.local = b.x * v0.local + b.y * v1.local + b.z * v2.local;
    v.position = v.local + instanceOrigin;
    v.normal = b.x * v0.normal + b.y * v1.normal + b.z * v2.normal;
    v.uv = b.x * v0.uv + b.y * v1.uv + b.z * v2.uv;
    v.uv1 = b.x * v0.uv1 + b.y * v1.uv1 + b.z * v2.uv1;
    v.tangent = b.x * v0.tangent + b.y * v1.tangent + b.z * v2.tangent;
    v.color = b.x * v0.color + b.y * v1.color + b.z * v2.color;
    Footprint f;
    f.dUVdx = (bx.x * v0.uv + bx.y * v1.uv + bx.z * v2.uv) - v.uv;
    f.dUVdy = (by.x * v0.uv + by.y * v1.uv + by.z * v2.uv) - v.uv;
    f.dUV1dx = (bx.x * v0.uv1 + bx.y * v1.uv1 + bx.z * v2.uv1) - v.uv1;
    f.dUV1dy = (by.x * v0.uv1 + by.y * v1.uv1 + by.z * v2.uv1) - v.uv1;
    f.dPdx = (bx.x * v0.local + bx.y * v1.local + bx.z * v2.local) - v.local;
    f.dPdy = (by.x * v0.local + by.y * v1.local + by.z * v2.local) - v.local;
    return shadeSurface(v, f, origin, mat);
}

// Barycentrics on the triangle's plane of the ray through screen point p.
vec3 triangleRay(GpuInstance inst, ShadedVertex v0, ShadedVertex v1, ShadedVertex v2, vec2 p) {
    return rayBarycentrics(v0.local, v1.local, v2.local, frame.cameraPos - inst.objectToWorld[3], primaryRay(p));
}

// The domain stage's vertex at weights w, as the raster passes get it
// (patch.tese.glsl), instance-relative: patches are static meshes.
ShadedVertex patchVertex(GpuInstance inst, GpuMaterial mat, Vertex c0, Vertex c1, Vertex c2, vec3 w) {
    PatchPoint p = patchPoint(c0, c1, c2, w, mat);
    return ShadeVertex(kVertexStatic, inst, mat, Vertex(p.position, p.normal, p.uv));
}

// The generated triangle taken as the sample's so far: its corners, and how
// far its point at the stored weights projects from the nearest of the
// pixel's sample locations, in pixels squared (0 for the sample's own
// triangle, to rounding).
struct PatchFind {
    ShadedVertex v0, v1, v2;
    float error;
};

// Tries the triangle v0 v1 v2, at weights t0 t1 t2, against the stored
// weights w.
void patchTry(inout PatchFind f, GpuInstance inst, ShadedVertex v0, ShadedVertex v1, ShadedVertex v2, vec3 t0, vec3 t1,
              vec3 t2, vec3 w, vec2 centre) {
    vec3 l = patchTriangleWeights(t0, t1, t2, w);
    vec4 clip = frame.viewProj * vec4(l.x * v0.local + l.y * v1.local + l.z * v2.local + inst.objectToWorld[3], 1.0);
    vec2 at = (clip.xy / clip.w * 0.5 + 0.5) * vec2(frame.width, frame.height);
    float error = dot(at - centre, at - centre);
    if ((frame.flags & kFlagStandardSamples) != 0u)
        for (uint s = 0u; s < SAMPLES; ++s) {  // unrolled, the locations constants
            vec2 e = at - (centre - 0.5 + standardSampleLocation(SAMPLES, s));
            error = min(error, dot(e, e));
        }
    if (error < f.error || f.error >= 1e30) {  // the first is taken whatever it is: f is never left unset
        f.error = error;
        f.v0 = v0;
        f.v1 = v1;
        f.v2 = v2;
    }
}

// Tries the generated triangles of the cell around the stored weights w
// (either cut). Selects, not indexing: the corners stay in registers.
void patchTryCell(inout PatchFind f, GpuInstance inst, GpuMaterial mat, Vertex c0, Vertex c1, Vertex c2, vec3 outer,
                  float inner, vec3 w, vec2 centre) {
    PatchCell cell = patchCell(w, outer, inner);
    ShadedVertex qa = patchVertex(inst, mat, c0, c1, c2, cell.a);
    ShadedVertex qb = patchVertex(inst, mat, c0, c1, c2, cell.b);
    ShadedVertex qc = patchVertex(inst, mat, c0, c1, c2, cell.c);
    bool quad = cell.corners == 4u;
    bool first = !quad || patchCutFirst(cell, w, 0u);  // a, b, c, or a, c, d
    ShadedVertex qd = qc;
    if (quad) qd = patchVertex(inst, mat, c0, c1, c2, cell.d);
    ShadedVertex m1 = first ? qb : qc, m2 = first ? qc : qd;
    vec3 s1 = first ? cell.b : cell.c, s2 = first ? cell.c : cell.d;
    patchTry(f, inst, qa, m1, m2, cell.a, s1, s2, w, centre);
    if (quad) {
        bool other = patchCutFirst(cell, w, 1u);  // a, b, d, or b, c, d
        patchTry(f, inst, other ? qa : qb, other ? qb : qc, qd, other ? cell.a : cell.b, other ? cell.b : cell.c, cell.d,
                 w, centre);
    }
}

vec3 shadePatchRecord(GpuInstance inst, GpuMaterial mat, uint patchId, uint uvWord, ivec2 pixel) {
    Vertex c0 = sceneVertex(vertexIndex(inst, 0u, patchId));
    Vertex c1 = sceneVertex(vertexIndex(inst, 1u, patchId));
    Vertex c2 = sceneVertex(vertexIndex(inst, 2u, patchId));
    // The levels the hull stage set (patch.tesc.glsl, the same expressions),
    // as the tessellator spaces them.
    precise vec3 w0 = inst.objectToWorld * vec4(c0.position, 1.0);
    precise vec3 w1 = inst.objectToWorld * vec4(c1.position, 1.0);
    precise vec3 w2 = inst.objectToWorld * vec4(c2.position, 1.0);
    precise float e0 = patchEdgeLevel(w1, w2), e1 = patchEdgeLevel(w2, w0), e2 = patchEdgeLevel(w0, w1);
    float top = frame.tessMaxLevel;
    vec3 outer = vec3(patchSpacedLevel(e0, top), patchSpacedLevel(e1, top), patchSpacedLevel(e2, top));
    float inner = patchSpacedLevel(max(max(e0, e1), e2), top);
    // The stored UV is that of the fragment's first covered sample, on its
    // generated triangle (visibility_pass.frag.glsl). The generated vertices
    // around it, through the domain stage, give that triangle back: of the
    // two cuts, the one whose point at the UV projects onto one of the
    // pixel's samples (the other folds off the sample's ray where the quad is
    // not flat). Then the triangle is shaded as the raster passes shade it:
    // at the pixel centre's ray, extrapolated where the centre is outside it,
    // with the neighbouring centres' rays for the differentials.
    vec3 w = patchWeights(unpackHalf2x16(uvWord));
    vec2 centre = vec2(pixel) + 0.5;
    PatchFind f;
    f.error = 1e30;
    patchTryCell(f, inst, mat, c0, c1, c2, outer, inner, w, centre);
    ShadedVertex v0 = f.v0, v1 = f.v1, v2 = f.v2;
    vec3 b = triangleRay(inst, v0, v1, v2, centre);
    vec3 bx = triangleRay(inst, v0, v1, v2, centre + vec2(1, 0));
    vec3 by = triangleRay(inst, v0, v1, v2, centre + vec2(0, 1));
#ifndef NO_BARYCENTRICS
    if ((frame.flags & kFlagBarycentrics) != 0u) barycentrics[pixel.y * frame.width + pixel.x] = w.yz;
#endif
    return shadeTriangleAt(inst, mat, v0, v1, v2, b, bx, by);
}

// The record's material is the dispatch's or draw's own, whose set 2 is
// bound (boundMaterial): its parameters are one uniform-block load for the
// whole dispatch, not a load per invocation through the instance.
// `uvWord` is the sample's second word: a patch's UV (id_encoding.h).
vec3 shadeRecord(uvec2 id, uint uvWord, ivec2 pixel) {
    GpuInstance inst = instances[id.x];
    GpuMaterial mat = boundMaterial;
    if ((MATERIAL_MAPS & kMapPatches) != 0u) return shadePatchRecord(inst, mat, id.y, uvWord, pixel);
    // Reload the triangle and rerun the vertex shader on its corners, so the
    // intersection sees the triangle the rasterizer saw (animated foliage too).
    uint i0 = vertexIndex(inst, 0u, id.y), i1 = vertexIndex(inst, 1u, id.y), i2 = vertexIndex(inst, 2u, id.y);
    ShadedVertex v0 = ShadeVertex(VERTEX_SHADER, inst, mat, sceneVertex(i0));
    ShadedVertex v1 = ShadeVertex(VERTEX_SHADER, inst, mat, sceneVertex(i1));
    ShadedVertex v2 = ShadeVertex(VERTEX_SHADER, inst, mat, sceneVertex(i2));
    if ((MATERIAL_MAPS & (kMapUv1 | kMapTangents)) != 0u) {
        mat3 linear = mat3(inst.objectToWorld);
        ShadeVertexExtra(v0, linear, loadVertexExtra(i0));
        ShadeVertexExtra(v1, linear, loadVertexExtra(i1));
        ShadeVertexExtra(v2, linear, loadVertexExtra(i2));
    }
    if ((MATERIAL_MAPS & kMapVertexColors) != 0u) {
        v0.color = loadVertexColor(i0);
        v1.color = loadVertexColor(i1);
        v2.color = loadVertexColor(i2);
    }
    // The pixel centre's ray meets the triangle's plane for the barycentrics,
    // the neighbouring centres' rays for the differentials.
    vec2 centre = vec2(pixel) + 0.5;
    vec3 b = triangleRay(inst, v0, v1, v2, centre);
    vec3 bx = triangleRay(inst, v0, v1, v2, centre + vec2(1, 0));
    vec3 by = triangleRay(inst, v0, v1, v2, centre + vec2(0, 1));
#ifndef NO_BARYCENTRICS
    if ((frame.flags & kFlagBarycentrics) != 0u) barycentrics[pixel.y * frame.width + pixel.x] = b.yz;
#endif
    return shadeTriangleAt(inst, mat, v0, v1, v2, b, bx, by);
}
#endif
