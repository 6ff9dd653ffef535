#version 460
// Copies every raw sample of the visibility buffer to a buffer, pixel-major
// then sample-major (vkCmdCopyImageToBuffer cannot read multisampled images).
// Used by tests, --dump-ids and the debug views.
#include "common.glsl"
#include "vis_sampling.glsl"

layout(local_size_x = 16, local_size_y = 8) in;
layout(set = kSetPass, binding = kBindReadbackIds) uniform VB_USAMPLER visIds;
layout(set = kSetPass, binding = kBindReadbackOut, scalar) writeonly buffer Out { uvec2 raw[]; };

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, ivec2(frame.width, frame.height)))) return;
    for (uint s = 0; s < frame.samples; ++s)
        raw[(p.y * frame.width + p.x) * frame.samples + s] = VB_FETCH(visIds, p, s).xy;
}
