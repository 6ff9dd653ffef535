// Order-independent transparency, after the opaque frame is shaded: the
// resolve sorts each pixel's nearest kOitMaxLayers layers by depth, gives
// each its weight (its alpha times the transmittance in front of it) and
// scales "color" by what all of them transmit; then, after the transparent
// worklist (WorklistPass, WorklistSource::OitLists), one indirect dispatch
// per transparent material adds its layers' shaded colors times their
// weights to "color". Reads the lists, "depth" and "tile light lists".
#pragma once

#include <map>

#include "render/scene_pass.h"

namespace vb {

// The resolve alone (before the transparent worklist, which skips layers it gave no weight).
class OitResolvePass : public ScenePass {
public:
    OitResolvePass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings);
    void declare(FrameGraph& graph) override;
    void build(const FrameGraph& graph) override;

private:
    Pipeline pipeline_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

class OitShadingPass : public ScenePass {
public:
    OitShadingPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings);
    void declare(FrameGraph& graph) override;
    void build(const FrameGraph& graph) override;

private:
    std::map<MaterialKernel, Pipeline> kernels_;  // one per transparent material kernel
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace vb
