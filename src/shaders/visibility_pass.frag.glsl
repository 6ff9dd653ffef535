#version 460
// Visibility pass (paper §2, §3.2), fragment stage: writes the packed
// (instance, triangle) ID and, implicitly, depth. Nothing else is computed,
// except the alpha test of alpha-masked materials (MASKED builds), which
// decides visibility. DEPTH_ONLY builds are the prepass's alpha test alone.
#include "common.glsl"
#if MASKED
#include "fragments/vertex.glsl"
#include "fragments/surface.glsl"
layout(location = 1) in vec2 inUv;
#endif

// The scene's ID split, fixed when the pipeline is made: no per-fragment loads.
layout(constant_id = 0) const uint TRI_BITS = 0;
layout(constant_id = 1) const uint WIDE_IDS = 0;
layout(location = 0) flat in uint inInstance;
#if !DEPTH_ONLY
layout(location = 0) out uvec4 outId;  // R32_UINT, or R32G32_UINT for 64-bit IDs
#endif
layout(push_constant, scalar) uniform Push { VisibilityDraw draw; };

void main() {
#if MASKED
    if (alphaDiscarded(materials[draw.material], inUv, dFdx(inUv), dFdy(inUv))) discard;
#endif
#if !DEPTH_ONLY
    outId = uvec4(encodeVisId(inInstance, uint(gl_PrimitiveID), TRI_BITS, WIDE_IDS), 0u, 0u);
#endif
}
