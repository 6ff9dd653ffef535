// Visibility pass (paper §2, §3.2): depth and one ID per sample, nothing else.
// Writes "depth" and "visibility IDs". With VisibilityOutput::DepthOnly it is
// the depth-only pass: the forward pipeline's z-prepass and the "depth"
// pipeline, the lower bound the paper compares the visibility pass to.
#pragma once

#include "render/scene_pass.h"

namespace vb {

enum class VisibilityOutput { Ids, DepthOnly };

// What a visibility-ID pass's draws have bound, so each instance binds only
// what changed: the pipeline, the material's set (textured pipelines), the
// cull state. Shared by VisibilityPass and OitVisibilityPass.
struct VisibilityDrawState {
    const Pipeline* pipeline = nullptr;
    uint32_t material = UINT32_MAX;
    CullState cull;
    // Instance `i` with pipeline `p`: binds the scene set, and for a textured
    // pipeline `passSet` and the material's set, where they are not bound
    // yet; then the instance's cull state and push constants. The draw is the caller's.
    void prepare(VkCommandBuffer cmd, const GpuScene& scene, uint32_t i, const Pipeline& p, bool textured,
                 VkDescriptorSet passSet);
};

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
