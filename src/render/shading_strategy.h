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
// The default: the fastest measured (docs/results/, README "Shading strategies").
ShadingStrategy defaultShading();

}  // namespace vb
