// Visibility-buffer ID encoding (paper §2): one 32-bit word per sample holding
// the instance ID in the high bits and the triangle ID in the low `triBits`
// bits, split chosen per scene. All ones is the background. Scenes that do not
// fit switch to a 64-bit ID: (instance, triangle) in two words.
//
// Scenes with patches (paper §5.1) store eight bytes a sample: word 0 is the
// 32-bit ID with the patch in place of the triangle (a plain instance's
// triangle as before), word 1 the patch UV, the barycentric weights of the
// patch's corners 0 and 1 (gl_TessCoord.xy), as two 16-bit floats
// (packHalf2x16; 0 for plain triangles), at the fragment's first covered
// sample, a point on its generated triangle (the pixel centre at 1 spp, or
// on devices without the standard sample locations). Both
// words name the record: the samples of one generated triangle in a pixel
// hold one UV, those of two generated triangles of a patch almost always
// two (a raster pass shades each generated triangle in a pixel once; two
// that agree on the 16-bit UV are one record, shaded alike).
#ifndef VB_ID_ENCODING_H
#define VB_ID_ENCODING_H
#include "prelude.h"

VB_NAMESPACE_BEGIN

VB_CONST uint kBackgroundId = 0xFFFFFFFFu;

// FrameConstants.wideIds: how a sample's two words are used.
VB_CONST uint kIdsNarrow = 0u;  // word 0: (instance, triangle); word 1 unused
VB_CONST uint kIdsWide = 1u;    // (instance, triangle) in two words
VB_CONST uint kIdsPatch = 2u;   // word 0: (instance, patch or triangle); word 1: patch UV

// raw.y is only written by the 64-bit encoding; the patch encoding's UV word
// is the visibility pass's own.
VB_INLINE uvec2 encodeVisId(uint instance, uint triangle, uint triBits, uint mode) {
    if (mode == kIdsWide) return uvec2(instance, triangle);
    return uvec2((instance << triBits) | triangle, 0u);
}

// Returns (instance, triangle or patch), or (kBackgroundId, kBackgroundId).
VB_INLINE uvec2 decodeVisId(uvec2 raw, uint triBits, uint mode) {
    if (mode == kIdsWide) return raw;
    if (raw.x == kBackgroundId) return uvec2(kBackgroundId, kBackgroundId);
    uint mask = (1u << triBits) - 1u;
    return uvec2(raw.x >> triBits, raw.x & mask);
}

// Whether two raw samples hold the same surface (one shading record, §3.3):
// both words, in every mode (the narrow mode's second word is 0).
VB_INLINE bool sameVisId(uvec2 a, uvec2 b) { return a.x == b.x && a.y == b.y; }

VB_NAMESPACE_END
#endif
