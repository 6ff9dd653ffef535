// Worklist pass (paper §2, §3.2): which 16x8 tiles each material must shade,
// built on the GPU in two compute phases with no CPU readback.
#include "render/visibility/worklist_pass.h"

#include <algorithm>

#include "render/resource_names.h"

namespace vb {

uint32_t WorklistPass::recordCapacity(const GpuScene& scene, const FrameSettings& s, WorklistSource source) {
    const uint32_t tiles = ((s.width + kTileWidth - 1) / kTileWidth) * ((s.height + kTileHeight - 1) / kTileHeight);
    // A list holds any number of layers: every material can be in a tile.
    const uint32_t perTile = source == WorklistSource::OitLists ? UINT32_MAX : vbgl::kTilePixels * s.samples;
    return tiles * std::min(uint32_t(scene.scene().materials.size()), perTile);
}

WorklistPass::Names WorklistPass::names(WorklistSource source) {
    if (source == WorklistSource::OitLists)
        return {res::kOitWorklistCounters, res::kOitWorklistRecords, res::kOitTileList, res::kOitDispatchArgs,
                res::kOitDrawArgs};
    return {res::kWorklistCounters, res::kWorklistRecords, res::kTileList, res::kDispatchArgs, res::kDrawArgs};
}

WorklistPass::WorklistPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s, WorklistSource source)
    : ScenePass(ctx, scene, s), source_(source), names_(names(source)) {
    tilesX_ = (s.width + kTileWidth - 1) / kTileWidth;
    tilesY_ = (s.height + kTileHeight - 1) / kTileHeight;
    push_.recordCapacity = recordCapacity(scene, s, source);
    push_.maxGroupsX = s.maxGroupsX ? std::min(s.maxGroupsX, ctx.info().maxComputeWorkGroupCountX)
                                    : ctx.info().maxComputeWorkGroupCountX;
}

void WorklistPass::declare(FrameGraph& g) {
    const Names& n = names_;
    const bool oit = source_ == WorklistSource::OitLists;
    const uint32_t materials = uint32_t(scene_.scene().materials.size());
    g.createBuffer(n.counters, sizeof(vbgl::WorklistHeader) + materials * sizeof(vbgl::MaterialWork));
    g.createBuffer(n.records, uint64_t(push_.recordCapacity) * 8);
    g.createBuffer(n.tileList, uint64_t(push_.recordCapacity) * 4);
    g.createBuffer(n.dispatchArgs, uint64_t(materials) * sizeof(vbgl::DispatchArgs));
    g.createBuffer(n.drawArgs, uint64_t(materials) * sizeof(vbgl::DrawArgs));
    const std::string scope = oit ? "transparent worklist" : "worklist build";
    g.addStep({oit ? "transparent worklist clear" : "worklist clear", StepKind::Transfer,
               {{n.counters, Use::TransferDst}}, {scope}, [this, &g](VkCommandBuffer cmd) {
                   vkCmdFillBuffer(cmd, g.buffer(names_.counters).handle(), 0, VK_WHOLE_SIZE, 0);
               }});
    std::vector<Access> source = {{res::kVisibilityIds, Use::Sampled}};
    if (oit) source = {{res::kOitHeads, Use::StorageRead}, {res::kOitNodes, Use::StorageRead}};
    source.push_back({n.counters, Use::StorageReadWrite});
    source.push_back({n.records, Use::StorageWrite});
    g.addStep({oit ? "transparent worklist build" : "worklist build", StepKind::Compute, source, {scope},
               [this](VkCommandBuffer cmd) {
                   bindSets(cmd, build_, {scene_.sceneSet(), buildSet_});
                   pushConstants(cmd, build_, push_);
                   vkCmdDispatch(cmd, (tilesX_ * tilesY_ + vbgl::kCullTilesPerGroup - 1) / vbgl::kCullTilesPerGroup, 1, 1);
               }});
    g.addStep({oit ? "transparent worklist sort" : "worklist sort", StepKind::Compute,
               {{n.counters, Use::StorageReadWrite}, {n.records, Use::StorageRead}, {n.tileList, Use::StorageWrite},
                {n.dispatchArgs, Use::StorageWrite}, {n.drawArgs, Use::StorageWrite}},
               {oit ? "transparent worklist" : "worklist sort"},
               [this](VkCommandBuffer cmd) {
                   bindSets(cmd, sort_, {scene_.sceneSet(), sortSet_});
                   pushConstants(cmd, sort_, push_);
                   vkCmdDispatch(cmd, 1, 1, 1);
               }});
}

void WorklistPass::build(const FrameGraph& g) {
    using namespace vbgl;
    const VkDescriptorType storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    const Names& n = names_;
    const bool oit = source_ == WorklistSource::OitLists;
    std::vector<BindingDesc> buildBindings = {{kBindWorklistWork, storage}, {kBindWorklistRecords, storage}};
    if (oit) {
        buildBindings.push_back({kBindWorklistOitHeads, storage});
        buildBindings.push_back({kBindWorklistOitNodes, storage});
    } else {
        buildBindings.push_back({kBindWorklistIds, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER});
    }
    build_ = Pipeline(ctx_.device(), {sceneSetBindings(), buildBindings}, sizeof(WorklistPush));
    build_.createCompute(oit ? spv::worklist_build_comp_oit
                             : settings_.samples > 1 ? spv::worklist_build_comp_ms1 : spv::worklist_build_comp_ms0);
    sort_ = Pipeline(ctx_.device(),
                     {sceneSetBindings(),
                      {{kBindWorklistWork, storage}, {kBindWorklistRecords, storage}, {kBindWorklistTileList, storage},
                       {kBindWorklistDispatch, storage}, {kBindWorklistDraws, storage}}},
                     sizeof(WorklistPush));
    sort_.createCompute(spv::worklist_sort_comp);

    pool_ = DescriptorPool(ctx_.device(), 2);
    buildSet_ = pool_.allocate(build_.setLayout(kSetPass));
    DescriptorWriter w(buildSet_);
    w.storage(kBindWorklistWork, g.buffer(n.counters)).storage(kBindWorklistRecords, g.buffer(n.records));
    if (oit)
        w.storage(kBindWorklistOitHeads, g.buffer(res::kOitHeads)).storage(kBindWorklistOitNodes, g.buffer(res::kOitNodes));
    else
        w.sampled(kBindWorklistIds, g.image(res::kVisibilityIds).view(), FrameGraph::layout(Use::Sampled),
                  scene_.nearestSampler());
    w.update(ctx_.device());
    sortSet_ = pool_.allocate(sort_.setLayout(kSetPass));
    DescriptorWriter(sortSet_)
        .storage(kBindWorklistWork, g.buffer(n.counters))
        .storage(kBindWorklistRecords, g.buffer(n.records))
        .storage(kBindWorklistTileList, g.buffer(n.tileList))
        .storage(kBindWorklistDispatch, g.buffer(n.dispatchArgs))
        .storage(kBindWorklistDraws, g.buffer(n.drawArgs))
        .update(ctx_.device());
}

}  // namespace vb
