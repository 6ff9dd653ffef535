#version 460
// Order-independent transparency, the resolve: per pixel, the list's nearest
// kOitMaxLayers nodes sorted front to back, and each one's weight in the
// pixel, the share of its color that reaches the eye:
//   w_i = mean over samples s covered by i of  alpha_i * prod_{j in front, covering s} (1 - alpha_j),
// written over its alpha; nodes behind the nearest kOitMaxLayers get weight 0
// (the overflow policy: bounded, the pixel counted). The opaque color is
// scaled by the mean transmittance in place, so the shading pass only adds
// w_i * color_i, in any order, one material dispatch after another.
#include "common.glsl"
#include "vis_sampling.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(constant_id = kSpecSamples) const uint SAMPLES = 1;
layout(set = kSetPass, binding = kBindOitHeads, scalar) readonly buffer Heads { uint heads[]; };
layout(set = kSetPass, binding = kBindOitNodes, scalar) buffer Nodes { OitNode nodes[]; };
layout(set = kSetPass, binding = kBindOitCounters, scalar) buffer Counters { OitCounters counters; };
layout(set = kSetPass, binding = kBindOitDepth) uniform VB_SAMPLER opaqueDepth;
layout(set = kSetPass, binding = kBindOitColor, rgba16f) uniform image2D colorImage;

void setWeight(uint node, float w) {
    nodes[node].cover = (nodes[node].cover & 0xFFFFu) | (uint(round(clamp(w, 0.0, 1.0) * 65535.0)) << 16);
}

// The counters, summed in the workgroup first: one global atomic per group, not per pixel.
shared uint sLayers, sMax, sOverflow;

uint resolvePixel(ivec2 p) {
    uint n = heads[p.y * frame.width + p.x];
    if (n == kOitEnd) return 0u;

    // Insertion into the nearest kOitMaxLayers, by depth; an evicted or
    // never-kept node weighs nothing. Links always point at older nodes, so
    // the walk ends even over a corrupted list.
    float depth[kOitMaxLayers];
    uint index[kOitMaxLayers];
    uint kept = 0u, total = 0u;
    for (uint prev = n + 1u; n != kOitEnd && n < prev; prev = n, n = nodes[n].next) {
        total++;
        float z = nodes[n].depth;
        uint k = kept;
        if (kept == kOitMaxLayers) {
            if (z >= depth[kOitMaxLayers - 1u]) {
                setWeight(n, 0.0);
                continue;
            }
            setWeight(index[kOitMaxLayers - 1u], 0.0);
            k = kOitMaxLayers - 1u;
        } else {
            kept++;
        }
        // Ties keep the older node in front: the order the hardware drew them.
        for (; k > 0u && depth[k - 1u] > z; --k) depth[k] = depth[k - 1u], index[k] = index[k - 1u];
        depth[k] = z, index[k] = n;
    }

    float transmit[kMaxSamples];
    float sampleDepth[kMaxSamples];
    for (uint s = 0u; s < SAMPLES; ++s) transmit[s] = 1.0, sampleDepth[s] = VB_FETCH(opaqueDepth, p, s).r;
    for (uint i = 0u; i < kept; ++i) {
        uint cover = nodes[index[i]].cover;
        float alpha = float(cover >> 16) / 65535.0;
        float w = 0.0;
        for (uint s = 0u; s < SAMPLES; ++s) {
            // The rasterizer tested the fragment against the opaque depth; at
            // several samples, its centre depth stands for each covered sample's.
            if ((cover & (1u << s)) == 0u || (SAMPLES > 1u && depth[i] > sampleDepth[s])) continue;
            w += transmit[s] * alpha;
            transmit[s] *= 1.0 - alpha;
        }
        setWeight(index[i], w / float(SAMPLES));
    }
    float t = 0.0;
    for (uint s = 0u; s < SAMPLES; ++s) t += transmit[s];
    vec4 c = imageLoad(colorImage, p);
    imageStore(colorImage, p, vec4(c.rgb * (t / float(SAMPLES)), c.a));
    return total;
}

void main() {
    if (gl_LocalInvocationIndex == 0u) sLayers = 0u, sMax = 0u, sOverflow = 0u;
    barrier();
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    uint total = all(lessThan(p, ivec2(frame.width, frame.height))) ? resolvePixel(p) : 0u;
    if (total > 0u) {
        atomicAdd(sLayers, total);
        atomicMax(sMax, total);
        if (total > kOitMaxLayers) atomicAdd(sOverflow, 1u);
    }
    barrier();
    if (gl_LocalInvocationIndex != 0u || sLayers == 0u) return;
    atomicAdd(counters.layers, sLayers);
    atomicMax(counters.maxLayers, sMax);
    if (sOverflow > 0u) atomicAdd(counters.overflowPixels, sOverflow);
}
