// A tile's light list copied into group-shared memory once per workgroup,
// for the compute passes that shade a tile's records (shading_pass,
// lighting_pass): the count, its point and spot counts, the lights.
#ifndef VB_TILE_LIGHTS_GLSL
#define VB_TILE_LIGHTS_GLSL

shared uint sLightCount, sPointLights, sSpotLights;
shared GpuLight sLights[kMaxTileLights];

// Call from every invocation of the group, then barrier().
void loadTileLights(uint tile) {
    uint base = tile * kTileLightStride;
    uint count = min(tileLights[base], kMaxTileLights);
    if (gl_LocalInvocationIndex == 0u) {
        sLightCount = count;
        sPointLights = tileLights[base + 1u];
        sSpotLights = tileLights[base + 2u];
    }
    for (uint i = gl_LocalInvocationIndex; i < count; i += kTilePixels) sLights[i] = lights[tileLights[base + kTileLightHeader + i]];
}
#endif
