// Lighting pass of the G-buffer pipeline (paper §3.1): one compute kernel
// over all tiles, shading one record per unique visibility ID per pixel.
#include <fmt/format.h>

#include "render/gbuffer/gbuffer_pipeline.h"

namespace vb {

LightingPass::LightingPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s, const GBufferTargets& t,
                           const Buffer& tileLights)
    : scene_(scene), targets_(t) {
    const uint32_t shared = vbgl::kTilePixels * s.samples * 12 + vbgl::kMaxTileLights * sizeof(vbgl::GpuLight) + 16;
    if (shared > ctx.info().maxComputeSharedMemory)
        throw Error(fmt::format("{} samples need {} bytes of compute shared memory; device '{}' has {}", s.samples,
                                shared, ctx.info().name, ctx.info().maxComputeSharedMemory));
    const uint64_t pixels = uint64_t(s.width) * s.height;
    counts_ = Buffer(ctx, s.shadingStats ? pixels * 4 : 4,
                     VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, false, "shading-sample counts");
    const VkDescriptorType sampled = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    pipeline_ = Pipeline(ctx.device(),
                         {sceneSetBindings(),
                          {{0, sampled}, {1, sampled}, {2, sampled}, {3, sampled}, {4, sampled},
                           {5, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, {6, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
                           {7, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, {8, sampled}}},
                         0);
    pipeline_.createCompute(s.samples > 1 ? "lighting_pass.comp.ms1.spv" : "lighting_pass.comp.ms0.spv",
                            SpecConstants().set(2, s.samples).set(3, t.emissive.handle() ? 1u : 0u));
    pool_ = DescriptorPool(ctx.device(), 1);
    set_ = pool_.allocate(pipeline_.setLayout(1));
    const VkImageLayout ro = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    VkSampler nearest = scene.nearestSampler();
    DescriptorWriter(set_)
        .sampled(0, t.ids.view(), ro, nearest)
        .sampled(1, t.position.view(), ro, nearest)
        .sampled(2, t.normal.view(), ro, nearest)
        .sampled(3, t.diffuse.view(), ro, nearest)
        .sampled(4, t.specular.view(), ro, nearest)
        .storage(5, tileLights)
        .storageImage(6, t.color.view())
        .storage(7, counts_)
        .sampled(8, (t.emissive.handle() ? t.emissive : t.diffuse).view(), ro, nearest)  // diffuse: never read
        .update(ctx.device());
}

void LightingPass::record(VkCommandBuffer cmd, GpuTimer& timer) {
    uint32_t t = timer.begin(cmd, "lighting");
    imageBarrier(cmd, targets_.color.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                 VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0,
                 VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    bindSets(cmd, pipeline_, {scene_.sceneSet(), set_});
    vkCmdDispatch(cmd, targets_.tilesX, targets_.tilesY, 1);
    timer.end(cmd, t);
}

}  // namespace vb
