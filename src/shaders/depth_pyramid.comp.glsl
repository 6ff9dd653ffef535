#version 460
// One level of the depth pyramid occlusion culling tests clusters against
// (hierarchical Z: Greene, Kass and Miller 1993; the two-phase use as in
// zeux's niagara and Bevy's meshlets). A texel holds the largest depth
// (the farthest, depth testing LESS) of the 2x2 texels below it; level 0
// of the 2x2 pixels' every sample. A texel past the edge of the level below
// is left out, so a texel at level l covers exactly its 2^(l+1) pixels
// square that are in the frame (shared/cluster.h).
#include "common.glsl"
#include "shared/cluster.h"
#include "vis_sampling.glsl"

layout(local_size_x = kDepthPyramidGroup, local_size_y = kDepthPyramidGroup) in;
layout(set = kSetPass, binding = kBindPyramidDepth) uniform VB_SAMPLER depthTex;
layout(set = kSetPass, binding = kBindPyramidTexels, scalar) buffer Pyramid { float texels[]; };
layout(push_constant, scalar) uniform Push { DepthPyramidPush p; };

void main() {
    uvec2 t = gl_GlobalInvocationID.xy;
    if (t.x >= p.width || t.y >= p.height) return;
    float d = 0.0;
    for (uint j = 0u; j < 2u; ++j)
        for (uint i = 0u; i < 2u; ++i) {
            uvec2 s = 2u * t + uvec2(i, j);
            if (s.x >= p.srcWidth || s.y >= p.srcHeight) continue;
            if (p.fromDepth != 0u)
                for (uint k = 0u; k < p.samples; ++k) d = max(d, VB_FETCH(depthTex, ivec2(s), k).r);
            else
                d = max(d, texels[p.srcOffset + s.y * p.srcWidth + s.x]);
        }
    texels[p.dstOffset + t.y * p.width + t.x] = d;
}
