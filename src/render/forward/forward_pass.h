// Forward+ shading (paper §1.1, the baseline a user would otherwise pick):
// after the z-prepass, every instance through its surface, light and BRDF
// shaders with the depth test set to equal, the tile's light list, and
// hardware MSAA (one shading sample per pixel per triangle) resolved to one
// color per pixel. Reads "depth" and "tile light lists"; writes "color" (and
// "color (multisampled)" above one sample).
#pragma once

#include <memory>

#include "render/common/surface_draws.h"
#include "render/scene_pass.h"

namespace vb {

class ForwardPass : public ScenePass {
public:
    ForwardPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings);
    void declare(FrameGraph& graph) override;
    void build(const FrameGraph& graph) override;

private:
    void record(VkCommandBuffer cmd, const FrameGraph& graph) const;

    std::unique_ptr<SurfaceDraws> draws_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace vb
