#include "render/common/light_cull_pass.h"

namespace vb {

uint32_t LightCullPass::tileStride() const { return vbgl::kMaxTileLights + 1; }

LightCullPass::LightCullPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s, const Image& depth)
    : scene_(scene) {
    tilesX_ = (s.width + kTileWidth - 1) / kTileWidth;
    tilesY_ = (s.height + kTileHeight - 1) / kTileHeight;
    const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                                     VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    tileLights_ = Buffer(ctx, uint64_t(tilesX_) * tilesY_ * tileStride() * 4, usage, false, "tile light lists");
    stats_ = Buffer(ctx, 16, usage, false, "light list stats");
    pipeline_ = Pipeline(ctx.device(),
                         {sceneSetBindings(),
                          {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER}, {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
                           {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}}},
                         0);
    pipeline_.createCompute(s.samples > 1 ? "light_cull_pass.comp.ms1.spv" : "light_cull_pass.comp.ms0.spv");
    pool_ = DescriptorPool(ctx.device(), 1);
    set_ = pool_.allocate(pipeline_.setLayout(1));
    DescriptorWriter(set_)
        .sampled(0, depth.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, scene.nearestSampler())
        .storage(1, stats_)
        .storage(2, tileLights_)
        .update(ctx.device());
}

void LightCullPass::record(VkCommandBuffer cmd, GpuTimer& timer) {
    uint32_t t = timer.begin(cmd, "light lists");
    vkCmdFillBuffer(cmd, stats_.handle(), 0, VK_WHOLE_SIZE, 0);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    bindSets(cmd, pipeline_, {scene_.sceneSet(), set_});
    vkCmdDispatch(cmd, tilesX_, tilesY_, 1);
    // Every pipeline's shading reads the lists: compute (visibility, gbuffer) or fragment (forward).
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                  VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
    timer.end(cmd, t);
}

}  // namespace vb
