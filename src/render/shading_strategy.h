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
// The default of the CLI, the bench and the viewer, as measured on lavapipe
// (docs/results/llvmpipe-2core/strategies/README.md): at 1 sample pixel (every
// pixel is one record, so bins have no idle invocations to save, and their
// indirection and scatter cost 15-20% on the real-content scenes, the paper
// scenes within 4%); above, bins, the fastest at 4 samples, where its buffers
// fit the device's maxStorageBufferRange, and paper where they do not.
ShadingStrategy defaultShading(const DeviceInfo& device, uint32_t samples, uint32_t width, uint32_t height);
// The bins strategy's largest buffer (its records, and as much staging) for
// a frame, and whether the device can bind it.
uint64_t binsBufferBytes(uint32_t samples, uint32_t width, uint32_t height);
bool binsFit(const DeviceInfo& device, uint32_t samples, uint32_t width, uint32_t height);

}  // namespace vb
