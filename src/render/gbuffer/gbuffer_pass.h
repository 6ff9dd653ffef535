// G-buffer pass (paper §3.1): surface shaders with hardware derivatives,
// results stored. Writes "depth" and Listing 1's targets ("gbuffer position",
// "gbuffer normal", "gbuffer diffuse", "gbuffer specular", "gbuffer IDs"),
// plus "gbuffer emissive" where the scene has emissive textures. With
// stochastic transparency the transparent instances follow, each fragment
// covering the samples its alpha picks (stochastic_coverage.glsl).
#pragma once

#include <memory>

#include "render/common/surface_draws.h"
#include "render/scene_pass.h"

namespace vb {

class GBufferPass : public RasterScenePass {
public:
    GBufferPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings);
    void declarePhase(FrameGraph& graph, ClusterPhase phase) override;
    void build(const FrameGraph& graph) override;

private:
    std::vector<const char*> colorTargets() const;  // in attachment (fragment output) order
    void record(VkCommandBuffer cmd, const FrameGraph& graph, ClusterPhase phase) const;

    std::unique_ptr<SurfaceDraws> draws_, stochastic_;
    DescriptorPool pool_;
    VkDescriptorSet emptySet_ = VK_NULL_HANDLE;
};

}  // namespace vb
