// Shading pass (paper Figure 3, §3.3): one kernel per material, dispatched
// indirectly over the material's tiles from the worklist.
#include "render/visibility/passes.h"

#include <fmt/format.h>

namespace vb {

namespace {
struct ShadingPush {
    uint32_t material;
};
// Shared memory of shading_pass.comp.glsl: per record an 8-byte ID/color and a
// 4-byte pixel/weight, and the tile's light list.
uint32_t sharedBytes(uint32_t samples) {
    return vbgl::kTilePixels * samples * 12 + vbgl::kMaxTileLights * sizeof(vbgl::GpuLight) + 16;
}
}  // namespace

ShadingPass::ShadingPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s, const VisibilityTargets& t,
                         const WorklistPass& worklist, const Buffer& tileLights)
    : scene_(scene), targets_(t), worklist_(worklist), settings_(s) {
    if (sharedBytes(s.samples) > ctx.info().maxComputeSharedMemory)
        throw Error(fmt::format("{} samples need {} bytes of compute shared memory; device '{}' has {}", s.samples,
                                sharedBytes(s.samples), ctx.info().name, ctx.info().maxComputeSharedMemory));
    if (s.barycentrics && s.samples != 1)
        throw Error("per-pixel barycentrics are recorded at 1 sample per pixel only", 1);
    const uint64_t pixels = uint64_t(s.width) * s.height;
    const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                                     VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    counts_ = Buffer(ctx, s.shadingStats ? pixels * 4 : 4, usage, false, "shading-sample counts");
    barycentrics_ = Buffer(ctx, s.barycentrics ? pixels * 8 : 8, usage, false, "barycentrics");

    const std::vector<std::vector<BindingDesc>> sets = {
        sceneSetBindings(),
        {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER}, {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
         {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, {3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
         {4, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE}, {5, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
         {6, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}},
        materialSetBindings()};
    const std::string spv = s.samples > 1 ? "shading_pass.comp.ms1.spv" : "shading_pass.comp.ms0.spv";
    for (uint32_t m : scene.usedMaterials()) {
        const Material& mat = scene.scene().materials[m];
        auto key = std::make_tuple(uint32_t(mat.surface), uint32_t(mat.vertex));
        if (kernels_.count(key)) continue;
        Pipeline p(ctx.device(), sets, sizeof(ShadingPush));
        p.createCompute(spv, SpecConstants().set(0, uint32_t(mat.surface)).set(1, uint32_t(mat.vertex)).set(2, s.samples));
        kernels_.emplace(key, std::move(p));
    }
    pool_ = DescriptorPool(ctx.device(), 1);
    set_ = pool_.allocate(kernels_.begin()->second.setLayout(1));
    DescriptorWriter(set_)
        .sampled(0, t.ids.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, scene.nearestSampler())
        .storage(1, worklist.work())
        .storage(2, worklist.tileList())
        .storage(3, tileLights)
        .storageImage(4, t.color.view())
        .storage(5, counts_)
        .storage(6, barycentrics_)
        .update(ctx.device());
}

void ShadingPass::record(VkCommandBuffer cmd, GpuTimer& timer) {
    const VkAccessFlags2 rw = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
    uint32_t total = timer.begin(cmd, "shading");
    // All samples start as background; each material's records replace their share.
    imageBarrier(cmd, targets_.color.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                 VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0,
                 VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    const glm::vec3 bg = scene_.scene().clearColor;
    VkClearColorValue clear{{bg.r, bg.g, bg.b, 1.0f}};
    VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdClearColorImage(cmd, targets_.color.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &clear, 1, &range);
    if (settings_.shadingStats) vkCmdFillBuffer(cmd, counts_.handle(), 0, VK_WHOLE_SIZE, 0);
    if (settings_.barycentrics) vkCmdFillBuffer(cmd, barycentrics_.handle(), 0, VK_WHOLE_SIZE, 0);
    imageBarrier(cmd, targets_.color.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                 VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                 VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, rw);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, rw);

    for (uint32_t m : scene_.usedMaterials()) {
        const Material& mat = scene_.scene().materials[m];
        const Pipeline& p = kernels_.at(std::make_tuple(uint32_t(mat.surface), uint32_t(mat.vertex)));
        uint32_t t = timer.begin(cmd, "shading: " + mat.name);
        bindSets(cmd, p, {scene_.sceneSet(), set_, scene_.materialSet(m)});
        pushConstants(cmd, p, ShadingPush{m});
        vkCmdDispatchIndirect(cmd, worklist_.dispatchArgs().handle(), VkDeviceSize(m) * 12);
        timer.end(cmd, t);
        // Materials share pixels at their boundaries: each blends into the color
        // the previous one left, so their dispatches are ordered.
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, rw);
    }
    timer.end(cmd, total);
}

}  // namespace vb
