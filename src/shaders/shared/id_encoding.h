// Visibility-buffer ID encoding (paper §2): one 32-bit word per sample holding
// the instance ID in the high bits and the triangle ID in the low `triBits`
// bits, split chosen per scene. All ones is the background. Scenes that do not
// fit switch to a 64-bit ID: (instance, triangle) in two words.
#ifndef VB_ID_ENCODING_H
#define VB_ID_ENCODING_H
#include "prelude.h"

VB_NAMESPACE_BEGIN

VB_CONST uint kBackgroundId = 0xFFFFFFFFu;

// raw.y is only used by the 64-bit encoding (wide != 0).
VB_INLINE uvec2 encodeVisId(uint instance, uint triangle, uint triBits, uint wide) {
    if (wide != 0u) return uvec2(instance, triangle);
    return uvec2((instance << triBits) | triangle, 0u);
}

// Returns (instance, triangle), or (kBackgroundId, kBackgroundId).
VB_INLINE uvec2 decodeVisId(uvec2 raw, uint triBits, uint wide) {
    if (wide != 0u) return raw;
    if (raw.x == kBackgroundId) return uvec2(kBackgroundId, kBackgroundId);
    uint mask = (1u << triBits) - 1u;
    return uvec2(raw.x >> triBits, raw.x & mask);
}

VB_NAMESPACE_END
#endif
