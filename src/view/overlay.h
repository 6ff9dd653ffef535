// The Dear ImGui overlay (Debian libimgui-dev 1.86, its GLFW and Vulkan
// backends): the viewer's settings, per-pass GPU times with rolling graphs,
// memory per render target, scene statistics and messages.
#pragma once

#include <deque>
#include <map>
#include <string>
#include <vector>

#include "render/renderer.h"
#include "view/camera_controller.h"
#include "view/swapchain.h"
#include "view/window.h"

namespace vb::view {

// The pipelines the viewer offers and the debug views (0 = the shaded picture).
const std::vector<PipelineKind>& viewPipelines();
const std::vector<std::string>& debugViewNames();  // "shaded", then render/visibility/readback.h's views
const std::vector<float>& resolutionScales();

// What the user chose; keys and the overlay edit it, the viewer applies it.
struct ViewSettings {
    size_t pipeline = 0;  // into viewPipelines()
    uint32_t samples = 1;
    size_t shading = 0;   // into allShadingStrategies() (the visibility pipeline's)
    size_t transparency = 0;  // into transparencyNames(); pipelines without the method draw sorted
    size_t scale = 3;     // into resolutionScales() (1.0)
    size_t debugView = 0; // into debugViewNames()
    CameraMode cameraMode = CameraMode::Fly;
    bool vsync = false;
    bool overlay = true;
    bool operator==(const ViewSettings&) const = default;
};

// Per-pass GPU times of the last frames, for the numbers and the graphs.
class TimeHistory {
public:
    static constexpr size_t kFrames = 240;
    void add(const FrameResult& frame, double cpuMs);
    const std::deque<float>& of(const std::string& pass) const;
    double average(const std::string& pass, size_t frames = 30) const;
    const std::vector<PassTime>& last() const { return last_; }
    void clear();

private:
    std::map<std::string, std::deque<float>> ms_;
    std::vector<PassTime> last_;
};

// What the overlay shows.
struct ViewStatus {
    std::string device, presentMode, swapFormat, sceneName, cameraFile;
    uint32_t windowWidth = 0, windowHeight = 0, renderWidth = 0, renderHeight = 0;
    std::vector<uint32_t> supportedSamples;
    const TimeHistory* times = nullptr;
    std::vector<ResourceInfo> targets;
    uint64_t sceneBytes = 0;
    SceneStats stats;
    Camera camera;
    float cameraSpeed = 0;
    std::string busy;                // e.g. "compiling gbuffer pipelines...", shown the frame before the stall
    std::string reloadError;         // the shader compiler's output of a failed R
    std::vector<std::string> log;    // recent events, newest last
    uint32_t validationErrors = 0;
};

class Overlay {
public:
    Overlay(const Context& ctx, Window& window, const Swapchain& swapchain);
    ~Overlay();
    Overlay(const Overlay&) = delete;
    Overlay& operator=(const Overlay&) = delete;

    void swapchainRebuilt(const Swapchain& swapchain);
    bool wantsMouse() const;
    // Builds this frame's widgets; edits `settings`. Returns true when the user asked to reload shaders.
    bool build(ViewSettings& settings, const ViewStatus& status, const ScriptedMouse& mouse);
    void record(VkCommandBuffer cmd);  // inside the swapchain's overlay render pass

private:
    const Context& ctx_;
    VkDescriptorPool pool_ = VK_NULL_HANDLE;
    bool shown_ = true;
};

}  // namespace vb::view
