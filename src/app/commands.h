// The visbuf command-line program: one function per subcommand.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "gpu/context.h"
#include "render/culling.h"
#include "render/shading_strategy.h"
#include "render/transparency.h"
#include "render/targets.h"
#include "scene/scene.h"
#include "view/viewer.h"

namespace vb {
struct OitReadback;
class Renderer;
}

namespace vb::app {

struct CommonOptions {
    std::string device;
    bool validate = false;
    bool robust = false;
    float time = 0;
    bool meshProcessing = true;  // --mesh-processing on|off (scene files only; scene/load.h)
    std::string commandLine;
};

struct RenderOptions {
    std::string scene = "warehouse";
    std::string pipeline = "visibility";
    uint32_t samples = 1, width = 1920, height = 1080;
    std::string out, camera, view, dumpIds, stats;
    std::string shading;  // empty: defaultShading()
    std::string transparency = "sorted";
    float oitNodesPerPixel = 4.0f;
    uint32_t warmup = 0, frames = 1;
    uint32_t tessLevel = 8;       // patches (paper §5.1): FrameSettings::tessLevel
    float tessEdgePixels = 0.0f;  // > 0: adaptive levels (FrameSettings::tessEdgePixels)
    std::string culling;  // FrameSettings::culling; empty: defaultCulling
    std::string raster = "hardware";  // FrameSettings::raster
    float computeRasterArea = kDefaultComputeRasterArea;  // FrameSettings::computeRasterArea
    std::string triangleCulling = kDefaultTriangleCulling ? "on" : "off";  // FrameSettings::triangleCulling
};

struct BenchOptions {
    // The paper's three, transparency, and real content (PBR maps, 4-5 lights a pixel).
    std::vector<std::string> scenes = {"warehouse", "ecosystem", "spheres", "glass", "atrium", "props"};
    std::vector<std::string> pipelines = pipelineNames();
    std::vector<uint32_t> samples = {1, 2, 4, 8};
    std::vector<std::string> shading = shadingNames();  // the visibility pipeline runs once per strategy
    // Every pipeline draws sorted; the visibility pipeline (default strategy) runs once more per other method.
    std::vector<std::string> transparency = transparencyNames();
    uint32_t width = 1920, height = 1080;
    uint32_t warmup = 1, frames = 5;
    bool quick = false;
    bool materialSweep = false;  // the spheres-<N>m scenes at the first sample count instead of --scenes
    std::string out = "out/bench", camera;
    // Scenes with patches run once per level (and sample count); others once.
    std::vector<uint32_t> tessLevels = {8};
    float tessEdgePixels = 0.0f;  // > 0: one more run per sample count with adaptive levels
    std::vector<std::string> culling;  // every pipeline once per mode; empty: defaultCulling
    std::vector<std::string> raster = {"hardware"};  // the visibility pipeline once per mode (with culling on)
    float computeRasterArea = kDefaultComputeRasterArea;
    // Occlusion culling once per value (on|off), interleaved; off is named <pipeline>@clusters.
    std::vector<std::string> triangleCulling = {kDefaultTriangleCulling ? "on" : "off"};
    // Triangle-size sweep: instead of --scenes, grids of equal triangles of these areas (pixels).
    std::vector<float> triangleSweep;
};

// visbuf bench's status when a timed configuration drew a wrong picture
// (bench.json and the report still written, that configuration untimed).
inline constexpr int kExitWrongPictures = 3;

int runInfo(const CommonOptions& common);
int runBench(const CommonOptions& common, const BenchOptions& options);
int runScenes(const CommonOptions& common, const std::vector<std::string>& names);
int runRender(const CommonOptions& common, const RenderOptions& options);
int runExport(const CommonOptions& common, const std::string& scene, const std::string& out);
int runView(const CommonOptions& common, const view::ViewerOptions& options);

// Shared by commands: the scene's camera, or the --camera file.
Camera cameraFor(const Scene& scene, const std::string& cameraFile);
// `scenes`: what will be drawn; a scene file turns robustBufferAccess2 on.
ContextOptions contextOptions(const CommonOptions& common, const std::vector<std::string>& scenes = {});
// --stats and bench.json: the oit method's lists, the overflow policy at work.
nlohmann::json transparentListsJson(const OitReadback& lists);
// --stats and bench.json: the culling mode and, where on, what the last frame's culling counted.
nlohmann::json cullingJson(const Context& ctx, const Renderer& renderer);
// loadScene with the common options (--mesh-processing); what the file lost
// goes to stderr (LoadOptions::reportWarnings) unless the command lists it itself.
Scene loadScene(const CommonOptions& common, const std::string& nameOrPath, bool reportWarnings = true);

}  // namespace vb::app
