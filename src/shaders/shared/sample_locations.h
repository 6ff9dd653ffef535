// Vulkan's standard sample locations (spec, "Multisampling", table of
// standard sample locations), in sixteenths of a pixel from its upper left
// corner: what a device with VkPhysicalDeviceLimits::standardSampleLocations
// uses. The visibility pass stores a patch sample's UV at the fragment's first
// covered sample, a point on its generated triangle (paper §5.1, shade_record.glsl).
#ifndef VB_SAMPLE_LOCATIONS_H
#define VB_SAMPLE_LOCATIONS_H
#include "prelude.h"

VB_NAMESPACE_BEGIN

// Sample s of `samples` (1, 2, 4, 8 or 16; s < samples). Four samples a
// word, a byte each: x in the low four bits, y in the high four.
VB_INLINE vec2 standardSampleLocation(uint samples, uint s) {
    uint word = 0x88u;
    if (samples == 2u) word = 0x44CCu;
    if (samples == 4u) word = 0xEAA26E26u;
    if (samples == 8u) word = s < 4u ? 0x359DB759u : 0x1FFB71D3u;
    if (samples == 16u) {
        word = s < 4u ? 0x7CA55799u : s < 8u ? 0x3BBDDA63u : s < 12u ? 0xC22418E6u : 0x01FE4F80u;
    }
    uint b = (word >> (8u * (s & 3u))) & 0xFFu;
    return vec2(float(b & 15u), float(b >> 4u)) / 16.0f;
}

VB_NAMESPACE_END
#endif
