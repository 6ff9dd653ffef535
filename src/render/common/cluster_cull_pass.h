// Cluster culling before the raster passes, two compute steps:
// cluster_cull.comp.glsl keeps or drops each draw slot's cluster
// (GpuScene::clusterSlots; dropped where it is outside the frustum or faces
// away) into "cluster visibility" and counts into "cull stats"
// (vbgl::CullStats); cluster_runs.comp.glsl writes each instance's runs of
// kept clusters as draws into "cluster draws", from the instance's first
// slot on, and their number into "cluster draw counts". Every raster pass of the pipeline
// (visibility, depth prepass, G-buffer, forward) then draws each opaque
// instance's clusters from it (drawInstance), so all of them see the same
// triangles and the comparison stays fair.
#pragma once

#include "render/scene_pass.h"

namespace vb {

class ClusterCullPass : public ScenePass {
public:
    ClusterCullPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings);
    void declare(FrameGraph& graph) override;
    void build(const FrameGraph& graph) override;

private:
    Pipeline cull_, runs_;  // cluster_cull.comp.glsl, cluster_runs.comp.glsl
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace vb
