// The foliage vertex shader's wind, written for the tests from its definition
// and sharing no source with the GPU's src/shaders/shared/foliage.h: a
// horizontal offset growing with the square of the vertex's object-space
// height (trunks and roots, at height <= 0, stay still), phase from the
// world position (x, z). Used by the Embree oracle (raycast.cpp), the CPU
// reference renderer and the unit tests, so a change of the GPU's sway shows there.
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

namespace vb::test {

// Offset of a vertex whose static world position is `world` and whose
// object-space height is `height`, for a foliage material with (amplitude,
// frequency) = Material::vertexParams, at animation time `time`.
inline glm::dvec3 foliageSway(glm::dvec3 world, double height, double time, double amplitude, double frequency) {
    const double phase = 0.37 * world.x + 0.53 * world.z;
    const double h = std::max(height, 0.0);
    const double s = amplitude * h * h;
    return {s * std::sin(frequency * time + phase), 0.0, 0.6 * s * std::cos(0.7 * frequency * time + 1.3 * phase)};
}

}  // namespace vb::test
