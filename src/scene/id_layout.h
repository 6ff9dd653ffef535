// Chooses the visibility-ID split for a scene (paper §2): the fewest triangle
// bits that hold the largest mesh, the rest for the instance. All ones is the
// background, so the largest instance ID must stay below the field's maximum.
// Scenes that do not fit use 64-bit IDs (instance, triangle).
#pragma once

#include <cstdint>
#include <string>

namespace vb {

struct IdLayout {
    uint32_t triangleBits = 0;  // 32-bit split; unused when wide
    bool wide = false;
    uint32_t instanceBits() const { return wide ? 32 : 32 - triangleBits; }
    uint32_t bytesPerSample() const { return wide ? 8 : 4; }
    std::string describe() const;
};

// Throws vb::Error when even 64 bits cannot hold the scene.
IdLayout chooseIdLayout(uint64_t instanceCount, uint64_t maxMeshTriangles);

}  // namespace vb
