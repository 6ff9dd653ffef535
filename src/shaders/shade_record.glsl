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
#ifndef VB_SHADE_RECORD_GLSL
#define VB_SHADE_RECORD_GLSL
#include "intersect.glsl"
#include "fragments/vertex.glsl"
#include "fragments/surface.glsl"
#include "fragments/light.glsl"
#include "fragments/brdf.glsl"

// Storage buffers, or device addresses for geometry past
// maxStorageBufferRange (slower loads on some devices, llvmpipe among them,
// so only where needed).
layout(constant_id = kSpecGeometryByAddress) const bool GEOMETRY_BY_ADDRESS = false;
uint sceneIndex(uint i) {
    if (GEOMETRY_BY_ADDRESS) return IndexArray(frame.indexAddress).i[i];
    return indices[i];
}
Vertex sceneVertex(uint i) {
    if (GEOMETRY_BY_ADDRESS) return VertexArray(frame.vertexAddress).v[i];
    return vertices[i];
}

uint vertexIndex(GpuInstance inst, uint corner, uint triangle) {
    return inst.vertexBase + sceneIndex(inst.indexBase + 3u * triangle + corner);
}

// `material` is the instance's material, passed by the caller as the
// dispatch's or draw's own (push constant): a uniform load of the material's
// parameters, as in the raster pipelines, not a gather through the instance.
vec3 shadeRecord(uvec2 id, ivec2 pixel, uint material) {
    GpuInstance inst = instances[id.x];
    GpuMaterial mat = materials[material];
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

    vec3 viewDir = normalize(origin - v.local);
    Surface s = ShadeSurface(SURFACE_SHADER, mat, v, viewDir, f);
    vec3 color = ShadeAmbient(s);
    VB_ADD_TILE_LIGHTS(color, s, viewDir, TILE_LIGHT_COUNT, TILE_POINT_LIGHTS, TILE_SPOT_LIGHTS, TILE_LIGHT)
    return color;
}
#endif
