// visbuf: the visibility buffer (Burns & Hunt 2013) beside its alternatives.
#include <cstdio>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "app/commands.h"
#include "render/culling.h"

using namespace vb::app;

int main(int argc, char** argv) {
    CLI::App app{"visbuf: the visibility buffer (Burns & Hunt, JCGT 2013) on Vulkan"};
    app.require_subcommand(1);
    CommonOptions common;
    std::string meshProcessing = "on";
    auto addMeshProcessing = [&](CLI::App* cmd) {
        cmd->add_option("--mesh-processing", meshProcessing,
                        "glTF files: weld identical vertices, then vertex-cache and vertex-fetch order every mesh "
                        "(meshoptimizer), then group the triangles into clusters; off: triangles as the file stores them, "
                        "clusters of consecutive triangles. Procedural scenes are clustered, not welded or reordered "
                        "for the cache")
            ->check(CLI::IsMember({"on", "off"}))
            ->capture_default_str();
    };
    auto addCommon = [&](CLI::App* cmd, bool gpu) {
        if (gpu) {
            cmd->add_option("--device", common.device, "Vulkan device: index or name substring (see `visbuf info`)");
            cmd->add_flag("--validate", common.validate, "enable the Khronos validation layer; fail on any error");
            cmd->add_flag("--robust", common.robust,
                          "require robustBufferAccess2 (default: on where supported, except for the procedural scenes on CPU devices)");
        }
        cmd->add_option("--time", common.time, "animation time in seconds (foliage wind)")->check(CLI::NonNegativeNumber);
    };

    auto* info = app.add_subcommand("info", "list Vulkan devices and the limits that matter here");
    info->add_option("--device", common.device, "unused; devices are listed with their indices");

    std::vector<std::string> sceneNames;
    auto* scenes = app.add_subcommand("scenes", "print scene statistics beside the paper's Table 1");
    scenes->add_option("names", sceneNames, "scenes (default: the paper's three)");
    addCommon(scenes, false);
    addMeshProcessing(scenes);

    RenderOptions ro;
    auto* render = app.add_subcommand("render", "render a scene to a PNG");
    addCommon(render, true);
    addMeshProcessing(render);
    render->add_option("--scene", ro.scene, "scene name")->capture_default_str();
    std::vector<std::string> renderPipelines = vb::pipelineNames();
    renderPipelines.push_back("all");
    render->add_option("--pipeline", ro.pipeline, fmt::format("{}, or all: every pipeline interleaved, "
                       "images side by side plus a difference image", fmt::join(vb::pipelineNames(), "|")))
        ->check(CLI::IsMember(renderPipelines))
        ->capture_default_str();
    render->add_option("--shading", ro.shading,
                       fmt::format("the visibility pipeline's shading strategy: {} (default: pixel at 1 sample, "
                                   "where the bins save nothing; above, bins, the fastest measured at 4 samples, or "
                                   "paper where the bins exceed the device's storage-buffer range)",
                                   fmt::join(vb::shadingNames(), "|")))
        ->check(CLI::IsMember(vb::shadingNames()));
    render->add_option("--transparency", ro.transparency,
                       fmt::format("how transparent (glTF BLEND) surfaces are drawn: {} (sorted: every pipeline; "
                                   "oit: per-pixel lists, the visibility pipeline; stochastic: samples covered by alpha, the "
                                   "visibility and gbuffer pipelines at 4 samples or more)",
                                   fmt::join(vb::transparencyNames(), "|")))
        ->check(CLI::IsMember(vb::transparencyNames()))
        ->capture_default_str();
    render->add_option("--oit-nodes", ro.oitNodesPerPixel,
                       "the oit method's node pool, in layers per pixel (fragments past it are dropped and counted)")
        ->check(CLI::Range(0.0f, 64.0f))
        ->capture_default_str();
    render->add_option("--tess-level", ro.tessLevel, "patches (paper §5.1): tessellation level, 1 to the device's maximum")
        ->capture_default_str();
    render->add_option("--tess-edge", ro.tessEdgePixels,
                       "patches: adaptive levels aiming at generated edges this many pixels long (0: --tess-level)")
        ->check(CLI::NonNegativeNumber);
    render->add_option("--culling", ro.culling,
                       fmt::format("cluster culling before every raster pass: {} (frustum: clusters outside the view "
                                   "frustum or facing away are not drawn; occlusion: and those behind what was visible "
                                   "the frame before; default: occlusion where the device can cull, else off)",
                                   fmt::join(vb::cullingNames(), "|")))
        ->check(CLI::IsMember(vb::cullingNames()));
    render->add_option("--raster", ro.raster,
                       fmt::format("the visibility pass's rasterizer: {} (compute: the clusters that can, hybrid: those "
                                   "with small triangles; both need --culling frustum or occlusion)",
                                   fmt::join(vb::rasterNames(), "|")))
        ->check(CLI::IsMember(vb::rasterNames()))
        ->capture_default_str();
    render->add_option("--triangle-culling", ro.triangleCulling,
                       "occlusion culling also culls triangle by triangle within the clusters it keeps: on|off")
        ->check(CLI::IsMember({"on", "off"}))
        ->capture_default_str();
    render->add_option("--compute-raster-area", ro.computeRasterArea,
                       "hybrid raster: a cluster goes to compute where its screen rectangle per triangle is at most "
                       "this many pixels")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    render->add_option("--samples", ro.samples, "visibility samples per pixel (1, 2, 4, 8 where supported)")->capture_default_str();
    render->add_option("--width", ro.width, "image width")->check(CLI::Range(1u, 16384u))->capture_default_str();
    render->add_option("--height", ro.height, "image height")->check(CLI::Range(1u, 16384u))->capture_default_str();
    render->add_option("--out", ro.out, "output PNG (with --pipeline all: side by side, and <name>.diff.png)");
    render->add_option("--camera", ro.camera, "camera JSON file (overrides the scene's camera)");
    render->add_option("--view", ro.view, "false-color debug view: ids|instances|materials|tiles|samples|lights (lights per tile)")
        ->check(CLI::IsMember({"ids", "instances", "materials", "tiles", "samples", "lights"}));
    render->add_option("--dump-ids", ro.dumpIds, "write decoded (instance, triangle) per sample as uint32 pairs");
    render->add_option("--stats", ro.stats, "write per-pass GPU times, memory and scene statistics as JSON");
    render->add_option("--warmup", ro.warmup, "untimed frames first (llvmpipe compiles shaders at first use)")->capture_default_str();
    render->add_option("--frames", ro.frames, "timed frames; medians are reported")->check(CLI::Range(1u, 10000u))->capture_default_str();

    BenchOptions bo;
    auto* bench = app.add_subcommand("bench", "the paper's evaluation: scenes x pipelines x sample counts, interleaved");
    addCommon(bench, true);
    addMeshProcessing(bench);
    bench->add_option("--scenes", bo.scenes, "scenes")->delimiter(',')->capture_default_str();
    bench->add_option("--pipelines", bo.pipelines, "pipelines")->delimiter(',')
        ->check(CLI::IsMember(vb::pipelineNames()))->capture_default_str();
    bench->add_option("--shading", bo.shading, "shading strategies of the visibility pipeline (each runs as a pipeline)")
        ->delimiter(',')
        ->check(CLI::IsMember(vb::shadingNames()))
        ->capture_default_str();
    bench->add_option("--transparency", bo.transparency,
                      "transparency methods: on scenes with transparent surfaces, each pipeline that has a method "
                      "other than sorted runs once more with it")
        ->delimiter(',')
        ->check(CLI::IsMember(vb::transparencyNames()))
        ->capture_default_str();
    bench->add_option("--samples", bo.samples, "sample counts (unsupported ones are skipped and reported)")
        ->delimiter(',')->capture_default_str();
    bench->add_option("--tess-levels", bo.tessLevels, "scenes with patches: tessellation levels, one run each")
        ->delimiter(',')
        ->capture_default_str();
    bench->add_option("--tess-edge", bo.tessEdgePixels,
                      "scenes with patches: also an adaptive run aiming at edges this many pixels long")
        ->check(CLI::NonNegativeNumber);
    bench->add_option("--culling", bo.culling,
                      fmt::format("cluster culling modes ({}): every pipeline runs once per mode, interleaved; a mode "
                                  "other than the default (occlusion where the device can cull) is named <pipeline>@<mode>",
                                  fmt::join(vb::cullingNames(), "|")))
        ->delimiter(',')
        ->check(CLI::IsMember(vb::cullingNames()));
    bench->add_option("--raster", bo.raster,
                      fmt::format("the visibility pipeline's rasterizers ({}): it runs once per mode, named "
                                  "<pipeline>~<mode> past hardware, with culling on",
                                  fmt::join(vb::rasterNames(), "|")))
        ->delimiter(',')
        ->check(CLI::IsMember(vb::rasterNames()))
        ->capture_default_str();
    bench->add_option("--triangle-culling", bo.triangleCulling,
                      "occlusion culling also culls triangle by triangle within the clusters it keeps: on|off, or "
                      "on,off: every pipeline with occlusion culling once each, interleaved (off named "
                      "<pipeline>@clusters)")
        ->delimiter(',')
        ->check(CLI::IsMember({"on", "off"}))
        ->capture_default_str();
    bench->add_option("--compute-raster-area", bo.computeRasterArea,
                      "hybrid raster: largest screen rectangle per triangle (pixels) a cluster goes to compute with")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    bench->add_option("--triangle-sweep", bo.triangleSweep,
                      "instead of --scenes: screen-filling grids of equal triangles of these areas in pixels "
                      "(e.g. 0.25,1,4,16,64), the visibility pass against triangle size")
        ->delimiter(',')
        ->check(CLI::PositiveNumber);
    bench->add_option("--width", bo.width, "image width")->check(CLI::Range(1u, 16384u))->capture_default_str();
    bench->add_option("--height", bo.height, "image height")->check(CLI::Range(1u, 16384u))->capture_default_str();
    bench->add_option("--warmup", bo.warmup, "untimed frames per pipeline first")->capture_default_str();
    bench->add_option("--frames", bo.frames, "timed frames per pipeline")->check(CLI::Range(1u, 10000u))->capture_default_str();
    bench->add_option("--camera", bo.camera, "camera JSON file for every scene");
    bench->add_flag("--material-sweep", bo.materialSweep,
                    "the spheres picture with 1, 4, 16, 64, 256 and 1024 materials (spheres-<N>m) instead of "
                    "--scenes, at the first sample count of --samples");
    bench->add_flag("--quick", bo.quick, "small sweep for smoke tests (160x90, 1 warm-up, 2 frames)");
    bench->add_option("--out", bo.out, "output folder")->capture_default_str();

    std::string exportScene, exportOut;
    auto* exp = app.add_subcommand("export", "write a scene as glTF 2.0 (.gltf or .glb, textures and lights included) or its "
                                             "world-space geometry as OBJ and its camera as JSON");
    addCommon(exp, false);
    exp->add_option("--scene", exportScene, "scene name")->required();
    exp->add_option("--out", exportOut, "output .gltf (with <name>.bin), .glb, or .obj (camera goes to <name>.camera.json)")
        ->required();

    vb::view::ViewerOptions vo;
    std::string reloadCommand;
    auto* view = app.add_subcommand("view", "interactive window: fly through a scene, switch pipelines, watch pass times");
    addCommon(view, true);
    addMeshProcessing(view);
    view->add_option("--scene", vo.scene, "scene name or .gltf/.glb file")->capture_default_str();
    view->add_option("--pipeline", vo.pipeline, "initial pipeline")
        ->check(CLI::IsMember({"visibility", "gbuffer", "forward"}))->capture_default_str();
    view->add_option("--samples", vo.samples, "initial samples per pixel")->capture_default_str();
    view->add_option("--shading", vo.shading,
                     fmt::format("initial shading strategy of the visibility pipeline: {} (default: as render's)",
                                 fmt::join(vb::shadingNames(), "|")))
        ->check(CLI::IsMember(vb::shadingNames()));
    view->add_option("--transparency", vo.transparency,
                     fmt::format("initial transparency method: {}", fmt::join(vb::transparencyNames(), "|")))
        ->check(CLI::IsMember(vb::transparencyNames()))
        ->capture_default_str();
    view->add_option("--tess-level", vo.tessLevel, "patches (paper §5.1): tessellation level")->capture_default_str();
    view->add_option("--tess-edge", vo.tessEdgePixels, "patches: adaptive levels aiming at edges this many pixels long")
        ->check(CLI::NonNegativeNumber);
    view->add_option("--culling", vo.culling,
                     fmt::format("cluster culling: {} (default: occlusion where the device can cull)",
                                 fmt::join(vb::cullingNames(), "|")))
        ->check(CLI::IsMember(vb::cullingNames()));
    view->add_option("--raster", vo.raster, fmt::format("the visibility pass's rasterizer: {}", fmt::join(vb::rasterNames(), "|")))
        ->check(CLI::IsMember(vb::rasterNames()))
        ->capture_default_str();
    view->add_option("--width", vo.width, "initial window width")->check(CLI::Range(1u, 16384u))->capture_default_str();
    view->add_option("--height", vo.height, "initial window height")->check(CLI::Range(1u, 16384u))->capture_default_str();
    view->add_option("--scale", vo.scale, "resolution scale: 0.25, 0.5, 0.75, 1, 1.5, 2")->capture_default_str();
    view->add_option("--debug-view", vo.debugView, "initial view: shaded|ids|instances|materials|tiles|samples|lights")
        ->capture_default_str();
    view->add_option("--camera", vo.camera, "camera JSON file (as saved with C)");
    view->add_option("--script", vo.script, "timed input events (see README: Viewer)");
    view->add_option("--frames", vo.frames, "exit with status 0 after this many frames");
    view->add_option("--out-dir", vo.outDir, "folder for screenshots (F12) and cameras (C)")->capture_default_str();
    view->add_flag("--vsync", vo.vsync, "present with vsync (FIFO); default: immediate or mailbox where available");
    view->add_flag("--hide-overlay", vo.hideOverlay, "start with the overlay hidden (F1 shows it)");
    view->add_option("--surface-format", vo.surfaceFormat, "preferred swapchain format")
        ->check(CLI::IsMember({"srgb", "unorm"}))->capture_default_str();
    view->add_option("--reload-command", reloadCommand,
                     "shell command R runs to rebuild shaders (default: this build's visbuf_shaders target)");

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "visbuf: error: %s (see --help)\n", e.what());
        return 2;
    }
    common.meshProcessing = meshProcessing == "on";
    for (int i = 0; i < argc; ++i) common.commandLine += (i ? " " : "") + std::string(argv[i]);
    try {
        if (*info) return runInfo(common);
        if (*bench) return runBench(common, bo);
        if (*scenes) return runScenes(common, sceneNames);
        if (*render) return runRender(common, ro);
        if (*exp) return runExport(common, exportScene, exportOut);
        if (*view) {
            vo.reloadCommand = view->count("--reload-command") ? reloadCommand : "default";
            return runView(common, vo);
        }
    } catch (const vb::Error& e) {
        std::fprintf(stderr, "visbuf: error: %s\n", e.what());
        return e.exitCode;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "visbuf: internal error: %s\n", e.what());
        return 1;
    }
    return 0;
}
