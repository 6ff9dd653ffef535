// Worklist pass (paper §2, §3.2): which 16x8 tiles each material must shade,
// built on the GPU in two compute phases with no CPU readback.
#include "render/visibility/worklist_pass.h"

#include <algorithm>

#include "render/resource_names.h"

namespace vb {

uint32_t WorklistPass::recordCapacity(const GpuScene& scene, const FrameSettings& s) {
    const uint32_t tiles = ((s.width + kTileWidth - 1) / kTileWidth) * ((s.height + kTileHeight - 1) / kTileHeight);
    return tiles * std::min(uint32_t(scene.scene().materials.size()), vbgl::kTilePixels * s.samples);
}

WorklistPass::WorklistPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s)
    : ScenePass(ctx, scene, s) {
    tilesX_ = (s.width + kTileWidth - 1) / kTileWidth;
    tilesY_ = (s.height + kTileHeight - 1) / kTileHeight;
    push_.recordCapacity = recordCapacity(scene, s);
    push_.maxGroupsX = s.maxGroupsX ? std::min(s.maxGroupsX, ctx.info().maxComputeWorkGroupCountX)
                                    : ctx.info().maxComputeWorkGroupCountX;
}

void WorklistPass::declare(FrameGraph& g) {
    const uint32_t materials = uint32_t(scene_.scene().materials.size());
    g.createBuffer(res::kWorklistCounters, sizeof(vbgl::WorklistHeader) + materials * sizeof(vbgl::MaterialWork));
    g.createBuffer(res::kWorklistRecords, uint64_t(push_.recordCapacity) * 8);
    g.createBuffer(res::kTileList, uint64_t(push_.recordCapacity) * 4);
    g.createBuffer(res::kDispatchArgs, uint64_t(materials) * sizeof(vbgl::DispatchArgs));
    g.createBuffer(res::kDrawArgs, uint64_t(materials) * sizeof(vbgl::DrawArgs));
    g.addStep({"worklist clear", StepKind::Transfer, {{res::kWorklistCounters, Use::TransferDst}}, {"worklist build"},
               [this, &g](VkCommandBuffer cmd) {
                   vkCmdFillBuffer(cmd, g.buffer(res::kWorklistCounters).handle(), 0, VK_WHOLE_SIZE, 0);
               }});
    g.addStep({"worklist build", StepKind::Compute,
               {{res::kVisibilityIds, Use::Sampled}, {res::kWorklistCounters, Use::StorageReadWrite},
                {res::kWorklistRecords, Use::StorageWrite}},
               {"worklist build"},
               [this](VkCommandBuffer cmd) {
                   bindSets(cmd, build_, {scene_.sceneSet(), buildSet_});
                   pushConstants(cmd, build_, push_);
                   vkCmdDispatch(cmd, (tilesX_ * tilesY_ + vbgl::kCullTilesPerGroup - 1) / vbgl::kCullTilesPerGroup, 1, 1);
               }});
    g.addStep({"worklist sort", StepKind::Compute,
               {{res::kWorklistCounters, Use::StorageReadWrite}, {res::kWorklistRecords, Use::StorageRead},
                {res::kTileList, Use::StorageWrite}, {res::kDispatchArgs, Use::StorageWrite},
                {res::kDrawArgs, Use::StorageWrite}},
               {"worklist sort"},
               [this](VkCommandBuffer cmd) {
                   bindSets(cmd, sort_, {scene_.sceneSet(), sortSet_});
                   pushConstants(cmd, sort_, push_);
                   vkCmdDispatch(cmd, 1, 1, 1);
               }});
}

void WorklistPass::build(const FrameGraph& g) {
    using namespace vbgl;
    const VkDescriptorType storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    build_ = Pipeline(ctx_.device(),
                      {sceneSetBindings(),
                       {{kBindWorklistIds, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER}, {kBindWorklistWork, storage},
                        {kBindWorklistRecords, storage}}},
                      sizeof(WorklistPush));
    build_.createCompute(settings_.samples > 1 ? spv::worklist_build_comp_ms1 : spv::worklist_build_comp_ms0);
    sort_ = Pipeline(ctx_.device(),
                     {sceneSetBindings(),
                      {{kBindWorklistWork, storage}, {kBindWorklistRecords, storage}, {kBindWorklistTileList, storage},
                       {kBindWorklistDispatch, storage}, {kBindWorklistDraws, storage}}},
                     sizeof(WorklistPush));
    sort_.createCompute(spv::worklist_sort_comp);

    pool_ = DescriptorPool(ctx_.device(), 2);
    buildSet_ = pool_.allocate(build_.setLayout(kSetPass));
    DescriptorWriter(buildSet_)
        .sampled(kBindWorklistIds, g.image(res::kVisibilityIds).view(), FrameGraph::layout(Use::Sampled),
                 scene_.nearestSampler())
        .storage(kBindWorklistWork, g.buffer(res::kWorklistCounters))
        .storage(kBindWorklistRecords, g.buffer(res::kWorklistRecords))
        .update(ctx_.device());
    sortSet_ = pool_.allocate(sort_.setLayout(kSetPass));
    DescriptorWriter(sortSet_)
        .storage(kBindWorklistWork, g.buffer(res::kWorklistCounters))
        .storage(kBindWorklistRecords, g.buffer(res::kWorklistRecords))
        .storage(kBindWorklistTileList, g.buffer(res::kTileList))
        .storage(kBindWorklistDispatch, g.buffer(res::kDispatchArgs))
        .storage(kBindWorklistDraws, g.buffer(res::kDrawArgs))
        .update(ctx_.device());
}

}  // namespace vb
