#version 460
// Visibility pass (paper §2, §3.2), fragment stage: writes the packed
// (instance, triangle) ID and, implicitly, depth. Nothing else is computed,
// except the alpha test of alpha-masked materials (MASKED builds), which
// decides visibility. DEPTH_ONLY builds are the prepass's alpha test alone.
// STOCHASTIC builds draw transparent materials: the fragment covers the
// samples stochastic_coverage.glsl picks by its alpha. PATCH builds draw
// patches (paper §5.1): the 8-byte sample adds the patch UV (id_encoding.h).
#include "common.glsl"
#ifndef PATCH
#define PATCH 0
#endif
#if PATCH
#include "shared/sample_locations.h"
// patch.tese.glsl: at the pixel centre, where the raster passes interpolate.
layout(location = 2) in vec2 inPatchUv;
layout(location = 3) in float inPatch;  // a whole number (patch.tese.glsl)

// The UV at the fragment's first covered sample, which lies on its generated
// triangle; the centre's is extrapolated where a triangle smaller than the
// pixel leaves the centre out (far out at grazing angles), and the deferred
// pass finds the triangle around the UV (shade_record.glsl). uv/w and 1/w are
// affine in the screen, so the quad's fine differences step them exactly.
vec2 patchUvAtFirstSample() {
    vec3 q = vec3(inPatchUv, 1.0) * gl_FragCoord.w;
    vec3 qx = dFdxFine(q), qy = dFdyFine(q);
    vec2 o = vec2(0.0);  // the centre, where the sample locations are not known
    if ((frame.flags & kFlagStandardSamples) != 0u)
        o = standardSampleLocation(frame.samples, uint(findLSB(uint(gl_SampleMaskIn[0])))) - 0.5;
    q += qx * o.x + qy * o.y;
    return q.xy / q.z;
}
#endif
#if MASKED
#include "fragments/vertex.glsl"
#include "fragments/surface.glsl"
layout(location = 1) in vec2 inUv;
layout(location = 5) in float inAlpha;  // COLOR_0's (visibility_pass.vert.glsl)
#endif
#if STOCHASTIC
#include "stochastic_coverage.glsl"
#endif

// The scene's ID split, fixed when the pipeline is made: no per-fragment loads.
layout(constant_id = kSpecTriBits) const uint TRI_BITS = 0;
layout(constant_id = kSpecWideIds) const uint WIDE_IDS = 0;
// Test hook (FrameSettings::corruptIds): writes IDs that no CPU check saw, so
// tests can show the later passes neither lose the device nor leave a buffer.
layout(constant_id = kSpecCorruptIds) const bool CORRUPT_IDS = false;
layout(location = 0) flat in uint inInstance;
// The triangle in its mesh: gl_PrimitiveID counts from the draw's start, and a
// culled cluster's draw carries its first triangle (visibility_pass.vert.glsl).
#if PATCH
#define TRIANGLE uint(gl_PrimitiveID)
#else
layout(location = 4) flat in uint inFirstTriangle;
#define TRIANGLE (inFirstTriangle + uint(gl_PrimitiveID))
#endif
#if !DEPTH_ONLY
layout(location = 0) out uvec4 outId;  // R32_UINT, or R32G32_UINT for 64-bit IDs
#endif
layout(push_constant, scalar) uniform Push { VisibilityDraw draw; };

uvec2 corrupted(uvec2 id) {
    uint h = uint(gl_FragCoord.x) * 73856093u ^ uint(gl_FragCoord.y) * 19349663u ^ TRIANGLE * 83492791u;
    h ^= h >> 13u;
    h *= 0x5bd1e995u;
    h ^= h >> 15u;
    switch (h % 5u) {
        case 0u: return id;                                                                    // left alone
        case 1u: return encodeVisId(frame.instanceCount + (h >> 20u), 0u, TRI_BITS, WIDE_IDS);  // instance past the end
        case 2u: return encodeVisId(inInstance, WIDE_IDS != 0u ? 0xFFFFFFF0u : (1u << TRI_BITS) - 2u, TRI_BITS, WIDE_IDS);  // triangle past the mesh
        case 3u: return uvec2(h * 2654435761u, h * 40503u);                                    // random words
        default: return uvec2(kBackgroundId - 1u);                                             // next to the background value
    }
}

void main() {
#if PATCH && !DEPTH_ONLY
    vec2 patchUv = patchUvAtFirstSample();  // before any discard: the quad's differences
#endif
#if STOCHASTIC
    float alpha = surfaceAlphaAt(materials[draw.material], inUv, dFdx(inUv), dFdy(inUv)) * inAlpha;
    uint cover = stochasticCoverage(alpha, frame.samples, uvec2(gl_FragCoord.xy), inInstance, TRIANGLE,
                                    frame.transparencySeed);
    if (cover == 0u) discard;
    gl_SampleMask[0] = int(cover);
#elif MASKED
    if (alphaDiscardedAt(materials[draw.material], inUv, dFdx(inUv), dFdy(inUv), inAlpha)) discard;
#endif
#if !DEPTH_ONLY
#if PATCH
    uvec2 id = encodeVisId(inInstance, uint(round(inPatch)), TRI_BITS, WIDE_IDS);
#else
    uvec2 id = encodeVisId(inInstance, TRIANGLE, TRI_BITS, WIDE_IDS);
#endif
    id = CORRUPT_IDS ? corrupted(id) : id;
#if PATCH
    id.y = packHalf2x16(patchUv);
#endif
    outId = uvec4(id, 0u, 0u);
#endif
}
