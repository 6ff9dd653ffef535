// G-buffer pass (paper §3.1): every instance, batched by material, through its
// surface shader into depth plus positionXYZ, normalXY, diffuseRGB,
// specularRGB_exp and the visibility ID (Listing 1).
#include "render/gbuffer/gbuffer_pipeline.h"

namespace vb {

GBufferPass::GBufferPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s, const GBufferTargets& t)
    : targets_(t), settings_(s) {
    std::vector<VkFormat> formats;
    for (const Image* i : colorTargets()) formats.push_back(i->desc().format);
    const bool emissive = scene.hasEmissiveTextures();
    draws_ = std::make_unique<SurfaceDraws>(ctx, scene, emissive ? "gbuffer_pass.frag.emissive.spv" : "gbuffer_pass.frag.listing1.spv", formats, t.depth.desc().format,
                                            s.samples, VK_COMPARE_OP_LESS_OR_EQUAL, true, std::vector<BindingDesc>{}, true);
    pool_ = DescriptorPool(ctx.device(), 1);
    emptySet_ = pool_.allocate(draws_->set1Layout());
}

std::vector<const Image*> GBufferPass::colorTargets() const {
    std::vector<const Image*> c = {&targets_.position, &targets_.normal, &targets_.diffuse, &targets_.specular, &targets_.ids};
    if (targets_.emissive.handle()) c.push_back(&targets_.emissive);
    return c;
}

void GBufferPass::record(VkCommandBuffer cmd, GpuTimer& timer) {
    uint32_t t = timer.begin(cmd, "gbuffer");
    const std::vector<const Image*> colors = colorTargets();
    imageBarrier(cmd, targets_.depth.handle(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                 VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, 0,
                 VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                 VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
    std::vector<VkRenderingAttachmentInfo> attachments;
    for (const Image* img : colors) {
        imageBarrier(cmd, img->handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                     VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, 0,
                     VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
        // Only the ID target needs clearing: the lighting pass reads nothing else at background samples.
        VkRenderingAttachmentInfo a = attachmentInfo(
            img->view(), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
            img == &targets_.ids ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_DONT_CARE, VK_ATTACHMENT_STORE_OP_STORE);
        a.clearValue.color.uint32[0] = a.clearValue.color.uint32[1] = vbgl::kBackgroundId;
        attachments.push_back(a);
    }
    VkRenderingAttachmentInfo depth = attachmentInfo(targets_.depth.view(), VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                                                     VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_STORE);
    depth.clearValue.depthStencil.depth = 1.0f;
    beginRendering(cmd, settings_.width, settings_.height, attachments, &depth);
    draws_->record(cmd, emptySet_);
    vkCmdEndRendering(cmd);

    imageBarrier(cmd, targets_.depth.handle(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                 VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                 VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                 VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    for (const Image* img : colors)
        imageBarrier(cmd, img->handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                     VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                     VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                     VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    timer.end(cmd, t);
}

}  // namespace vb
