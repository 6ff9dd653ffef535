// Order-independent transparency: the resolve and the deferred material
// pass of the transparent layers (oit_resolve.comp.glsl, oit_shading.comp.glsl).
#include "render/visibility/oit_shading_pass.h"

#include "render/resource_names.h"
#include "render/visibility/oit_visibility_pass.h"

namespace vb {

OitResolvePass::OitResolvePass(const Context& ctx, const GpuScene& scene, const FrameSettings& s)
    : ScenePass(ctx, scene, s) {}

void OitResolvePass::declare(FrameGraph& g) {
    g.addStep({"transparent resolve", StepKind::Compute,
               {{res::kOitHeads, Use::StorageRead}, {res::kOitNodes, Use::StorageReadWrite},
                {res::kOitCounters, Use::StorageReadWrite}, {res::kDepth, Use::Sampled},
                {res::kColor, Use::StorageReadWrite}},
               {"transparent resolve"}, [this](VkCommandBuffer cmd) {
                   bindSets(cmd, pipeline_, {scene_.sceneSet(), set_});
                   vkCmdDispatch(cmd, (settings_.width + 7) / 8, (settings_.height + 7) / 8, 1);
               }});
}

void OitResolvePass::build(const FrameGraph& g) {
    using namespace vbgl;
    std::vector<BindingDesc> lists = oitListBindings();
    lists.insert(lists.end(), {{kBindOitDepth, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
                               {kBindOitColor, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE}});
    pipeline_ = Pipeline(ctx_.device(), {sceneSetBindings(), lists}, 0);
    SpecConstants spec;
    spec.set(kSpecSamples, settings_.samples);
    pipeline_.createCompute(settings_.samples > 1 ? spv::oit_resolve_comp_ms1 : spv::oit_resolve_comp_ms0, spec);
    pool_ = DescriptorPool(ctx_.device(), 1);
    set_ = pool_.allocate(pipeline_.setLayout(kSetPass));
    DescriptorWriter w(set_);
    writeOitLists(w, g)
        .sampled(kBindOitDepth, g.image(res::kDepth).view(), FrameGraph::layout(Use::Sampled), scene_.nearestSampler())
        .storageImage(kBindOitColor, g.image(res::kColor).view())
        .update(ctx_.device());
}

OitShadingPass::OitShadingPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s)
    : ScenePass(ctx, scene, s) {}

void OitShadingPass::declare(FrameGraph& g) {
    // Each material adds into the color the previous one left: a step each.
    for (uint32_t m : scene_.transparentMaterials()) {
        const std::string name = "transparent shading: " + scene_.scene().materials[m].name;
        g.addStep({name, StepKind::Compute,
                   {{res::kOitHeads, Use::StorageRead}, {res::kOitNodes, Use::StorageRead},
                    {res::kOitWorklistCounters, Use::StorageRead}, {res::kOitTileList, Use::StorageRead},
                    {res::kTileLights, Use::StorageRead}, {res::kColor, Use::StorageReadWrite},
                    {res::kOitDispatchArgs, Use::IndirectArgs}},
                   {"transparent shading", name},
                   [this, m, &g](VkCommandBuffer cmd) {
                       const Pipeline& p = kernels_.at(materialKernel(scene_.scene().materials[m]));
                       bindSets(cmd, p, {scene_.sceneSet(), set_, scene_.materialSet(m)});
                       pushConstants(cmd, p, vbgl::ShadingPush{m});
                       vkCmdDispatchIndirect(cmd, g.buffer(res::kOitDispatchArgs).handle(),
                                             VkDeviceSize(m) * sizeof(vbgl::DispatchArgs));
                   }});
    }
}

void OitShadingPass::build(const FrameGraph& g) {
    using namespace vbgl;
    const VkDescriptorType storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    const std::vector<std::vector<BindingDesc>> sets = {
        sceneSetBindings(),
        {{kBindOitHeads, storage}, {kBindOitNodes, storage}, {kBindOitWork, storage}, {kBindOitTileList, storage},
         {kBindOitTileLights, storage}, {kBindOitColor, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE}},
        materialSetBindings()};
    for (uint32_t m : scene_.transparentMaterials()) {
        const Material& mat = scene_.scene().materials[m];
        MaterialKernel key = materialKernel(mat);
        if (kernels_.count(key)) continue;
        Pipeline p(ctx_.device(), sets, sizeof(ShadingPush));
        p.createCompute(spv::oit_shading_comp, scene_.specConstants(mat).set(kSpecSamples, settings_.samples));
        kernels_.emplace(key, std::move(p));
    }
    pool_ = DescriptorPool(ctx_.device(), 1);
    set_ = pool_.allocate(kernels_.begin()->second.setLayout(kSetPass));
    DescriptorWriter(set_)
        .storage(kBindOitHeads, g.buffer(res::kOitHeads))
        .storage(kBindOitNodes, g.buffer(res::kOitNodes))
        .storage(kBindOitWork, g.buffer(res::kOitWorklistCounters))
        .storage(kBindOitTileList, g.buffer(res::kOitTileList))
        .storage(kBindOitTileLights, g.buffer(res::kTileLights))
        .storageImage(kBindOitColor, g.image(res::kColor).view())
        .update(ctx_.device());
}

}  // namespace vb
