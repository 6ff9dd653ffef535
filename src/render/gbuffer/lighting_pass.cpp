// Lighting pass of the G-buffer pipeline (paper §3.1): one compute kernel
// over all tiles, shading one record per unique visibility ID per pixel.
#include "render/gbuffer/lighting_pass.h"

#include <fmt/format.h>

#include "render/resource_names.h"

namespace vb {

LightingPass::LightingPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s)
    : ScenePass(ctx, scene, s) {
    const uint32_t shared = vbgl::kTilePixels * s.samples * 12 + vbgl::kMaxTileLights * sizeof(vbgl::GpuLight) + 24;
    if (shared > ctx.info().maxComputeSharedMemory)
        throw Error(fmt::format("{} samples need {} bytes of compute shared memory; device '{}' has {}", s.samples,
                                shared, ctx.info().name, ctx.info().maxComputeSharedMemory));
}

void LightingPass::declare(FrameGraph& g) {
    const uint64_t pixels = uint64_t(settings_.width) * settings_.height;
    g.createBuffer(res::kShadingCounts, settings_.shadingStats ? pixels * 4 : 4);
    std::vector<Access> accesses = {{res::kGbufferIds, Use::Sampled},      {res::kGbufferPosition, Use::Sampled},
                                    {res::kGbufferNormal, Use::Sampled},   {res::kGbufferDiffuse, Use::Sampled},
                                    {res::kGbufferSpecular, Use::Sampled}, {res::kTileLights, Use::StorageRead},
                                    {res::kColor, Use::StorageWrite},      {res::kShadingCounts, Use::StorageWrite}};
    if (scene_.hasEmissiveTextures()) accesses.push_back({res::kGbufferEmissive, Use::Sampled});
    g.addStep({"lighting", StepKind::Compute, accesses, {"lighting"}, [this](VkCommandBuffer cmd) {
                   bindSets(cmd, pipeline_, {scene_.sceneSet(), set_});
                   vkCmdDispatch(cmd, (settings_.width + kTileWidth - 1) / kTileWidth,
                                 (settings_.height + kTileHeight - 1) / kTileHeight, 1);
               }});
}

void LightingPass::build(const FrameGraph& g) {
    using namespace vbgl;
    const VkDescriptorType sampled = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    const bool emissive = scene_.hasEmissiveTextures();
    pipeline_ = Pipeline(ctx_.device(),
                         {sceneSetBindings(),
                          {{kBindLightingIds, sampled}, {kBindLightingPosition, sampled}, {kBindLightingNormal, sampled},
                           {kBindLightingDiffuse, sampled}, {kBindLightingSpecular, sampled},
                           {kBindLightingTileLights, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
                           {kBindLightingColor, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
                           {kBindLightingCounts, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, {kBindLightingEmissive, sampled}}},
                         0);
    pipeline_.createCompute(settings_.samples > 1 ? spv::lighting_pass_comp_ms1 : spv::lighting_pass_comp_ms0,
                            scene_.specConstants().set(kSpecSamples, settings_.samples).set(kSpecEmissiveTarget, emissive ? 1u : 0u));
    pool_ = DescriptorPool(ctx_.device(), 1);
    set_ = pool_.allocate(pipeline_.setLayout(kSetPass));
    const VkImageLayout ro = FrameGraph::layout(Use::Sampled);
    VkSampler nearest = scene_.nearestSampler();
    DescriptorWriter(set_)
        .sampled(kBindLightingIds, g.image(res::kGbufferIds).view(), ro, nearest)
        .sampled(kBindLightingPosition, g.image(res::kGbufferPosition).view(), ro, nearest)
        .sampled(kBindLightingNormal, g.image(res::kGbufferNormal).view(), ro, nearest)
        .sampled(kBindLightingDiffuse, g.image(res::kGbufferDiffuse).view(), ro, nearest)
        .sampled(kBindLightingSpecular, g.image(res::kGbufferSpecular).view(), ro, nearest)
        .storage(kBindLightingTileLights, g.buffer(res::kTileLights))
        .storageImage(kBindLightingColor, g.image(res::kColor).view())
        .storage(kBindLightingCounts, g.buffer(res::kShadingCounts))
        // Without an emissive target the diffuse target stands in; it is never read.
        .sampled(kBindLightingEmissive, g.image(emissive ? res::kGbufferEmissive : res::kGbufferDiffuse).view(), ro, nearest)
        .update(ctx_.device());
}

}  // namespace vb
