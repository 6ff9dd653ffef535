#include "view/viewer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <GLFW/glfw3.h>
#include <fmt/core.h>
#include <fmt/format.h>

#include "core/image_io.h"
#include "render/visibility/readback.h"
#include "scene/load.h"
#include "scene/scene_io.h"
#include "view/overlay.h"
#include "view/presenter.h"
#include "view/renderer_cache.h"
#include "view/script.h"
#include "view/shader_reload.h"
#include "view/swapchain.h"
#include "view/window.h"

namespace vb::view {

namespace {

using Clock = std::chrono::steady_clock;

size_t indexOf(const std::vector<std::string>& names, const std::string& name, const char* what) {
    auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
        std::string list;
        for (auto& n : names) list += (list.empty() ? "" : ", ") + n;
        throw Error(fmt::format("unknown {} '{}' ({})", what, name, list));
    }
    return size_t(it - names.begin());
}

// The first free `<dir>/<stem>-NNNN<ext>`.
std::string freshPath(const std::string& dir, const std::string& stem, const std::string& ext) {
    for (int i = 1;; ++i) {
        std::filesystem::path p = std::filesystem::path(dir) / fmt::format("{}-{:04}{}", stem, i, ext);
        if (!std::filesystem::exists(p)) return p.string();
    }
}

const char* formatName(VkFormat f) {
    switch (f) {
        case VK_FORMAT_B8G8R8A8_SRGB: return "B8G8R8A8_SRGB";
        case VK_FORMAT_R8G8B8A8_SRGB: return "R8G8B8A8_SRGB";
        case VK_FORMAT_B8G8R8A8_UNORM: return "B8G8R8A8_UNORM";
        case VK_FORMAT_R8G8B8A8_UNORM: return "R8G8B8A8_UNORM";
        default: return "other format";
    }
}

// Everything one viewer run holds; members in construction order (the window
// outlives the device, the device outlives everything drawn with it).
class Viewer {
public:
    Viewer(ContextOptions base, const ViewerOptions& o, std::vector<ScriptEvent> script);
    int run();

private:
    RendererKey wantedKey() const;
    FrameSettings frameSettings(const RendererKey& key) const;
    void applyScript();
    void handleKeys();
    void reconcileSettings();
    bool ensureRenderer();  // false while the frame only shows the "compiling" message
    void reloadShaders();
    void screenshot(const Rgba8Image& debugPixels);
    void saveCamera();
    void note(const std::string& line);

    const ViewerOptions o_;
    std::vector<ScriptEvent> script_;
    size_t scriptNext_ = 0;
    Scene scene_;
    Window window_;
    Context ctx_;
    GpuScene gpuScene_;
    Swapchain swapchain_;
    Presenter presenter_;
    Overlay overlay_;
    CameraController camera_;
    RendererCache cache_{4};
    Renderer* renderer_ = nullptr;
    RendererKey rendererKey_;
    ViewSettings settings_, applied_;
    ViewStatus status_;
    TimeHistory times_;
    std::string reloadCommand_;
    uint64_t frame_ = 0;
    bool rebuild_ = false, paused_ = false;
    bool wantScreenshot_ = false, wantCapture_ = false, wantCamera_ = false;
    // Work that stalls (pipeline compiles, shader builds) shows its message one frame first.
    bool reloadPending_ = false, reloadShown_ = false;
    bool createShown_ = false;
    RendererKey createKey_;
};

ContextOptions withWindow(ContextOptions o, Window& window) {
    o.instanceExtensions = Window::requiredInstanceExtensions();
    o.deviceExtensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
    o.createSurface = [&window](VkInstance instance) { return window.createSurface(instance); };
    return o;
}

Viewer::Viewer(ContextOptions base, const ViewerOptions& o, std::vector<ScriptEvent> script)
    : o_(o),
      script_(std::move(script)),
      scene_(loadScene(o.scene, {.meshProcessing = o.meshProcessing, .reportWarnings = true})),
      window_(o.width, o.height, "visbuf view: " + o.scene),
      ctx_(withWindow(std::move(base), window_)),
      gpuScene_(ctx_, scene_),
      swapchain_(ctx_, o.vsync, o.surfaceFormat == "unorm" ? SurfaceFormatChoice::Unorm : SurfaceFormatChoice::Srgb),
      presenter_(ctx_, swapchain_),
      overlay_(ctx_, window_, swapchain_),
      camera_(o.camera.empty() ? scene_.camera : readCameraFile(o.camera)) {
    ctx_.requireSamples(o.samples);
    std::vector<std::string> pipes;
    for (PipelineKind k : viewPipelines()) pipes.push_back(pipelineName(k));
    settings_.pipeline = indexOf(pipes, o.pipeline, "pipeline");
    settings_.samples = o.samples;
    settings_.shading = indexOf(shadingNames(),
                                o.shading.empty() ? shadingName(defaultShading(ctx_.info(), o.samples, o.width, o.height)) : o.shading,
                                "shading strategy");
    settings_.transparency = indexOf(transparencyNames(), o.transparency, "transparency method");
    auto sc = std::find(resolutionScales().begin(), resolutionScales().end(), o.scale);
    settings_.scale = size_t(sc - resolutionScales().begin());
    settings_.debugView = indexOf(debugViewNames(), o.debugView, "debug view");
    if (settings_.debugView != 0) settings_.pipeline = 0;  // debug views read the visibility buffer
    settings_.vsync = o.vsync;
    settings_.overlay = !o.hideOverlay;
    applied_ = settings_;
    reloadCommand_ = o.reloadCommand == "default" ? defaultShaderBuildCommand() : o.reloadCommand;

    status_.device = fmt::format("{} ({})", ctx_.info().name, ctx_.info().typeName);
    status_.sceneName = scene_.name;
    status_.supportedSamples = ctx_.info().supportedSampleCounts();
    status_.stats = gpuScene_.stats();
    for (auto& [name, bytes] : gpuScene_.resourceBytes()) status_.sceneBytes += bytes;
    status_.swapFormat = formatName(swapchain_.format());
    status_.times = &times_;
    rebuild_ = true;
}

void Viewer::note(const std::string& line) {
    fmt::print("{}\n", line);
    std::fflush(stdout);
    status_.log.push_back(line);
    if (status_.log.size() > 8) status_.log.erase(status_.log.begin());
}

RendererKey Viewer::wantedKey() const {
    const VkExtent2D e = swapchain_.extent();
    const float s = resolutionScales()[settings_.scale];
    RendererKey k;
    k.pipeline = viewPipelines()[settings_.pipeline];
    k.samples = settings_.samples;
    k.shading = allShadingStrategies()[settings_.shading];
    // A method the pipeline lacks (oit outside the visibility pipeline) draws sorted.
    k.transparency = parseTransparency(transparencyNames()[settings_.transparency]);
    if (!pipelineHasTransparency(k.pipeline, k.transparency)) k.transparency = TransparencyMethod::Sorted;
    k.width = std::max(1u, uint32_t(std::lround(double(e.width) * s)));
    k.height = std::max(1u, uint32_t(std::lround(double(e.height) * s)));
    k.shadingStats = debugViewNames()[settings_.debugView] == "samples";
    return k;
}

FrameSettings Viewer::frameSettings(const RendererKey& k) const {
    FrameSettings fs;
    fs.width = k.width;
    fs.height = k.height;
    fs.samples = k.samples;
    fs.shading = k.shading;
    fs.transparency = k.transparency;
    fs.time = o_.time;
    fs.camera = camera_.camera();
    fs.shadingStats = k.shadingStats;
    fs.tessLevel = o_.tessLevel;
    fs.tessEdgePixels = o_.tessEdgePixels;
    fs.culling = o_.culling.empty() ? defaultCulling(ctx_.info()) : parseCulling(o_.culling);
    fs.raster = parseRaster(o_.raster);
    return fs;
}

void Viewer::applyScript() {
    for (; scriptNext_ < script_.size() && script_[scriptNext_].frame <= frame_; ++scriptNext_) {
        const ScriptEvent& e = script_[scriptNext_];
        using T = ScriptEvent::Type;
        switch (e.type) {
            case T::Key:
                window_.onKey(e.key, GLFW_PRESS, e.mods);
                window_.onKey(e.key, GLFW_RELEASE, e.mods);
                break;
            case T::Press: window_.onKey(e.key, GLFW_PRESS, 0); break;
            case T::Release: window_.onKey(e.key, GLFW_RELEASE, 0); break;
            case T::Mouse: window_.onCursor(e.x, e.y, true); break;
            case T::Button: window_.onButton(e.button, e.down, true); break;
            case T::Scroll: window_.onScroll(e.y, true); break;
            case T::Resize:
                window_.setSize(uint32_t(e.x), uint32_t(e.y));
                note(fmt::format("script: resize window to {}x{}", uint32_t(e.x), uint32_t(e.y)));
                break;
            case T::Iconify: window_.iconify(); note("script: iconify"); break;
            case T::Restore: window_.restore(); note("script: restore"); break;
            case T::Quit: window_.requestClose(); break;
        }
    }
}

void Viewer::handleKeys() {
    for (const KeyPress& k : window_.takeKeyPresses()) {
        switch (k.key) {
            case GLFW_KEY_F1: settings_.overlay = !settings_.overlay; break;
            case GLFW_KEY_F2:
                settings_.pipeline = (settings_.pipeline + 1) % viewPipelines().size();
                break;
            case GLFW_KEY_F3: {
                const auto& s = status_.supportedSamples;
                auto it = std::find(s.begin(), s.end(), settings_.samples);
                settings_.samples = (it == s.end() || it + 1 == s.end()) ? s.front() : *(it + 1);
                break;
            }
            case GLFW_KEY_F4: settings_.debugView = (settings_.debugView + 1) % debugViewNames().size(); break;
            case GLFW_KEY_F5: settings_.scale = (settings_.scale + 1) % resolutionScales().size(); break;
            case GLFW_KEY_F12:
                if (k.mods & GLFW_MOD_SHIFT) wantCapture_ = true;
                else wantScreenshot_ = true;
                break;
            case GLFW_KEY_C: wantCamera_ = true; break;
            case GLFW_KEY_R: reloadPending_ = true; break;
            case GLFW_KEY_O:
                settings_.cameraMode = settings_.cameraMode == CameraMode::Fly ? CameraMode::Orbit : CameraMode::Fly;
                break;
            case GLFW_KEY_ESCAPE: window_.requestClose(); break;
            default: break;
        }
    }
}

// Debug views read the visibility buffer: choosing one selects that pipeline,
// choosing another pipeline returns to the shaded picture.
void Viewer::reconcileSettings() {
    if (settings_.debugView != applied_.debugView && settings_.debugView != 0) settings_.pipeline = 0;
    else if (settings_.pipeline != applied_.pipeline && settings_.pipeline != 0) settings_.debugView = 0;
    if (settings_.cameraMode != applied_.cameraMode) {
        camera_.setMode(settings_.cameraMode);
        note(fmt::format("camera: {}", cameraModeName(settings_.cameraMode)));
    }
    if (settings_.vsync != applied_.vsync) {
        swapchain_.setVsync(settings_.vsync);
        rebuild_ = true;
    }
    // These apply at once; pipeline, samples, scale and view once their renderer exists.
    applied_.cameraMode = settings_.cameraMode;
    applied_.vsync = settings_.vsync;
    applied_.overlay = settings_.overlay;
}

bool Viewer::ensureRenderer() {
    const RendererKey want = wantedKey();
    if (renderer_ && want == rendererKey_) return true;
    auto describe = [this](const RendererKey& k) {
        return fmt::format("{}, {} spp, {}x{}{}{}{}", pipelineName(k.pipeline), k.samples, k.width, k.height,
                           k.pipeline == PipelineKind::Visibility ? ", " + shadingName(k.shading) + " shading" : "",
                           gpuScene_.hasTransparency() ? ", " + transparencyName(k.transparency) + " transparency" : "",
                           k.shadingStats ? ", shading statistics" : "");
    };
    if (Renderer* cached = cache_.find(want)) {
        renderer_ = cached;
        rendererKey_ = want;
        note("pipeline: " + describe(want));
        return true;
    }
    // Not built yet: this frame shows the message (over the previous picture), the next one compiles.
    if (renderer_ && !(createShown_ && createKey_ == want)) {
        createShown_ = true;
        createKey_ = want;
        status_.busy = "compiling " + describe(want) + " ...";
        note(status_.busy);
        return false;
    }
    createShown_ = false;
    status_.busy.clear();
    const FrameSettings fs = frameSettings(want);
    try {
        auto t0 = Clock::now();
        auto r = makeRenderer(want.pipeline, ctx_, gpuScene_, fs);
        renderer_ = cache_.insert(want, std::move(r));
        rendererKey_ = want;
        cache_.keepOnly(want.width, want.height);  // targets at another size are not needed again soon
        note(fmt::format("pipeline: {} (built in {:.2f} s)", describe(want),
                         std::chrono::duration<double>(Clock::now() - t0).count()));
    } catch (const Error& e) {
        if (!renderer_) throw;  // nothing to fall back to
        note(fmt::format("cannot build {}: {}", describe(want), e.what()));
        settings_ = applied_;  // back to what works
    }
    return true;
}

void Viewer::reloadShaders() {
    if (!reloadShown_) {  // one frame with the message first
        reloadShown_ = true;
        status_.busy = reloadCommand_.empty() ? "re-reading shaders ..." : "rebuilding shaders: " + reloadCommand_;
        return;
    }
    reloadPending_ = reloadShown_ = false;
    status_.busy.clear();
    if (!reloadCommand_.empty()) {
        CommandResult r = runCommand(reloadCommand_);
        if (r.status != 0) {
            status_.reloadError = r.output.empty() ? fmt::format("'{}' failed with status {}", reloadCommand_, r.status)
                                                   : r.output;
            note(fmt::format("shader reload failed (status {}); keeping the last good pipelines", r.status));
            return;
        }
    }
    // Build the new renderer before dropping anything, so a bad shader keeps the old one.
    const RendererKey want = rendererKey_;
    const FrameSettings fs = frameSettings(want);
    try {
        auto fresh = makeRenderer(want.pipeline, ctx_, gpuScene_, fs);
        cache_.clear();  // the others hold the old shaders
        renderer_ = cache_.insert(want, std::move(fresh));
        status_.reloadError.clear();
        note("shaders reloaded");
    } catch (const Error& e) {
        status_.reloadError = e.what();
        note(fmt::format("shader reload failed: {}; keeping the last good pipelines", e.what()));
    }
}

// The displayed picture without the overlay, at the render resolution: for
// the shaded view the same pixels `visbuf render` writes.
void Viewer::screenshot(const Rgba8Image& debugPixels) {
    Rgba8Image img = debugPixels;
    const std::string& view = debugViewNames()[applied_.debugView];
    if (view == "shaded") img = {rendererKey_.width, rendererKey_.height, readColorRGBA8(ctx_, renderer_->color())};
    std::string path = freshPath(o_.outDir, "visbuf", ".png");
    writePng(path, img);
    note(fmt::format("screenshot: {} ({}, {} spp, {}x{}, view {})", path, pipelineName(rendererKey_.pipeline),
                     rendererKey_.samples, img.width, img.height, view));
}

void Viewer::saveCamera() {
    std::string path = freshPath(o_.outDir, "visbuf-camera", ".json");
    writeCameraFile(path, camera_.camera());
    status_.cameraFile = path;
    note("camera: " + path);
}

int Viewer::run() {
    auto last = Clock::now();
    const bool scripted = !script_.empty();
    for (;; ++frame_) {
        glfwPollEvents();
        applyScript();
        if (window_.shouldClose()) break;
        if (o_.frames && frame_ >= o_.frames) break;

        // Minimised (or no area): render nothing, wait for events.
        uint32_t fw = 0, fh = 0;
        window_.framebufferSize(fw, fh);
        if (fw == 0 || fh == 0 || window_.iconified()) {
            if (!paused_) note("paused: the window is minimised or has no area");
            paused_ = true;
            // A script keeps its clock running; a user's pause sleeps until an event.
            if (scripted) glfwWaitEventsTimeout(kScriptFrameSeconds);
            else glfwWaitEvents();
            continue;
        }
        if (paused_) {
            note("resumed");
            paused_ = false;
            rebuild_ = true;
        }
        const VkExtent2D e = swapchain_.extent();
        if (rebuild_ || e.width != fw || e.height != fh) {
            if (!swapchain_.rebuild(fw, fh)) {
                glfwWaitEventsTimeout(kScriptFrameSeconds);
                continue;
            }
            overlay_.swapchainRebuilt(swapchain_);
            // The old renderer shows one more (scaled) frame with the "compiling" message.
            if (swapchain_.extent().width != e.width || swapchain_.extent().height != e.height) {
                note(fmt::format("swapchain: {}x{}, {}, {}", swapchain_.extent().width, swapchain_.extent().height,
                                 presentModeName(swapchain_.presentMode()), formatName(swapchain_.format())));
            }
            rebuild_ = false;
        }

        handleKeys();
        reconcileSettings();
        auto now = Clock::now();
        double dt = scripted ? kScriptFrameSeconds : std::min(std::chrono::duration<double>(now - last).count(), 0.1);
        double cpuMs = std::chrono::duration<double, std::milli>(now - last).count();
        last = now;
        camera_.update(window_.takeCameraInput(), dt);

        bool ready = ensureRenderer();
        if (ready) applied_ = settings_;
        if (reloadPending_ && renderer_) reloadShaders();
        renderer_->setView(camera_.camera(), o_.time);
        FrameResult result = renderer_->render();
        if (ready) times_.add(result, cpuMs);

        const std::string& view = debugViewNames()[applied_.debugView];
        Rgba8Image debugPixels;
        if (view != "shaded")
            debugPixels = renderDebugView(readFrame(ctx_, *renderer_), parseDebugView(view));
        if (wantCamera_) saveCamera();
        if (wantScreenshot_) screenshot(debugPixels);
        wantCamera_ = wantScreenshot_ = false;

        status_.windowWidth = swapchain_.extent().width;
        status_.windowHeight = swapchain_.extent().height;
        status_.renderWidth = rendererKey_.width;
        status_.renderHeight = rendererKey_.height;
        status_.presentMode = presentModeName(swapchain_.presentMode());
        status_.targets = renderer_->resources();
        status_.camera = camera_.camera();
        status_.cameraSpeed = camera_.speed();
        status_.validationErrors = ctx_.validationErrors();
        if (overlay_.build(settings_, status_, window_.scriptedMouse())) reloadPending_ = true;
        window_.setUiWantsMouse(overlay_.wantsMouse());

        Presenter::Source src;
        if (view != "shaded") src.pixels = &debugPixels;
        else src.color = &renderer_->color();
        Rgba8Image capture;
        PresentStatus ps = presenter_.present(src, [&](VkCommandBuffer cmd) { overlay_.record(cmd); },
                                              wantCapture_ ? &capture : nullptr);
        if (wantCapture_) {
            std::string path = freshPath(o_.outDir, "visbuf-window", ".png");
            writePng(path, capture);
            note(fmt::format("window capture: {} ({}x{}, {})", path, capture.width, capture.height,
                             applied_.overlay ? "with overlay" : "without overlay"));
            wantCapture_ = false;
        }
        if (ps == PresentStatus::Rebuild) {
            note("swapchain out of date or suboptimal: rebuilding");
            rebuild_ = true;
        }
    }
    vkDeviceWaitIdle(ctx_.device());
    note(fmt::format("exit after {} frames", frame_));
    if (ctx_.validationErrors() > 0) {
        fmt::print(stderr, "visbuf: error: {} Vulkan validation errors\n", ctx_.validationErrors());
        return 1;
    }
    return 0;
}

}  // namespace

int runViewer(ContextOptions base, const ViewerOptions& o) {
    // Everything that can be checked without a window first: bad input exits 2 before any display is needed.
    std::vector<ScriptEvent> script = o.script.empty() ? std::vector<ScriptEvent>{} : readScript(o.script);
    if (std::find(resolutionScales().begin(), resolutionScales().end(), o.scale) == resolutionScales().end())
        throw Error(fmt::format("--scale {}: must be one of 0.25, 0.5, 0.75, 1, 1.5, 2", o.scale));
    indexOf(debugViewNames(), o.debugView, "debug view");
    if (!o.camera.empty()) readCameraFile(o.camera);
    std::error_code ec;
    if (!std::filesystem::is_directory(o.outDir, ec))
        throw Error(fmt::format("--out-dir {}: not a directory", o.outDir));
    // As in the GPU tests: synchronization validation on request (hazards are errors).
    if (base.validation && std::getenv("VISBUF_SYNC_VALIDATION")) base.syncValidation = true;
    Viewer viewer(std::move(base), o, std::move(script));
    return viewer.run();
}

}  // namespace vb::view
