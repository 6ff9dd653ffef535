// Anti-aliasing records (paper §3.3), shared by the visibility shading pass
// and the G-buffer lighting pass: which of a pixel's samples is the first to
// hold its visibility ID, and how many samples hold it. Written with loops over
// the SAMPLES specialization constant only, so they unroll and every array
// index is static (registers, not scratch memory).
#ifndef VB_UNIQUE_SAMPLES_GLSL
#define VB_UNIQUE_SAMPLES_GLSL

// weight[s] > 0 when sample s starts a new ID: the number of samples holding it.
void uniqueSamples(in uvec2 raw[kMaxSamples], out uint weight[kMaxSamples]) {
    for (uint s = 0; s < SAMPLES; ++s) {
        bool first = true;
        for (uint t = 0; t < s; ++t) first = first && !sameVisId(raw[t], raw[s]);
        uint w = 0u;
        for (uint t = s; t < SAMPLES; ++t) w += sameVisId(raw[t], raw[s]) ? 1u : 0u;
        weight[s] = first ? w : 0u;
    }
}
// Bit s set when sample s starts a new ID (the samples uniqueSamples weighs).
uint uniqueStarts(in uvec2 raw[kMaxSamples]) {
    uint starts = 0u;
    for (uint s = 0; s < SAMPLES; ++s) {
        bool first = true;
        for (uint t = 0; t < s; ++t) first = first && !sameVisId(raw[t], raw[s]);
        starts |= first ? 1u << s : 0u;
    }
    return starts;
}
#endif
