#version 460
// Order-independent transparency, the transparent visibility pass: every
// transparent fragment in front of the opaque depth appends a node of
// (depth, visibility ID, coverage, alpha) to its pixel's linked list (per-pixel
// linked lists: Yang et al., "Real-time concurrent linked list construction
// on the GPU", EGSR 2010; The Forge's first visibility buffer listed
// triangle IDs the same way). Alpha is evaluated here, where alpha-tested
// materials evaluate theirs, so the resolve can weigh the layers before any
// is shaded. A full pool drops the fragment; OitCounters.nodes counts it.
#include "common.glsl"
#include "fragments/vertex.glsl"
#include "fragments/surface.glsl"

// Depth-tested before the shader runs, so hidden fragments append nothing.
layout(early_fragment_tests) in;
layout(constant_id = kSpecTriBits) const uint TRI_BITS = 0;
layout(constant_id = kSpecOitCapacity) const uint CAPACITY = 1;
layout(location = 0) flat in uint inInstance;
layout(location = 1) in vec2 inUv;
layout(location = 5) in float inAlpha;  // COLOR_0's (visibility_pass.vert.glsl)
layout(push_constant, scalar) uniform Push { VisibilityDraw draw; };
layout(set = kSetPass, binding = kBindOitHeads, scalar) coherent buffer Heads { uint heads[]; };
layout(set = kSetPass, binding = kBindOitNodes, scalar) writeonly buffer Nodes { OitNode nodes[]; };
layout(set = kSetPass, binding = kBindOitCounters, scalar) buffer Counters { OitCounters counters; };

void main() {
    float alpha = clamp(surfaceAlphaAt(materials[draw.material], inUv, dFdx(inUv), dFdy(inUv)) * inAlpha, 0.0, 1.0);
    uint node = atomicAdd(counters.nodes, 1u);
    if (node >= CAPACITY) return;  // the pool is full: dropped
    uint pixel = uint(gl_FragCoord.y) * frame.width + uint(gl_FragCoord.x);
    uint id = encodeVisId(inInstance, uint(gl_PrimitiveID), TRI_BITS, 0u).x;
    uint cover = (uint(gl_SampleMaskIn[0]) & 0xFFu) | (uint(round(alpha * 65535.0)) << 16);
    nodes[node] = OitNode(gl_FragCoord.z, id, atomicExchange(heads[pixel], node), cover);
}
