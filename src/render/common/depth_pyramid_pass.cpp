#include "render/common/depth_pyramid_pass.h"

#include <fmt/format.h>

#include "render/resource_names.h"
#include "shared/cluster.h"

namespace vb {

DepthPyramidPass::DepthPyramidPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s)
    : ScenePass(ctx, scene, s),
      width0_(vbgl::depthPyramidBase(s.width)),
      height0_(vbgl::depthPyramidBase(s.height)),
      levels_(vbgl::depthPyramidLevels(width0_, height0_)) {}

void DepthPyramidPass::declare(FrameGraph& g) {
    const uint64_t pixels = settings_.samples > 1 ? uint64_t(settings_.width) * settings_.height : 0;
    g.createBuffer(res::kDepthPyramid, (vbgl::depthPyramidPixels(width0_, height0_) + pixels) * sizeof(float));
    // Levels 0 to 2 from the depth, then the rest in one workgroup (depth_pyramid.comp.glsl).
    for (uint32_t step = 0; step < 2; ++step) {
        if (step == 1 && levels_ <= vbgl::kDepthPyramidFirstLevels) break;
        std::vector<Access> accesses = {{res::kDepthPyramid, step == 0 ? Use::StorageWrite : Use::StorageReadWrite}};
        if (step == 0) accesses.push_back({res::kDepth, Use::Sampled});
        g.addStep({step == 0 ? "depth pyramid" : "depth pyramid: top levels", StepKind::Compute, accesses,
                   {"culling", "depth pyramid"}, [this, step](VkCommandBuffer cmd) {
                       vbgl::DepthPyramidPush p{};
                       p.width = width0_;
                       p.height = height0_;
                       p.frameWidth = settings_.width;
                       p.frameHeight = settings_.height;
                       p.levels = levels_;
                       p.firstLevel = vbgl::kDepthPyramidFirstLevels;
                       p.fromDepth = step == 0 ? 1 : 0;
                       bindSets(cmd, pipeline_, {scene_.sceneSet(), set_});
                       pushConstants(cmd, pipeline_, p);
                       const uint32_t n = vbgl::kDepthPyramidGroup;
                       const uint32_t w2 = vbgl::depthPyramidSize(width0_, 2), h2 = vbgl::depthPyramidSize(height0_, 2);
                       if (step == 0) vkCmdDispatch(cmd, (w2 + n - 1) / n, (h2 + n - 1) / n, 1);
                       else vkCmdDispatch(cmd, 1, 1, 1);
                   }});
    }
}

void DepthPyramidPass::build(const FrameGraph& g) {
    pipeline_ = Pipeline(ctx_.device(),
                         {sceneSetBindings(),
                          {{vbgl::kBindPyramidDepth, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
                           {vbgl::kBindPyramidTexels, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}}},
                         sizeof(vbgl::DepthPyramidPush));
    pipeline_.createCompute(settings_.samples > 1 ? spv::depth_pyramid_comp_ms1 : spv::depth_pyramid_comp_ms0,
                            SpecConstants().set(vbgl::kSpecSamples, settings_.samples));
    pool_ = DescriptorPool(ctx_.device(), 1);
    set_ = pool_.allocate(pipeline_.setLayout(vbgl::kSetPass));
    DescriptorWriter(set_)
        .sampled(vbgl::kBindPyramidDepth, g.image(res::kDepth).view(), FrameGraph::layout(Use::Sampled),
                 scene_.nearestSampler())
        .storage(vbgl::kBindPyramidTexels, g.buffer(res::kDepthPyramid))
        .update(ctx_.device());
}

}  // namespace vb
