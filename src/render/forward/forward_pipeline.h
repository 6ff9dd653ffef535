// The baseline a user would otherwise pick (paper §1.1): a z-prepass, then
// Forward+ shading with the depth test set to equal, per-tile light lists and
// hardware MSAA (one shading sample per pixel per triangle), resolved to one
// color per pixel. With depthOnly it is the "depth" pipeline: the prepass
// alone, the lower bound for the visibility pass.
#pragma once

#include <memory>

#include "render/common/light_cull_pass.h"
#include "render/common/surface_draws.h"
#include "render/renderer.h"
#include "render/visibility/passes.h"

namespace vb {

class ForwardPipeline : public Renderer {
public:
    ForwardPipeline(const Context& ctx, GpuScene& scene, const FrameSettings& settings, bool depthOnly);
    ~ForwardPipeline() override;
    std::string name() const override { return depthOnly_ ? "depth" : "forward"; }
    FrameResult render() override;
    void setView(const Camera& camera, float time) override { settings_.camera = camera; settings_.time = time; }
    std::vector<ResourceInfo> resources() const override;
    const Image& color() const override;

private:
    void recordForward(VkCommandBuffer cmd);

    const Context& ctx_;
    GpuScene& scene_;
    FrameSettings settings_;
    bool depthOnly_;
    Image depth_, msColor_, color_;
    std::unique_ptr<VisibilityPass> prepass_;
    std::unique_ptr<LightCullPass> lights_;
    std::unique_ptr<SurfaceDraws> draws_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
    GpuTimer timer_;
};

}  // namespace vb
