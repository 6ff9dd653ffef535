// Lighting pass of the G-buffer pipeline (paper §3.1): one dispatch over every
// tile. Reads the G-buffer targets and "tile light lists"; writes "color" and
// "shading-sample counts".
#pragma once

#include "render/scene_pass.h"

namespace vb {

class LightingPass : public ScenePass {
public:
    LightingPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings);
    void declare(FrameGraph& graph) override;
    void build(const FrameGraph& graph) override;

private:
    Pipeline pipeline_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace vb
