// Shared fixture of the GPU tests: a Vulkan context on the default device
// (lavapipe here) under the Khronos validation layer. Every test fails on any
// validation error it caused.
#pragma once

#include <map>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "gpu/context.h"
#include "render/gpu_scene.h"
#include "render/visibility/readback.h"
#include "render/visibility/visibility_pipeline.h"
#include "scene/procedural.h"

namespace vb::test {

inline Context& gpu() {
    static std::unique_ptr<Context> ctx = [] {
        ContextOptions o;
        o.validation = true;
        o.syncValidation = std::getenv("VISBUF_SYNC_VALIDATION") != nullptr;
        if (const char* d = std::getenv("VISBUF_TEST_DEVICE")) o.device = d;
        return std::make_unique<Context>(o);
    }();
    return *ctx;
}

// Procedural scenes are generated once per test process.
inline const Scene& paperScene(const std::string& name) {
    static std::map<std::string, std::unique_ptr<Scene>> cache;
    auto& s = cache[name];
    if (!s) s = std::make_unique<Scene>(makeProceduralScene(name));
    return *s;
}

class GpuTest : public ::testing::Test {
protected:
    void SetUp() override { errorsBefore_ = gpu().validationErrors(); }
    void TearDown() override {
        EXPECT_EQ(gpu().validationErrors(), errorsBefore_) << "Vulkan validation errors (see stderr)";
    }
    bool supports(uint32_t samples) const { return gpu().info().supportsSamples(samples); }

private:
    uint32_t errorsBefore_ = 0;
};

// Renders one frame of the visibility pipeline and reads everything back.
struct RenderedFrame {
    std::unique_ptr<GpuScene> scene;
    std::unique_ptr<VisibilityPipeline> pipeline;
    FrameReadback readback;
    std::vector<uint8_t> color;  // sRGB RGBA8
};

inline RenderedFrame renderVisibility(const Scene& scene, FrameSettings s) {
    RenderedFrame f;
    f.scene = std::make_unique<GpuScene>(gpu(), scene);
    f.pipeline = std::make_unique<VisibilityPipeline>(gpu(), *f.scene, s);
    f.pipeline->render();
    f.readback = readFrame(gpu(), *f.pipeline);
    f.color = readColorRGBA8(gpu(), f.pipeline->color());
    return f;
}

inline FrameSettings smallFrame(const Scene& scene, uint32_t samples, uint32_t w = 320, uint32_t h = 180) {
    FrameSettings s;
    s.width = w;
    s.height = h;
    s.samples = samples;
    s.camera = scene.camera;
    s.shadingStats = true;
    return s;
}

}  // namespace vb::test
