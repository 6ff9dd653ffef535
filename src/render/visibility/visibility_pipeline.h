// The paper's pipeline (Figure 2, bottom): visibility pass, light lists,
// worklist pass, per-material shading pass.
#pragma once

#include <memory>

#include "render/common/light_cull_pass.h"
#include "render/renderer.h"
#include "render/visibility/passes.h"

namespace vb {

class VisibilityPipeline : public Renderer {
public:
    VisibilityPipeline(const Context& ctx, GpuScene& scene, const FrameSettings& settings);
    ~VisibilityPipeline() override;

    std::string name() const override { return "visibility"; }
    FrameResult render() override;
    void setView(const Camera& camera, float time) override { settings_.camera = camera; settings_.time = time; }
    std::vector<ResourceInfo> resources() const override;
    const Image& color() const override { return targets_.color; }
    const Buffer* shadingCounts() const override { return &shading_->shadingCounts(); }

    // Read-backs for tests, --dump-ids and the debug views (after render()).
    std::vector<uint32_t> readRawIds();  // samples x (1 or 2) words, pixel-major, sample-major
    const VisibilityTargets& targets() const { return targets_; }
    const WorklistPass& worklist() const { return *worklist_; }
    const ShadingPass& shading() const { return *shading_; }
    const LightCullPass& lightCull() const { return *lights_; }
    const FrameSettings& settings() const { return settings_; }
    const GpuScene& scene() const { return scene_; }

private:
    const Context& ctx_;
    GpuScene& scene_;
    FrameSettings settings_;
    VisibilityTargets targets_;
    std::unique_ptr<VisibilityPass> visibility_;
    std::unique_ptr<LightCullPass> lights_;
    std::unique_ptr<WorklistPass> worklist_;
    std::unique_ptr<ShadingPass> shading_;
    GpuTimer timer_;
};

}  // namespace vb
