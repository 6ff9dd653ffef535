// Chooses the visibility-ID split for a scene (paper §2): the fewest triangle
// bits that hold the largest mesh, the rest for the instance. All ones is the
// background, so the largest instance ID must stay below the field's maximum.
// Scenes that do not fit use 64-bit IDs (instance, triangle).
#pragma once

#include <cstdint>
#include <string>

#include "shared/id_encoding.h"

namespace vb {

struct IdLayout {
    uint32_t triangleBits = 0;  // 32-bit split; unused when 64-bit
    bool wide = false;          // two words a sample
    bool patchUv = false;       // §5.1's 8-byte sample: word 0 the 32-bit split, word 1 the patch UV
    uint32_t instanceBits() const { return wide && !patchUv ? 32 : 32 - triangleBits; }
    uint32_t bytesPerSample() const { return wide ? 8 : 4; }
    uint32_t mode() const { return patchUv ? vbgl::kIdsPatch : wide ? vbgl::kIdsWide : vbgl::kIdsNarrow; }
    std::string describe() const;
};

// Throws vb::Error when even 64 bits cannot hold the scene. Scenes with
// patches take §5.1's 8-byte sample, whose instance and patch share 32 bits.
IdLayout chooseIdLayout(uint64_t instanceCount, uint64_t maxMeshTriangles, bool patches = false);

}  // namespace vb
