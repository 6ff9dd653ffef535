#version 460
// Transparent pass, the conventional baseline (paper §3: conventional
// solutions still apply): each transparent surface forward-shaded with the
// same fragments as the opaque ones and the tiles' lists for transparent
// surfaces, tested against the opaque depth, blended back to front into a
// layer target cleared to (0, 0, 0, 1):
//   rgb = alpha * color + (1 - alpha) * rgb,  a = (1 - alpha) * a,
// so `a` ends as the layers' transmittance and rgb as what they add over
// the opaque color (transparent_composite.comp.glsl).
#include "common.glsl"
#include "surface_fragment.glsl"
layout(set = kSetPass, binding = kBindTransparentTileLights, scalar) readonly buffer TileLights { uint tileLights[]; };
#include "forward_shading.glsl"

layout(location = 0) out vec4 outColor;

void main() {
    vec3 viewDir;
    ShadedVertex v;
    Surface s = fragmentSurface(viewDir, v);
    float alpha = clamp(surfaceAlpha(materials[draw.material], v, fragmentFootprint()), 0.0, 1.0);
    uint lists = frame.tilesX * frame.tilesY * kTileLightStride;  // after the opaque surfaces' lists
    outColor = vec4(shadeWithTileList(s, viewDir, fragmentTileList(lists)), alpha);
}
