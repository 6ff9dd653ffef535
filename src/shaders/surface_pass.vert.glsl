#version 460
// Vertex stage of the G-buffer and forward passes: the material's full
// vertex shader (ShadeVertex) with hardware interpolation of its outputs.
#include "common.glsl"
#include "fragments/vertex.glsl"

layout(constant_id = kSpecVertexShader) const uint VERTEX_SHADER = 0;
layout(constant_id = kSpecMaterialMaps) const uint MATERIAL_MAPS = 0u;
layout(location = kAttribPosition) in vec3 inPosition;
layout(location = kAttribNormal) in vec3 inNormal;
layout(location = kAttribUv) in vec2 inUv;
layout(location = 0) out vec3 outWorld;
layout(location = 1) out vec3 outNormal;
layout(location = 2) out vec2 outUv;
layout(location = 3) flat out uint outInstance;
layout(location = 4) out vec2 outUv1;
layout(location = 5) out vec4 outTangent;
layout(location = 6) out float outPatch;  // only patches have one (patch.tese.glsl)
// The draw's first triangle in its mesh: a culled cluster's draw carries it
// in firstInstance (shared/cluster.h); gl_PrimitiveID counts from the draw.
layout(location = 7) flat out uint outFirstTriangle;
layout(location = 8) out vec4 outColor;  // glTF COLOR_0 (kMapVertexColors), else white
layout(push_constant, scalar) uniform Push { SurfaceDraw draw; };


void main() {
    vec2 vertexParams = VERTEX_SHADER == kVertexStatic ? vec2(0.0) : materials[draw.material].vertexParams;
    vec3 local = ShadeVertexLocal(VERTEX_SHADER, mat3(draw.objectToWorld), draw.objectToWorld[3].xyz, vertexParams, inPosition);
    precise vec3 world = local + draw.objectToWorld[3].xyz;
    // The forward pass tests depth for equality against the prepass: both
    // compute the position with this expression, `precise` so no compiler
    // contracts it differently in the two shaders.
    precise vec4 clip = frame.viewProj * vec4(world, 1.0);
    gl_Position = clip;
    outWorld = world;
    outNormal = mat3(draw.normalToWorld) * inNormal;
    outUv = inUv;
    outInstance = draw.instance;
    outPatch = 0.0;
    outFirstTriangle = uint(gl_InstanceIndex);
    outUv1 = vec2(0.0);
    outTangent = vec4(0.0);
    outColor = vec4(1.0);
    if ((MATERIAL_MAPS & kMapVertexColors) != 0u) outColor = loadVertexColor(uint(gl_VertexIndex));
    if ((MATERIAL_MAPS & (kMapUv1 | kMapTangents)) != 0u) {
        // gl_VertexIndex counts from the vertex buffer's start (the draw's vertexOffset included).
        VertexExtra e = loadVertexExtra(uint(gl_VertexIndex));
        outUv1 = e.uv1;
        outTangent = worldTangent(mat3(draw.objectToWorld), e.tangent);
    }
}
