#include "render/culling.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.h"
#include "render/resource_names.h"

namespace vb {

std::pair<const char*, const char*> clusterDrawNames(Culling c, ClusterPhase phase) {
    if (c == Culling::Occlusion && phase == ClusterPhase::Late) return {res::kClusterLateDraws, res::kClusterLateDrawCounts};
    if (c == Culling::Occlusion && phase == ClusterPhase::All) return {res::kClusterAllDraws, res::kClusterAllDrawCounts};
    return {res::kClusterDraws, res::kClusterDrawCounts};  // the early phase, or frustum culling's one
}

const std::vector<std::string>& cullingNames() {
    static const std::vector<std::string> names{"off", "frustum", "occlusion"};
    return names;
}

std::string cullingName(Culling c) { return cullingNames()[size_t(c)]; }

Culling parseCulling(const std::string& name) {
    for (size_t i = 0; i < cullingNames().size(); ++i)
        if (cullingNames()[i] == name) return Culling(i);
    throw Error(fmt::format("unknown culling '{}' (known: {})", name, fmt::join(cullingNames(), ", ")));
}

Culling defaultCulling(const DeviceInfo& device) {
    return device.multiDrawIndirect && device.drawIndirectFirstInstance && device.drawIndirectCount ? Culling::Occlusion
                                                                                                  : Culling::Off;
}

void checkCulling(const DeviceInfo& device, Culling c) {
    if (c == Culling::Off) return;
    if (!device.multiDrawIndirect || !device.drawIndirectFirstInstance || !device.drawIndirectCount)
        throw Error(fmt::format("culling '{}' draws clusters indirectly and needs multiDrawIndirect, "
                                "drawIndirectFirstInstance and drawIndirectCount, which device '{}' lacks",
                                cullingName(c), device.name));
}

}  // namespace vb
