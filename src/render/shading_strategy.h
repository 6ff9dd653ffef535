// How the visibility pipeline's shading pass runs its materials (paper §3.3
// is "paper"; the others shade the same records with the same fragments).
// Listed once here with their command-line names (render/shading_strategy.cpp).
#pragma once

#include <string>
#include <vector>

namespace vb {

enum class ShadingStrategy {
    Paper,  // per-material compute dispatches over the worklist's tiles, records packed in group-shared memory
    Pixel,  // the same dispatches, each invocation shading its own pixel's records: no barriers
    MaterialDepth,  // per-material draws of the worklist's tiles, depth-tested against each sample's material
};

const std::vector<ShadingStrategy>& allShadingStrategies();
const std::vector<std::string>& shadingNames();  // in allShadingStrategies() order
std::string shadingName(ShadingStrategy s);
ShadingStrategy parseShading(const std::string& name);  // throws vb::Error listing the names
struct DeviceInfo;
// The default of the CLI, the bench and the viewer: the fastest measured on
// lavapipe at 1920x1080 (docs/results/llvmpipe-2core/shading_strategies.md):
// material-depth at 1 sample per pixel where the device has what it needs,
// paper above (its packed records win where pixels hold several).
ShadingStrategy defaultShading(const DeviceInfo& device, uint32_t samples);

}  // namespace vb
