// ShadeVertex (paper Figure 3): the material's vertex shader. Runs in the
// visibility pass (position only) and again in the shading pass.
#ifndef VB_FRAGMENT_VERTEX
#define VB_FRAGMENT_VERTEX
#include "../shared/foliage.h"

struct ShadedVertex {
    vec3 position;  // world space
    vec3 local;     // world-space offset from the instance's origin
    vec3 normal;    // world space, unnormalized
    vec2 uv;
    vec2 uv1;       // TEXCOORD_1 (kMapUv1 materials)
    vec4 tangent;   // world space, w = bitangent sign (kMapTangents materials)
    vec4 color;     // linear RGBA, glTF COLOR_0 (kMapVertexColors materials), else white
};

// World-space position relative to the instance's origin (objectToWorld[3]):
// small numbers, so the shading pass can intersect a distant, tiny triangle
// without the cancellation that full world coordinates would cost in fp32.
vec3 ShadeVertexLocal(uint shader, mat3 linear, vec3 origin, vec2 vertexParams, vec3 objPos) {
    vec3 local = linear * objPos;
    if (shader == kVertexFoliage)
        local += foliageOffset(local + origin, objPos.y, frame.time, vertexParams.x, vertexParams.y);
    return local;
}

ShadedVertex ShadeVertex(uint shader, GpuInstance inst, GpuMaterial mat, Vertex v) {
    ShadedVertex o;
    o.local = ShadeVertexLocal(shader, mat3(inst.objectToWorld), inst.objectToWorld[3], mat.vertexParams, v.position);
    o.position = o.local + inst.objectToWorld[3];
    o.normal = inst.normalToWorld * v.normal;
    o.uv = v.uv;
    o.uv1 = vec2(0.0);
    o.tangent = vec4(0.0);
    o.color = vec4(1.0);
    return o;
}

// A glTF tangent in world space: it follows the surface like a position
// difference; a mirroring transform flips the bitangent's sign, which
// cross(normal, tangent) alone would not.
vec4 worldTangent(mat3 linear, vec4 t) {
    return vec4(linear * t.xyz, determinant(linear) < 0.0 ? -t.w : t.w);
}

// The extra stream's attributes, for materials whose maps read them.
void ShadeVertexExtra(inout ShadedVertex o, mat3 linear, VertexExtra e) {
    o.uv1 = e.uv1;
    o.tangent = worldTangent(linear, e.tangent);
}
#endif
