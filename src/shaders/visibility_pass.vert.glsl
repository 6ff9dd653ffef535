#version 460
// Visibility pass (paper §2, §3.2), vertex stage: position only (and, for
// alpha-tested materials, the texture coordinates the test needs). The
// material's vertex shader runs here just far enough to place the vertex.
// Per-draw instance data comes in push constants, so no vertex loads an
// instance or material record.
#include "common.glsl"
#include "fragments/vertex.glsl"

layout(location = kAttribPosition) in vec3 inPosition;
layout(location = 0) flat out uint outInstance;
// The draw's first triangle in its mesh: a culled cluster's draw carries it
// in firstInstance (shared/cluster.h); gl_PrimitiveID counts from the draw.
layout(location = 4) flat out uint outFirstTriangle;
#if MASKED
layout(location = kAttribUv) in vec2 inUv;
layout(location = 1) out vec2 outUv;
// COLOR_0's alpha, which multiplies the material's (1 without vertex colors).
layout(location = 5) out float outAlpha;
#endif
layout(push_constant, scalar) uniform Push { VisibilityDraw draw; };

void main() {
    precise vec3 world = ShadeVertexLocal(draw.vertexShader, mat3(draw.objectToWorld), draw.objectToWorld[3].xyz,
                                          draw.vertexParams, inPosition) +
                         draw.objectToWorld[3].xyz;
    // The forward pass tests depth for equality against the prepass: both
    // compute the position with this expression, `precise` so no compiler
    // contracts it differently in the two shaders.
    precise vec4 clip = frame.viewProj * vec4(world, 1.0);
    gl_Position = clip;
    outInstance = draw.instance;
    outFirstTriangle = uint(gl_InstanceIndex);
#if MASKED
    // The base texture's coordinates: TEXCOORD_1 from the extra stream where
    // the material says so (its meshes have one; gl_VertexIndex includes the
    // draw's vertexOffset).
    outUv = materials[draw.material].baseTexCoord == 1u ? loadVertexExtra(uint(gl_VertexIndex)).uv1 : inUv;
    // One pipeline serves every alpha-tested material: the material's flag
    // picks, per vertex; the fragment stage only multiplies.
    outAlpha = materials[draw.material].vertexColors != 0u ? loadVertexColor(uint(gl_VertexIndex)).a : 1.0;
#endif
}
