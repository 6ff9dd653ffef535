// G-buffer pass (paper §3.1): every instance, batched by material, through its
// surface shader into depth plus positionXYZ, normalXY, diffuseRGB,
// specularRGB_exp and the visibility ID (Listing 1).
#include "render/gbuffer/gbuffer_pass.h"

#include <cstring>

#include "render/resource_names.h"

namespace vb {

GBufferPass::GBufferPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s)
    : RasterScenePass(ctx, scene, s) {}

std::vector<const char*> GBufferPass::colorTargets() const {
    std::vector<const char*> c = {res::kGbufferPosition, res::kGbufferNormal, res::kGbufferDiffuse,
                                  res::kGbufferSpecular, res::kGbufferIds};
    if (scene_.hasEmissiveTextures()) c.push_back(res::kGbufferEmissive);
    return c;
}

void GBufferPass::declarePhase(FrameGraph& g, ClusterPhase phase) {
    const bool late = phase == ClusterPhase::Late;
    std::vector<Access> accesses = {{res::kDepth, late ? Use::DepthTargetLoad : Use::DepthTarget}};
    for (const char* t : colorTargets()) accesses.push_back({t, late ? Use::ColorTargetLoad : Use::ColorTarget});
    addClusterDraws(accesses, phase);
    g.addStep({late ? "gbuffer: late" : "gbuffer", StepKind::Graphics, accesses, {"gbuffer"},
               [this, &g, phase](VkCommandBuffer cmd) { record(cmd, g, phase); }});
}

void GBufferPass::build(const FrameGraph& g) {
    SurfaceDrawsDesc d;
    d.fragment = scene_.hasEmissiveTextures() ? spv::gbuffer_pass_frag_emissive : spv::gbuffer_pass_frag_listing1;
    for (const char* t : colorTargets()) d.colorFormats.push_back(g.imageDesc(t).format);
    d.depthFormat = g.imageDesc(res::kDepth).format;
    d.samples = settings_.samples;
    d.depthCompare = VK_COMPARE_OP_LESS_OR_EQUAL;
    d.depthWrite = true;
    d.alphaTest = true;
    draws_ = std::make_unique<SurfaceDraws>(ctx_, scene_, d);
    if (settings_.transparency == TransparencyMethod::Stochastic && scene_.hasTransparency()) {
        d.fragment = scene_.hasEmissiveTextures() ? spv::gbuffer_pass_frag_emissive_stochastic
                                                  : spv::gbuffer_pass_frag_listing1_stochastic;
        d.alphaTest = false;
        d.transparent = true;
        stochastic_ = std::make_unique<SurfaceDraws>(ctx_, scene_, d);
    }
    pool_ = DescriptorPool(ctx_.device(), 1);
    emptySet_ = pool_.allocate(draws_->passSetLayout());
}

void GBufferPass::record(VkCommandBuffer cmd, const FrameGraph& g, ClusterPhase phase) const {
    const bool late = phase == ClusterPhase::Late;  // drawn over the early phase's targets
    std::vector<VkRenderingAttachmentInfo> attachments;
    for (const char* t : colorTargets()) {
        // Only the ID target needs clearing: the lighting pass reads nothing else at background samples.
        const bool ids = std::strcmp(t, res::kGbufferIds) == 0;
        VkRenderingAttachmentInfo a =
            attachmentInfo(g.image(t).view(), FrameGraph::layout(Use::ColorTarget),
                           late  ? VK_ATTACHMENT_LOAD_OP_LOAD
                           : ids ? VK_ATTACHMENT_LOAD_OP_CLEAR
                                 : VK_ATTACHMENT_LOAD_OP_DONT_CARE, VK_ATTACHMENT_STORE_OP_STORE);
        a.clearValue.color.uint32[0] = a.clearValue.color.uint32[1] = vbgl::kBackgroundId;
        attachments.push_back(a);
    }
    VkRenderingAttachmentInfo depth =
        attachmentInfo(g.image(res::kDepth).view(), FrameGraph::layout(Use::DepthTarget),
                       late ? VK_ATTACHMENT_LOAD_OP_LOAD : VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_STORE);
    depth.clearValue.depthStencil.depth = 1.0f;
    beginRendering(cmd, settings_.width, settings_.height, attachments, &depth);
    draws_->record(cmd, emptySet_, clusterDraws(g, phase));
    // Any order: each sample keeps its nearest surface.
    if (stochastic_ && !late) stochastic_->record(cmd, emptySet_, scene_.transparentInstances());
    vkCmdEndRendering(cmd);
}

}  // namespace vb
