// Transparent surfaces (glTF alphaMode BLEND), the conventional baseline of
// every pipeline (paper §1 leaves transparency open, §3 says conventional
// solutions still apply): after the opaque frame, the transparent instances,
// sorted back to front on the CPU per instance (GpuScene::backToFront), are
// forward-shaded with the shading fragments and the tiles' lists for
// transparent surfaces, depth-tested against the opaque depth without writing
// it, and blended into "transparent layers" at the frame's sample count; the
// resolved layers are then composited over "color" in place. Reads "depth"
// and "tile light lists"; reads and writes "color".
#pragma once

#include <memory>

#include "render/common/surface_draws.h"
#include "render/scene_pass.h"

namespace vb {

class TransparentPass : public ScenePass {
public:
    TransparentPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings);
    void declare(FrameGraph& graph) override;
    void build(const FrameGraph& graph) override;

private:
    void record(VkCommandBuffer cmd, const FrameGraph& graph) const;

    std::unique_ptr<SurfaceDraws> draws_;
    Pipeline composite_;
    DescriptorPool pool_;
    VkDescriptorSet drawSet_ = VK_NULL_HANDLE, compositeSet_ = VK_NULL_HANDLE;
};

}  // namespace vb
