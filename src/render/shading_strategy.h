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
    Bins,   // per-material dispatches over compacted bins of the material's records, one invocation a record
};

const std::vector<ShadingStrategy>& allShadingStrategies();
const std::vector<std::string>& shadingNames();  // in allShadingStrategies() order
std::string shadingName(ShadingStrategy s);
ShadingStrategy parseShading(const std::string& name);  // throws vb::Error listing the names
struct DeviceInfo;
// The default of the CLI, the bench and the viewer: the fastest measured on
// lavapipe (docs/results/llvmpipe-2core/strategies/README.md): bins at every
// sample count; it needs no optional feature. Kept a function of the device
// and sample count so a device where another strategy wins can say so.
ShadingStrategy defaultShading(const DeviceInfo& device, uint32_t samples);

}  // namespace vb
