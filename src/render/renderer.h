// What every pipeline (visibility, and later G-buffer, forward, depth) offers
// the CLI, the tests and the benchmark, so they swap only the pipeline.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gpu/timer.h"
#include "render/gpu_scene.h"
#include "render/targets.h"

namespace vb {

struct FrameResult {
    std::vector<PassTime> passes;  // per pass, in submission order; "frame" is the whole frame
    double frameMs = 0;
};

// Per-pass times plus the "frame" scope's time.
FrameResult frameResult(std::vector<PassTime> passes);

// One frame of a pipeline: uploads the frame constants for `settings`,
// records `passes` inside a timed "frame" scope, submits, waits and returns
// the timings.
FrameResult timedFrame(const Context& ctx, GpuScene& scene, const FrameSettings& settings, GpuTimer& timer,
                       const std::function<void(VkCommandBuffer)>& passes);

struct ResourceInfo {
    std::string name;
    uint64_t bytes = 0;  // bytes the resource holds (width x height x samples x texel size for targets)
};

class Renderer {
public:
    virtual ~Renderer() = default;
    virtual std::string name() const = 0;
    // Records, submits and waits for one frame; returns its GPU timings.
    virtual FrameResult render() = 0;
    // Camera and animation time of the next render() (the viewer moves them every frame).
    virtual void setView(const Camera& camera, float time) = 0;
    virtual std::vector<ResourceInfo> resources() const = 0;
    // The resolved linear color, RGBA16F, one sample per pixel, in GENERAL layout.
    virtual const Image& color() const = 0;
    // Shading records per pixel (FrameSettings::shadingStats), where the
    // pipeline shades from records (visibility, gbuffer).
    virtual const Buffer* shadingCounts() const { return nullptr; }
};

// Creates a pipeline's render target from its description (render/targets.h).
Image makeTarget(const Context& ctx, const struct TargetDesc& desc, uint32_t width, uint32_t height, VkImageUsageFlags usage);

// Each pipeline's resources as ResourceInfo: its targets, then its buffers.
std::vector<ResourceInfo> targetResources(const std::vector<struct TargetDesc>& targets, uint32_t width, uint32_t height);

std::unique_ptr<Renderer> makeRenderer(PipelineKind kind, const Context& ctx, GpuScene& scene, const FrameSettings& settings);

// The sRGB encoding of a linear value in [0, 1] (clamped), as readColorRGBA8 writes it.
uint8_t linearToSrgb8(float linear);

// sRGB-encoded RGBA8 pixels of a color target, row-major, row 0 at the top.
std::vector<uint8_t> readColorRGBA8(const Context& ctx, const Image& color);

}  // namespace vb
