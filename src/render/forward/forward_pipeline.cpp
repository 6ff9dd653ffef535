// Forward pass: z-prepass (the visibility pass without IDs), light lists from
// its depth, then every instance shaded with depth test EQUAL.
#include "render/forward/forward_pipeline.h"

namespace vb {

ForwardPipeline::ForwardPipeline(const Context& ctx, GpuScene& scene, const FrameSettings& s, bool depthOnly)
    : ctx_(ctx), scene_(scene), settings_(s), depthOnly_(depthOnly), timer_(ctx, 8) {
    ctx.requireSamples(s.samples);
    auto descs = pipelineTargets(depthOnly ? PipelineKind::Depth : PipelineKind::Forward, s.samples, false);
    depth_ = makeTarget(ctx, findTarget(descs, "depth"), s.width, s.height,
                        VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT);
    prepass_ = std::make_unique<VisibilityPass>(ctx, scene, s, depth_, nullptr);
    if (depthOnly) return;
    const VkImageUsageFlags attach = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    color_ = makeTarget(ctx, findTarget(descs, "color"), s.width, s.height, attach | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    if (s.samples > 1) msColor_ = makeTarget(ctx, findTarget(descs, "color (multisampled)"), s.width, s.height, attach);
    lights_ = std::make_unique<LightCullPass>(ctx, scene, s, depth_);
    draws_ = std::make_unique<SurfaceDraws>(ctx, scene, "forward_pass.frag.spv",
                                            std::vector<VkFormat>{VK_FORMAT_R16G16B16A16_SFLOAT},
                                            depth_.desc().format, s.samples, VK_COMPARE_OP_EQUAL, false,
                                            std::vector<BindingDesc>{{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}}, false);
    pool_ = DescriptorPool(ctx.device(), 1);
    set_ = pool_.allocate(draws_->set1Layout());
    DescriptorWriter(set_).storage(0, lights_->tileLights()).update(ctx.device());
}

ForwardPipeline::~ForwardPipeline() = default;

const Image& ForwardPipeline::color() const {
    if (depthOnly_) throw Error("the depth pipeline renders no image (use it for timings)");
    return color_;
}

void ForwardPipeline::recordForward(VkCommandBuffer cmd) {
    uint32_t t = timer_.begin(cmd, "forward");
    imageBarrier(cmd, depth_.handle(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                 VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, 0,
                 VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                 VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT);
    const Image& target = settings_.samples > 1 ? msColor_ : color_;
    for (const Image* img : {&color_, &msColor_}) {
        if (!*img) continue;
        imageBarrier(cmd, img->handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                     VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0,
                     VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                     VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT);
    }
    const glm::vec3 bg = scene_.scene().clearColor;
    VkRenderingAttachmentInfo color =
        attachmentInfo(target.view(), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_ATTACHMENT_LOAD_OP_CLEAR,
                       settings_.samples > 1 ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE);
    color.clearValue.color = {{bg.r, bg.g, bg.b, 1.0f}};
    if (settings_.samples > 1) {  // hardware resolve: background samples blend with the clear color
        color.resolveMode = VK_RESOLVE_MODE_AVERAGE_BIT;
        color.resolveImageView = color_.view();
        color.resolveImageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    }
    VkRenderingAttachmentInfo depth = attachmentInfo(depth_.view(), VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL,
                                                     VK_ATTACHMENT_LOAD_OP_LOAD, VK_ATTACHMENT_STORE_OP_NONE);
    beginRendering(cmd, settings_.width, settings_.height, {color}, &depth);
    draws_->record(cmd, set_);
    vkCmdEndRendering(cmd);
    imageBarrier(cmd, color_.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                 VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                 VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                 VK_ACCESS_2_TRANSFER_READ_BIT);
    timer_.end(cmd, t);
}

FrameResult ForwardPipeline::render() {
    return timedFrame(ctx_, scene_, settings_, timer_, [&](VkCommandBuffer cmd) {
        prepass_->record(cmd, timer_);
        if (!depthOnly_) {
            lights_->record(cmd, timer_);
            recordForward(cmd);
        }
    });
}

std::vector<ResourceInfo> ForwardPipeline::resources() const {
    auto out = targetResources(pipelineTargets(depthOnly_ ? PipelineKind::Depth : PipelineKind::Forward,
                                               settings_.samples, false),
                               settings_.width, settings_.height);
    if (lights_) out.push_back({"tile light lists", lights_->tileLights().size()});
    return out;
}

}  // namespace vb
