// The paper's reference G-buffer pipeline (§3.1, Figure 2 top): a geometry
// pass writing depth and the 24-byte G-buffer of Listing 1, per-tile light
// lists, and one lighting kernel over all 16x8 tiles with the same
// unique-sample anti-aliasing as the visibility pipeline (§3.3).
#pragma once

#include <memory>

#include "render/common/light_cull_pass.h"
#include "render/common/surface_draws.h"
#include "render/renderer.h"
#include "render/targets.h"

namespace vb {

struct GBufferTargets {
    Image depth, position, normal, diffuse, specular, ids, color;
    Image emissive;  // only where the scene has emissive textures
    uint32_t tilesX = 0, tilesY = 0;
};

// Geometry pass: surface shaders with hardware derivatives, results stored.
class GBufferPass {
public:
    GBufferPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s, const GBufferTargets& t);
    void record(VkCommandBuffer cmd, GpuTimer& timer);

private:
    std::vector<const Image*> colorTargets() const;  // in attachment (fragment output) order
    const GBufferTargets& targets_;
    FrameSettings settings_;
    std::unique_ptr<SurfaceDraws> draws_;
    DescriptorPool pool_;
    VkDescriptorSet emptySet_ = VK_NULL_HANDLE;
};

// Lighting pass: one dispatch over every tile.
class LightingPass {
public:
    LightingPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s, const GBufferTargets& t,
                 const Buffer& tileLights);
    void record(VkCommandBuffer cmd, GpuTimer& timer);
    const Buffer& shadingCounts() const { return counts_; }

private:
    const GpuScene& scene_;
    const GBufferTargets& targets_;
    Buffer counts_;
    Pipeline pipeline_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

class GBufferPipeline : public Renderer {
public:
    GBufferPipeline(const Context& ctx, GpuScene& scene, const FrameSettings& settings);
    ~GBufferPipeline() override;
    std::string name() const override { return "gbuffer"; }
    FrameResult render() override;
    void setView(const Camera& camera, float time) override { settings_.camera = camera; settings_.time = time; }
    std::vector<ResourceInfo> resources() const override;
    const Image& color() const override { return targets_.color; }
    const Buffer* shadingCounts() const override { return &lighting_->shadingCounts(); }

private:
    const Context& ctx_;
    GpuScene& scene_;
    FrameSettings settings_;
    GBufferTargets targets_;
    std::unique_ptr<GBufferPass> gbuffer_;
    std::unique_ptr<LightCullPass> lights_;
    std::unique_ptr<LightingPass> lighting_;
    GpuTimer timer_;
};

}  // namespace vb
