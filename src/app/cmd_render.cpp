#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/timings.h"
#include "core/image_compare.h"
#include "core/image_io.h"
#include "render/visibility/readback.h"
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

std::string withSuffix(const std::string& path, const std::string& suffix) {
    std::filesystem::path p(path);
    return (p.parent_path() / (p.stem().string() + suffix + p.extension().string())).string();
}

nlohmann::json passesJson(const Timings& t) {
    nlohmann::json passes = nlohmann::json::array();
    for (auto& name : t.order) {
        auto& v = t.ms.at(name);
        passes.push_back({{"name", name}, {"median_ms", median(v)}, {"min_ms", *std::min_element(v.begin(), v.end())},
                          {"max_ms", *std::max_element(v.begin(), v.end())}, {"frames_ms", v}});
    }
    return passes;
}

}  // namespace

nlohmann::json transparentListsJson(const OitReadback& oit) {
    return {{"node_capacity", oit.capacity},
            {"nodes_requested", oit.requested},
            {"nodes_dropped_pool_full", oit.dropped()},
            {"layers", oit.layers},
            {"listed_pixels", oit.listedPixels},
            {"max_layers_per_pixel", oit.maxLayers},
            {"layers_composited_per_pixel", vbgl::kOitMaxLayers},
            {"overflow_pixels", oit.overflowPixels}};
}

nlohmann::json cullingJson(const Context& ctx, const Renderer& r) {
    nlohmann::json j = {{"mode", cullingName(r.settings().culling)}};
    const Buffer* b = r.cullStats();
    if (!b) return j;
    const vbgl::CullStats s = readBufferAs<vbgl::CullStats>(ctx, *b).at(0);
    j["clusters"] = s.clusters;
    j["triangles"] = s.triangles;
    j["frustum_culled_clusters"] = s.frustumClusters;
    j["frustum_culled_triangles"] = s.frustumTriangles;
    j["cone_culled_clusters"] = s.coneClusters;
    j["cone_culled_triangles"] = s.coneTriangles;
    if (r.settings().raster != Raster::Hardware) {
        j["raster"] = rasterName(r.settings().raster);
        j["compute_rasterized_clusters"] = s.computeClusters;
        j["compute_rasterized_triangles"] = s.computeTriangles;
    }
    if (r.settings().culling == Culling::Occlusion) {
        j["triangle_culling"] = r.settings().cullsTriangles();
        j["occlusion_culled_clusters"] = s.occlusionClusters;
        j["occlusion_culled_triangles"] = s.occlusionTriangles;
        // Of the drawn clusters' triangles, those the triangle steps left out (hidden behind the pyramid).
        j["triangle_culled_triangles"] = s.hiddenTriangles;
        // With triangle culling: the triangles the late phase tested (kHistoryRefreshFrames).
        if (r.settings().cullsTriangles()) j["late_tested_triangles"] = s.listedTriangles;
        j["late_drawn_clusters"] = s.lateClusters;
        j["late_drawn_triangles"] = s.lateTriangles;
        j["redrawn_clusters"] = s.redrawnClusters;  // drawn early and again late (the draw order's ties)
        j["redrawn_triangles"] = s.redrawnTriangles;
    }
    j["drawn_clusters"] = s.drawnClusters;
    j["drawn_triangles"] = s.drawnTriangles;
    return j;
}

int runRender(const CommonOptions& common, const RenderOptions& o) {
    if (o.samples != 1 && o.samples != 2 && o.samples != 4 && o.samples != 8)
        throw Error(fmt::format("--samples {}: must be 1, 2, 4 or 8", o.samples));
    const bool all = o.pipeline == "all";
    std::vector<PipelineKind> kinds = all ? allPipelines() : std::vector<PipelineKind>{parsePipeline(o.pipeline)};
    const bool visibilityOnly = kinds.size() == 1 && kinds[0] == PipelineKind::Visibility;
    if ((!o.view.empty() || !o.dumpIds.empty()) && !visibilityOnly)
        throw Error("--view and --dump-ids read the visibility buffer: use them with --pipeline visibility");
    if (o.out.empty() && !(kinds.size() == 1 && kinds[0] == PipelineKind::Depth))
        throw Error("--out FILE.png is required (only --pipeline depth renders no image)");
    for (PipelineKind k : kinds)
        if (k != PipelineKind::Depth) requireTransparency(k, parseTransparency(o.transparency), o.samples);
    checkWritable(o.out, "image");
    checkWritable(o.dumpIds, "ID dump");
    checkWritable(o.stats, "statistics");

    auto t0 = std::chrono::steady_clock::now();
    Scene scene = loadScene(common, o.scene);
    Camera camera = cameraFor(scene, o.camera);
    double loadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    Context ctx(contextOptions(common, {o.scene}));
    GpuScene gpuScene(ctx, scene);
    FrameSettings fs;
    fs.width = o.width;
    fs.height = o.height;
    fs.samples = o.samples;
    fs.time = common.time;
    fs.camera = camera;
    fs.shadingStats = !o.stats.empty() || o.view == "samples";
    fs.shading = o.shading.empty() ? defaultShading(ctx.info(), o.samples, o.width, o.height) : parseShading(o.shading);
    fs.transparency = parseTransparency(o.transparency);
    fs.oitNodesPerPixel = o.oitNodesPerPixel;
    fs.tessLevel = o.tessLevel;
    fs.tessEdgePixels = o.tessEdgePixels;
    fs.culling = o.culling.empty() ? defaultCulling(ctx.info()) : parseCulling(o.culling);
    fs.raster = parseRaster(o.raster);
    fs.computeRasterArea = o.computeRasterArea;
    fs.triangleCulling = o.triangleCulling == "on";
    std::vector<std::unique_ptr<Renderer>> renderers;
    for (PipelineKind k : kinds) renderers.push_back(makeRenderer(k, ctx, gpuScene, fs));

    // Interleaved frame by frame (A B C D A B C D ...) so drift hits all alike.
    for (uint32_t i = 0; i < o.warmup; ++i)
        for (auto& r : renderers) r->render();
    std::vector<Timings> timings(renderers.size());
    for (uint32_t i = 0; i < o.frames; ++i)
        for (size_t k = 0; k < renderers.size(); ++k) timings[k].add(renderers[k]->render());

    // Images.
    std::vector<Rgba8Image> images(renderers.size());
    for (size_t k = 0; k < renderers.size(); ++k)
        if (kinds[k] != PipelineKind::Depth) images[k] = {o.width, o.height, readColorRGBA8(ctx, renderers[k]->color())};
    FrameReadback readback;
    const Renderer* visibility = visibilityOnly ? renderers[0].get() : nullptr;
    if (visibility && (!o.view.empty() || !o.dumpIds.empty() || !o.stats.empty())) readback = readFrame(ctx, *visibility);
    if (all) {
        // visibility | gbuffer | forward, and where each reference differs from visibility (x8).
        writePng(o.out, sideBySide({&images[0], &images[1], &images[2]}));
        Rgba8Image d1 = differenceImage(images[0], images[1], 8), d2 = differenceImage(images[0], images[2], 8);
        writePng(withSuffix(o.out, ".diff"), sideBySide({&d1, &d2}));
    } else if (!o.view.empty()) {
        writePng(o.out, renderDebugView(readback, parseDebugView(o.view)));
    } else if (!o.out.empty()) {
        writePng(o.out, images[0]);
    }
    if (!o.dumpIds.empty()) writeIdDump(o.dumpIds, readback);

    // Report.
    for (size_t k = 0; k < renderers.size(); ++k) {
        const Timings& t = timings[k];
        fmt::print("{} {} {}x{} {} spp on {}: frame {:.2f} ms (median of {})\n", renderers[k]->name(), scene.name,
                   o.width, o.height, o.samples, ctx.info().name, t.frame(), o.frames);
        for (auto& name : t.order)
            if (name != "frame") fmt::print("  {:<32} {:9.3f} ms\n", name, median(t.ms.at(name)));
        if (auto oit = readOit(ctx, *renderers[k], false))
            fmt::print("  transparent lists: {} layers, at most {} in a pixel; {} pixels past {} (nearer {} kept); "
                       "{} fragments dropped (pool of {} nodes full)\n",
                       oit->layers, oit->maxLayers, oit->overflowPixels, vbgl::kOitMaxLayers, vbgl::kOitMaxLayers,
                       oit->dropped(), oit->capacity);
    }
    nlohmann::json comparisons = nlohmann::json::array();
    if (all) {
        fmt::print("gbuffer / visibility frame time: {:.2f}x, forward / visibility: {:.2f}x\n",
                   timings[1].frame() / timings[0].frame(), timings[2].frame() / timings[0].frame());
        for (size_t k : {1u, 2u}) {
            ImageDifference d = compareImages(images[0], images[k], 4);
            fmt::print("visibility vs {}: PSNR {:.2f} dB, {:.3f}% of pixels differ by more than 4/255 (max {})\n",
                       renderers[k]->name(), d.psnr, 100.0 * d.fractionOver, d.maxChannelDiff);
            comparisons.push_back({{"a", "visibility"}, {"b", renderers[k]->name()}, {"psnr_db", d.psnr},
                                   {"fraction_over_4", d.fractionOver}, {"max_channel_diff", d.maxChannelDiff}});
        }
    }

    if (!o.stats.empty()) {
        const SceneStats& st = gpuScene.stats();
        nlohmann::json j;
        j["scene"] = scene.name;
        j["device"] = {{"name", ctx.info().name}, {"driver", ctx.info().driverName + " " + ctx.info().driverInfo},
                       {"robust_buffer_access2", ctx.robustEnabled()}};
        j["width"] = o.width;
        j["height"] = o.height;
        j["samples"] = o.samples;
        j["time"] = common.time;
        j["mesh_processing"] = common.meshProcessing;
        j["frames"] = o.frames;
        j["warmup"] = o.warmup;
        j["scene_load_seconds"] = loadSeconds;
        j["id_layout"] = gpuScene.ids().describe();
        if (st.patches > 0) {
            j["patches"] = st.patches;
            j["tess_level"] = o.tessLevel;
            j["tess_edge_pixels"] = o.tessEdgePixels;
            if (ctx.info().pipelineStatistics) j["rasterized_triangles"] = countRasterizedTriangles(ctx, gpuScene, fs);
        }
        j["scene_stats"] = {{"unique_vertices", st.uniqueVertices}, {"unique_triangles", st.uniqueTriangles},
                            {"rasterized_triangles", st.rasterizedTriangles}, {"instances", st.instances},
                            {"materials", st.materials}, {"lights", st.lights}};
        if (auto paper = paperStats(scene.name))
            j["paper"] = {{"lights_per_pixel", paper->lightsPerPixel},
                          {"shading_samples_per_covered_pixel", paper->shadingSamplesPerCoveredPixel}};
        nlohmann::json pipelines = nlohmann::json::array();
        for (size_t k = 0; k < renderers.size(); ++k) {
            nlohmann::json p;
            p["pipeline"] = renderers[k]->name();
            p["frame_median_ms"] = timings[k].frame();
            p["passes"] = passesJson(timings[k]);
            nlohmann::json res = nlohmann::json::array();
            for (auto& r : renderers[k]->resources()) res.push_back({{"name", r.name}, {"bytes", r.bytes}});
            p["resources"] = res;
            if (const Buffer* counts = renderers[k]->shadingCounts()) {
                uint64_t covered = 0, total = 0;
                for (uint32_t c : readBufferAs<uint32_t>(ctx, *counts)) covered += c > 0, total += c;
                p["shading_samples_per_covered_pixel"] = covered ? double(total) / double(covered) : 0.0;
            }
            p["culling"] = cullingJson(ctx, *renderers[k]);
            pipelines.push_back(p);
        }
        if (visibility) {
            j["lights_per_covered_pixel"] = readback.lightsPerCoveredPixel();
            j["covered_pixels"] = readback.coveredPixels();
            j["dropped_light_entries"] = readback.droppedLights;
            // (tile, material) pairs: the shading work that grows with the materials per tile.
            j["worklist_records"] = readback.worklist.recordCount;
            if (auto oit = readOit(ctx, *visibility, true)) {
                // The overflow policy at work: dropped fragments and pixels past kOitMaxLayers.
                j["transparent_lists"] = transparentListsJson(*oit);
            }
        }
        j["pipelines"] = pipelines;
        if (all) j["comparisons"] = comparisons;
        nlohmann::json sceneRes = nlohmann::json::array();
        for (auto& [name, bytes] : gpuScene.resourceBytes()) sceneRes.push_back({{"name", name}, {"bytes", bytes}});
        j["scene_resources"] = sceneRes;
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
