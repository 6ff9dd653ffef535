#version 460
// Hull stage of patches (paper §5.1), the same in every raster pass (depth
// prepass, visibility, G-buffer, forward), so all tessellate alike: the
// control points pass through, the levels come from patchEdgeLevel.
#include "common.glsl"
#include "fragments/patch.glsl"

layout(vertices = 3) out;
layout(location = 0) in vec3 inPosition[];
layout(location = 1) in vec3 inNormal[];
layout(location = 2) in vec2 inUv[];
layout(location = 3) flat in uint inPatch[];
layout(location = 0) out vec3 outPosition[];
layout(location = 1) out vec3 outNormal[];
layout(location = 2) out vec2 outUv[];
layout(location = 3) flat out uint outPatch[];  // the patch's index in its mesh (patch.vert.glsl)
#include "patch_draw.glsl"

void main() {
    outPosition[gl_InvocationID] = inPosition[gl_InvocationID];
    outNormal[gl_InvocationID] = inNormal[gl_InvocationID];
    outUv[gl_InvocationID] = inUv[gl_InvocationID];
    outPatch[gl_InvocationID] = inPatch[gl_InvocationID];
    if (gl_InvocationID != 0) return;
    precise vec3 w0 = (draw.objectToWorld * vec4(inPosition[0], 1.0)).xyz;
    precise vec3 w1 = (draw.objectToWorld * vec4(inPosition[1], 1.0)).xyz;
    precise vec3 w2 = (draw.objectToWorld * vec4(inPosition[2], 1.0)).xyz;
    // Outer level i is the edge opposite corner i (weight i zero).
    // `precise`: the prepass and the forward pass compile this stage apart
    // and must generate the same triangles (forward tests depth for equality).
    precise float e0 = patchEdgeLevel(w1, w2), e1 = patchEdgeLevel(w2, w0), e2 = patchEdgeLevel(w0, w1);
    gl_TessLevelOuter[0] = e0;
    gl_TessLevelOuter[1] = e1;
    gl_TessLevelOuter[2] = e2;
    gl_TessLevelInner[0] = max(max(e0, e1), e2);
}
