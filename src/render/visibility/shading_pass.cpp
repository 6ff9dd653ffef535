// Shading pass (paper Figure 3, §3.3): one kernel per material, dispatched
// indirectly over the material's tiles from the worklist (paper, pixel) or
// over its shading bins, one round of dispatches per record rank (bins).
#include "render/visibility/shading_pass.h"

#include <fmt/format.h>

#include "render/resource_names.h"

namespace vb {

namespace {
// Shared memory of shading_pass.comp.glsl: per record an 8-byte ID/color and a
// 4-byte pixel/weight, and the tile's light list.
uint32_t sharedBytes(uint32_t samples) {
    return vbgl::kTilePixels * samples * 12 + vbgl::kMaxTileLights * sizeof(vbgl::GpuLight) + 24;
}
}  // namespace

ShadingPass::ShadingPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s)
    : ScenePass(ctx, scene, s) {
    if (s.shading == ShadingStrategy::Paper && sharedBytes(s.samples) > ctx.info().maxComputeSharedMemory)
        throw Error(fmt::format("{} samples need {} bytes of compute shared memory; device '{}' has {}", s.samples,
                                sharedBytes(s.samples), ctx.info().name, ctx.info().maxComputeSharedMemory));
    if (s.barycentrics && s.samples != 1)
        throw Error("per-pixel barycentrics are recorded at 1 sample per pixel only", 1);
}

const Pipeline& ShadingPass::kernel(const Material& m) const {
    return kernels_.at(materialKernel(m));
}

void ShadingPass::declare(FrameGraph& g) {
    const uint64_t pixels = uint64_t(settings_.width) * settings_.height;
    g.createBuffer(res::kShadingCounts, settings_.shadingStats ? pixels * 4 : 4);
    g.createBuffer(res::kBarycentrics, settings_.barycentrics ? pixels * 8 : 8);

    // All samples start as background; each material's records replace their share.
    std::vector<Access> clears = {{res::kColor, Use::TransferDst}};
    if (settings_.shadingStats) clears.push_back({res::kShadingCounts, Use::TransferDst});
    if (settings_.barycentrics) clears.push_back({res::kBarycentrics, Use::TransferDst});
    g.addStep({"shading clear", StepKind::Transfer, clears, {"shading"}, [this, &g](VkCommandBuffer cmd) {
                   const glm::vec3 bg = scene_.scene().clearColor;
                   VkClearColorValue clear{{bg.r, bg.g, bg.b, 1.0f}};
                   VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
                   vkCmdClearColorImage(cmd, g.image(res::kColor).handle(), FrameGraph::layout(Use::TransferDst), &clear,
                                        1, &range);
                   if (settings_.shadingStats) vkCmdFillBuffer(cmd, g.buffer(res::kShadingCounts).handle(), 0, VK_WHOLE_SIZE, 0);
                   if (settings_.barycentrics) vkCmdFillBuffer(cmd, g.buffer(res::kBarycentrics).handle(), 0, VK_WHOLE_SIZE, 0);
               }});

    // Every step reads the IDs and light lists and blends into the color;
    // the work is the worklist's tiles (paper, pixel) or the bins.
    const bool bins = settings_.shading == ShadingStrategy::Bins;
    std::vector<Access> access = {{res::kVisibilityIds, Use::Sampled}, {res::kTileLights, Use::StorageRead},
                                  {res::kColor, Use::StorageReadWrite}, {res::kShadingCounts, Use::StorageReadWrite},
                                  {res::kBarycentrics, Use::StorageWrite}};
    if (bins)
        access.insert(access.end(), {{res::kBinWork, Use::StorageRead}, {res::kBinRecords, Use::StorageRead},
                                     {res::kBinDispatchArgs, Use::IndirectArgs}});
    else
        access.insert(access.end(), {{res::kWorklistCounters, Use::StorageRead}, {res::kTileList, Use::StorageRead},
                                     {res::kDispatchArgs, Use::IndirectArgs}});
    const std::vector<uint32_t> shaded = scene_.shadedMaterials(settings_.transparency);
    // One material's dispatch; `args` indexes the arguments buffer.
    auto dispatch = [this, &g, bins](VkCommandBuffer cmd, uint32_t m, uint32_t round, uint32_t args) {
        const Pipeline& p = kernel(scene_.scene().materials[m]);
        bindSets(cmd, p, {scene_.sceneSet(), set_, scene_.materialSet(m)});
        pushConstants(cmd, p, vbgl::ShadingPush{m, round});
        vkCmdDispatchIndirect(cmd, g.buffer(bins ? res::kBinDispatchArgs : res::kDispatchArgs).handle(),
                              VkDeviceSize(args) * sizeof(vbgl::DispatchArgs));
    };

    if (bins) {
        // A pixel holds at most one record of each rank: a round's dispatches
        // write disjoint pixels, so a round is one step (no barrier between
        // its materials) and only the next rank, which adds to the pixels,
        // waits for it. Rounds past 0 shade the edges' further records.
        const uint32_t materials = uint32_t(scene_.scene().materials.size());
        for (uint32_t round = 0; round < settings_.samples; ++round) {
            const std::string name = round == 0 ? std::string("shading bins") : fmt::format("shading bins, rank {}", round);
            g.addStep({name, StepKind::Compute, access, {"shading", name},
                       [dispatch, shaded, round, materials](VkCommandBuffer cmd) {
                           for (uint32_t m : shaded) dispatch(cmd, m, round, round * materials + m);
                       }});
        }
        return;
    }

    // Materials share pixels at their boundaries: each blends into the color
    // the previous one left, so each dispatch is a step that reads and writes it.
    for (uint32_t m : shaded) {
        const std::string name = "shading: " + scene_.scene().materials[m].name;
        g.addStep({name, StepKind::Compute, access, {"shading", name},
                   [dispatch, m](VkCommandBuffer cmd) { dispatch(cmd, m, 0, m); }});
    }
}

void ShadingPass::build(const FrameGraph& g) {
    using namespace vbgl;
    const VkDescriptorType storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    const bool bins = settings_.shading == ShadingStrategy::Bins;
    std::vector<BindingDesc> pass = {{kBindShadingIds, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
                                     {kBindShadingWork, storage},
                                     {kBindShadingTileList, storage},
                                     {kBindShadingTileLights, storage},
                                     {kBindShadingColor, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
                                     {kBindShadingCounts, storage},
                                     {kBindShadingBarycentrics, storage}};
    if (bins) pass.insert(pass.end(), {{kBindShadingBinWork, storage}, {kBindShadingBinRecords, storage}});
    const std::vector<std::vector<BindingDesc>> sets = {sceneSetBindings(), pass, materialSetBindings()};
    const bool ms = settings_.samples > 1;
    const ShaderName spv = settings_.shading == ShadingStrategy::Pixel
                               ? (ms ? spv::shading_pixel_comp_ms1 : spv::shading_pixel_comp_ms0)
                           : bins ? (ms ? spv::shading_bins_comp_ms1 : spv::shading_bins_comp_ms0)
                                  : (ms ? spv::shading_pass_comp_ms1 : spv::shading_pass_comp_ms0);
    for (uint32_t m : scene_.shadedMaterials(settings_.transparency)) {
        const Material& mat = scene_.scene().materials[m];
        MaterialKernel key = materialKernel(mat);
        if (kernels_.count(key)) continue;
        Pipeline p(ctx_.device(), sets, sizeof(ShadingPush));
        p.createCompute(spv, scene_.specConstants(mat).set(kSpecSamples, settings_.samples));
        kernels_.emplace(key, std::move(p));
    }
    pool_ = DescriptorPool(ctx_.device(), 1);
    set_ = pool_.allocate(kernels_.begin()->second.setLayout(kSetPass));
    DescriptorWriter w(set_);
    w.sampled(kBindShadingIds, g.image(res::kVisibilityIds).view(), FrameGraph::layout(Use::Sampled),
                 scene_.nearestSampler())
        .storage(kBindShadingWork, g.buffer(res::kWorklistCounters))
        .storage(kBindShadingTileList, g.buffer(res::kTileList))
        .storage(kBindShadingTileLights, g.buffer(res::kTileLights))
        .storageImage(kBindShadingColor, g.image(res::kColor).view())
        .storage(kBindShadingCounts, g.buffer(res::kShadingCounts))
        .storage(kBindShadingBarycentrics, g.buffer(res::kBarycentrics));
    if (bins) w.storage(kBindShadingBinWork, g.buffer(res::kBinWork)).storage(kBindShadingBinRecords, g.buffer(res::kBinRecords));
    w.update(ctx_.device());
}

}  // namespace vb
