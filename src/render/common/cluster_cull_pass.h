// Cluster culling before the raster passes, two compute steps:
// cluster_cull.comp.glsl keeps or drops each draw slot's cluster
// (GpuScene::clusterSlots; dropped where it is outside the frustum, faces
// away or, with occlusion culling, lies behind the depth pyramid) into
// "cluster visibility" and counts into "cull stats" (vbgl::CullStats);
// cluster_runs.comp.glsl writes each instance's runs of kept clusters as
// draws, from the instance's first slot on, and their number. Every raster
// pass of the pipeline (visibility, depth prepass, G-buffer, forward) then
// draws each opaque instance's clusters from them (drawInstance), so all of
// them see the same triangles and the comparison stays fair.
//
// Occlusion culling then culls triangle by triangle within the kept
// clusters (triangle_cull.comp.glsl): each phase's triangle step writes the
// culled index buffer the draws index, the hidden triangles degenerate.
//
// Occlusion culling runs two phases (niagara, Bevy): this pass's Early
// step before the first raster pass draws what was visible the frame
// before; after it the depth pyramid (depth_pyramid_pass.h) and this pass's
// Late step, whose draws the raster passes' LatePhase draws over the
// early ones. "cluster history" outlives the frame: it is cleared on a
// renderer's first frame, so that frame's early phase draws nothing and its
// late phase tests everything in view against an empty pyramid.
#pragma once

#include "render/scene_pass.h"
#include "shared/cluster.h"

namespace vb {

enum class CullStep {
    First,  // frustum culling's one step, or occlusion culling's early phase
    Late,   // occlusion culling's late phase
};

class ClusterCullPass : public ScenePass {
public:
    // `allDraws` (late step): also the runs of both phases together, for forward's colour pass.
    ClusterCullPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings, CullStep step,
                    bool allDraws = false);
    void declare(FrameGraph& graph) override;
    void build(const FrameGraph& graph) override;

private:
    void addRuns(FrameGraph& g, const char* name, ClusterPhase phase, uint32_t mask);
    void addTriangleStep(FrameGraph& g);
    void bindPassSet(DescriptorWriter& w, const FrameGraph& g, ClusterPhase phase) const;
    vbgl::ClusterCullPush cullPush() const;
    uint32_t phase() const;  // kCullPhase*

    CullStep step_;
    bool allDraws_;
    bool historyCleared_ = false, masksCleared_ = false;
    uint32_t frame_ = 0;  // CullStats::frame
    Pipeline cull_, runs_;  // cluster_cull.comp.glsl, cluster_runs.comp.glsl
    Pipeline triangles_;    // occlusion: triangle_cull.comp.glsl
    Pipeline tests_;        // occlusion, late: its test variant
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
    VkDescriptorSet triangleSet_ = VK_NULL_HANDLE;  // the triangle step's: set_'s, and late the depth
    struct Runs {
        ClusterPhase phase;
        uint32_t mask;  // kSlotDrawn* bits it draws
        VkDescriptorSet set = VK_NULL_HANDLE;
    };
    std::vector<Runs> runSteps_;
};

}  // namespace vb
