#include "render/common/cluster_cull_pass.h"

#include "render/resource_names.h"
#include "shared/cluster.h"

namespace vb {

ClusterCullPass::ClusterCullPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s)
    : ScenePass(ctx, scene, s) {}

void ClusterCullPass::declare(FrameGraph& g) {
    g.createBuffer(res::kClusterDraws, uint64_t(std::max(scene_.slotCount(), 1u)) * sizeof(vbgl::ClusterDrawArgs));
    g.createBuffer(res::kCullStats, sizeof(vbgl::CullStats));
    g.addStep({"cull stats clear", StepKind::Transfer, {{res::kCullStats, Use::TransferDst}}, {"culling"},
               [this, &g](VkCommandBuffer cmd) { vkCmdFillBuffer(cmd, g.buffer(res::kCullStats).handle(), 0, VK_WHOLE_SIZE, 0); }});
    g.addStep({"culling", StepKind::Compute,
               {{res::kClusterDraws, Use::StorageWrite}, {res::kCullStats, Use::StorageReadWrite}},
               {"culling"},
               [this](VkCommandBuffer cmd) {
                   const uint32_t slots = scene_.slotCount();
                   if (slots == 0) return;
                   bindSets(cmd, pipeline_, {scene_.sceneSet(), set_});
                   pushConstants(cmd, pipeline_, slots);
                   vkCmdDispatch(cmd, (slots + vbgl::kClusterCullGroup - 1) / vbgl::kClusterCullGroup, 1, 1);
               }});
}

void ClusterCullPass::build(const FrameGraph& g) {
    const VkDescriptorType storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    pipeline_ = Pipeline(ctx_.device(),
                         {sceneSetBindings(),
                          {{vbgl::kBindClusterClusters, storage},
                           {vbgl::kBindClusterSlots, storage},
                           {vbgl::kBindClusterDraws, storage},
                           {vbgl::kBindClusterStats, storage}}},
                         sizeof(uint32_t));
    pipeline_.createCompute(spv::cluster_cull_comp, SpecConstants());
    pool_ = DescriptorPool(ctx_.device(), 1);
    set_ = pool_.allocate(pipeline_.setLayout(vbgl::kSetPass));
    DescriptorWriter(set_)
        .storage(vbgl::kBindClusterClusters, scene_.clusters())
        .storage(vbgl::kBindClusterSlots, scene_.clusterSlots())
        .storage(vbgl::kBindClusterDraws, g.buffer(res::kClusterDraws))
        .storage(vbgl::kBindClusterStats, g.buffer(res::kCullStats))
        .update(ctx_.device());
}

}  // namespace vb
