// Stochastic transparency (Enderton, Sintorn, Shirley and Luebke,
// "Stochastic Transparency", I3D 2010): a transparent fragment covers a
// subset of its pixel's samples chosen by its alpha, and is then depth-tested
// and stored like an opaque one. Stratified: ⌊alpha·S + u⌋ consecutive
// sample indices from a first one r, with u and r hashed from the pixel,
// instance, triangle and the frame's seed (pcg4d: Jarzynski and Olano, "Hash
// Functions for GPU Rendering", JCGT 2020). Every sample is covered with
// probability alpha, independently of the other layers' fragments, so the
// nearest covering surface of each sample composites "over" in expectation.
// The visibility and G-buffer passes call the same function, so they cover
// the same samples.
#ifndef VB_STOCHASTIC_COVERAGE_GLSL
#define VB_STOCHASTIC_COVERAGE_GLSL

uvec4 pcg4d(uvec4 v) {
    v = v * 1664525u + 1013904223u;
    v.x += v.y * v.w; v.y += v.z * v.x; v.z += v.x * v.y; v.w += v.y * v.z;
    v ^= v >> 16u;
    v.x += v.y * v.w; v.y += v.z * v.x; v.z += v.x * v.y; v.w += v.y * v.z;
    return v;
}

// The samples (bits) of `samples` a fragment of `alpha` covers.
uint stochasticCoverage(float alpha, uint samples, uvec2 pixel, uint instance, uint triangle, uint seed) {
    uvec4 h = pcg4d(uvec4(pixel, instance ^ (seed * 0x9E3779B9u), triangle));
    float u = float(h.x >> 8) * (1.0 / 16777216.0);
    uint k = min(uint(clamp(alpha, 0.0, 1.0) * float(samples) + u), samples);
    uint all = samples >= 32u ? ~0u : (1u << samples) - 1u;
    uint run = k >= 32u ? ~0u : (1u << k) - 1u;
    uint r = h.y % samples;
    return ((run << r) | (run >> ((samples - r) % samples))) & all;
}
#endif
