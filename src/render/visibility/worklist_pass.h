// Worklist pass (paper §2, §3.2): (tile, material) records from "visibility
// IDs", then the counting sort into one packed "tile list" with per-material
// offsets ("worklist counters") and the shading pass's "dispatch arguments".
#pragma once

#include "render/scene_pass.h"

namespace vb {

class WorklistPass : public ScenePass {
public:
    WorklistPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings);
    void declare(FrameGraph& graph) override;
    void build(const FrameGraph& graph) override;

    // Worst case: every tile holds every material it can (at most one per sample).
    static uint32_t recordCapacity(const GpuScene& scene, const FrameSettings& settings);

private:
    uint32_t tilesX_, tilesY_;
    vbgl::WorklistPush push_{};
    Pipeline build_, sort_;
    DescriptorPool pool_;
    VkDescriptorSet buildSet_ = VK_NULL_HANDLE, sortSet_ = VK_NULL_HANDLE;
};

}  // namespace vb
