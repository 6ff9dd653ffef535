// The compute rasterizer for the visibility pass (--raster compute|hybrid;
// compute_raster.comp.glsl says how it follows the hardware's rules). The
// culling pass lists the clusters it draws per phase; this pass clears its
// 64-bit-per-sample buffer ("compute raster samples") at the frame's start,
// rasterizes each phase's list into it after that phase's hardware draws,
// and merges it into "depth" and "visibility IDs"
// (compute_raster_merge.frag.glsl), so every later pass (the depth
// pyramid, light lists, worklist, shading) reads one visibility buffer.
// Only a visibility buffer can do this: its sample is a depth and a 32-bit
// ID, which one 64-bit atomic writes.
#pragma once

#include "render/scene_pass.h"

namespace vb {

class ComputeRasterPass : public RasterScenePass {
public:
    ComputeRasterPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings);
    void declarePhase(FrameGraph& graph, ClusterPhase phase) override;
    void build(const FrameGraph& graph) override;

private:
    Pipeline raster_, merge_;  // compute_raster.comp.glsl, compute_raster_merge.frag.glsl
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace vb
