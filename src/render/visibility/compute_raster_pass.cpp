#include "render/visibility/compute_raster_pass.h"

#include "render/resource_names.h"
#include "shared/cluster.h"

namespace vb {

static_assert(vbgl::kComputeRasterGroup >= vbgl::kClusterTriangles, "an invocation per triangle of a cluster");

ComputeRasterPass::ComputeRasterPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s)
    : RasterScenePass(ctx, scene, s) {}

void ComputeRasterPass::declarePhase(FrameGraph& g, ClusterPhase phase) {
    const bool late = phase == ClusterPhase::Late;
    if (!late) {
        g.createBuffer(res::kComputeRasterSamples,
                       uint64_t(settings_.width) * settings_.height * settings_.samples * sizeof(uint64_t));
        g.addStep({"compute raster clear", StepKind::Transfer, {{res::kComputeRasterSamples, Use::TransferDst}},
                   {"visibility", "compute raster"}, [this, &g](VkCommandBuffer cmd) {
                       vkCmdFillBuffer(cmd, g.buffer(res::kComputeRasterSamples).handle(), 0, VK_WHOLE_SIZE, 0);
                   }});
    }
    const uint32_t list = late ? 1 : 0;
    g.addStep({late ? "compute raster: late" : "compute raster", StepKind::Compute,
               {{res::kComputeRasterList, Use::StorageRead},
                {res::kComputeRasterArgs, Use::IndirectArgs},
                {res::kComputeRasterSamples, Use::StorageReadWrite}},
               {"visibility", "compute raster"}, [this, &g, list](VkCommandBuffer cmd) {
                   vbgl::ComputeRasterPush push{list, scene_.slotCount(), ctx_.info().subPixelPrecisionBits, 0};
                   bindSets(cmd, raster_, {scene_.sceneSet(), set_});
                   pushConstants(cmd, raster_, push);
                   vkCmdDispatchIndirect(cmd, g.buffer(res::kComputeRasterArgs).handle(),
                                         list * vbgl::kComputeRasterArgsStride * sizeof(uint32_t));
               }});
    // The merge draws over what the phase's hardware draws left (the late one over everything before).
    g.addStep({late ? "compute raster merge: late" : "compute raster merge", StepKind::Graphics,
               {{res::kDepth, Use::DepthTargetLoad},
                {res::kVisibilityIds, Use::ColorTargetLoad},
                {res::kComputeRasterSamples, Use::StorageRead}},
               {"visibility", "compute raster"}, [this, &g](VkCommandBuffer cmd) {
                   VkRenderingAttachmentInfo ids =
                       attachmentInfo(g.image(res::kVisibilityIds).view(), FrameGraph::layout(Use::ColorTargetLoad),
                                      VK_ATTACHMENT_LOAD_OP_LOAD, VK_ATTACHMENT_STORE_OP_STORE);
                   VkRenderingAttachmentInfo depth =
                       attachmentInfo(g.image(res::kDepth).view(), FrameGraph::layout(Use::DepthTargetLoad),
                                      VK_ATTACHMENT_LOAD_OP_LOAD, VK_ATTACHMENT_STORE_OP_STORE);
                   beginRendering(cmd, settings_.width, settings_.height, {ids}, &depth);
                   bindSets(cmd, merge_, {scene_.sceneSet(), set_});
                   vkCmdSetCullMode(cmd, VK_CULL_MODE_NONE);
                   vkCmdSetFrontFace(cmd, VK_FRONT_FACE_COUNTER_CLOCKWISE);
                   vkCmdDraw(cmd, 3, 1, 0, 0);
                   vkCmdEndRendering(cmd);
               }});
}

void ComputeRasterPass::build(const FrameGraph& g) {
    const VkDescriptorType storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    const std::vector<std::vector<BindingDesc>> sets = {
        sceneSetBindings(),
        {{vbgl::kBindRasterClusters, storage}, {vbgl::kBindRasterSlots, storage}, {vbgl::kBindRasterList, storage},
         {vbgl::kBindRasterSamples, storage}}};
    raster_ = Pipeline(ctx_.device(), sets, sizeof(vbgl::ComputeRasterPush));
    raster_.createCompute(spv::compute_raster_comp,
                          SpecConstants().set(vbgl::kSpecGeometryByAddress, scene_.geometryByAddress() ? 1u : 0u));
    merge_ = Pipeline(ctx_.device(), sets, 0);
    Pipeline::GraphicsDesc d;
    d.vertex = spv::fullscreen_vert;
    d.fragment = settings_.samples > 1 ? spv::compute_raster_merge_frag_ms1 : spv::compute_raster_merge_frag_ms0;
    d.colorFormats = {g.imageDesc(res::kVisibilityIds).format};
    d.depthFormat = g.imageDesc(res::kDepth).format;
    d.samples = VkSampleCountFlagBits(settings_.samples);
    merge_.createGraphics(d);
    pool_ = DescriptorPool(ctx_.device(), 1);
    set_ = pool_.allocate(raster_.setLayout(vbgl::kSetPass));
    DescriptorWriter(set_)
        .storage(vbgl::kBindRasterClusters, scene_.clusters())
        .storage(vbgl::kBindRasterSlots, scene_.clusterSlots())
        .storage(vbgl::kBindRasterList, g.buffer(res::kComputeRasterList))
        .storage(vbgl::kBindRasterSamples, g.buffer(res::kComputeRasterSamples))
        .update(ctx_.device());
}

}  // namespace vb
