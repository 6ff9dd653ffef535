// One shading record (paper Figure 3, §3.3), shared by every shading
// strategy: the visibility ID's triangle is reloaded and its corners run
// through the vertex shader, the pixel centre's ray intersects it for the
// barycentrics and uv differentials, and the material's surface shader and
// the tile's lights give the color. The includer defines SURFACE_SHADER,
// VERTEX_SHADER, TILE_LIGHT_COUNT, TILE_POINT_LIGHTS, TILE_SPOT_LIGHTS (the
// list's counts, gpu_types.h) and TILE_LIGHT(i) (the i-th light of the
// tile's list: group-shared or straight from the list) and binds the
// barycentrics buffer, unless it defines NO_BARYCENTRICS (the record is not
// the pixel's opaque surface).
//
// A patch's record (paper §5.1; materials with kMapPatches) reruns the
// domain stage instead: the patch's control points are loaded and
// evaluated at the stored UV, which the visibility pass interpolated at the
// pixel centre. The pixel centre's ray and its neighbours' meet the
// surface's tangent plane there (spanned by the domain's derivatives in the
// UV, by finite differences) for the shading point and the differentials.
#ifndef VB_SHADE_RECORD_GLSL
#define VB_SHADE_RECORD_GLSL
#include "intersect.glsl"
#include "fragments/vertex.glsl"
#include "fragments/surface.glsl"
#include "fragments/light.glsl"
#include "fragments/brdf.glsl"
#include "fragments/patch.glsl"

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

// The instance-relative point of a patch at weights b (fragments/patch.glsl).
vec3 patchLocal(mat3 linear, Vertex c0, Vertex c1, Vertex c2, vec3 b, GpuMaterial mat) {
    return linear * patchPoint(c0, c1, c2, b, mat).position;
}

// Where a ray meets the plane through p with normal n.
vec3 rayPlane(vec3 origin, vec3 dir, vec3 p, vec3 n) {
    float d = dot(dir, n);
    return origin + dir * (abs(d) > 1e-30 ? dot(p - origin, n) / d : 0.0);
}

vec3 shadePatchRecord(GpuInstance inst, GpuMaterial mat, uint patchId, uint uvWord, ivec2 pixel) {
    Vertex c0 = sceneVertex(vertexIndex(inst, 0u, patchId));
    Vertex c1 = sceneVertex(vertexIndex(inst, 1u, patchId));
    Vertex c2 = sceneVertex(vertexIndex(inst, 2u, patchId));
    // The stored UV is the pixel centre's, as a raster pass interpolates
    // there: outside the patch where the centre is (more than one sample per
    // pixel). Normal and texture coordinates are linear in the weights, so
    // they extrapolate there as in a raster pass; the surface is evaluated
    // at the nearest point of the patch instead.
    vec3 b = patchWeights(unpackHalf2x16(uvWord));
    vec3 inside = max(b, vec3(0.0));
    inside /= inside.x + inside.y + inside.z;
    mat3 linear = mat3(inst.objectToWorld);
    vec3 local = patchLocal(linear, c0, c1, c2, inside, mat);
    // The tangent plane: derivatives along the weights of corners 0 and 1
    // (corner 2's weight taking up the difference), over a sixteenth of the
    // patch, the scale of the triangles the raster passes draw; at an edge
    // the step may leave the patch: the domain's formulas hold there too.
    const float h = 1.0 / 16.0;
    vec3 du = (patchLocal(linear, c0, c1, c2, inside + vec3(h, 0.0, -h), mat) - local) / h;
    vec3 dv = (patchLocal(linear, c0, c1, c2, inside + vec3(0.0, h, -h), mat) - local) / h;
    vec3 n = cross(du, dv);
    // On the plane the point moves to where it projects onto the pixel
    // centre (a raster pass's point lies on the centre's ray), by its offset
    // in pixels: small, also where the plane meets the rays at a grazing
    // angle. The neighbouring pixels' rays give the differentials. (Measured
    // against not moving, at 4 spp: the displaced grazing checkerboard
    // agrees with the raster pipelines on all but 0.08% of pixels instead of
    // 0.45%; the tessellated scene's sphere silhouettes, where the surface's
    // plane is more grazing than the generated triangle's, on all but
    // 1.4-1.9% instead of 1.0-1.6%.)
    vec3 origin = frame.cameraPos - inst.objectToWorld[3];
    vec4 clip = frame.viewProj * vec4(local + inst.objectToWorld[3], 1.0);
    vec2 seen = (clip.xy / clip.w * 0.5 + 0.5) * vec2(frame.width, frame.height);
    vec3 hit = rayPlane(origin, primaryRay(seen), local, n);
    vec3 dPdx = rayPlane(origin, primaryRay(seen + vec2(1, 0)), local, n) - hit;
    vec3 dPdy = rayPlane(origin, primaryRay(seen + vec2(0, 1)), local, n) - hit;
    vec2 toCentre = vec2(pixel) + 0.5 - seen;
    vec3 at = local + dPdx * toCentre.x + dPdy * toCentre.y;
    // Texture-coordinate differentials: the plane's offsets as weight steps
    // (least squares on du, dv), through uv's linear dependence on them.
    float a = dot(du, du), c = dot(du, dv), d = dot(dv, dv);
    float det = a * d - c * c;
    mat2 inv = abs(det) > 1e-30 ? mat2(d, -c, -c, a) / det : mat2(0.0);
    vec2 wx = inv * vec2(dot(dPdx, du), dot(dPdx, dv)), wy = inv * vec2(dot(dPdy, du), dot(dPdy, dv));
    mat2 uvByWeights = mat2(c0.uv - c2.uv, c1.uv - c2.uv);

    ShadedVertex v;
    v.local = at;
    v.position = at + inst.objectToWorld[3];
    v.normal = inst.normalToWorld * (b.x * c0.normal + b.y * c1.normal + b.z * c2.normal);
    v.uv = b.x * c0.uv + b.y * c1.uv + b.z * c2.uv;
    v.uv1 = vec2(0.0);
    v.tangent = vec4(0.0);
    Footprint f;
    f.dUVdx = uvByWeights * wx;
    f.dUVdy = uvByWeights * wy;
    f.dUV1dx = vec2(0.0);
    f.dUV1dy = vec2(0.0);
    f.dPdx = dPdx;
    f.dPdy = dPdy;
#ifndef NO_BARYCENTRICS
    if ((frame.flags & kFlagBarycentrics) != 0u) barycentrics[pixel.y * frame.width + pixel.x] = b.yz;
#endif
    return shadeSurface(v, f, origin, mat);
}

// `material` is the instance's material, passed by the caller as the
// dispatch's or draw's own (push constant): a uniform load of the material's
// parameters, as in the raster pipelines, not a gather through the instance.
// `uvWord` is the sample's second word: a patch's UV (id_encoding.h).
vec3 shadeRecord(uvec2 id, uint uvWord, ivec2 pixel, uint material) {
    GpuInstance inst = instances[id.x];
    GpuMaterial mat = materials[material];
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
    vec3 instanceOrigin = inst.objectToWorld[3];
    vec3 origin = frame.cameraPos - instanceOrigin;  // the ray in the vertices' instance-relative frame
    vec2 centre = vec2(pixel) + 0.5;
    vec3 b = rayBarycentrics(v0.local, v1.local, v2.local, origin, primaryRay(centre));
    // Texture-coordinate differentials from the rays through the neighbouring
    // pixel centres on the same plane: what a 2x2 quad's finite differences see.
    vec3 bx = rayBarycentrics(v0.local, v1.local, v2.local, origin, primaryRay(centre + vec2(1, 0)));
    vec3 by = rayBarycentrics(v0.local, v1.local, v2.local, origin, primaryRay(centre + vec2(0, 1)));
    ShadedVertex v;
    v.local = b.x * v0.local + b.y * v1.local + b.z * v2.local;
    v.position = v.local + instanceOrigin;
    v.normal = b.x * v0.normal + b.y * v1.normal + b.z * v2.normal;
    v.uv = b.x * v0.uv + b.y * v1.uv + b.z * v2.uv;
    v.uv1 = b.x * v0.uv1 + b.y * v1.uv1 + b.z * v2.uv1;
    v.tangent = b.x * v0.tangent + b.y * v1.tangent + b.z * v2.tangent;
    Footprint f;
    f.dUVdx = (bx.x * v0.uv + bx.y * v1.uv + bx.z * v2.uv) - v.uv;
    f.dUVdy = (by.x * v0.uv + by.y * v1.uv + by.z * v2.uv) - v.uv;
    f.dUV1dx = (bx.x * v0.uv1 + bx.y * v1.uv1 + bx.z * v2.uv1) - v.uv1;
    f.dUV1dy = (by.x * v0.uv1 + by.y * v1.uv1 + by.z * v2.uv1) - v.uv1;
    f.dPdx = (bx.x * v0.local + bx.y * v1.local + bx.z * v2.local) - v.local;
    f.dPdy = (by.x * v0.local + by.y * v1.local + by.z * v2.local) - v.local;
#ifndef NO_BARYCENTRICS
    if ((frame.flags & kFlagBarycentrics) != 0u) barycentrics[pixel.y * frame.width + pixel.x] = b.yz;
#endif

    return shadeSurface(v, f, origin, mat);
}
#endif
