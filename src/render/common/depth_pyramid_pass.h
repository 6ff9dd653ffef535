// The depth pyramid occlusion culling's late phase tests clusters against
// (hierarchical Z, Greene, Kass and Miller 1993; layout in shared/cluster.h):
// built by depth_pyramid.comp.glsl from the depth the early phase of the
// first raster pass left, in two compute steps: levels 0 to 2 from the
// depth buffer's samples, then the rest.
#pragma once

#include "render/scene_pass.h"

namespace vb {

class DepthPyramidPass : public ScenePass {
public:
    DepthPyramidPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings);
    void declare(FrameGraph& graph) override;
    void build(const FrameGraph& graph) override;

private:
    uint32_t width0_, height0_, levels_;
    Pipeline pipeline_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace vb
