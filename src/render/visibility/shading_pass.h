// Shading pass (paper Figure 3, §3.3): one indirect dispatch per material
// over its tiles, with §3.3's unique-sample anti-aliasing. Reads "visibility
// IDs", the worklist and "tile light lists"; writes "color" (cleared to the
// background first), "shading-sample counts" and "barycentrics".
#pragma once

#include <map>
#include <tuple>

#include "render/scene_pass.h"

namespace vb {

class ShadingPass : public ScenePass {
public:
    ShadingPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings);
    void declare(FrameGraph& graph) override;
    void build(const FrameGraph& graph) override;

private:
    const Pipeline& kernel(const Material& m) const;

    // One pipeline per (surface shader, vertex shader): the kernel of a material.
    std::map<MaterialKernel, Pipeline> kernels_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace vb
