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
    // pass's "cluster draws": the access they declare, and the buffer their
    // draws read (none when off: every triangle is drawn).
    void addClusterDraws(std::vector<Access>& accesses) const {
        if (settings_.culling == Culling::Off) return;
        accesses.push_back({res::kClusterDraws, Use::IndirectArgs});
        accesses.push_back({res::kClusterDrawCounts, Use::IndirectArgs});
    }
    ClusterDraws clusterDraws(const FrameGraph& g) const {
        if (settings_.culling == Culling::Off) return {};
        return {g.buffer(res::kClusterDraws).handle(), g.buffer(res::kClusterDrawCounts).handle()};
    }

    const Context& ctx_;
    const GpuScene& scene_;
    FrameSettings settings_;
};

}  // namespace vb
