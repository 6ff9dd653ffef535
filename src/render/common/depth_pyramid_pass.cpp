#include "render/common/depth_pyramid_pass.h"

#include <fmt/format.h>

#include "render/resource_names.h"
#include "shared/cluster.h"

namespace vb {

DepthPyramidPass::DepthPyramidPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s)
    : ScenePass(ctx, scene, s),
      width0_((s.width + 1) / 2),
      height0_((s.height + 1) / 2),
      levels_(vbgl::depthPyramidLevels(width0_, height0_)) {}

void DepthPyramidPass::declare(FrameGraph& g) {
    g.createBuffer(res::kDepthPyramid,
                   uint64_t(vbgl::depthPyramidOffset(width0_, height0_, levels_)) * sizeof(float));
    for (uint32_t level = 0; level < levels_; ++level) {
        std::vector<Access> accesses = {{res::kDepthPyramid, level == 0 ? Use::StorageWrite : Use::StorageReadWrite}};
        if (level == 0) accesses.push_back({res::kDepth, Use::Sampled});
        g.addStep({fmt::format("depth pyramid {}", level), StepKind::Compute, accesses, {"culling", "depth pyramid"},
                   [this, level](VkCommandBuffer cmd) {
                       vbgl::DepthPyramidPush p{};
                       p.width = vbgl::depthPyramidSize(width0_, level);
                       p.height = vbgl::depthPyramidSize(height0_, level);
                       p.srcWidth = level == 0 ? settings_.width : vbgl::depthPyramidSize(width0_, level - 1);
                       p.srcHeight = level == 0 ? settings_.height : vbgl::depthPyramidSize(height0_, level - 1);
                       p.srcOffset = level == 0 ? 0 : vbgl::depthPyramidOffset(width0_, height0_, level - 1);
                       p.dstOffset = vbgl::depthPyramidOffset(width0_, height0_, level);
                       p.samples = settings_.samples;
                       p.fromDepth = level == 0 ? 1 : 0;
                       bindSets(cmd, pipeline_, {scene_.sceneSet(), set_});
                       pushConstants(cmd, pipeline_, p);
                       const uint32_t n = vbgl::kDepthPyramidGroup;
                       vkCmdDispatch(cmd, (p.width + n - 1) / n, (p.height + n - 1) / n, 1);
                   }});
    }
}

void DepthPyramidPass::build(const FrameGraph& g) {
    pipeline_ = Pipeline(ctx_.device(),
                         {sceneSetBindings(),
                          {{vbgl::kBindPyramidDepth, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
                           {vbgl::kBindPyramidTexels, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}}},
                         sizeof(vbgl::DepthPyramidPush));
    pipeline_.createCompute(settings_.samples > 1 ? spv::depth_pyramid_comp_ms1 : spv::depth_pyramid_comp_ms0);
    pool_ = DescriptorPool(ctx_.device(), 1);
    set_ = pool_.allocate(pipeline_.setLayout(vbgl::kSetPass));
    DescriptorWriter(set_)
        .sampled(vbgl::kBindPyramidDepth, g.image(res::kDepth).view(), FrameGraph::layout(Use::Sampled),
                 scene_.nearestSampler())
        .storage(vbgl::kBindPyramidTexels, g.buffer(res::kDepthPyramid))
        .update(ctx_.device());
}

}  // namespace vb
