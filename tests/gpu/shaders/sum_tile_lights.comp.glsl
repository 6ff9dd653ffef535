#version 460
// Test pass: the sum of every tile light list's length.
#include "common.glsl"
#include "test_bindings.h"

layout(local_size_x = 64) in;
layout(set = kSetPass, binding = kBindTestInput, scalar) readonly buffer TileLights { uint tileLights[]; };
layout(set = kSetPass, binding = kBindTestOutput, scalar) buffer Out { uint total; };

void main() {
    uint tile = gl_GlobalInvocationID.x;
    if (tile < frame.tilesX * frame.tilesY) atomicAdd(total, tileLights[tile * kTileLightStride]);
}
