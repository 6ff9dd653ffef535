#include "render/common/light_cull_pass.h"

#include "render/resource_names.h"

namespace vb {

LightCullPass::LightCullPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s)
    : ScenePass(ctx, scene, s) {
    tilesX_ = (s.width + kTileWidth - 1) / kTileWidth;
    tilesY_ = (s.height + kTileHeight - 1) / kTileHeight;
}

// Stochastic transparency stores the transparent samples in the depth
// buffer: the tiles' depth bounds cover them and the opaque lists serve.
bool LightCullPass::transparentLists() const {
    return scene_.hasTransparency() && settings_.transparency != TransparencyMethod::Stochastic;
}

void LightCullPass::declare(FrameGraph& g) {
    // Transparent surfaces have a second list per tile, after the opaque ones.
    const uint64_t lists = uint64_t(tilesX_) * tilesY_ * (transparentLists() ? 2 : 1);
    g.createBuffer(res::kTileLights, lists * vbgl::kTileLightStride * 4);
    g.createBuffer(res::kLightStats, 16);
    g.createBuffer(res::kTileCoverage, uint64_t(tilesX_) * tilesY_ * 4);
    g.addStep({"light list stats clear", StepKind::Transfer, {{res::kLightStats, Use::TransferDst}}, {"light lists"},
               [this, &g](VkCommandBuffer cmd) { vkCmdFillBuffer(cmd, g.buffer(res::kLightStats).handle(), 0, VK_WHOLE_SIZE, 0); }});
    g.addStep({"light lists", StepKind::Compute,
               {{res::kDepth, Use::Sampled}, {res::kLightStats, Use::StorageReadWrite}, {res::kTileLights, Use::StorageWrite},
                {res::kTileCoverage, Use::StorageWrite}},
               {"light lists"},
               [this](VkCommandBuffer cmd) {
                   bindSets(cmd, pipeline_, {scene_.sceneSet(), set_});
                   vkCmdDispatch(cmd, (tilesX_ * tilesY_ + vbgl::kCullTilesPerGroup - 1) / vbgl::kCullTilesPerGroup, 1, 1);
               }});
}

void LightCullPass::build(const FrameGraph& g) {
    pipeline_ = Pipeline(ctx_.device(),
                         {sceneSetBindings(),
                          {{vbgl::kBindCullDepth, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
                           {vbgl::kBindCullStats, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
                           {vbgl::kBindCullTileLights, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
                           {vbgl::kBindCullTileCoverage, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}}},
                         0);
    pipeline_.createCompute(settings_.samples > 1 ? spv::light_cull_pass_comp_ms1 : spv::light_cull_pass_comp_ms0,
                            SpecConstants().set(vbgl::kSpecTransparentLists, transparentLists() ? 1u : 0u));
    pool_ = DescriptorPool(ctx_.device(), 1);
    set_ = pool_.allocate(pipeline_.setLayout(vbgl::kSetPass));
    DescriptorWriter(set_)
        .sampled(vbgl::kBindCullDepth, g.image(res::kDepth).view(), FrameGraph::layout(Use::Sampled), scene_.nearestSampler())
        .storage(vbgl::kBindCullStats, g.buffer(res::kLightStats))
        .storage(vbgl::kBindCullTileLights, g.buffer(res::kTileLights))
        .storage(vbgl::kBindCullTileCoverage, g.buffer(res::kTileCoverage))
        .update(ctx_.device());
}

}  // namespace vb
