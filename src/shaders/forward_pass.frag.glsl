#version 460
// Forward pass (z-prepass + Forward+): depth test "equal" against the
// prepass, so each pixel's visible triangle is shaded once (hardware MSAA: one
// shading sample per pixel per triangle), with the tile's light list.
#include "common.glsl"
#include "surface_fragment.glsl"
layout(set = kSetPass, binding = kBindForwardTileLights, scalar) readonly buffer TileLights { uint tileLights[]; };
#include "forward_shading.glsl"

layout(location = 0) out vec4 outColor;

void main() {
    vec3 viewDir;
    ShadedVertex v;
    Surface s = fragmentSurface(viewDir, v);
    outColor = vec4(shadeWithTileList(s, viewDir, fragmentTileList(0u)), 1.0);
}
