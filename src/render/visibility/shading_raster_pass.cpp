// Shading pass, material-depth strategy (shading_raster.frag.glsl): the
// worklist's tiles of each material drawn as rectangles at the material's
// depth, tested for equality against the material depth.
#include "render/visibility/shading_raster_pass.h"

#include <cstddef>

#include <fmt/format.h>

#include "render/resource_names.h"

namespace vb {

ShadingRasterPass::ShadingRasterPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s)
    : ScenePass(ctx, scene, s) {
    if (!ctx.info().fragmentStores)
        throw Error(fmt::format("shading strategy 'material-depth' needs fragmentStoresAndAtomics, which device '{}' lacks",
                                ctx.info().name));
    if (s.barycentrics && s.samples != 1)
        throw Error("per-pixel barycentrics are recorded at 1 sample per pixel only", 1);
}

void ShadingRasterPass::declare(FrameGraph& g) {
    const uint64_t pixels = uint64_t(settings_.width) * settings_.height;
    g.createBuffer(res::kShadingCounts, settings_.shadingStats ? pixels * 4 : 4);
    g.createBuffer(res::kBarycentrics, settings_.barycentrics ? pixels * 8 : 8);
    std::vector<Access> clears;
    if (settings_.shadingStats) clears.push_back({res::kShadingCounts, Use::TransferDst});
    if (settings_.barycentrics) clears.push_back({res::kBarycentrics, Use::TransferDst});
    if (!clears.empty())
        g.addStep({"shading clear", StepKind::Transfer, clears, {"shading"}, [this, &g](VkCommandBuffer cmd) {
                       if (settings_.shadingStats) vkCmdFillBuffer(cmd, g.buffer(res::kShadingCounts).handle(), 0, VK_WHOLE_SIZE, 0);
                       if (settings_.barycentrics) vkCmdFillBuffer(cmd, g.buffer(res::kBarycentrics).handle(), 0, VK_WHOLE_SIZE, 0);
                   }});
    std::vector<Access> accesses = {{res::kVisibilityIds, Use::Sampled},      {res::kTileList, Use::StorageRead},
                                    {res::kTileLights, Use::StorageRead},      {res::kMaterialDepth, Use::DepthTest},
                                    {res::kColor, Use::ColorTarget},           {res::kShadingCounts, Use::StorageReadWrite},
                                    {res::kBarycentrics, Use::StorageWrite},   {res::kDrawArgs, Use::IndirectArgs}};
    if (settings_.samples > 1) {  // shaded per sample, resolved into "color" as the forward pass does
        g.createImage(res::kShadingColorMultisampled,
                      {g.imageDesc(res::kColor).format, settings_.width, settings_.height, 1,
                       VkSampleCountFlagBits(settings_.samples), 0, res::kShadingColorMultisampled});
        accesses.push_back({res::kShadingColorMultisampled, Use::ColorTarget});
    }
    g.addStep({"shading", StepKind::Graphics, accesses, {"shading"}, [this, &g](VkCommandBuffer cmd) { record(cmd, g); }});
}

void ShadingRasterPass::build(const FrameGraph& g) {
    using namespace vbgl;
    const VkDescriptorType storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    const std::vector<std::vector<BindingDesc>> sets = {
        sceneSetBindings(),
        {{kBindRasterIds, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER}, {kBindRasterTileList, storage},
         {kBindRasterTileLights, storage}, {kBindRasterCounts, storage}, {kBindRasterBarycentrics, storage}},
        materialSetBindings()};
    Pipeline::GraphicsDesc d;
    d.vertex = spv::shading_raster_vert;
    d.fragment = settings_.samples > 1 ? spv::shading_raster_frag_ms1 : spv::shading_raster_frag_ms0;
    d.colorFormats = {g.imageDesc(res::kColor).format};
    d.depthFormat = g.imageDesc(res::kMaterialDepth).format;
    d.samples = VkSampleCountFlagBits(settings_.samples);
    d.depthCompare = VK_COMPARE_OP_EQUAL;
    d.depthWrite = false;
    for (uint32_t m : scene_.shadedMaterials(settings_.transparency)) {
        const Material& mat = scene_.scene().materials[m];
        MaterialKernel key = materialKernel(mat);
        if (kernels_.count(key)) continue;
        d.spec = scene_.specConstants(mat).set(kSpecSamples, settings_.samples);
        Pipeline p(ctx_.device(), sets, sizeof(ShadingPush));
        p.createGraphics(d);
        kernels_.emplace(key, std::move(p));
    }
    pool_ = DescriptorPool(ctx_.device(), 1);
    set_ = pool_.allocate(kernels_.begin()->second.setLayout(kSetPass));
    DescriptorWriter(set_)
        .sampled(kBindRasterIds, g.image(res::kVisibilityIds).view(), FrameGraph::layout(Use::Sampled),
                 scene_.nearestSampler())
        .storage(kBindRasterTileList, g.buffer(res::kTileList))
        .storage(kBindRasterTileLights, g.buffer(res::kTileLights))
        .storage(kBindRasterCounts, g.buffer(res::kShadingCounts))
        .storage(kBindRasterBarycentrics, g.buffer(res::kBarycentrics))
        .update(ctx_.device());
}

void ShadingRasterPass::record(VkCommandBuffer cmd, const FrameGraph& g) const {
    const bool ms = settings_.samples > 1;
    const glm::vec3 bg = scene_.scene().clearColor;
    // Background samples keep the clear color.
    VkRenderingAttachmentInfo color = clearedColorAttachment(
        g.image(ms ? res::kShadingColorMultisampled : res::kColor).view(), ms ? g.image(res::kColor).view() : VK_NULL_HANDLE,
        FrameGraph::layout(Use::ColorTarget), {{bg.r, bg.g, bg.b, 1.0f}});
    VkRenderingAttachmentInfo depth = attachmentInfo(g.image(res::kMaterialDepth).view(), FrameGraph::layout(Use::DepthTest),
                                                     VK_ATTACHMENT_LOAD_OP_LOAD, VK_ATTACHMENT_STORE_OP_NONE);
    beginRendering(cmd, settings_.width, settings_.height, {color}, &depth);
    vkCmdSetCullMode(cmd, VK_CULL_MODE_NONE);
    vkCmdSetFrontFace(cmd, VK_FRONT_FACE_COUNTER_CLOCKWISE);
    for (uint32_t m : scene_.shadedMaterials(settings_.transparency)) {
        const Material& mat = scene_.scene().materials[m];
        const Pipeline& p = kernels_.at(materialKernel(mat));
        bindSets(cmd, p, {scene_.sceneSet(), set_, scene_.materialSet(m)});
        pushConstants(cmd, p, vbgl::ShadingPush{m});
        const VkBuffer draws = g.buffer(res::kDrawArgs).handle();
        const VkDeviceSize at = VkDeviceSize(m) * sizeof(vbgl::MaterialDraw);
        // A count draw where the device has them: a material without tiles
        // draws nothing, and no driver state of an earlier count draw (the
        // culled scene draws) is left for a plain indirect draw to pick up,
        // which Mesa 22.3's lavapipe does (its vkCmdDrawIndirect keeps the
        // last count buffer: every draw of the second frame on drew nothing).
        if (ctx_.info().drawIndirectCount)
            vkCmdDrawIndirectCount(cmd, draws, at, draws, at + offsetof(vbgl::MaterialDraw, drawCount), 1,
                                   sizeof(vbgl::MaterialDraw));
        else
            vkCmdDrawIndirect(cmd, draws, at, 1, sizeof(vbgl::MaterialDraw));
    }
    vkCmdEndRendering(cmd);
}

}  // namespace vb
