#include "render/shading_strategy.h"

#include "core/name_table.h"
#include "gpu/context.h"
#include "shaders/shared/gpu_types.h"

namespace vb {

namespace {
const NameTable<ShadingStrategy>& strategies() {
    static const NameTable<ShadingStrategy> table({{ShadingStrategy::Paper, "paper"},
                                                   {ShadingStrategy::Pixel, "pixel"},
                                                   {ShadingStrategy::MaterialDepth, "material-depth"},
                                                   {ShadingStrategy::Bins, "bins"}},
                                                  "shading strategy", "strategies");
    return table;
}
}  // namespace

const std::vector<ShadingStrategy>& allShadingStrategies() { return strategies().values(); }
const std::vector<std::string>& shadingNames() { return strategies().names(); }
std::string shadingName(ShadingStrategy strategy) { return strategies().name(strategy); }
ShadingStrategy parseShading(const std::string& name) { return strategies().parse(name); }

uint64_t binsBufferBytes(uint32_t samples, uint32_t width, uint32_t height) {
    // Whole tiles: the staging gives every tile kTilePixels * samples slots.
    const uint64_t tiles = uint64_t((width + vbgl::kTileWidth - 1) / vbgl::kTileWidth) *
                           ((height + vbgl::kTileHeight - 1) / vbgl::kTileHeight);
    return tiles * vbgl::kTilePixels * samples * 4;
}

bool binsFit(const DeviceInfo& device, uint32_t samples, uint32_t width, uint32_t height) {
    return binsBufferBytes(samples, width, height) <= device.maxStorageBufferRange;
}

ShadingStrategy defaultShading(const DeviceInfo& device, uint32_t samples, uint32_t width, uint32_t height) {
    if (samples == 1) return ShadingStrategy::Pixel;
    return binsFit(device, samples, width, height) ? ShadingStrategy::Bins : ShadingStrategy::Paper;
}

}  // namespace vb
