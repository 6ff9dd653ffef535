#include <cstdio>
#include <cstdlib>

#include <fmt/core.h>

#include "app/commands.h"
#include "scene/load.h"

namespace vb::app {

ContextOptions contextOptions(const CommonOptions& common, const std::vector<std::string>& scenes) {
    ContextOptions o;
    for (auto& s : scenes) o.untrustedInput = o.untrustedInput || isSceneFile(s);
    o.device = common.device;
    o.validation = common.validate;
    // As the tests and the viewer: synchronization validation on request, with --validate.
    o.syncValidation = common.validate && std::getenv("VISBUF_SYNC_VALIDATION");
    o.robust = common.robust;
    return o;
}

Scene loadScene(const CommonOptions& common, const std::string& nameOrPath, bool reportWarnings) {
    return vb::loadScene(nameOrPath, {.meshProcessing = common.meshProcessing, .reportWarnings = reportWarnings});
}

int runInfo(const CommonOptions&) {
    auto devices = enumerateDevices();
    if (devices.empty()) throw Error("no Vulkan device found (install mesa-vulkan-drivers for lavapipe)");
    for (auto& d : devices) {
        std::string samples;
        for (uint32_t n : d.supportedSampleCounts()) samples += (samples.empty() ? "" : ", ") + std::to_string(n);
        fmt::print("device {}: {} ({})\n", d.index, d.name, d.typeName);
        fmt::print("  Vulkan {}.{}.{}, driver {} {}\n", VK_API_VERSION_MAJOR(d.apiVersion), VK_API_VERSION_MINOR(d.apiVersion),
                   VK_API_VERSION_PATCH(d.apiVersion), d.driverName, d.driverInfo);
        fmt::print("  MSAA sample counts (R32_UINT, R32G32_UINT, D32_SFLOAT, RGBA16F; attachment + sampled): {}\n",
                   samples.empty() ? "none" : samples);
        fmt::print("  timestamps: {} (period {} ns)\n", d.timestamps ? "yes" : "no", d.timestampPeriodNs);
        fmt::print("  maxStorageBufferRange: {} bytes ({} MiB)\n", d.maxStorageBufferRange, d.maxStorageBufferRange >> 20);
        fmt::print("  maxBufferSize: {} bytes ({} MiB)\n", d.maxBufferSize, d.maxBufferSize >> 20);
        fmt::print("  subgroup size: {}\n", d.subgroupSize);
        fmt::print("  compute shared memory: {} bytes, max workgroup invocations: {}\n", d.maxComputeSharedMemory,
                   d.maxComputeWorkGroupInvocations);
        fmt::print("  sampled images per stage: {}\n", d.maxPerStageSampledImages);
        fmt::print("  robustBufferAccess2: {}, multiDrawIndirect: {}, drawIndirectFirstInstance: {}, "
                   "drawIndirectCount: {}\n",
                   d.robustness2 ? "yes" : "no", d.multiDrawIndirect ? "yes" : "no",
                   d.drawIndirectFirstInstance ? "yes" : "no", d.drawIndirectCount ? "yes" : "no");
        fmt::print("  compute rasterizer: shaderInt64: {}, shaderBufferInt64Atomics: {}, sampleRateShading: {}, "
                   "subPixelPrecisionBits: {}\n",
                   d.shaderInt64 ? "yes" : "no", d.shaderBufferInt64Atomics ? "yes" : "no",
                   d.sampleRateShading ? "yes" : "no", d.subPixelPrecisionBits);
        if (d.missing.empty()) {
            fmt::print("  usable: yes\n");
        } else {
            std::string m;
            for (auto& x : d.missing) m += (m.empty() ? "" : ", ") + x;
            fmt::print("  usable: no (missing {})\n", m);
        }
    }
    // The default device: what `render` picks without --device.
    try {
        Context ctx;
        fmt::print("default device: {}: {}\n", ctx.info().index, ctx.info().name);
    } catch (const Error& e) {
        fmt::print("default device: none ({})\n", e.what());
    }
    return 0;
}

}  // namespace vb::app
