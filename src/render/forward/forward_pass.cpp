// Forward pass: every instance shaded with depth test EQUAL against the
// prepass's depth, each pixel's visible triangle once.
#include "render/forward/forward_pass.h"

#include "render/resource_names.h"

namespace vb {

ForwardPass::ForwardPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s)
    : ScenePass(ctx, scene, s) {}

void ForwardPass::declare(FrameGraph& g) {
    std::vector<Access> accesses = {{res::kDepth, Use::DepthTest}, {res::kTileLights, Use::StorageRead},
                                    {res::kColor, Use::ColorTarget}};
    if (settings_.samples > 1) accesses.push_back({res::kColorMultisampled, Use::ColorTarget});
    addClusterDraws(accesses, ClusterPhase::All);
    g.addStep({"forward", StepKind::Graphics, accesses, {"forward"}, [this, &g](VkCommandBuffer cmd) { record(cmd, g); }});
}

void ForwardPass::build(const FrameGraph& g) {
    SurfaceDrawsDesc d;
    d.fragment = spv::forward_pass_frag;
    d.colorFormats = {g.imageDesc(res::kColor).format};
    d.depthFormat = g.imageDesc(res::kDepth).format;
    d.samples = settings_.samples;
    d.depthCompare = VK_COMPARE_OP_EQUAL;
    d.depthWrite = false;
    d.passSet = {{vbgl::kBindForwardTileLights, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}};
    d.alphaTest = false;  // the prepass decided visibility; "equal" rejects what it discarded
    draws_ = std::make_unique<SurfaceDraws>(ctx_, scene_, d);
    pool_ = DescriptorPool(ctx_.device(), 1);
    set_ = pool_.allocate(draws_->passSetLayout());
    DescriptorWriter(set_).storage(vbgl::kBindForwardTileLights, g.buffer(res::kTileLights)).update(ctx_.device());
}

void ForwardPass::record(VkCommandBuffer cmd, const FrameGraph& g) const {
    const bool ms = settings_.samples > 1;
    const glm::vec3 bg = scene_.scene().clearColor;
    // Hardware resolve above 1 sample: background samples blend with the clear color.
    VkRenderingAttachmentInfo color = clearedColorAttachment(
        g.image(ms ? res::kColorMultisampled : res::kColor).view(), ms ? g.image(res::kColor).view() : VK_NULL_HANDLE,
        FrameGraph::layout(Use::ColorTarget), {{bg.r, bg.g, bg.b, 1.0f}});
    VkRenderingAttachmentInfo depth = attachmentInfo(g.image(res::kDepth).view(), FrameGraph::layout(Use::DepthTest),
                                                     VK_ATTACHMENT_LOAD_OP_LOAD, VK_ATTACHMENT_STORE_OP_NONE);
    beginRendering(cmd, settings_.width, settings_.height, {color}, &depth);
    draws_->record(cmd, set_, clusterDraws(g, ClusterPhase::All));
    vkCmdEndRendering(cmd);
}

}  // namespace vb
