#include "render/common/cluster_cull_pass.h"

#include "render/resource_names.h"
#include "shared/cluster.h"

namespace vb {

ClusterCullPass::ClusterCullPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s)
    : ScenePass(ctx, scene, s) {}

void ClusterCullPass::declare(FrameGraph& g) {
    const uint64_t slots = std::max(scene_.slotCount(), 1u), instances = std::max<size_t>(scene_.draws().size(), 1);
    g.createBuffer(res::kClusterVisible, slots * sizeof(uint32_t));
    g.createBuffer(res::kClusterDraws, slots * sizeof(vbgl::ClusterDrawArgs));
    g.createBuffer(res::kClusterDrawCounts, instances * sizeof(uint32_t));
    g.createBuffer(res::kCullStats, sizeof(vbgl::CullStats));
    g.addStep({"cull stats clear", StepKind::Transfer, {{res::kCullStats, Use::TransferDst}}, {"culling"},
               [this, &g](VkCommandBuffer cmd) { vkCmdFillBuffer(cmd, g.buffer(res::kCullStats).handle(), 0, VK_WHOLE_SIZE, 0); }});
    g.addStep({"cluster culling", StepKind::Compute,
               {{res::kClusterVisible, Use::StorageWrite}, {res::kCullStats, Use::StorageReadWrite}},
               {"culling"},
               [this](VkCommandBuffer cmd) {
                   const uint32_t slots = scene_.slotCount();
                   if (slots == 0) return;
                   bindSets(cmd, cull_, {scene_.sceneSet(), set_});
                   pushConstants(cmd, cull_, slots);
                   vkCmdDispatch(cmd, (slots + vbgl::kClusterCullGroup - 1) / vbgl::kClusterCullGroup, 1, 1);
               }});
    g.addStep({"cluster runs", StepKind::Compute,
               {{res::kClusterVisible, Use::StorageRead},
                {res::kClusterDraws, Use::StorageWrite},
                {res::kClusterDrawCounts, Use::StorageWrite}},
               {"culling"},
               [this](VkCommandBuffer cmd) {
                   const uint32_t instances = uint32_t(scene_.draws().size());
                   bindSets(cmd, runs_, {scene_.sceneSet(), set_});
                   pushConstants(cmd, runs_, instances);
                   vkCmdDispatch(cmd, (instances + vbgl::kClusterCullGroup - 1) / vbgl::kClusterCullGroup, 1, 1);
               }});
}

void ClusterCullPass::build(const FrameGraph& g) {
    const VkDescriptorType storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    const std::vector<std::vector<BindingDesc>> sets = {
        sceneSetBindings(),
        {{vbgl::kBindClusterClusters, storage}, {vbgl::kBindClusterSlots, storage}, {vbgl::kBindClusterDraws, storage},
         {vbgl::kBindClusterStats, storage}, {vbgl::kBindClusterVisible, storage}, {vbgl::kBindClusterInstances, storage},
         {vbgl::kBindClusterCounts, storage}}};
    cull_ = Pipeline(ctx_.device(), sets, sizeof(uint32_t));
    cull_.createCompute(spv::cluster_cull_comp);
    runs_ = Pipeline(ctx_.device(), sets, sizeof(uint32_t));
    runs_.createCompute(spv::cluster_runs_comp);
    pool_ = DescriptorPool(ctx_.device(), 1);
    set_ = pool_.allocate(cull_.setLayout(vbgl::kSetPass));
    DescriptorWriter(set_)
        .storage(vbgl::kBindClusterClusters, scene_.clusters())
        .storage(vbgl::kBindClusterSlots, scene_.clusterSlots())
        .storage(vbgl::kBindClusterDraws, g.buffer(res::kClusterDraws))
        .storage(vbgl::kBindClusterStats, g.buffer(res::kCullStats))
        .storage(vbgl::kBindClusterVisible, g.buffer(res::kClusterVisible))
        .storage(vbgl::kBindClusterInstances, scene_.clusterInstances())
        .storage(vbgl::kBindClusterCounts, g.buffer(res::kClusterDrawCounts))
        .update(ctx_.device());
}

}  // namespace vb
