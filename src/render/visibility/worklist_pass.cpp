// Worklist pass (paper §2, §3.2): which 16x8 tiles each material must shade,
// built on the GPU in two compute phases with no CPU readback.
#include "render/visibility/worklist_pass.h"

#include <algorithm>

#include <fmt/format.h>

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
    : ScenePass(ctx, scene, s),
      source_(source),
      names_(names(source)),
      bins_(source == WorklistSource::VisibilityIds && s.shading == ShadingStrategy::Bins) {
    tilesX_ = (s.width + kTileWidth - 1) / kTileWidth;
    tilesY_ = (s.height + kTileHeight - 1) / kTileHeight;
    push_.recordCapacity = recordCapacity(scene, s, source);
    if (bins_ && !binsFit(ctx.info(), s.samples, s.width, s.height))
        throw Error(fmt::format("shading strategy 'bins' at {}x{} with {} samples needs {} bytes of shading bins, more "
                                "than device '{}''s maxStorageBufferRange ({} bytes); --shading paper needs none",
                                s.width, s.height, s.samples, binsBufferBytes(s.samples, s.width, s.height),
                                ctx.info().name, ctx.info().maxStorageBufferRange));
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
    g.createBuffer(n.drawArgs, uint64_t(materials) * sizeof(vbgl::MaterialDraw));
    std::vector<Access> clears = {{n.counters, Use::TransferDst}};
    if (bins_) {
        // A bin per (rank, material); each sample starts at most one record.
        const uint64_t bins = uint64_t(materials) * settings_.samples;
        g.createBuffer(res::kBinWork, bins * sizeof(vbgl::BinWork));
        const uint64_t bytes = binsBufferBytes(settings_.samples, settings_.width, settings_.height);
        g.createBuffer(res::kBinRecords, bytes);  // a record a sample at most
        g.createBuffer(res::kBinDispatchArgs, bins * sizeof(vbgl::DispatchArgs));
        g.createBuffer(res::kBinStaging, bytes);  // a run a record at most
        g.createBuffer(res::kBinTileRecords, uint64_t(tilesX_) * tilesY_ * 4);
        clears.push_back({res::kBinWork, Use::TransferDst});
    }
    const std::string scope = oit ? "transparent worklist" : "worklist build";
    const uint32_t tileGroups = (tilesX_ * tilesY_ + vbgl::kCullTilesPerGroup - 1) / vbgl::kCullTilesPerGroup;  // build, scatter
    g.addStep({oit ? "transparent worklist clear" : "worklist clear", StepKind::Transfer, clears, {scope},
               [this, &g](VkCommandBuffer cmd) {
                   vkCmdFillBuffer(cmd, g.buffer(names_.counters).handle(), 0, VK_WHOLE_SIZE, 0);
                   if (bins_) vkCmdFillBuffer(cmd, g.buffer(res::kBinWork).handle(), 0, VK_WHOLE_SIZE, 0);
               }});
    std::vector<Access> source = {{res::kVisibilityIds, Use::Sampled}, {res::kTileCoverage, Use::StorageRead}};
    if (oit) source = {{res::kOitHeads, Use::StorageRead}, {res::kOitNodes, Use::StorageRead}};
    source.push_back({n.counters, Use::StorageReadWrite});
    source.push_back({n.records, Use::StorageWrite});
    if (bins_)
        source.insert(source.end(), {{res::kBinWork, Use::StorageReadWrite}, {res::kBinStaging, Use::StorageWrite},
                                     {res::kBinTileRecords, Use::StorageWrite}});
    std::vector<Access> sorted = {{n.counters, Use::StorageReadWrite}, {n.records, Use::StorageRead},
                                  {n.tileList, Use::StorageWrite}, {n.dispatchArgs, Use::StorageWrite},
                                  {n.drawArgs, Use::StorageWrite}};
    if (bins_) {
        sorted.push_back({res::kBinWork, Use::StorageReadWrite});
        sorted.push_back({res::kBinDispatchArgs, Use::StorageWrite});
    }
    g.addStep({oit ? "transparent worklist build" : "worklist build", StepKind::Compute, source, {scope},
               [this, tileGroups](VkCommandBuffer cmd) {
                   bindSets(cmd, build_, {scene_.sceneSet(), buildSet_});
                   pushConstants(cmd, build_, push_);
                   vkCmdDispatch(cmd, tileGroups, 1, 1);
               }});
    g.addStep({oit ? "transparent worklist sort" : "worklist sort", StepKind::Compute, sorted,
               {oit ? "transparent worklist" : "worklist sort"},
               [this](VkCommandBuffer cmd) {
                   bindSets(cmd, sort_, {scene_.sceneSet(), sortSet_});
                   pushConstants(cmd, sort_, push_);
                   vkCmdDispatch(cmd, 1, 1, 1);
               }});
    if (!bins_) return;
    g.addStep({"bin scatter", StepKind::Compute,
               {{res::kBinStaging, Use::StorageRead}, {res::kBinTileRecords, Use::StorageRead},
                {res::kBinWork, Use::StorageReadWrite}, {res::kBinRecords, Use::StorageWrite}},
               {"bin scatter"},
               [this, tileGroups](VkCommandBuffer cmd) {
                   bindSets(cmd, scatter_, {scene_.sceneSet(), scatterSet_});
                   vkCmdDispatch(cmd, tileGroups, 1, 1);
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
        buildBindings.push_back({kBindWorklistTileCoverage, storage});
    }
    if (bins_)
        buildBindings.insert(buildBindings.end(), {{kBindWorklistBinWork, storage}, {kBindWorklistBinStaging, storage},
                                                   {kBindWorklistBinTileRecords, storage}});
    const bool ms = settings_.samples > 1;
    const SpecConstants samples = SpecConstants().set(kSpecSamples, settings_.samples);
    build_ = Pipeline(ctx_.device(), {sceneSetBindings(), buildBindings}, sizeof(WorklistPush));
    build_.createCompute(oit     ? spv::worklist_build_comp_oit
                         : bins_ ? (ms ? spv::worklist_build_comp_bins_ms1 : spv::worklist_build_comp_bins_ms0)
                                 : (ms ? spv::worklist_build_comp_ms1 : spv::worklist_build_comp_ms0),
                         samples);
    std::vector<BindingDesc> sortBindings = {{kBindWorklistWork, storage}, {kBindWorklistRecords, storage},
                                             {kBindWorklistTileList, storage}, {kBindWorklistDispatch, storage},
                                             {kBindWorklistDraws, storage}};
    if (bins_) {
        sortBindings.push_back({kBindWorklistBinWork, storage});
        sortBindings.push_back({kBindWorklistBinDispatch, storage});
    }
    sort_ = Pipeline(ctx_.device(), {sceneSetBindings(), sortBindings}, sizeof(WorklistPush));
    sort_.createCompute(bins_ ? spv::worklist_sort_comp_bins : spv::worklist_sort_comp_plain);

    pool_ = DescriptorPool(ctx_.device(), 3);
    buildSet_ = pool_.allocate(build_.setLayout(kSetPass));
    DescriptorWriter w(buildSet_);
    w.storage(kBindWorklistWork, g.buffer(n.counters)).storage(kBindWorklistRecords, g.buffer(n.records));
    if (oit)
        w.storage(kBindWorklistOitHeads, g.buffer(res::kOitHeads)).storage(kBindWorklistOitNodes, g.buffer(res::kOitNodes));
    else
        w.sampled(kBindWorklistIds, g.image(res::kVisibilityIds).view(), FrameGraph::layout(Use::Sampled),
                  scene_.nearestSampler())
            .storage(kBindWorklistTileCoverage, g.buffer(res::kTileCoverage));
    if (bins_)
        w.storage(kBindWorklistBinWork, g.buffer(res::kBinWork))
            .storage(kBindWorklistBinStaging, g.buffer(res::kBinStaging))
            .storage(kBindWorklistBinTileRecords, g.buffer(res::kBinTileRecords));
    w.update(ctx_.device());
    sortSet_ = pool_.allocate(sort_.setLayout(kSetPass));
    DescriptorWriter sw(sortSet_);
    sw.storage(kBindWorklistWork, g.buffer(n.counters))
        .storage(kBindWorklistRecords, g.buffer(n.records))
        .storage(kBindWorklistTileList, g.buffer(n.tileList))
        .storage(kBindWorklistDispatch, g.buffer(n.dispatchArgs))
        .storage(kBindWorklistDraws, g.buffer(n.drawArgs));
    if (bins_) sw.storage(kBindWorklistBinWork, g.buffer(res::kBinWork)).storage(kBindWorklistBinDispatch, g.buffer(res::kBinDispatchArgs));
    sw.update(ctx_.device());
    if (!bins_) return;

    scatter_ = Pipeline(ctx_.device(),
                        {sceneSetBindings(),
                         {{kBindWorklistBinWork, storage}, {kBindWorklistBinRecords, storage},
                          {kBindWorklistBinStaging, storage}, {kBindWorklistBinTileRecords, storage}}},
                        0);
    scatter_.createCompute(spv::bin_scatter_comp, samples);
    scatterSet_ = pool_.allocate(scatter_.setLayout(kSetPass));
    DescriptorWriter(scatterSet_)
        .storage(kBindWorklistBinWork, g.buffer(res::kBinWork))
        .storage(kBindWorklistBinRecords, g.buffer(res::kBinRecords))
        .storage(kBindWorklistBinStaging, g.buffer(res::kBinStaging))
        .storage(kBindWorklistBinTileRecords, g.buffer(res::kBinTileRecords))
        .update(ctx_.device());
}

}  // namespace vb
