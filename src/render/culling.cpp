#include "render/culling.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.h"

namespace vb {

const std::vector<std::string>& cullingNames() {
    static const std::vector<std::string> names{"off", "frustum"};
    return names;
}

std::string cullingName(Culling c) { return cullingNames()[size_t(c)]; }

Culling parseCulling(const std::string& name) {
    for (size_t i = 0; i < cullingNames().size(); ++i)
        if (cullingNames()[i] == name) return Culling(i);
    throw Error(fmt::format("unknown culling '{}' (known: {})", name, fmt::join(cullingNames(), ", ")));
}

void checkCulling(const DeviceInfo& device, Culling c) {
    if (c == Culling::Off) return;
    if (!device.multiDrawIndirect || !device.drawIndirectFirstInstance || !device.drawIndirectCount)
        throw Error(fmt::format("culling '{}' draws clusters indirectly and needs multiDrawIndirect, "
                                "drawIndirectFirstInstance and drawIndirectCount, which device '{}' lacks",
                                cullingName(c), device.name));
}

}  // namespace vb
