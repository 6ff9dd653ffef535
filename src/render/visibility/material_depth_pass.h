// Material depth (the material-depth shading strategy): a full-screen pass
// that writes each sample's material as its depth (material_depth.frag.glsl).
// Reads "visibility IDs"; creates and writes "material depth".
#pragma once

#include "render/scene_pass.h"

namespace vb {

class MaterialDepthPass : public ScenePass {
public:
    MaterialDepthPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings);
    void declare(FrameGraph& graph) override;
    void build(const FrameGraph& graph) override;

private:
    Pipeline pipeline_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace vb
