#include "render/shading_strategy.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.h"
#include "gpu/context.h"
#include "shaders/shared/gpu_types.h"

namespace vb {

namespace {
const std::pair<ShadingStrategy, const char*> kStrategies[] = {
    {ShadingStrategy::Paper, "paper"},
    {ShadingStrategy::Pixel, "pixel"},
    {ShadingStrategy::MaterialDepth, "material-depth"},
    {ShadingStrategy::Bins, "bins"},
};
}  // namespace

const std::vector<ShadingStrategy>& allShadingStrategies() {
    static const std::vector<ShadingStrategy> all = [] {
        std::vector<ShadingStrategy> v;
        for (auto& [s, n] : kStrategies) v.push_back(s);
        return v;
    }();
    return all;
}

const std::vector<std::string>& shadingNames() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> v;
        for (auto& [s, n] : kStrategies) v.push_back(n);
        return v;
    }();
    return names;
}

std::string shadingName(ShadingStrategy strategy) {
    for (auto& [s, n] : kStrategies)
        if (s == strategy) return n;
    return "?";
}

ShadingStrategy parseShading(const std::string& name) {
    for (auto& [s, n] : kStrategies)
        if (n == name) return s;
    throw Error(fmt::format("unknown shading strategy '{}' (strategies: {})", name, fmt::join(shadingNames(), ", ")));
}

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
