// What every pipeline (visibility, G-buffer, forward, depth) offers the CLI,
// the tests, the benchmark and the viewer, so they swap only the pipeline.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gpu/timer.h"
#include "render/frame_graph.h"
#include "render/gpu_scene.h"
#include "render/resource_names.h"
#include "render/targets.h"

namespace vb {

struct FrameResult {
    std::vector<PassTime> passes;  // per pass, in submission order; "frame" is the whole frame
    double frameMs = 0;
};

struct ResourceInfo {
    std::string name;
    uint64_t bytes = 0;  // bytes the resource holds (width x height x samples x texel size for targets)
};

// What a pipeline is: its render targets (created in the graph under their
// names) and its passes, in order (render/pipelines.cpp lists the built-in ones).
struct PipelineDesc {
    std::string name;
    std::vector<TargetDesc> targets;
    std::vector<std::unique_ptr<Pass>> passes;
};

// A pipeline ready to render: the frame graph of its passes. Every pipeline
// (visibility, gbuffer, forward, depth, or one a test assembles) is one.
class Renderer {
public:
    Renderer(const Context& ctx, GpuScene& scene, const FrameSettings& settings, PipelineDesc desc);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    const std::string& name() const { return name_; }
    // Records, submits and waits for one frame; returns its GPU timings.
    FrameResult render();
    // One frame inside a pipeline-statistics query: the primitives that
    // reached clipping, i.e. the triangles rasterization saw after
    // tessellation. Throws where the device lacks pipelineStatisticsQuery.
    uint64_t renderCountingPrimitives();
    // Camera and animation time of the next render() (the viewer moves them every frame).
    void setView(const Camera& camera, float time) { settings_.camera = camera, settings_.time = time; }
    // Stochastic transparency: which samples the next render()'s transparent fragments cover.
    void setTransparencySeed(uint32_t seed) { settings_.transparencySeed = seed; }
    // Every target and buffer of the frame graph.
    std::vector<ResourceInfo> resources() const;
    // The resolved linear color, RGBA16F, one sample per pixel, in GENERAL
    // layout after render(). Throws for a pipeline without one (depth).
    const Image& color() const;
    // Shading records per pixel (FrameSettings::shadingStats), where the
    // pipeline shades from records (visibility, gbuffer); else null.
    const Buffer* shadingCounts() const { return graph_.findBuffer(res::kShadingCounts); }
    // The last frame's cluster culling counts (vbgl::CullStats) where culling is on; else null.
    const Buffer* cullStats() const { return graph_.findBuffer(res::kCullStats); }
    // The visibility buffer, in SHADER_READ_ONLY_OPTIMAL after render(); null without one.
    const Image* visibilityIds() const { return graph_.findImage(res::kVisibilityIds); }
    const FrameGraph& graph() const { return graph_; }
    const FrameSettings& settings() const { return settings_; }
    const GpuScene& scene() const { return scene_; }

private:
    const Context& ctx_;
    GpuScene& scene_;
    FrameSettings settings_;
    std::string name_;
    std::vector<std::unique_ptr<Pass>> passes_;
    FrameGraph graph_;
    std::unique_ptr<GpuTimer> timer_;
};

// The built-in pipelines (render/pipelines.cpp).
PipelineDesc pipelineDesc(PipelineKind kind, const Context& ctx, GpuScene& scene, const FrameSettings& settings);
std::unique_ptr<Renderer> makeRenderer(PipelineKind kind, const Context& ctx, GpuScene& scene, const FrameSettings& settings);

// Triangles the depth prepass rasterizes (generated ones for patches), by
// a pipeline-statistics query (Renderer::renderCountingPrimitives).
uint64_t countRasterizedTriangles(const Context& ctx, GpuScene& scene, const FrameSettings& settings);

// The depth buffer after render() of a 1-sample pipeline made with
// FrameSettings::depthReadback, row-major, row 0 at the top (tests: decoded
// visibility samples against it).
std::vector<float> readDepth(const Context& ctx, const Renderer& pipeline);

// The sRGB encoding of a linear value in [0, 1] (clamped), as readColorRGBA8 writes it.
uint8_t linearToSrgb8(float linear);

// sRGB-encoded RGBA8 pixels of a color target, row-major, row 0 at the top.
std::vector<uint8_t> readColorRGBA8(const Context& ctx, const Image& color);

}  // namespace vb
