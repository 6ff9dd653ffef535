#version 460
// Forward pass (z-prepass + Forward+): depth test "equal" against the
// prepass, so each pixel's visible triangle is shaded once (hardware MSAA: one
// shading sample per pixel per triangle), with the tile's light list.
#include "common.glsl"
#include "surface_fragment.glsl"
#include "fragments/light.glsl"
#include "fragments/brdf.glsl"
layout(set = kSetPass, binding = kBindForwardTileLights, scalar) readonly buffer TileLights { uint tileLights[]; };

layout(location = 0) out vec4 outColor;

void main() {
    vec3 viewDir;
    ShadedVertex v;
    Surface s = fragmentSurface(viewDir, v);
    uvec2 tile = uvec2(gl_FragCoord.xy) / uvec2(kTileWidth, kTileHeight);
    uint base = (tile.y * frame.tilesX + tile.x) * kTileLightStride;
    uint count = min(tileLights[base], kMaxTileLights);
    vec3 color = ShadeAmbient(s);
#define TILE_LIGHT(i) lights[tileLights[base + kTileLightHeader + (i)]]
    VB_ADD_TILE_LIGHTS(color, s, viewDir, count, tileLights[base + 1u], tileLights[base + 2u], TILE_LIGHT)
    outColor = vec4(color, 1.0);
}
