// A pixel's records of the pass's material (paper §3.3) for the strategies
// that shade a pixel per invocation (shading_pixel.comp.glsl) or per fragment
// (shading_raster.frag.glsl): one record per unique visibility ID among its
// samples, shaded once and rounded as the paper strategy's group-shared half4
// rounds it, so the strategies agree exactly. The includer binds visIds and
// pc and includes shade_record.glsl.
#ifndef VB_PIXEL_RECORDS_GLSL
#define VB_PIXEL_RECORDS_GLSL
#include "unique_samples.glsl"

struct PixelRecords {
    vec3 sum;      // each record's color minus `base`, times its samples in the mask
    uint samples;  // the records' samples in the mask
    uint records;  // the records whose first sample is in the mask
};

// `mask`: the samples the caller writes (all of a pixel's, or a fragment's coverage).
PixelRecords shadePixelRecords(ivec2 pixel, uint mask, vec3 base) {
    uvec2 raw[kMaxSamples];
    uint weight[kMaxSamples];
    for (uint s = 0; s < SAMPLES; ++s) raw[s] = VB_FETCH(visIds, pixel, s).xy;
    uniqueSamples(raw, weight);
    PixelRecords r = PixelRecords(vec3(0.0), 0u, 0u);
    const uint all = (1u << SAMPLES) - 1u;
    for (uint s = 0; s < SAMPLES; ++s) {
        if (weight[s] == 0u) continue;
        uint mine = weight[s];  // with the whole mask, every sample holding the ID
        if (mask != all) {
            mine = 0u;
            for (uint t = s; t < SAMPLES; ++t) mine += sameVisId(raw[t], raw[s]) && ((mask >> t) & 1u) != 0u ? 1u : 0u;
        }
        if (mine == 0u) continue;
        uvec2 id = decodeSample(raw[s]);
        if (id.x == kBackgroundId || instances[id.x].material != pc.material) continue;  // another dispatch's or draw's
        vec3 c = shadeRecord(id, raw[s].y, pixel);
        c = vec3(unpackHalf2x16(packHalf2x16(c.rg)), unpackHalf2x16(packHalf2x16(vec2(c.b, 0.0))).x);
        r.sum += float(mine) * (c - base);
        r.samples += mine;
        r.records += (mask >> s) & 1u;
    }
    return r;
}
#endif
