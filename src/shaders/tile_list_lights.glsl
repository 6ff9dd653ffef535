// A tile's lights read straight from its light list, for the shading
// passes whose invocations may each shade a different tile (shading_pixel,
// shading_bins, shading_raster, oit_shading): the TILE_* macros
// shade_record.glsl reads, set by useTileLights(). The includer binds
// tileLights. tile_lights.glsl is the group-shared counterpart.
#ifndef VB_TILE_LIST_LIGHTS_GLSL
#define VB_TILE_LIST_LIGHTS_GLSL

uint gLightBase, gLightCount;
#define TILE_LIGHT_COUNT gLightCount
#define TILE_LIGHT(i) sceneLight(tileLights[gLightBase + kTileLightHeader + (i)])
#define TILE_POINT_LIGHTS tileLights[gLightBase + 1u]
#define TILE_SPOT_LIGHTS tileLights[gLightBase + 2u]

// `list`: the tile's index among the lists (the transparent lists follow the opaque ones).
void useTileLights(uint list) {
    gLightBase = list * kTileLightStride;
    gLightCount = min(tileLights[gLightBase], kMaxTileLights);
}
#endif
