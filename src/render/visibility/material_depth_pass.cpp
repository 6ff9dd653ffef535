// Material depth: one full-screen triangle, depth written per sample.
#include "render/visibility/material_depth_pass.h"

#include <fmt/format.h>

#include "render/resource_names.h"

namespace vb {

MaterialDepthPass::MaterialDepthPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s)
    : ScenePass(ctx, scene, s) {
    if (s.samples > 1 && !ctx.info().sampleRateShading)
        throw Error(fmt::format("shading strategy 'material-depth' at {} samples needs sampleRateShading, which device "
                                "'{}' lacks",
                                s.samples, ctx.info().name));
}

void MaterialDepthPass::declare(FrameGraph& g) {
    g.createImage(res::kMaterialDepth, {VK_FORMAT_D32_SFLOAT, settings_.width, settings_.height, 1,
                                        VkSampleCountFlagBits(settings_.samples), 0, res::kMaterialDepth});
    g.addStep({"material depth", StepKind::Graphics,
               {{res::kVisibilityIds, Use::Sampled}, {res::kMaterialDepth, Use::DepthTarget}}, {"material depth"},
               [this, &g](VkCommandBuffer cmd) {
                   VkRenderingAttachmentInfo depth =
                       attachmentInfo(g.image(res::kMaterialDepth).view(), FrameGraph::layout(Use::DepthTarget),
                                      VK_ATTACHMENT_LOAD_OP_DONT_CARE, VK_ATTACHMENT_STORE_OP_STORE);
                   beginRendering(cmd, settings_.width, settings_.height, {}, &depth);
                   vkCmdSetCullMode(cmd, VK_CULL_MODE_NONE);
                   vkCmdSetFrontFace(cmd, VK_FRONT_FACE_COUNTER_CLOCKWISE);
                   bindSets(cmd, pipeline_, {scene_.sceneSet(), set_});
                   vkCmdDraw(cmd, 3, 1, 0, 0);
                   vkCmdEndRendering(cmd);
               }});
}

void MaterialDepthPass::build(const FrameGraph& g) {
    pipeline_ = Pipeline(ctx_.device(),
                         {sceneSetBindings(), {{vbgl::kBindMaterialDepthIds, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER}}}, 0);
    Pipeline::GraphicsDesc d;
    d.vertex = spv::fullscreen_vert;
    d.fragment = settings_.samples > 1 ? spv::material_depth_frag_ms1 : spv::material_depth_frag_ms0;
    d.depthFormat = g.imageDesc(res::kMaterialDepth).format;
    d.samples = VkSampleCountFlagBits(settings_.samples);
    d.depthCompare = VK_COMPARE_OP_ALWAYS;
    d.depthWrite = true;
    pipeline_.createGraphics(d);
    pool_ = DescriptorPool(ctx_.device(), 1);
    set_ = pool_.allocate(pipeline_.setLayout(vbgl::kSetPass));
    DescriptorWriter(set_)
        .sampled(vbgl::kBindMaterialDepthIds, g.image(res::kVisibilityIds).view(), FrameGraph::layout(Use::Sampled),
                 scene_.nearestSampler())
        .update(ctx_.device());
}

}  // namespace vb
