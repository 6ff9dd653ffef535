// Set 1 and the push constants of the compute shading strategies
// (shading_pass.comp.glsl: paper, shading_pixel.comp.glsl: pixel,
// shading_bins.comp.glsl: bins), and their specialization constants: the
// material's kernel and the sample count.
#ifndef VB_SHADING_BINDINGS_GLSL
#define VB_SHADING_BINDINGS_GLSL
#include "common.glsl"
#include "vis_sampling.glsl"

layout(constant_id = kSpecSurfaceShader) const uint SURFACE_SHADER = 0;
layout(constant_id = kSpecVertexShader) const uint VERTEX_SHADER = 0;
layout(constant_id = kSpecSamples) const uint SAMPLES = 1;
#include "unique_samples.glsl"

layout(set = kSetPass, binding = kBindShadingIds) uniform VB_USAMPLER visIds;
layout(set = kSetPass, binding = kBindShadingWork, scalar) readonly buffer Work { WorklistHeader header; MaterialWork work[]; };
layout(set = kSetPass, binding = kBindShadingTileList, scalar) readonly buffer TileList { uint tileList[]; };
layout(set = kSetPass, binding = kBindShadingTileLights, scalar) readonly buffer TileLights { uint tileLights[]; };
layout(set = kSetPass, binding = kBindShadingColor, rgba16f) uniform image2D colorImage;
layout(set = kSetPass, binding = kBindShadingCounts, scalar) buffer ShadingCounts { uint shadingCounts[]; };
layout(set = kSetPass, binding = kBindShadingBarycentrics, scalar) writeonly buffer Barycentrics { vec2 barycentrics[]; };
layout(push_constant, scalar) uniform Push { ShadingPush pc; };

// Adds `share` (this dispatch's records' part of the pixel) to the target,
// which starts as the clear color. Where `whole`, the records hold every
// sample of the pixel, so no other dispatch adds to it and the target need
// not be read back (at 1 sample, every pixel). A loop of at most one trip,
// which lock-step devices (llvmpipe) skip where no lane enters.
void addToPixel(ivec2 pixel, vec3 share, bool whole) {
    vec4 acc = frame.clearColor;
    for (bool load = !whole; load; load = false) acc = imageLoad(colorImage, pixel);
    imageStore(colorImage, pixel, vec4(acc.rgb + share, acc.a));
}
#endif
