// What every built-in pass is made from: the device, the uploaded scene and
// the frame's settings (resolution, samples, test hooks).
#pragma once

#include "render/frame_graph.h"
#include "render/gpu_scene.h"
#include "render/resource_names.h"

namespace vb {

class ScenePass : public Pass {
protected:
    ScenePass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings)
        : ctx_(ctx), scene_(scene), settings_(settings) {}

    // Where culling is on, the raster passes draw from the cluster culling
    // pass's draws (common/cluster_cull_pass.h) of a phase: the accesses they
    // declare, and the buffers their draws read (none when off: every
    // triangle is drawn).
    void addClusterDraws(std::vector<Access>& accesses, ClusterPhase phase) const {
        if (settings_.culling == Culling::Off) return;
        auto [draws, counts] = clusterDrawNames(settings_.culling, phase);
        accesses.push_back({draws, Use::IndirectArgs});
        accesses.push_back({counts, Use::IndirectArgs});
        if (settings_.cullsTriangles()) accesses.push_back({res::kCulledIndices, Use::IndexRead});
    }
    ClusterDraws clusterDraws(const FrameGraph& g, ClusterPhase phase) const {
        if (settings_.culling == Culling::Off) return {};
        auto [draws, counts] = clusterDrawNames(settings_.culling, phase);
        // The triangle steps' draws index the culled index buffer.
        const VkBuffer indices = settings_.cullsTriangles() ? g.buffer(res::kCulledIndices).handle() : VK_NULL_HANDLE;
        return {g.buffer(draws).handle(), g.buffer(counts).handle(), indices, phase == ClusterPhase::Late};
    }

    const Context& ctx_;
    const GpuScene& scene_;
    FrameSettings settings_;
};

}  // namespace vb

namespace vb {

// A raster pass that draws the scene's opaque clusters (visibility, depth
// prepass, G-buffer). Under occlusion culling it draws twice a frame: the
// early phase from its declare(), the late phase, after the depth pyramid
// and the late culling step, from a LatePhase listed after them.
class RasterScenePass : public ScenePass {
public:
    // Adds the step that draws `phase`'s clusters; the late phase draws over
    // the early phase's targets (Use::DepthTargetLoad, ColorTargetLoad).
    virtual void declarePhase(FrameGraph& graph, ClusterPhase phase) = 0;
    void declare(FrameGraph& graph) override {
        declarePhase(graph, settings_.culling == Culling::Occlusion ? ClusterPhase::Early : ClusterPhase::All);
    }

protected:
    using ScenePass::ScenePass;
};

// The late phase of a raster pass: its step, declared where the pipeline lists it.
class LatePhase : public Pass {
public:
    explicit LatePhase(RasterScenePass& pass) : pass_(pass) {}
    void declare(FrameGraph& graph) override { pass_.declarePhase(graph, ClusterPhase::Late); }
    void build(const FrameGraph&) override {}  // the pass's own pipelines draw it

private:
    RasterScenePass& pass_;
};

}  // namespace vb
