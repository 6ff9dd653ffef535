// Per-tile light lists from the tile's depth bounds and the lights' ranges,
// shared by every pipeline (paper §3: both renderers shade from per-tile
// light lists). Layout per tile: count, then up to kMaxTileLights indices.
#pragma once

#include "gpu/timer.h"
#include "render/gpu_scene.h"

namespace vb {

class LightCullPass {
public:
    LightCullPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings, const Image& depth);
    // `depth` must be in SHADER_READ_ONLY_OPTIMAL.
    void record(VkCommandBuffer cmd, GpuTimer& timer);

    const Buffer& tileLights() const { return tileLights_; }
    const Buffer& stats() const { return stats_; }  // uint: lights dropped by full lists
    uint32_t tileStride() const;                     // uints per tile

private:
    const GpuScene& scene_;
    uint32_t tilesX_, tilesY_;
    Buffer tileLights_, stats_;
    Pipeline pipeline_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace vb
