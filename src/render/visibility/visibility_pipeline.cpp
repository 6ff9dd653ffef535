#include "render/visibility/visibility_pipeline.h"

namespace vb {

VisibilityPipeline::VisibilityPipeline(const Context& ctx, GpuScene& scene, const FrameSettings& s)
    : ctx_(ctx), scene_(scene), settings_(s), timer_(ctx, 8 + uint32_t(scene.usedMaterials().size())) {
    ctx.requireSamples(s.samples);
    auto descs = pipelineTargets(PipelineKind::Visibility, s.samples, scene.ids().wide);
    const VkImageUsageFlags sampled = VK_IMAGE_USAGE_SAMPLED_BIT;
    targets_.depth = makeTarget(ctx, findTarget(descs, "depth"), s.width, s.height,
                                VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | sampled);
    targets_.ids = makeTarget(ctx, findTarget(descs, "visibility IDs"), s.width, s.height,
                              VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | sampled);
    targets_.color = makeTarget(ctx, findTarget(descs, "color"), s.width, s.height,
                                VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
                                    VK_IMAGE_USAGE_TRANSFER_DST_BIT);
    targets_.tilesX = (s.width + kTileWidth - 1) / kTileWidth;
    targets_.tilesY = (s.height + kTileHeight - 1) / kTileHeight;
    visibility_ = std::make_unique<VisibilityPass>(ctx, scene, s, targets_.depth, &targets_.ids);
    lights_ = std::make_unique<LightCullPass>(ctx, scene, s, targets_.depth);
    worklist_ = std::make_unique<WorklistPass>(ctx, scene, s, targets_);
    shading_ = std::make_unique<ShadingPass>(ctx, scene, s, targets_, *worklist_, lights_->tileLights());
}

VisibilityPipeline::~VisibilityPipeline() = default;

FrameResult VisibilityPipeline::render() {
    return timedFrame(ctx_, scene_, settings_, timer_, [&](VkCommandBuffer cmd) {
        visibility_->record(cmd, timer_);
        lights_->record(cmd, timer_);
        worklist_->record(cmd, timer_);
        shading_->record(cmd, timer_);
    });
}

std::vector<ResourceInfo> VisibilityPipeline::resources() const {
    auto out = targetResources(pipelineTargets(PipelineKind::Visibility, settings_.samples, scene_.ids().wide),
                               settings_.width, settings_.height);
    std::vector<ResourceInfo> buffers = {
        {"tile light lists", lights_->tileLights().size()},
        {"worklist records", worklist_->records().size()},
        {"tile list", worklist_->tileList().size()},
        {"worklist counters", worklist_->work().size() + worklist_->dispatchArgs().size()},
    };
    out.insert(out.end(), buffers.begin(), buffers.end());
    return out;
}

std::vector<uint32_t> VisibilityPipeline::readRawIds() {
    const uint32_t words = scene_.ids().wide ? 2 : 1;
    const uint64_t samples = uint64_t(settings_.width) * settings_.height * settings_.samples;
    Buffer out(ctx_, samples * 8, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, false,
               "id readback");
    Pipeline p(ctx_.device(),
               {sceneSetBindings(), {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER}, {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}}}, 0);
    p.createCompute(settings_.samples > 1 ? "vis_readback.comp.ms1.spv" : "vis_readback.comp.ms0.spv");
    DescriptorPool pool(ctx_.device(), 1);
    VkDescriptorSet set = pool.allocate(p.setLayout(1));
    DescriptorWriter(set)
        .sampled(0, targets_.ids.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, scene_.nearestSampler())
        .storage(1, out)
        .update(ctx_.device());
    ctx_.submitAndWait([&](VkCommandBuffer cmd) {
        bindSets(cmd, p, {scene_.sceneSet(), set});
        vkCmdDispatch(cmd, targets_.tilesX, targets_.tilesY, 1);
    });
    auto pairs = readBufferAs<uint32_t>(ctx_, out);
    if (words == 2) return pairs;
    std::vector<uint32_t> single(samples);
    for (uint64_t i = 0; i < samples; ++i) single[i] = pairs[2 * i];
    return single;
}

}  // namespace vb
