// Visibility pass (paper §2, §3.2): depth and one ID per sample, nothing else.
// Writes "depth" and "visibility IDs". With VisibilityOutput::DepthOnly it is
// the depth-only pass: the forward pipeline's z-prepass and the "depth"
// pipeline, the lower bound the paper compares the visibility pass to.
#pragma once

#include "render/scene_pass.h"

namespace vb {

enum class VisibilityOutput { Ids, DepthOnly };

class VisibilityPass : public RasterScenePass {
public:
    VisibilityPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings, VisibilityOutput output);
    void declarePhase(FrameGraph& graph, ClusterPhase phase) override;
    void build(const FrameGraph& graph) override;

private:
    void record(VkCommandBuffer cmd, const FrameGraph& graph, ClusterPhase phase) const;
    bool stochasticIds() const;  // the transparent instances are drawn here too

    bool ids_;
    Pipeline pipeline_;
    // Alpha-tested materials: their own pipeline with the material texture (set 2).
    Pipeline masked_;
    // Stochastic transparency: the transparent instances after the others, each
    // fragment covering the samples its alpha picks (stochastic_coverage.glsl).
    Pipeline stochastic_;
    // Patches (paper §5.1): the shared hull and domain stages, the patch UV in the sample.
    Pipeline patches_;
    DescriptorPool pool_;
    VkDescriptorSet emptySet_ = VK_NULL_HANDLE;
};

}  // namespace vb
