// Wind animation of the foliage vertex shader (ecosystem scene). Shared by the
// GPU vertex fragment and the CPU (export, ray-casting oracle) so both see the
// same animated geometry at a given --time.
#ifndef VB_FOLIAGE_H
#define VB_FOLIAGE_H
#include "prelude.h"

VB_NAMESPACE_BEGIN

// Displacement in world space of a world-space position. `sway` is the
// vertex's height above its instance origin: trunks and roots stay still,
// canopies move. Amplitude and frequency are the material's parameters.
VB_INLINE vec3 foliageOffset(vec3 worldPos, float sway, float time, float amplitude, float frequency) {
    float phase = dot(worldPos, vec3(0.37f, 0.0f, 0.53f));
    float s = amplitude * max(sway, 0.0f) * max(sway, 0.0f);
    return vec3(s * sin(frequency * time + phase), 0.0f, s * 0.6f * cos(0.7f * frequency * time + 1.3f * phase));
}

VB_NAMESPACE_END
#endif
