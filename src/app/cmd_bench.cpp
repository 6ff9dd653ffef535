// visbuf bench: the paper's evaluation (Figures 5 and 6) on one device.
// Scenes x sample counts, every pipeline interleaved frame by frame
// (A B C D A B C D ...) so drift on a noisy machine hits all alike; GPU
// timestamps around every pass. Writes bench.json (docs/bench.md has the
// schema), bench.csv (one row per frame and pass) and the images.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/timings.h"
#include "core/image_compare.h"
#include "core/image_io.h"
#include "render/visibility/readback.h"
#include "scene/load.h"
#include "scene/procgen.h"
#include "scene/procedural.h"

namespace vb::app {

namespace {

std::string shell(const std::string& cmd) {
    std::string out;
    if (FILE* p = popen(cmd.c_str(), "r")) {
        char buf[256];
        while (fgets(buf, sizeof buf, p)) out += buf;
        pclose(p);
    }
    while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
    return out;
}

std::string gitRevision() {
    std::string dir = VB_SOURCE_DIR;
    std::string rev = shell("git -C '" + dir + "' rev-parse HEAD 2>/dev/null");
    if (rev.empty()) return "unknown";
    if (!shell("git -C '" + dir + "' status --porcelain --untracked-files=no 2>/dev/null").empty()) rev += "-dirty";
    return rev;
}

std::string utcNow() {
    std::time_t t = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
    return buf;
}

// A progress bar with the time left, on the terminal only.
class Progress {
public:
    explicit Progress(uint64_t total) : total_(total), start_(std::chrono::steady_clock::now()), tty_(isatty(2)) {}
    void add(uint64_t steps) { total_ += steps; }  // runs known only once their scene is loaded
    void step(const std::string& what) {
        ++done_;
        if (!tty_) return;
        double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        double left = done_ ? elapsed / double(done_) * double(total_ - done_) : 0.0;
        int filled = int(30 * done_ / std::max<uint64_t>(total_, 1));
        fmt::print(stderr, "\r[{}{}] {:3}% {:>4.0f}s left  {:<40.40}", std::string(filled, '#'), std::string(30 - filled, '-'),
                   100 * done_ / std::max<uint64_t>(total_, 1), left, what);
        if (done_ == total_) fmt::print(stderr, "\n");
        std::fflush(stderr);
    }

private:
    uint64_t total_, done_ = 0;
    std::chrono::steady_clock::time_point start_;
    bool tty_;
};

// What the bench requires of a picture it times (kSamePicture): its last
// frame against its own first, and against the run's reference picture.
nlohmann::json pictureCheck(const Rgba8Image& picture, const Rgba8Image& against, const PictureBound& bound) {
    const ImageDifference d = compareImages(picture, against, kChannelThreshold);
    return {{"psnr_db", std::isfinite(d.psnr) ? d.psnr : 999.0}, {"fraction_over", d.fractionOver},
            {"max_channel_diff", d.maxChannelDiff}, {"ok", bound.holds(d)}};
}

nlohmann::json passStats(const Timings& t) {
    nlohmann::json out = nlohmann::json::array();
    for (auto& name : t.order) {
        auto& v = t.ms.at(name);
        out.push_back({{"name", name}, {"median_ms", median(v)}, {"min_ms", *std::min_element(v.begin(), v.end())},
                       {"max_ms", *std::max_element(v.begin(), v.end())}, {"p95_ms", percentile(v, 0.95)}});
    }
    return out;
}

}  // namespace

int runBench(const CommonOptions& common, const BenchOptions& in) {
    BenchOptions o = in;
    if (o.quick) {
        o.width = 160, o.height = 90, o.frames = 2, o.warmup = 1;
    }
    // The visibility pipeline runs once per shading strategy, as a pipeline of its own.
    // And every pipeline once per culling mode, interleaved with the others.
    std::vector<PipelineKind> kinds;
    std::vector<ShadingStrategy> strategies;
    std::vector<Culling> cullings;
    std::vector<Raster> rasters;
    std::vector<bool> triangleCullings;
    if (o.raster.empty()) throw Error("--raster: name at least one mode");
    if (o.triangleCulling.empty()) throw Error("--triangle-culling: name on, off or both");
    if (o.shading.empty()) throw Error("--shading: name at least one strategy");
    // Without --culling: the default mode (occlusion, or off where the device cannot cull).
    const bool defaultMode = o.culling.empty();
    if (defaultMode) o.culling = {cullingName(Culling::Occlusion)};
    for (auto& name : o.culling) {
        const Culling c = parseCulling(name);
        // Triangle culling is a step of occlusion culling: the other modes run once.
        for (size_t t = 0; t < (c == Culling::Occlusion ? o.triangleCulling.size() : 1); ++t) {
            const bool triangles = o.triangleCulling[t] == "on";
            for (auto& p : o.pipelines) {
                PipelineKind k = parsePipeline(p);
                if (k != PipelineKind::Visibility) {
                    kinds.push_back(k), strategies.push_back(ShadingStrategy::Paper);  // unused outside the visibility pipeline
                    cullings.push_back(c), rasters.push_back(Raster::Hardware), triangleCullings.push_back(triangles);
                    continue;
                }
                // The compute rasterizer draws the clusters culling classifies: not with culling off.
                for (auto& rn : o.raster) {
                    const Raster r = parseRaster(rn);
                    if (r != Raster::Hardware && c == Culling::Off) continue;
                    for (auto& s : o.shading)
                        kinds.push_back(k), strategies.push_back(parseShading(s)), cullings.push_back(c),
                            rasters.push_back(r), triangleCullings.push_back(triangles);
                }
            }
        }
    }
    if (kinds.empty()) throw Error("--pipelines: name at least one pipeline");
    // Every pipeline draws its scenes' transparent surfaces sorted; each other
    // method runs once more, in every pipeline that has it at the sample
    // count, on scenes that have them.
    std::vector<TransparencyMethod> extraMethods;
    for (auto& m : o.transparency)
        if (parseTransparency(m) != TransparencyMethod::Sorted) extraMethods.push_back(parseTransparency(m));
    const size_t firstVisibility = size_t(std::find(kinds.begin(), kinds.end(), PipelineKind::Visibility) - kinds.begin());
    for (uint32_t s : o.samples)
        if (s != 1 && s != 2 && s != 4 && s != 8) throw Error(fmt::format("--samples {}: must be 1, 2, 4 or 8", s));
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(o.out) / "images", ec);
    if (ec) throw Error(fmt::format("{}: cannot create output folder ({})", o.out, ec.message()));
    if (o.materialSweep) {
        if (o.samples.empty()) throw Error("--samples: name at least one sample count");
        o.scenes = materialSweepSceneNames();
        o.samples = {o.samples.front()};
    }
    // The triangle-size sweep's grids are made at the bench's height, not loaded by name.
    const bool sweep = !o.triangleSweep.empty();
    if (sweep) {
        o.scenes.clear();
        for (float a : o.triangleSweep) o.scenes.push_back(procgen::triangleGridName(a));
    }
    if (!sweep)
        for (auto& name : o.scenes) loadScene(common, name), (void)0;  // fail on a bad name before any GPU work

    Context ctx(contextOptions(common, sweep ? std::vector<std::string>{} : o.scenes));
    const DeviceInfo& dev = ctx.info();
    if (defaultMode && defaultCulling(dev) == Culling::Off) {
        std::fill(cullings.begin(), cullings.end(), Culling::Off);
        o.culling = {cullingName(Culling::Off)};
    }
    for (Culling c : cullings) checkCulling(dev, c);
    std::vector<uint32_t> samples, skipped;
    for (uint32_t s : o.samples) (dev.supportsSamples(s) ? samples : skipped).push_back(s);
    if (samples.empty()) ctx.requireSamples(o.samples.front());  // names what is supported
    // Every level checked before any frame (checkTessellation: the scenes with patches check again).
    for (uint32_t l : o.tessLevels)
        if (l < 1 || (dev.tessellation && l > dev.maxTessellationLevel))
            throw Error(fmt::format("--tess-levels {}: levels run from 1 to the maxTessellationGenerationLevel {} of device '{}'",
                                    l, dev.maxTessellationLevel, dev.name));

    nlohmann::json j;
    j["schema"] = "visbuf-bench/1";
    j["device"] = {{"name", dev.name},
                   {"type", dev.typeName},
                   {"driver", dev.driverName + " " + dev.driverInfo},
                   {"vulkan", fmt::format("{}.{}.{}", VK_API_VERSION_MAJOR(dev.apiVersion),
                                          VK_API_VERSION_MINOR(dev.apiVersion), VK_API_VERSION_PATCH(dev.apiVersion))},
                   {"supported_samples", dev.supportedSampleCounts()},
                   {"robust_buffer_access2", ctx.robustEnabled()}};
    j["resolution"] = {o.width, o.height};
    j["frames"] = o.frames;
    j["warmup"] = o.warmup;
    j["samples"] = samples;
    j["skipped_samples"] = skipped;
    j["pipelines"] = o.pipelines;
    j["shading"] = o.shading;
    j["transparency"] = o.transparency;
    j["culling"] = o.culling;
    j["raster"] = o.raster;
    j["compute_raster_area"] = o.computeRasterArea;
    j["triangle_culling"] = o.triangleCulling;
    j["triangle_sweep"] = o.triangleSweep;
    j["material_sweep"] = o.materialSweep;
    j["mesh_processing"] = common.meshProcessing;
    j["command_line"] = common.commandLine;
    j["date"] = utcNow();
    j["git_revision"] = gitRevision();
    j["glibc_tunables"] = std::getenv("GLIBC_TUNABLES") ? std::getenv("GLIBC_TUNABLES") : "";

    const std::string csvPath = (std::filesystem::path(o.out) / "bench.csv").string();
    std::ofstream csv(csvPath);
    if (!csv) throw Error(fmt::format("{}: cannot open for writing", csvPath));
    csv << "scene,samples,pipeline,frame,pass,ms\n";
    Progress progress(uint64_t(o.scenes.size()) * samples.size() * (o.warmup + o.frames) * kinds.size());
    nlohmann::json scenes = nlohmann::json::array();
    std::vector<std::string> failures;  // configurations whose pictures are wrong
    // Test hook (tests/bench_quick.sh): the visibility pipeline with this
    // strategy draws corrupted IDs, a wrong picture the check must catch.
    const char* corrupt = std::getenv("VISBUF_BENCH_CORRUPT_IDS");
    for (size_t si = 0; si < o.scenes.size(); ++si) {
        Scene scene = sweep ? procgen::makeTriangleGrid(o.triangleSweep[si], o.height) : loadScene(common, o.scenes[si]);
        Camera camera = cameraFor(scene, o.camera);
        GpuScene gpuScene(ctx, scene);
        const SceneStats& st = gpuScene.stats();
        // Scenes with patches (paper §5.1): one entry per tessellation level,
        // named <scene>-L<level> (or -E<pixels> for adaptive levels).
        struct TessRun { uint32_t level; float edgePixels; std::string name; };
        std::vector<TessRun> tessRuns = {{kDefaultTessLevel, 0.0f, scene.name}};
        if (st.patches > 0) {
            tessRuns.clear();
            for (uint32_t l : o.tessLevels) tessRuns.push_back({l, 0.0f, fmt::format("{}-L{}", scene.name, l)});
            if (o.tessEdgePixels > 0)
                tessRuns.push_back({kDefaultTessLevel, o.tessEdgePixels, fmt::format("{}-E{:g}", scene.name, o.tessEdgePixels)});
        }
        for (const TessRun& tess : tessRuns) {
            if (&tess != &tessRuns.front()) progress.add(uint64_t(samples.size()) * (o.warmup + o.frames) * kinds.size());
            FrameSettings tessSettings;
            tessSettings.tessLevel = tess.level;
            tessSettings.tessEdgePixels = tess.edgePixels;
            checkTessellation(dev, scene, tessSettings);
            nlohmann::json sj;
            sj["name"] = tess.name;
            if (st.patches > 0) {
                sj["tess_level"] = tess.level;
                sj["tess_edge_pixels"] = tess.edgePixels;
                FrameSettings counted = tessSettings;
                counted.width = o.width, counted.height = o.height, counted.camera = camera;
                if (dev.pipelineStatistics) sj["rasterized_triangles"] = countRasterizedTriangles(ctx, gpuScene, counted);
            }
            sj["stats"] = {{"unique_vertices", st.uniqueVertices}, {"unique_triangles", st.uniqueTriangles},
                           {"rasterized_triangles", st.rasterizedTriangles}, {"instances", st.instances},
                           {"materials", st.materials}, {"lights", st.lights}, {"patches", st.patches}};
            sj["id_layout"] = gpuScene.ids().describe();
            if (auto paper = paperStats(scene.name))
                sj["paper"] = {{"unique_vertices", paper->uniqueVertices}, {"unique_triangles", paper->uniqueTriangles},
                               {"rasterized_triangles", paper->rasterizedTriangles},
                               {"lights_per_pixel", paper->lightsPerPixel},
                               {"shading_samples_per_covered_pixel", paper->shadingSamplesPerCoveredPixel}};
            nlohmann::json runs = nlohmann::json::array();
            for (uint32_t spp : samples) {
                FrameSettings fs;
                fs.width = o.width;
                fs.height = o.height;
                fs.samples = spp;
                fs.time = common.time;
                fs.camera = camera;
                fs.shadingStats = true;  // one extra store per pixel, in both record-based pipelines alike
                fs.tessLevel = tess.level;
                fs.tessEdgePixels = tess.edgePixels;
                std::vector<std::unique_ptr<Renderer>> renderers;
                std::vector<TransparencyMethod> methods;
                std::vector<PipelineKind> pipelineOf;  // each renderer's pipeline
                for (size_t k = 0; k < kinds.size(); ++k) {
                    fs.shading = strategies[k];
                    fs.culling = cullings[k];
                    fs.raster = rasters[k];
                    fs.computeRasterArea = o.computeRasterArea;
                    fs.triangleCulling = triangleCullings[k];
                    fs.corruptIds = corrupt && kinds[k] == PipelineKind::Visibility && shadingName(strategies[k]) == corrupt;
                    renderers.push_back(makeRenderer(kinds[k], ctx, gpuScene, fs));
                    fs.corruptIds = false;
                    methods.push_back(TransparencyMethod::Sorted);
                    pipelineOf.push_back(kinds[k]);
                }
                fs.culling = cullings.front();  // the other transparency methods run at the first mode
                fs.triangleCulling = triangleCullings.front();
                // The other methods with the default shading strategy.
                for (TransparencyMethod m : gpuScene.hasTransparency() ? extraMethods : std::vector<TransparencyMethod>{})
                    for (const std::string& name : o.pipelines)
                        if (PipelineKind k = parsePipeline(name); pipelineHasTransparency(k, m, spp)) {
                            fs.shading = defaultShading(dev, spp, o.width, o.height);
                            fs.transparency = m;
                            renderers.push_back(makeRenderer(k, ctx, gpuScene, fs));
                            methods.push_back(m);
                            pipelineOf.push_back(k);
                            progress.add(o.warmup + o.frames);
                            fs.transparency = TransparencyMethod::Sorted;
                        }
                std::string label = fmt::format("{} {} spp", tess.name, spp);
                // Each renderer's first picture (its first frame: no culling
                // history yet), to compare its last with.
                std::vector<Rgba8Image> first(renderers.size());
                auto picture = [&](size_t k) {
                    return Rgba8Image{o.width, o.height, readColorRGBA8(ctx, renderers[k]->color())};
                };
                auto firstFrame = [&](size_t k, uint32_t frame) {
                    if (frame == 0 && pipelineOf[k] != PipelineKind::Depth) first[k] = picture(k);
                };
                for (uint32_t i = 0; i < o.warmup; ++i)
                    for (size_t k = 0; k < renderers.size(); ++k)
                        renderers[k]->render(), firstFrame(k, i), progress.step(label + " warm-up");
                std::vector<Timings> timings(renderers.size());
                for (uint32_t f = 0; f < o.frames; ++f)
                    for (size_t k = 0; k < renderers.size(); ++k) {
                        FrameResult res = renderers[k]->render();
                        firstFrame(k, o.warmup + f);
                        timings[k].add(res);
                        for (auto& p : res.passes)
                            csv << tess.name << ',' << spp << ',' << renderers[k]->name() << ',' << f << ",\"" << p.name
                                << "\"," << p.ms << '\n';
                        progress.step(label);
                    }
                nlohmann::json run;
                run["samples"] = spp;
                // The last pictures, and each one's reference: the first
                // G-buffer's of its transparency method, else the first of
                // that method. OIT, the visibility pipeline's alone, is held
                // to the sorted reference too, as the OIT tests hold it to
                // the reference renderer (40 dB: the layers past its lists differ).
                std::vector<Rgba8Image> last(renderers.size());
                std::vector<int> reference(renderers.size(), -1);
                const PictureBound oitBound{40.0, 1.0};
                for (size_t k = 0; k < renderers.size(); ++k) {
                    if (first[k].pixels.empty()) continue;  // the depth pipeline draws no picture
                    last[k] = picture(k);
                    auto firstOf = [&](bool gbufferOnly) {
                        for (size_t q = 0; q < renderers.size(); ++q)
                            if (!first[q].pixels.empty() && methods[q] == methods[k] &&
                                (!gbufferOnly || pipelineOf[q] == PipelineKind::GBuffer))
                                return int(q);
                        return -1;
                    };
                    const int gbuffer = firstOf(true);
                    reference[k] = gbuffer >= 0 ? gbuffer : firstOf(false);
                }
                int sortedReference = -1;
                for (size_t k = 0; k < renderers.size() && sortedReference < 0; ++k)
                    if (methods[k] == TransparencyMethod::Sorted && reference[k] >= 0) sortedReference = reference[k];
                nlohmann::json pj = nlohmann::json::array();
                for (size_t k = 0; k < renderers.size(); ++k) {
                    Renderer& r = *renderers[k];
                    const bool depthOnly = pipelineOf[k] == PipelineKind::Depth;  // no image
                    nlohmann::json p;
                    p["pipeline"] = r.name();
                    if (!depthOnly) {
                        // A timing of a wrong picture is reported as a failure, never as a time.
                        nlohmann::json check;
                        check["first_frame"] = pictureCheck(last[k], first[k], kSamePicture);
                        check["reference"] = pictureCheck(last[k], last[size_t(reference[k])], kSamePicture);
                        check["reference"]["pipeline"] = renderers[size_t(reference[k])]->name();
                        bool ok = check["first_frame"]["ok"] && check["reference"]["ok"];
                        if (methods[k] == TransparencyMethod::Oit && sortedReference >= 0) {
                            check["sorted_reference"] = pictureCheck(last[k], last[size_t(sortedReference)], oitBound);
                            check["sorted_reference"]["pipeline"] = renderers[size_t(sortedReference)]->name();
                            ok = ok && check["sorted_reference"]["ok"];
                        }
                        check["ok"] = ok;
                        p["check"] = check;
                        if (!ok) {
                            std::string why;
                            for (const char* what : {"first_frame", "reference", "sorted_reference"})
                                if (check.contains(what) && !check[what]["ok"])
                                    why += fmt::format("{}{} {:.1f} dB, {:.3f}% over {}/255", why.empty() ? "" : "; ",
                                                       std::string(what) == "first_frame" ? "vs its first frame"
                                                       : fmt::format("vs {}", check[what]["pipeline"].get<std::string>()),
                                                       check[what]["psnr_db"].get<double>(),
                                                       100.0 * check[what]["fraction_over"].get<double>(), kChannelThreshold);
                            p["failed"] = why;
                            failures.push_back(fmt::format("{} {} spp {}: wrong picture ({})", tess.name, spp, r.name(), why));
                        }
                    }
                    if (k < kinds.size() && kinds[k] == PipelineKind::Visibility) p["shading"] = shadingName(strategies[k]);
                    if (k >= kinds.size()) p["shading"] = shadingName(defaultShading(dev, spp, o.width, o.height));
                    if (gpuScene.hasTransparency() && !depthOnly) p["transparency"] = transparencyName(methods[k]);
                    if (auto oit = readOit(ctx, r, false))
                        p["transparent_lists"] = transparentListsJson(*oit);
                    p["culling"] = cullingJson(ctx, r);
                    if (!p.contains("failed")) {
                        p["frame_median_ms"] = timings[k].frame();
                        p["passes"] = passStats(timings[k]);
                    }
                    nlohmann::json res = nlohmann::json::array();
                    uint64_t total = 0;
                    for (auto& ri : r.resources()) res.push_back({{"name", ri.name}, {"bytes", ri.bytes}}), total += ri.bytes;
                    p["resources"] = res;
                    p["resource_bytes"] = total;
                    if (const Buffer* counts = r.shadingCounts()) {
                        uint64_t covered = 0, records = 0;
                        for (uint32_t c : readBufferAs<uint32_t>(ctx, *counts)) covered += c > 0, records += c;
                        p["shading_samples_per_covered_pixel"] = covered ? double(records) / double(covered) : 0.0;
                    }
                    if (!depthOnly) {
                        std::string img = fmt::format("images/{}_{}_{}spp.png", tess.name, r.name(), spp);
                        writePng((std::filesystem::path(o.out) / img).string(), last[k]);
                        p["image"] = img;
                    }
                    if (k == firstVisibility) {  // light lists and coverage: the same for every strategy
                        FrameReadback fr = readFrame(ctx, r);
                        run["lights_per_covered_pixel"] = fr.lightsPerCoveredPixel();
                        run["covered_pixels"] = fr.coveredPixels();
                        run["dropped_light_entries"] = fr.droppedLights;
                    }
                    pj.push_back(p);
                }
                run["pipelines"] = pj;
                runs.push_back(run);
            }
            sj["runs"] = runs;
            scenes.push_back(sj);
        }
    }
    j["scenes"] = scenes;
    const std::string jsonPath = (std::filesystem::path(o.out) / "bench.json").string();
    std::ofstream json(jsonPath);
    json << j.dump(2) << "\n";
    csv.flush();
    if (!json || !csv) throw Error(fmt::format("{}: write failed", !json ? jsonPath : csvPath));
    fmt::print("wrote {}/bench.json and bench.csv ({} on {})\n", o.out, o.quick ? "quick sweep" : "sweep", dev.name);
    if (!skipped.empty()) {
        std::string s;
        for (uint32_t n : skipped) s += (s.empty() ? "" : ", ") + std::to_string(n);
        fmt::print("skipped sample counts the device does not support: {}\n", s);
    }
    if (ctx.validationErrors() > 0) {
        fmt::print(stderr, "visbuf: error: {} Vulkan validation errors\n", ctx.validationErrors());
        return 1;
    }
    for (const std::string& f : failures) fmt::print(stderr, "visbuf: error: {}; not timed\n", f);
    return failures.empty() ? 0 : kExitWrongPictures;
}

}  // namespace vb::app
