// Transparent layers per pixel of a scene seen from its camera, counted by a
// small CPU rasterizer (pixel centres, triangles clipped at the near plane,
// depth-tested against the opaque surfaces, both faces of every triangle, at
// time 0 without foliage sway): what `visbuf scenes` reports for scenes with
// transparent surfaces, independent of the GPU.
#pragma once

#include <cstdint>
#include <vector>

#include "scene/scene.h"

namespace vb {

struct LayerStats {
    uint32_t width = 0, height = 0;
    uint64_t coveredPixels = 0;       // where any surface, opaque or transparent, is
    std::vector<uint64_t> histogram;  // [k]: covered pixels with k transparent layers
    uint32_t maxLayers() const { return histogram.empty() ? 0 : uint32_t(histogram.size() - 1); }
    double meanLayersPerCoveredPixel() const;
};

LayerStats transparentLayerStats(const Scene& scene, uint32_t width, uint32_t height);

}  // namespace vb
