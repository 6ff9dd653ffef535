// The three passes of the visibility-buffer pipeline (paper §2, §3.2, Figure 2).
#pragma once

#include <map>
#include <tuple>

#include "gpu/timer.h"
#include "render/gpu_scene.h"

namespace vb {

// Render targets of the visibility pipeline for one resolution and sample count.
struct VisibilityTargets {
    Image depth;  // D32, multisampled
    Image ids;    // R32_UINT (or R32G32_UINT for 64-bit IDs), multisampled
    Image color;  // RGBA16F, one sample: 8 bytes per pixel as in Figure 2
    uint32_t tilesX = 0, tilesY = 0;
};

// Visibility pass: depth and one ID per sample, nothing else. Without an ID
// target it is the depth-only pass (the forward pipeline's z-prepass and the
// "depth" pipeline, the lower bound the paper compares it to).
class VisibilityPass {
public:
    VisibilityPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings, const Image& depth,
                   const Image* ids);
    // Leaves depth (and ids) in SHADER_READ_ONLY_OPTIMAL.
    void record(VkCommandBuffer cmd, GpuTimer& timer);

private:
    const GpuScene& scene_;
    const Image& depth_;
    const Image* ids_;
    FrameSettings settings_;
    Pipeline pipeline_;
    // Alpha-tested materials: their own pipeline with the material texture (set 2).
    Pipeline masked_;
    DescriptorPool pool_;
    VkDescriptorSet emptySet_ = VK_NULL_HANDLE;
};

// Worklist pass: (tile, material) records, then the counting sort into one
// packed tile list with per-material offsets and indirect dispatch arguments.
class WorklistPass {
public:
    WorklistPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings, const VisibilityTargets& t);
    void record(VkCommandBuffer cmd, GpuTimer& timer);

    const Buffer& work() const { return work_; }  // WorklistHeader + MaterialWork[materials]
    const Buffer& records() const { return records_; }
    const Buffer& tileList() const { return tileList_; }
    const Buffer& dispatchArgs() const { return dispatchArgs_; }
    uint32_t recordCapacity() const { return capacity_; }

private:
    const GpuScene& scene_;
    const VisibilityTargets& targets_;
    uint32_t capacity_ = 0;
    uint32_t maxGroupsX_ = 65535;
    Buffer work_, records_, tileList_, dispatchArgs_;
    Pipeline build_, sort_;
    DescriptorPool pool_;
    VkDescriptorSet buildSet_ = VK_NULL_HANDLE, sortSet_ = VK_NULL_HANDLE;
};

// Shading pass: one indirect dispatch per material over its tiles (Figure 3),
// with §3.3's unique-sample anti-aliasing.
class ShadingPass {
public:
    ShadingPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings, const VisibilityTargets& t,
                const WorklistPass& worklist, const Buffer& tileLights);
    // Clears color to the background, then shades; color ends in GENERAL.
    void record(VkCommandBuffer cmd, GpuTimer& timer);

    const Buffer& shadingCounts() const { return counts_; }  // uint per pixel (FrameSettings::shadingStats)
    const Buffer& barycentrics() const { return barycentrics_; }  // vec2 per pixel (FrameSettings::barycentrics)

private:
    const GpuScene& scene_;
    const VisibilityTargets& targets_;
    const WorklistPass& worklist_;
    FrameSettings settings_;
    Buffer counts_, barycentrics_;
    // One pipeline per (surface shader, vertex shader): the kernel of a material.
    std::map<std::tuple<uint32_t, uint32_t>, Pipeline> kernels_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace vb
