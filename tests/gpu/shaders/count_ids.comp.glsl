#version 460
// Test pass: counts the samples of the visibility buffer that hold an ID.
#include "common.glsl"
#include "vis_sampling.glsl"
#include "test_bindings.h"

layout(local_size_x = 16, local_size_y = 8) in;
layout(set = kSetPass, binding = kBindTestIds) uniform VB_USAMPLER visIds;
layout(set = kSetPass, binding = kBindTestOutput, scalar) buffer Out { uint covered; };

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, ivec2(frame.width, frame.height)))) return;
    uint n = 0;
    for (uint s = 0; s < frame.samples; ++s)
        if (VB_FETCH(visIds, p, s).x != kBackgroundId) ++n;
    atomicAdd(covered, n);
}
