// Cluster culling before the raster passes (cluster_cull.comp.glsl): writes
// "cluster draws", one indexed draw per draw slot (GpuScene::clusterSlots),
// with no instance where the cluster is outside the frustum or faces away,
// and "cull stats" (vbgl::CullStats). Every raster pass of the pipeline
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
    Pipeline pipeline_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace vb
