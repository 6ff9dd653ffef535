#include "render/gbuffer/gbuffer_pipeline.h"

namespace vb {

GBufferPipeline::GBufferPipeline(const Context& ctx, GpuScene& scene, const FrameSettings& s)
    : ctx_(ctx), scene_(scene), settings_(s), timer_(ctx, 8) {
    ctx.requireSamples(s.samples);
    auto descs = pipelineTargets(PipelineKind::GBuffer, s.samples, scene.ids().wide, scene.hasEmissiveTextures());
    const VkImageUsageFlags attach = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
    targets_.depth = makeTarget(ctx, findTarget(descs, "depth"), s.width, s.height,
                                VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT);
    targets_.position = makeTarget(ctx, findTarget(descs, "gbuffer position"), s.width, s.height, attach);
    targets_.normal = makeTarget(ctx, findTarget(descs, "gbuffer normal"), s.width, s.height, attach);
    targets_.diffuse = makeTarget(ctx, findTarget(descs, "gbuffer diffuse"), s.width, s.height, attach);
    targets_.specular = makeTarget(ctx, findTarget(descs, "gbuffer specular"), s.width, s.height, attach);
    targets_.ids = makeTarget(ctx, findTarget(descs, "gbuffer IDs"), s.width, s.height, attach);
    if (scene.hasEmissiveTextures())
        targets_.emissive = makeTarget(ctx, findTarget(descs, "gbuffer emissive"), s.width, s.height, attach);
    targets_.color = makeTarget(ctx, findTarget(descs, "color"), s.width, s.height,
                                VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    targets_.tilesX = (s.width + kTileWidth - 1) / kTileWidth;
    targets_.tilesY = (s.height + kTileHeight - 1) / kTileHeight;
    gbuffer_ = std::make_unique<GBufferPass>(ctx, scene, s, targets_);
    lights_ = std::make_unique<LightCullPass>(ctx, scene, s, targets_.depth);
    lighting_ = std::make_unique<LightingPass>(ctx, scene, s, targets_, lights_->tileLights());
}

GBufferPipeline::~GBufferPipeline() = default;

FrameResult GBufferPipeline::render() {
    return timedFrame(ctx_, scene_, settings_, timer_, [&](VkCommandBuffer cmd) {
        gbuffer_->record(cmd, timer_);
        lights_->record(cmd, timer_);
        lighting_->record(cmd, timer_);
    });
}

std::vector<ResourceInfo> GBufferPipeline::resources() const {
    auto out = targetResources(pipelineTargets(PipelineKind::GBuffer, settings_.samples, scene_.ids().wide, scene_.hasEmissiveTextures()),
                               settings_.width, settings_.height);
    out.push_back({"tile light lists", lights_->tileLights().size()});
    return out;
}

}  // namespace vb
