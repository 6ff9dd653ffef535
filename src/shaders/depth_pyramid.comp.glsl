#version 460
// The depth pyramid occlusion culling tests clusters against (hierarchical
// Z: Greene, Kass and Miller 1993; the two-phase use as in zeux's niagara
// and Bevy's meshlets). A texel holds the largest depth (the farthest,
// depth testing LESS_OR_EQUAL) of the 2x2 texels below it; level 0 of the
// 2x2 pixels' every sample. A texel past the edge of the level below is
// left out (0, which no depth is below), so a texel at level l covers
// exactly its 2^(l+1) pixels square that are in the frame (shared/cluster.h).
// Above 1 spp, after the levels, every pixel's farthest sample, for small
// triangles.
//
// Two dispatches, not one per level: p.fromDepth = 1: an invocation
// reduces 8x8 pixels to its texels of levels 0, 1 and 2 (no shared memory,
// no barrier: on a CPU device a workgroup barrier costs more than the
// loads); 0: one workgroup makes the levels from 3 on, level by level, with
// a barrier between.
#include "common.glsl"
#include "shared/cluster.h"
#include "vis_sampling.glsl"

layout(local_size_x = kDepthPyramidGroup, local_size_y = kDepthPyramidGroup) in;
layout(set = kSetPass, binding = kBindPyramidDepth) uniform VB_SAMPLER depthTex;
layout(set = kSetPass, binding = kBindPyramidTexels, scalar) buffer Pyramid { float texels[]; };
layout(push_constant, scalar) uniform Push { DepthPyramidPush p; };
// A constant sample count: the loop over samples unrolls.
layout(constant_id = kSpecSamples) const uint SAMPLES = 1;

uint levelWidth(uint l) { return depthPyramidSize(p.width, l); }
uint levelHeight(uint l) { return depthPyramidSize(p.height, l); }

// The farthest of texel t's 2x2 children at level l - 1 (0 past the edge).
float children(uint l, uvec2 t) {
    uint w = levelWidth(l - 1u), h = levelHeight(l - 1u), base = depthPyramidOffset(p.width, p.height, l - 1u);
    float d = 0.0;
    for (uint j = 0u; j < 2u; ++j)
        for (uint i = 0u; i < 2u; ++i) {
            uvec2 c = 2u * t + uvec2(i, j);
            if (c.x < w && c.y < h) d = max(d, texels[base + c.y * w + c.x]);
        }
    return d;
}

void store(uint l, uvec2 t, float d) {
    if (t.x < levelWidth(l) && t.y < levelHeight(l))
        texels[depthPyramidOffset(p.width, p.height, l) + t.y * levelWidth(l) + t.x] = d;
}

// Past the levels above 1 spp: pixel s's farthest sample.
bool inFrame(ivec2 s) { return s.x < int(p.frameWidth) && s.y < int(p.frameHeight); }
uint pixelIndex(ivec2 s) { return uint(s.y) * p.frameWidth + uint(s.x); }

void main() {
    uvec2 local = gl_LocalInvocationID.xy;
    if (p.fromDepth != 0u) {
        // Level 2's texel u: its four level-1 texels, each of four level-0
        // texels, each of 2x2 pixels' every sample. A pixel past the frame's
        // edge reads the edge's (clamped): it is inside the texel's square,
        // so the farthest is unchanged, and the loops need no branch and unroll.
        uvec2 u = gl_GlobalInvocationID.xy;
        if (u.x >= levelWidth(2u) || u.y >= levelHeight(2u)) return;
        ivec2 last = ivec2(p.frameWidth - 1u, p.frameHeight - 1u);
        uint pixels = depthPyramidOffset(p.width, p.height, p.levels);
        float far2 = 0.0;
        for (uint r = 0u; r < 4u; ++r) {
            uvec2 t = 2u * u + uvec2(r & 1u, r >> 1u);
            float far1 = 0.0;
            for (uint q = 0u; q < 4u; ++q) {
                uvec2 t0 = 2u * t + uvec2(q & 1u, q >> 1u);
#if MS
                float d = 0.0;
                for (uint c = 0u; c < 4u; ++c) {
                    ivec2 s = ivec2(2u * t0 + uvec2(c & 1u, c >> 1u));
                    float pixel = 0.0;
                    for (uint k = 0u; k < SAMPLES; ++k) pixel = max(pixel, VB_FETCH(depthTex, min(s, last), k).r);
                    if (inFrame(s)) texels[pixels + pixelIndex(s)] = pixel;
                    d = max(d, pixel);
                }
#else
                // One gather at the pixels' shared corner reads the four (the
                // sampler clamps to the edge).
                vec4 g = textureGather(depthTex, vec2(2u * t0 + 1u) / vec2(p.frameWidth, p.frameHeight));
                float d = max(max(g.x, g.y), max(g.z, g.w));
#endif
                store(0u, t0, d);
                far1 = max(far1, d);
            }
            if (p.levels > 1u) store(1u, t, far1);
            far2 = max(far2, far1);
        }
        if (p.levels > 2u) store(2u, u, far2);
        return;
    }
    // The levels from p.firstLevel on, from the buffer, one at a time.
    uint invocation = local.y * kDepthPyramidGroup + local.x;
    for (uint l = p.firstLevel; l < p.levels; ++l) {
        uint w = levelWidth(l), h = levelHeight(l);
        for (uint i = invocation; i < w * h; i += kDepthPyramidGroup * kDepthPyramidGroup)
            store(l, uvec2(i % w, i / w), children(l, uvec2(i % w, i / w)));
        memoryBarrierBuffer();
        barrier();
    }
}
