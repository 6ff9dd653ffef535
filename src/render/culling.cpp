#include "render/culling.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.h"
#include "core/name_table.h"
#include "render/resource_names.h"

namespace vb {

std::pair<const char*, const char*> clusterDrawNames(Culling c, ClusterPhase phase) {
    if (c == Culling::Occlusion && phase == ClusterPhase::Late) return {res::kClusterLateDraws, res::kClusterLateDrawCounts};
    if (c == Culling::Occlusion && phase == ClusterPhase::All) return {res::kClusterAllDraws, res::kClusterAllDrawCounts};
    return {res::kClusterDraws, res::kClusterDrawCounts};  // the early phase, or frustum culling's one
}

namespace {
const NameTable<Culling>& cullings() {
    static const NameTable<Culling> table({{Culling::Off, "off"}, {Culling::Frustum, "frustum"}, {Culling::Occlusion, "occlusion"}},
                                          "culling", "known");
    return table;
}
const NameTable<Raster>& rasters() {
    static const NameTable<Raster> table({{Raster::Hardware, "hardware"}, {Raster::Compute, "compute"}, {Raster::Hybrid, "hybrid"}},
                                         "raster mode", "known");
    return table;
}
}  // namespace

const std::vector<std::string>& cullingNames() { return cullings().names(); }
std::string cullingName(Culling c) { return cullings().name(c); }
Culling parseCulling(const std::string& name) { return cullings().parse(name); }

const std::vector<std::string>& rasterNames() { return rasters().names(); }
std::string rasterName(Raster r) { return rasters().name(r); }
Raster parseRaster(const std::string& name) { return rasters().parse(name); }

void checkRaster(const DeviceInfo& device, Raster r, Culling c, uint32_t samples, bool narrowIds) {
    if (r == Raster::Hardware) return;
    const std::string n = rasterName(r);
    if (c == Culling::Off)
        throw Error(fmt::format("raster '{}' rasterizes the clusters culling classifies: it needs --culling frustum or "
                                "occlusion, not off", n));
    if (!narrowIds)
        throw Error(fmt::format("raster '{}' writes a 32-bit ID and a depth with one 64-bit atomic; this scene needs "
                                "64-bit IDs or patch UVs", n));
    std::vector<std::string> lack;
    if (!device.shaderInt64) lack.push_back("shaderInt64");
    if (!device.shaderBufferInt64Atomics) lack.push_back("shaderBufferInt64Atomics");
    if (samples > 1 && !device.sampleRateShading) lack.push_back("sampleRateShading");
    if (device.subPixelPrecisionBits == 0 || device.subPixelPrecisionBits > 8)
        lack.push_back("subPixelPrecisionBits of 1 to 8");
    if (!device.standardSampleLocations && samples > 1) lack.push_back("standardSampleLocations");
    if (!lack.empty())
        throw Error(fmt::format("raster '{}' needs {}, which device '{}' lacks", n, fmt::join(lack, ", "), device.name));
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
