// ShadeVertex (paper Figure 3): the material's vertex shader. Runs in the
// visibility pass (position only) and again in the shading pass.
#ifndef VB_FRAGMENT_VERTEX
#define VB_FRAGMENT_VERTEX
#include "../shared/foliage.h"

const uint kVertexStatic = 0u;
const uint kVertexFoliage = 1u;

struct ShadedVertex {
    vec3 position;  // world space
    vec3 normal;    // world space, unnormalized
    vec2 uv;
};

vec3 ShadeVertexPosition(uint shader, mat4 objectToWorld, vec2 vertexParams, vec3 objPos) {
    vec3 world = (objectToWorld * vec4(objPos, 1.0)).xyz;
    if (shader == kVertexFoliage)
        world += foliageOffset(world, objPos.y, frame.time, vertexParams.x, vertexParams.y);
    return world;
}

ShadedVertex ShadeVertex(uint shader, GpuInstance inst, GpuMaterial mat, VertexData v) {
    ShadedVertex o;
    o.position = ShadeVertexPosition(shader, inst.objectToWorld, mat.vertexParams, v.position);
    o.normal = mat3(inst.normalToWorld) * v.normal;
    o.uv = v.uv;
    return o;
}
#endif
