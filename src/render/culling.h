// Cluster culling before the raster passes (common/cluster_cull_pass.h),
// the same for every pipeline. Listed once here with their command-line names.
#pragma once

#include <string>
#include <vector>

#include "gpu/context.h"

namespace vb {

enum class Culling {
    Off,      // every triangle of every instance
    Frustum,  // clusters outside the view frustum or facing away are not drawn
};
const std::vector<std::string>& cullingNames();
std::string cullingName(Culling c);
Culling parseCulling(const std::string& name);  // throws vb::Error listing the names
// Throws vb::Error (exit 2) naming what the device lacks for culling `c`.
void checkCulling(const DeviceInfo& device, Culling c);

}  // namespace vb
