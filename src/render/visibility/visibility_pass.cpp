// Visibility pass (paper §2, §3.2): rasterizes every instance into depth plus
// a packed (instance, triangle) ID per sample. No attributes, no textures.
#include "render/visibility/passes.h"

namespace vb {

VisibilityPass::VisibilityPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings,
                               const Image& depth, const Image* ids)
    : scene_(scene), depth_(depth), ids_(ids), settings_(settings) {
    pipeline_ = Pipeline(ctx.device(), {sceneSetBindings()}, sizeof(vbgl::VisibilityDraw));
    Pipeline::GraphicsDesc d;
    d.vertexSpv = "visibility_pass.vert.opaque.spv";
    if (ids) {
        d.fragmentSpv = "visibility_pass.frag.ids.spv";
        d.colorFormats = {ids->desc().format};
    }
    d.depthFormat = depth.desc().format;
    d.samples = VkSampleCountFlagBits(settings.samples);
    d.vertexBindings = {{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX}};
    d.vertexAttributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)}};
    d.spec.set(0, scene.ids().triangleBits).set(1, scene.ids().wide ? 1u : 0u).set(2, settings.corruptIds ? 1u : 0u);
    pipeline_.createGraphics(d);

    const Scene& sc = scene.scene();
    bool anyMasked = false;
    for (const Instance& inst : sc.instances) anyMasked = anyMasked || sc.materials[inst.material].alphaMasked();
    if (!anyMasked) return;
    masked_ = Pipeline(ctx.device(), {sceneSetBindings(), {}, materialSetBindings()}, sizeof(vbgl::VisibilityDraw));
    d.vertexSpv = "visibility_pass.vert.masked.spv";
    d.fragmentSpv = ids ? "visibility_pass.frag.ids_masked.spv" : "visibility_pass.frag.depth_masked.spv";
    d.vertexAttributes.push_back({2, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv)});
    masked_.createGraphics(d);
    pool_ = DescriptorPool(ctx.device(), 1);
    emptySet_ = pool_.allocate(masked_.setLayout(1));
}

void VisibilityPass::record(VkCommandBuffer cmd, GpuTimer& timer) {
    uint32_t t = timer.begin(cmd, ids_ ? "visibility" : "depth");
    imageBarrier(cmd, depth_.handle(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                 VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, 0,
                 VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                 VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
    if (ids_)
        imageBarrier(cmd, ids_->handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                     VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, 0,
                     VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);

    VkRenderingAttachmentInfo color = attachmentInfo(ids_ ? ids_->view() : VK_NULL_HANDLE, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                                                     VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_STORE);
    color.clearValue.color.uint32[0] = vbgl::kBackgroundId;
    color.clearValue.color.uint32[1] = vbgl::kBackgroundId;
    VkRenderingAttachmentInfo depth = attachmentInfo(depth_.view(), VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                                                     VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_STORE);
    depth.clearValue.depthStencil.depth = 1.0f;
    beginRendering(cmd, settings_.width, settings_.height,
                   ids_ ? std::vector<VkRenderingAttachmentInfo>{color} : std::vector<VkRenderingAttachmentInfo>{}, &depth);
    bindSets(cmd, pipeline_, {scene_.sceneSet()});
    VkDeviceSize zero = 0;
    VkBuffer vb = scene_.vertexBuffer().handle();
    vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &zero);
    vkCmdBindIndexBuffer(cmd, scene_.indexBuffer().handle(), 0, VK_INDEX_TYPE_UINT32);
    const Scene& scene = scene_.scene();
    // The scene's draw order (opaque, then alpha-tested, by material), the
    // same in every pipeline's raster passes.
    CullState cull;
    uint32_t bound = UINT32_MAX;
    for (uint32_t i : scene_.drawOrder()) {
        const Instance& inst = scene.instances[i];
        const Material& mat = scene.materials[inst.material];
        const Pipeline& p = mat.alphaMasked() ? masked_ : pipeline_;
        if (mat.alphaMasked() && inst.material != bound) {
            bindSets(cmd, masked_, {scene_.sceneSet(), emptySet_, scene_.materialSet(inst.material)});
            bound = inst.material;
        }
        const GpuScene::Draw& d = scene_.draws()[i];
        cull.apply(cmd, d.cull, d.frontFace);
        vbgl::VisibilityDraw push{inst.transform, i, uint32_t(mat.vertex), mat.vertexParams, inst.material};
        pushConstants(cmd, p, push);
        vkCmdDrawIndexed(cmd, d.indexCount, 1, d.firstIndex, d.vertexOffset, 0);
    }
    vkCmdEndRendering(cmd);

    const VkPipelineStageFlags2 readers = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
    imageBarrier(cmd, depth_.handle(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                 VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                 VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, readers, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    if (ids_)
        imageBarrier(cmd, ids_->handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                     VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                     VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, readers, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    timer.end(cmd, t);
}

}  // namespace vb
