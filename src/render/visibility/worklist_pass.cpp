// Worklist pass (paper §2, §3.2): which 16x8 tiles each material must shade,
// built on the GPU in two compute phases with no CPU readback.
#include "render/visibility/passes.h"

#include <algorithm>

namespace vb {

namespace {
struct WorklistPush {
    uint32_t recordCapacity;
    uint32_t maxGroupsX;
};
}  // namespace

WorklistPass::WorklistPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s, const VisibilityTargets& t)
    : scene_(scene), targets_(t),
      maxGroupsX_(s.maxGroupsX ? std::min(s.maxGroupsX, ctx.info().maxComputeWorkGroupCountX)
                               : ctx.info().maxComputeWorkGroupCountX) {
    const uint32_t materials = uint32_t(scene.scene().materials.size());
    const uint32_t tiles = t.tilesX * t.tilesY;
    // Worst case: every tile holds every material it can (at most one per sample).
    capacity_ = tiles * std::min(materials, vbgl::kTilePixels * s.samples);
    const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                                     VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    work_ = Buffer(ctx, sizeof(vbgl::WorklistHeader) + materials * sizeof(vbgl::MaterialWork), usage, false, "worklist counters");
    records_ = Buffer(ctx, uint64_t(capacity_) * 8, usage, false, "worklist records");
    tileList_ = Buffer(ctx, uint64_t(capacity_) * 4, usage, false, "tile list");
    dispatchArgs_ = Buffer(ctx, uint64_t(materials) * 12, usage | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT, false,
                           "dispatch arguments");

    const std::string ms = s.samples > 1 ? "ms1" : "ms0";
    build_ = Pipeline(ctx.device(),
                      {sceneSetBindings(),
                       {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER}, {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
                        {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}}},
                      sizeof(WorklistPush));
    build_.createCompute("worklist_build.comp." + ms + ".spv");
    sort_ = Pipeline(ctx.device(),
                     {sceneSetBindings(),
                      {{1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
                       {3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, {4, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}}},
                     sizeof(WorklistPush));
    sort_.createCompute("worklist_sort.comp.spv");

    pool_ = DescriptorPool(ctx.device(), 2);
    buildSet_ = pool_.allocate(build_.setLayout(1));
    DescriptorWriter(buildSet_)
        .sampled(0, t.ids.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, scene.nearestSampler())
        .storage(1, work_)
        .storage(2, records_)
        .update(ctx.device());
    sortSet_ = pool_.allocate(sort_.setLayout(1));
    DescriptorWriter(sortSet_).storage(1, work_).storage(2, records_).storage(3, tileList_).storage(4, dispatchArgs_).update(ctx.device());
}

void WorklistPass::record(VkCommandBuffer cmd, GpuTimer& timer) {
    const WorklistPush push{capacity_, maxGroupsX_};
    const VkAccessFlags2 rw = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;

    uint32_t t = timer.begin(cmd, "worklist build");
    vkCmdFillBuffer(cmd, work_.handle(), 0, VK_WHOLE_SIZE, 0);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, rw);
    bindSets(cmd, build_, {scene_.sceneSet(), buildSet_});
    pushConstants(cmd, build_, push);
    vkCmdDispatch(cmd, targets_.tilesX, targets_.tilesY, 1);
    timer.end(cmd, t);

    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, rw);
    t = timer.begin(cmd, "worklist sort");
    bindSets(cmd, sort_, {scene_.sceneSet(), sortSet_});
    pushConstants(cmd, sort_, push);
    vkCmdDispatch(cmd, 1, 1, 1);
    timer.end(cmd, t);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT,
                  VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT);
}

}  // namespace vb
