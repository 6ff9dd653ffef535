#version 460
// Visibility pass (paper §2, §3.2), vertex stage: position only. The
// material's vertex shader runs here just far enough to place the vertex.
#include "common.glsl"
#include "fragments/vertex.glsl"

layout(location = 0) in vec3 inPosition;
layout(location = 0) flat out uint outInstance;

void main() {
    uint instance = gl_InstanceIndex;  // firstInstance of the draw = instance ID
    GpuInstance inst = instances[instance];
    GpuMaterial mat = materials[inst.material];
    vec3 world = ShadeVertexPosition(mat.vertexShader, inst, mat, inPosition);
    gl_Position = frame.viewProj * vec4(world, 1.0);
    outInstance = instance;
}
