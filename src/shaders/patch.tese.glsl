#version 460
// Domain stage of patches (paper §5.1): the point of the patch at the
// generated vertex's weights (fragments/patch.glsl). SURFACE builds feed the
// G-buffer and forward fragment shaders what surface_pass.vert.glsl gives
// them; visibility builds (the visibility pass and the depth prepass) give
// the patch UV, which the visibility pass stores for the deferred pass to
// rerun this stage at.
#include "common.glsl"
#include "fragments/patch.glsl"

// `cw`: Vulkan's tessellation domain has its origin in the upper left, which
// reverses the sense of cw and ccw against OpenGL's; with `cw` the generated
// triangles wind as their patch does (counter-clockwise from the front).
layout(triangles, equal_spacing, cw) in;
layout(location = 0) in vec3 inPosition[];
layout(location = 1) in vec3 inNormal[];
layout(location = 2) in vec2 inUv[];
layout(location = 3) flat in uint inPatch[];
#include "patch_draw.glsl"
#if SURFACE
layout(location = 0) out vec3 outWorld;
layout(location = 1) out vec3 outNormal;
layout(location = 2) out vec2 outUv;
layout(location = 3) flat out uint outInstance;
layout(location = 4) out vec2 outUv1;
layout(location = 5) out vec4 outTangent;
layout(location = 6) out float outPatch;  // the G-buffer's ID for anti-aliasing
layout(location = 7) flat out uint outFirstTriangle;  // (surface_pass.vert.glsl) 0: patches are not culled
layout(location = 8) out vec4 outColor;  // white: patches have no vertex colors (validateScene)
#else
layout(location = 0) flat out uint outInstance;
layout(location = 2) out vec2 outPatchUv;
// The patch as a float, the same at every vertex (exact below 2^24, which
// validateScene keeps), not a flat integer: flat outputs of this stage are
// not reliably the patch's own on every implementation (llvmpipe mixes
// them up across patches), while interpolating one value gives it back.
layout(location = 3) out float outPatch;
#endif

void main() {
    Vertex c0 = Vertex(inPosition[0], inNormal[0], inUv[0]);
    Vertex c1 = Vertex(inPosition[1], inNormal[1], inUv[1]);
    Vertex c2 = Vertex(inPosition[2], inNormal[2], inUv[2]);
    PatchPoint p = patchPoint(c0, c1, c2, gl_TessCoord, materials[draw.material]);
    // The prepass and the forward pass test depth for equality: both
    // variants compute the position with this expression, `precise`.
    precise vec3 world = mat3(draw.objectToWorld) * p.position + draw.objectToWorld[3].xyz;
    precise vec4 clip = frame.viewProj * vec4(world, 1.0);
    gl_Position = clip;
    outInstance = draw.instance;
#if SURFACE
    outWorld = world;
    outNormal = mat3(draw.normalToWorld) * p.normal;
    outUv = p.uv;
    outUv1 = vec2(0.0);
    outTangent = vec4(0.0);
    outColor = vec4(1.0);
    outPatch = float(inPatch[0]);
    outFirstTriangle = 0u;
#else
    outPatchUv = gl_TessCoord.xy;
    outPatch = float(inPatch[0]);
#endif
}
