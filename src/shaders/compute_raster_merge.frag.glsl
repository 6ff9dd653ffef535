#version 460
// Merges the compute rasterizer's samples (compute_raster.comp.glsl) into the
// visibility pass's depth and IDs: one full-screen triangle, shaded per
// sample (MS=1), writing each sample's depth and ID where the compute
// rasterizer covered it; the depth test (LESS_OR_EQUAL, as the visibility
// pass) keeps what is nearer, the hardware's draws or the compute ones.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#include "common.glsl"

layout(set = kSetPass, binding = kBindRasterSamples, scalar) readonly buffer Samples { uint64_t samples[]; };
layout(location = 0) out uvec4 outId;

void main() {
    uvec2 px = uvec2(gl_FragCoord.xy);
#if MS
    uint s = uint(gl_SampleID);
#else
    uint s = 0u;
#endif
    uint64_t key = samples[(px.y * frame.width + px.x) * frame.samples + s];
    if (key == 0ul) discard;
    gl_FragDepth = uintBitsToFloat(~uint(key >> 32));
    outId = uvec4(uint(key), 0u, 0u, 0u);
}
