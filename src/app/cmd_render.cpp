#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "core/image_io.h"
#include "render/visibility/readback.h"
#include "render/visibility/visibility_pipeline.h"
#include "scene/load.h"
#include "scene/procedural.h"

namespace vb::app {

namespace {

// Fails before any rendering when an output path cannot be created.
void checkWritable(const std::string& path, const char* what) {
    if (path.empty()) return;
    std::filesystem::path p(path);
    std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : ".";
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
        throw Error(fmt::format("{}: cannot write {}: directory '{}' does not exist", path, what, dir.string()));
    if (std::filesystem::is_directory(p, ec)) throw Error(fmt::format("{}: cannot write {}: is a directory", path, what));
    std::ofstream probe(path, std::ios::app);
    if (!probe) throw Error(fmt::format("{}: cannot write {}: permission denied", path, what));
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    size_t n = v.size();
    return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

}  // namespace

int runRender(const CommonOptions& common, const RenderOptions& o) {
    if (o.samples != 1 && o.samples != 2 && o.samples != 4 && o.samples != 8)
        throw Error(fmt::format("--samples {}: must be 1, 2, 4 or 8", o.samples));
    checkWritable(o.out, "image");
    checkWritable(o.dumpIds, "ID dump");
    checkWritable(o.stats, "statistics");

    auto t0 = std::chrono::steady_clock::now();
    Scene scene = loadScene(o.scene);
    Camera camera = cameraFor(scene, o.camera);
    double loadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    Context ctx(contextOptions(common));
    GpuScene gpuScene(ctx, scene);
    FrameSettings fs;
    fs.width = o.width;
    fs.height = o.height;
    fs.samples = o.samples;
    fs.time = common.time;
    fs.camera = camera;
    fs.shadingStats = !o.stats.empty() || o.view == "samples";
    VisibilityPipeline pipeline(ctx, gpuScene, fs);

    for (uint32_t i = 0; i < o.warmup; ++i) pipeline.render();
    std::vector<FrameResult> frames;
    for (uint32_t i = 0; i < o.frames; ++i) frames.push_back(pipeline.render());

    // Median per pass over the timed frames, in submission order.
    std::vector<std::string> order;
    std::map<std::string, std::vector<double>> times;
    for (auto& f : frames)
        for (auto& p : f.passes) {
            if (!times.count(p.name)) order.push_back(p.name);
            times[p.name].push_back(p.ms);
        }

    bool needReadback = !o.view.empty() || !o.dumpIds.empty() || !o.stats.empty();
    FrameReadback readback;
    if (needReadback) readback = readFrame(ctx, pipeline);
    if (o.view.empty()) {
        writePng(o.out, {o.width, o.height, readColorRGBA8(ctx, pipeline.color())});
    } else {
        writePng(o.out, renderDebugView(readback, parseDebugView(o.view)));
    }
    if (!o.dumpIds.empty()) writeIdDump(o.dumpIds, readback);

    const SceneStats& st = gpuScene.stats();
    fmt::print("{} {} {}x{} {} spp on {}: frame {:.2f} ms (median of {})\n", o.pipeline, scene.name, o.width, o.height,
               o.samples, ctx.info().name, median(times["frame"]), frames.size());
    for (auto& name : order)
        if (name != "frame") fmt::print("  {:<32} {:9.3f} ms\n", name, median(times[name]));
    if (readback.droppedLights) fmt::print("  warning: {} tile light-list entries dropped (lists hold {} lights)\n",
                                           readback.droppedLights, vbgl::kMaxTileLights);

    if (!o.stats.empty()) {
        nlohmann::json j;
        j["pipeline"] = o.pipeline;
        j["scene"] = scene.name;
        j["device"] = {{"name", ctx.info().name}, {"driver", ctx.info().driverName + " " + ctx.info().driverInfo}};
        j["width"] = o.width;
        j["height"] = o.height;
        j["samples"] = o.samples;
        j["time"] = common.time;
        j["frames"] = frames.size();
        j["warmup"] = o.warmup;
        j["scene_load_seconds"] = loadSeconds;
        j["id_layout"] = gpuScene.ids().describe();
        j["scene_stats"] = {{"unique_vertices", st.uniqueVertices}, {"unique_triangles", st.uniqueTriangles},
                            {"rasterized_triangles", st.rasterizedTriangles}, {"instances", st.instances},
                            {"materials", st.materials}, {"lights", st.lights}};
        j["lights_per_covered_pixel"] = readback.lightsPerCoveredPixel();
        j["shading_samples_per_covered_pixel"] = readback.shadingSamplesPerCoveredPixel();
        j["covered_pixels"] = readback.coveredPixels();
        j["dropped_light_entries"] = readback.droppedLights;
        if (auto paper = paperStats(scene.name))
            j["paper"] = {{"lights_per_pixel", paper->lightsPerPixel},
                          {"shading_samples_per_covered_pixel", paper->shadingSamplesPerCoveredPixel}};
        nlohmann::json passes = nlohmann::json::array();
        for (auto& name : order) {
            auto& v = times[name];
            passes.push_back({{"name", name}, {"median_ms", median(v)},
                              {"min_ms", *std::min_element(v.begin(), v.end())},
                              {"max_ms", *std::max_element(v.begin(), v.end())}, {"frames_ms", v}});
        }
        j["passes"] = passes;
        nlohmann::json res = nlohmann::json::array();
        for (auto& r : pipeline.resources()) res.push_back({{"name", r.name}, {"bytes", r.bytes}});
        for (auto& [name, bytes] : gpuScene.resourceBytes()) res.push_back({{"name", "scene " + name}, {"bytes", bytes}});
        j["resources"] = res;
        std::ofstream f(o.stats);
        f << j.dump(2) << "\n";
        if (!f) throw Error(fmt::format("{}: write failed", o.stats));
    }
    if (ctx.validationErrors() > 0) {
        fmt::print(stderr, "visbuf: error: {} Vulkan validation errors\n", ctx.validationErrors());
        return 1;
    }
    return 0;
}

}  // namespace vb::app
