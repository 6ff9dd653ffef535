// The standard sample positions of 2, 4 and 8 samples per pixel (Vulkan
// spec, "Multisampling", where the limit standardSampleLocations holds), in
// the pixel, (0, 0) its upper-left corner.
#ifndef VB_SAMPLE_POSITIONS_H
#define VB_SAMPLE_POSITIONS_H
#include "prelude.h"

VB_NAMESPACE_BEGIN

VB_INLINE vec2 standardSamplePosition(uint samples, uint i) {
    if (samples == 2u) return i == 0u ? vec2(0.75f, 0.75f) : vec2(0.25f, 0.25f);
    if (samples == 4u) {
        if (i == 0u) return vec2(0.375f, 0.125f);
        if (i == 1u) return vec2(0.875f, 0.375f);
        if (i == 2u) return vec2(0.125f, 0.625f);
        return vec2(0.625f, 0.875f);
    }
    if (samples == 8u) {
        if (i == 0u) return vec2(0.5625f, 0.3125f);
        if (i == 1u) return vec2(0.4375f, 0.6875f);
        if (i == 2u) return vec2(0.8125f, 0.5625f);
        if (i == 3u) return vec2(0.3125f, 0.1875f);
        if (i == 4u) return vec2(0.1875f, 0.8125f);
        if (i == 5u) return vec2(0.0625f, 0.4375f);
        if (i == 6u) return vec2(0.6875f, 0.9375f);
        return vec2(0.9375f, 0.0625f);
    }
    return vec2(0.5f, 0.5f);
}

VB_NAMESPACE_END
#endif
