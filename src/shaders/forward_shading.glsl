// A forward-shaded fragment's color (forward_pass, transparent_pass):
// ambient, emission and the lights of one tile light list, read from the
// shader's `tileLights[]` at `base` (gpu_types.h, kTileLightStride).
#ifndef VB_FORWARD_SHADING_GLSL
#define VB_FORWARD_SHADING_GLSL
#include "fragments/light.glsl"
#include "fragments/brdf.glsl"

// The fragment's tile's list among the lists starting at `first`.
uint fragmentTileList(uint first) {
    uvec2 tile = uvec2(gl_FragCoord.xy) / uvec2(kTileWidth, kTileHeight);
    return first + (tile.y * frame.tilesX + tile.x) * kTileLightStride;
}

vec3 shadeWithTileList(Surface s, vec3 viewDir, uint base) {
    uint count = min(tileLights[base], kMaxTileLights);
    vec3 color = ShadeAmbient(s);
#define TILE_LIGHT(i) sceneLight(tileLights[base + kTileLightHeader + (i)])
    VB_ADD_TILE_LIGHTS(color, s, viewDir, count, tileLights[base + 1u], tileLights[base + 2u], TILE_LIGHT)
#undef TILE_LIGHT
    return color;
}
#endif
