// `visbuf view`: the interactive viewer's loop. Per frame: input (window and
// script), camera, the chosen pipeline's frame (Renderer::render waits for
// it), the picture and the overlay onto the swapchain, present.
#pragma once

#include <cstdint>
#include <string>

#include "gpu/context.h"

namespace vb::view {

struct ViewerOptions {
    std::string scene = "spheres";
    std::string pipeline = "visibility";
    uint32_t samples = 1, width = 1280, height = 720;
    std::string shading;              // the visibility pipeline's strategy; empty: the default
    std::string transparency = "sorted";  // the transparency method (render/transparency.h)
    float scale = 1.0f;               // one of resolutionScales()
    std::string debugView = "shaded";
    std::string camera;               // camera JSON (scene_io.h); empty: the scene's
    std::string script;               // --script FILE (view/script.h)
    std::string outDir = ".";         // screenshots and saved cameras
    uint64_t frames = 0;              // exit after this many frames; 0: until the window closes
    bool vsync = false;
    bool hideOverlay = false;
    std::string surfaceFormat = "srgb";  // srgb | unorm: which swapchain format to prefer
    std::string reloadCommand;        // R's shader build; "default": defaultShaderBuildCommand()
    float time = 0;                   // animation time
    bool meshProcessing = true;       // scene files: weld and reorder meshes (scene/load.h)
    uint32_t tessLevel = 8;           // patches: FrameSettings::tessLevel
    float tessEdgePixels = 0.0f;      // patches: > 0, adaptive levels (FrameSettings::tessEdgePixels)
    std::string culling;              // FrameSettings::culling; empty: defaultCulling
    std::string raster = "hardware";  // FrameSettings::raster
};

// `base`: device, validation, robustness (app/commands.h contextOptions).
// Returns the exit status: 0, or 1 after validation errors.
int runViewer(ContextOptions base, const ViewerOptions& options);

}  // namespace vb::view
