#include "render/shading_strategy.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.h"
#include "gpu/context.h"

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

ShadingStrategy defaultShading(const DeviceInfo&, uint32_t) {
    return ShadingStrategy::Bins;
}

}  // namespace vb
