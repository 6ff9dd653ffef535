#include "render/common/transparent_pass.h"

#include "render/resource_names.h"

namespace vb {

TransparentPass::TransparentPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s)
    : ScenePass(ctx, scene, s) {}

void TransparentPass::declare(FrameGraph& g) {
    const bool ms = settings_.samples > 1;
    const VkFormat format = VK_FORMAT_R16G16B16A16_SFLOAT;
    g.createImage(res::kTransparentLayers, {format, settings_.width, settings_.height, 1, VK_SAMPLE_COUNT_1_BIT, 0,
                                            res::kTransparentLayers});
    std::vector<Access> draw = {{res::kDepth, Use::DepthTest}, {res::kTileLights, Use::StorageRead},
                                {res::kTransparentLayers, Use::ColorTarget}};
    if (ms) {
        g.createImage(res::kTransparentLayersMultisampled, {format, settings_.width, settings_.height, 1,
                                                            VkSampleCountFlagBits(settings_.samples), 0,
                                                            res::kTransparentLayersMultisampled});
        draw.push_back({res::kTransparentLayersMultisampled, Use::ColorTarget});
    }
    g.addStep({"transparent surfaces", StepKind::Graphics, draw, {"transparency"},
               [this, &g](VkCommandBuffer cmd) { record(cmd, g); }});
    g.addStep({"transparent composite", StepKind::Compute,
               {{res::kTransparentLayers, Use::Sampled}, {res::kColor, Use::StorageReadWrite}}, {"transparency"},
               [this](VkCommandBuffer cmd) {
                   bindSets(cmd, composite_, {scene_.sceneSet(), compositeSet_});
                   vkCmdDispatch(cmd, (settings_.width + 7) / 8, (settings_.height + 7) / 8, 1);
               }});
}

void TransparentPass::build(const FrameGraph& g) {
    using namespace vbgl;
    SurfaceDrawsDesc d;
    d.fragment = spv::transparent_pass_frag;
    d.colorFormats = {g.imageDesc(res::kTransparentLayers).format};
    d.depthFormat = g.imageDesc(res::kDepth).format;
    d.samples = settings_.samples;
    d.depthCompare = VK_COMPARE_OP_LESS_OR_EQUAL;  // coplanar decals show over their surface
    d.depthWrite = false;
    d.passSet = {{kBindTransparentTileLights, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}};
    d.transparent = true;
    // Back to front "over", the transmittance in alpha (transparent_pass.frag.glsl).
    VkPipelineColorBlendAttachmentState over{};
    over.blendEnable = VK_TRUE;
    over.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
    over.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    over.colorBlendOp = VK_BLEND_OP_ADD;
    over.srcAlphaBlendFactor = VK_BLEND_FACTOR_ZERO;
    over.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    over.alphaBlendOp = VK_BLEND_OP_ADD;
    d.blend = over;
    draws_ = std::make_unique<SurfaceDraws>(ctx_, scene_, d);

    composite_ = Pipeline(ctx_.device(),
                          {sceneSetBindings(),
                           {{kBindCompositeLayers, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
                            {kBindCompositeColor, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE}}},
                          0);
    composite_.createCompute(spv::transparent_composite_comp);
    pool_ = DescriptorPool(ctx_.device(), 2);
    drawSet_ = pool_.allocate(draws_->passSetLayout());
    compositeSet_ = pool_.allocate(composite_.setLayout(kSetPass));
    DescriptorWriter(drawSet_).storage(kBindTransparentTileLights, g.buffer(res::kTileLights)).update(ctx_.device());
    DescriptorWriter(compositeSet_)
        .sampled(kBindCompositeLayers, g.image(res::kTransparentLayers).view(), FrameGraph::layout(Use::Sampled),
                 scene_.nearestSampler())
        .storageImage(kBindCompositeColor, g.image(res::kColor).view())
        .update(ctx_.device());
}

void TransparentPass::record(VkCommandBuffer cmd, const FrameGraph& g) const {
    const bool ms = settings_.samples > 1;
    // Nothing added, everything behind transmitted.
    VkRenderingAttachmentInfo layers = clearedColorAttachment(
        g.image(ms ? res::kTransparentLayersMultisampled : res::kTransparentLayers).view(),
        ms ? g.image(res::kTransparentLayers).view() : VK_NULL_HANDLE, FrameGraph::layout(Use::ColorTarget),
        {{0.0f, 0.0f, 0.0f, 1.0f}});
    VkRenderingAttachmentInfo depth = attachmentInfo(g.image(res::kDepth).view(), FrameGraph::layout(Use::DepthTest),
                                                     VK_ATTACHMENT_LOAD_OP_LOAD, VK_ATTACHMENT_STORE_OP_NONE);
    beginRendering(cmd, settings_.width, settings_.height, {layers}, &depth);
    // The camera of the frame being recorded (the viewer moves it every frame).
    draws_->record(cmd, drawSet_, scene_.backToFront(scene_.frame().cameraPos));
    vkCmdEndRendering(cmd);
}

}  // namespace vb
