// Visibility pass (paper §2, §3.2): rasterizes every instance into depth plus
// a packed (instance, triangle) ID per sample. No attributes, no textures.
// Patches (paper §5.1) go through the shared hull and domain stages and add
// their patch UV to the sample (id_encoding.h).
#include "render/visibility/visibility_pass.h"

#include "render/resource_names.h"

namespace vb {

VisibilityPass::VisibilityPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings,
                               VisibilityOutput output)
    : RasterScenePass(ctx, scene, settings), ids_(output == VisibilityOutput::Ids) {}

void VisibilityPass::declarePhase(FrameGraph& g, ClusterPhase phase) {
    const bool late = phase == ClusterPhase::Late;
    std::vector<Access> accesses = {{res::kDepth, late ? Use::DepthTargetLoad : Use::DepthTarget}};
    if (ids_) accesses.push_back({res::kVisibilityIds, late ? Use::ColorTargetLoad : Use::ColorTarget});
    addClusterDraws(accesses, phase);
    const char* name = ids_ ? "visibility" : "depth";
    g.addStep({late ? std::string(name) + ": late" : name, StepKind::Graphics, accesses, {name},
               [this, &g, phase](VkCommandBuffer cmd) { record(cmd, g, phase); }});
}

void VisibilityPass::build(const FrameGraph& g) {
    pipeline_ = Pipeline(ctx_.device(), {sceneSetBindings()}, sizeof(vbgl::VisibilityDraw));
    Pipeline::GraphicsDesc d;
    d.vertex = spv::visibility_pass_vert_opaque;
    if (ids_) {
        d.fragment = spv::visibility_pass_frag_ids;
        d.colorFormats = {g.imageDesc(res::kVisibilityIds).format};
    }
    d.depthFormat = g.imageDesc(res::kDepth).format;
    d.samples = VkSampleCountFlagBits(settings_.samples);
    d.vertexBindings = {{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX}};
    d.vertexAttributes = {{vbgl::kAttribPosition, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)}};
    d.spec.set(vbgl::kSpecTriBits, scene_.ids().triangleBits)
        .set(vbgl::kSpecWideIds, scene_.ids().mode())
        .set(vbgl::kSpecCorruptIds, settings_.corruptIds ? 1u : 0u);
    pipeline_.createGraphics(d);

    const Scene& sc = scene_.scene();
    bool anyMasked = false, anyPatches = false;
    for (const Instance& inst : sc.instances) {
        anyMasked = anyMasked || sc.materials[inst.material].alphaMasked();
        anyPatches = anyPatches || sc.materials[inst.material].patches;
    }
    const bool stochastic = stochasticIds();
    if (!anyMasked && !stochastic && !anyPatches) return;
    const std::vector<std::vector<BindingDesc>> sets = {sceneSetBindings(), {}, materialSetBindings()};
    pool_ = DescriptorPool(ctx_.device(), 1);
    if (anyPatches) {
        Pipeline::GraphicsDesc pd = d;
        pd.vertex = spv::patch_vert_visibility;
        pd.tessControl = spv::patch_tesc_visibility;
        pd.tessEval = spv::patch_tese_visibility;
        if (ids_) pd.fragment = spv::visibility_pass_frag_ids_patch;
        pd.vertexBindings.clear();  // patch.vert.glsl reads its indices and vertices itself
        pd.vertexAttributes.clear();
        pd.spec.set(vbgl::kSpecGeometryByAddress, scene_.geometryByAddress() ? 1u : 0u);
        patches_ = Pipeline(ctx_.device(), sets, sizeof(vbgl::VisibilityDraw));
        patches_.createGraphics(pd);
        emptySet_ = pool_.allocate(patches_.setLayout(vbgl::kSetPass));
    }
    if (!anyMasked && !stochastic) return;
    d.vertex = spv::visibility_pass_vert_masked;
    d.vertexAttributes.push_back({vbgl::kAttribUv, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv)});
    if (anyMasked) {
        masked_ = Pipeline(ctx_.device(), sets, sizeof(vbgl::VisibilityDraw));
        d.fragment = ids_ ? spv::visibility_pass_frag_ids_masked : spv::visibility_pass_frag_depth_masked;
        masked_.createGraphics(d);
    }
    if (stochastic) {
        stochastic_ = Pipeline(ctx_.device(), sets, sizeof(vbgl::VisibilityDraw));
        d.fragment = spv::visibility_pass_frag_ids_stochastic;
        stochastic_.createGraphics(d);
    }
    if (!emptySet_) emptySet_ = pool_.allocate((anyMasked ? masked_ : stochastic_).setLayout(vbgl::kSetPass));
}

bool VisibilityPass::stochasticIds() const {
    return ids_ && settings_.transparency == TransparencyMethod::Stochastic && scene_.hasTransparency();
}

void VisibilityPass::record(VkCommandBuffer cmd, const FrameGraph& g, ClusterPhase phase) const {
    // The late phase draws over the early one's depth and IDs.
    const VkAttachmentLoadOp load = phase == ClusterPhase::Late ? VK_ATTACHMENT_LOAD_OP_LOAD : VK_ATTACHMENT_LOAD_OP_CLEAR;
    VkRenderingAttachmentInfo color =
        attachmentInfo(ids_ ? g.image(res::kVisibilityIds).view() : VK_NULL_HANDLE, FrameGraph::layout(Use::ColorTarget),
                       load, VK_ATTACHMENT_STORE_OP_STORE);
    color.clearValue.color.uint32[0] = vbgl::kBackgroundId;
    color.clearValue.color.uint32[1] = vbgl::kBackgroundId;
    VkRenderingAttachmentInfo depth = attachmentInfo(g.image(res::kDepth).view(), FrameGraph::layout(Use::DepthTarget),
                                                     load, VK_ATTACHMENT_STORE_OP_STORE);
    depth.clearValue.depthStencil.depth = 1.0f;
    beginRendering(cmd, settings_.width, settings_.height,
                   ids_ ? std::vector<VkRenderingAttachmentInfo>{color} : std::vector<VkRenderingAttachmentInfo>{}, &depth);
    bindSets(cmd, pipeline_, {scene_.sceneSet()});
    VkDeviceSize zero = 0;
    VkBuffer vb = scene_.vertexBuffer().handle();
    vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &zero);
    IndexBinding indices(scene_);
    const Scene& scene = scene_.scene();
    // The scene's draw order (opaque, then alpha-tested, by material), the
    // same in every pipeline's raster passes.
    VisibilityDrawState state;
    state.pipeline = &pipeline_;
    const uint32_t perDraw = patchesPerDraw(scene_.frame());
    const ClusterDraws draws = clusterDraws(g, phase);
    auto draw = [&](uint32_t i) {
        // Drawn whole in the early phase: patches, transparent and unclustered instances.
        const Material& mat = scene.materials[scene.instances[i].material];
        if (draws.late && (scene_.draws()[i].slotCount == 0 || mat.patches)) return;
        // blend: only drawn here when stochastic; patches read the height map
        const bool textured = mat.alphaMasked() || mat.blend || mat.patches;
        const Pipeline& p = mat.blend ? stochastic_ : mat.alphaMasked() ? masked_ : mat.patches ? patches_ : pipeline_;
        state.prepare(cmd, scene_, i, p, textured, emptySet_);
        drawInstance(cmd, scene_.draws()[i], mat.patches, perDraw, draws, indices);
    };
    for (uint32_t i : scene_.drawOrder()) draw(i);
    // Stochastic transparency: then the transparent instances, in any order.
    if (stochasticIds())
        for (uint32_t i : scene_.transparentInstances()) draw(i);
    vkCmdEndRendering(cmd);
}

void VisibilityDrawState::prepare(VkCommandBuffer cmd, const GpuScene& scene, uint32_t i, const Pipeline& p,
                                  bool textured, VkDescriptorSet passSet) {
    const Instance& inst = scene.scene().instances[i];
    const Material& mat = scene.scene().materials[inst.material];
    if (&p != pipeline || (textured && inst.material != material)) {
        if (textured)
            bindSets(cmd, p, {scene.sceneSet(), passSet, scene.materialSet(inst.material)});
        else
            bindSets(cmd, p, {scene.sceneSet()});
        material = textured ? inst.material : UINT32_MAX;
        pipeline = &p;
    }
    const GpuScene::Draw& d = scene.draws()[i];
    cull.apply(cmd, d.cull, d.frontFace);
    vbgl::VisibilityDraw push{inst.transform, i, uint32_t(mat.vertex), mat.vertexParams, inst.material};
    pushConstants(cmd, p, push);
}

}  // namespace vb
