// The visbuf program as a user runs it: outputs, formats, and one clear error
// line with a non-zero status for bad requests. Every GPU command runs with
// --validate, which turns any validation error into a failure.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/image_io.h"
#include "gltf_writer.h"
#include "gpu_test.h"
#include "scene/scene_io.h"

namespace vb::test {
namespace {

struct CliRun {
    int status = -1;
    std::string out, err;
};

CliRun visbuf(const std::string& args) {
    auto dir = std::filesystem::temp_directory_path();
    std::string errPath = dir / ("visbuf_cli_err_" + std::to_string(::getpid()));
    std::string cmd = std::string(VB_VISBUF_EXE) + " " + args + " 2>" + errPath;
    CliRun r;
    FILE* p = popen(cmd.c_str(), "r");
    std::array<char, 4096> buf;
    size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
    int st = pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    std::ifstream e(errPath);
    std::stringstream ss;
    ss << e.rdbuf();
    r.err = ss.str();
    std::filesystem::remove(errPath);
    return r;
}

std::string tmp(const std::string& name) { return std::filesystem::temp_directory_path() / ("visbuf_cli_" + name); }

size_t lines(const std::string& s) { return std::count(s.begin(), s.end(), '\n'); }

TEST(Cli, InfoListsDevicesAndLimits) {
    CliRun r = visbuf("info");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("MSAA sample counts"), std::string::npos);
    EXPECT_NE(r.out.find("maxStorageBufferRange"), std::string::npos);
    EXPECT_NE(r.out.find("subgroup size"), std::string::npos);
    EXPECT_NE(r.out.find("timestamps: yes"), std::string::npos);
    EXPECT_NE(r.out.find("default device"), std::string::npos);
}

TEST(Cli, ScenesPrintsPaperStatistics) {
    CliRun r = visbuf("scenes spheres");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("92720"), std::string::npos) << r.out;  // ours and the paper's rasterized triangles
    EXPECT_NE(r.out.find("32-bit"), std::string::npos) << r.out;
}

TEST(Cli, RenderWritesImageStatsAndIdDump) {
    std::string png = tmp("spheres.png"), stats = tmp("spheres.json"), ids = tmp("spheres.ids");
    CliRun r = visbuf("render --validate --scene spheres --samples 4 --width 96 --height 64 --out " + png + " --stats " +
                   stats + " --dump-ids " + ids);
    ASSERT_EQ(r.status, 0) << r.err;
    Rgba8Image img = readPng(png);
    EXPECT_EQ(img.width, 96u);
    EXPECT_EQ(img.height, 64u);
    EXPECT_EQ(std::filesystem::file_size(ids), 96u * 64u * 4u * 8u);
    std::ifstream f(stats);
    std::stringstream ss;
    ss << f.rdbuf();
    EXPECT_NE(ss.str().find("\"shading_samples_per_covered_pixel\""), std::string::npos);
    EXPECT_NE(ss.str().find("\"visibility IDs\""), std::string::npos);

    // The dump decodes to valid IDs or the background pair.
    const Scene& scene = paperScene("spheres");
    std::ifstream d(ids, std::ios::binary);
    std::vector<uint32_t> words(96 * 64 * 4 * 2);
    d.read(reinterpret_cast<char*>(words.data()), std::streamsize(words.size() * 4));
    size_t covered = 0;
    for (size_t i = 0; i < words.size(); i += 2) {
        if (words[i] == 0xFFFFFFFFu) {
            EXPECT_EQ(words[i + 1], 0xFFFFFFFFu);
            continue;
        }
        ASSERT_LT(words[i], scene.instances.size());
        ASSERT_LT(words[i + 1], 760u);
        ++covered;
    }
    EXPECT_GT(covered, words.size() / 8);
}

// Each --view writes that view's false colours of the frame: exactly
// renderDebugView of the same frame rendered here, and not the shaded image.
TEST(Cli, DebugViewsRender) {
    const Scene& scene = paperScene("spheres");
    RenderedFrame f = renderVisibility(scene, smallFrame(scene, 4, 64, 48));
    for (std::string view : {"ids", "instances", "materials", "tiles", "samples", "lights"}) {
        std::string png = tmp("view_" + view + ".png");
        CliRun r = visbuf("render --validate --scene spheres --samples 4 --width 64 --height 48 --view " + view + " --out " + png);
        ASSERT_EQ(r.status, 0) << view << ": " << r.err;
        Rgba8Image img = readPng(png);
        Rgba8Image want = renderDebugView(f.readback, parseDebugView(view));
        ASSERT_EQ(img.pixels.size(), want.pixels.size()) << view;
        size_t differing = 0;
        for (size_t i = 0; i < img.pixels.size(); ++i) differing += img.pixels[i] != want.pixels[i];
        EXPECT_EQ(differing, 0u) << view << ": bytes that are not the debug view's";
        EXPECT_NE(img.pixels, f.color) << view << ": the shaded image";
        std::set<uint32_t> colours;
        for (size_t i = 0; i < img.pixels.size(); i += 4)
            colours.insert(img.pixels[i] | img.pixels[i + 1] << 8 | img.pixels[i + 2] << 16);
        EXPECT_GE(colours.size(), 2u) << view << ": one flat colour";
    }
}

TEST(Cli, CameraFileOverridesCamera) {
    std::string cam = tmp("cam.json"), a = tmp("cam_a.png"), b = tmp("cam_b.png");
    Camera c = paperScene("spheres").camera;
    writeCameraFile(cam, c);
    ASSERT_EQ(visbuf("render --validate --scene spheres --width 64 --height 48 --out " + a).status, 0);
    ASSERT_EQ(visbuf("render --validate --scene spheres --width 64 --height 48 --camera " + cam + " --out " + b).status, 0);
    EXPECT_EQ(readPng(a).pixels, readPng(b).pixels);  // the default camera, through a file
    c.position = c.position * 2.0f;
    writeCameraFile(cam, c);
    ASSERT_EQ(visbuf("render --validate --scene spheres --width 64 --height 48 --camera " + cam + " --out " + b).status, 0);
    EXPECT_NE(readPng(a).pixels, readPng(b).pixels);
}

TEST(Cli, ExportWritesObjAndCamera) {
    std::string obj = tmp("export.obj");
    CliRun r = visbuf("export --scene spheres --out " + obj);
    ASSERT_EQ(r.status, 0) << r.err;
    std::string cam = obj.substr(0, obj.size() - 4) + ".camera.json";
    EXPECT_TRUE(std::filesystem::exists(cam));
    Camera c = readCameraFile(cam);
    EXPECT_EQ(c.position, paperScene("spheres").camera.position);
    std::ifstream f(obj);
    std::string line;
    size_t objects = 0, faces = 0;
    while (std::getline(f, line)) {
        objects += line.rfind("o ", 0) == 0;
        faces += line.rfind("f ", 0) == 0;
    }
    EXPECT_EQ(objects, 122u);
    EXPECT_EQ(faces, 92720u);
}


// Bad requests: one line on stderr naming the problem, non-zero status.
void expectCleanError(const CliRun& r, int status, const std::string& needle) {
    EXPECT_EQ(r.status, status) << r.err;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
}

// glTF export from the command line: the file renders, and what glTF cannot
// hold of a paper scene (its procedural surfaces) is said on stderr.
TEST(Cli, ExportWritesGltfThatRenders) {
    for (const char* ext : {".gltf", ".glb"}) {
        const std::string out = tmp(std::string("export") + ext);
        CliRun r = visbuf("export --scene spheres --out " + out);
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_NE(r.err.find("note: " + out + ": procedural surface shaders"), std::string::npos) << r.err;
        EXPECT_NE(r.out.find("4 materials"), std::string::npos) << r.out;
        CliRun again = visbuf("render --validate --scene " + out + " --width 64 --height 36 --out " + tmp("export.png"));
        EXPECT_EQ(again.status, 0) << again.err;
        std::filesystem::remove(out);
        std::filesystem::remove(std::filesystem::path(out).replace_extension(".bin"));
    }
    expectCleanError(visbuf("export --scene spheres --out " + tmp("export.fbx")), 2, "export writes .gltf, .glb or .obj");
}

TEST(Cli, UnsupportedSampleCountNamesSupportedOnes) {
    const DeviceInfo& d = gpu().info();
    if (d.supportsSamples(2) && d.supportsSamples(8))
        std::printf("note: %s supports 2 and 8 samples; only the count outside 1/2/4/8 is checked\n", d.name.c_str());
    for (uint32_t n : {2u, 8u}) {
        if (d.supportsSamples(n)) continue;
        std::string supported;
        for (uint32_t s : d.supportedSampleCounts()) supported += (supported.empty() ? "" : ", ") + std::to_string(s);
        CliRun r = visbuf("render --scene spheres --samples " + std::to_string(n) + " --width 32 --height 32 --out " + tmp("x.png"));
        expectCleanError(r, 2, "supported: " + supported);
    }
    expectCleanError(visbuf("render --scene spheres --samples 3 --out " + tmp("x.png")), 2, "must be 1, 2, 4 or 8");
}

TEST(Cli, BadInputGetsOneClearLine) {
    expectCleanError(visbuf("render --scene nosuch --out " + tmp("x.png")), 2, "unknown scene 'nosuch'");
    expectCleanError(visbuf("render --scene spheres --width 0 --out " + tmp("x.png")), 2, "--width");
    expectCleanError(visbuf("render --scene spheres --out /nonexistent-dir/x.png"), 2, "does not exist");
    expectCleanError(visbuf("render --scene spheres --device nosuchgpu --out " + tmp("x.png")), 2, "no Vulkan device matches");
    std::string cam = tmp("bad_cam.json");
    std::ofstream(cam) << "{\"position\": [0, 0, 1]}";
    expectCleanError(visbuf("render --scene spheres --camera " + cam + " --out " + tmp("x.png")), 2, cam);
    expectCleanError(visbuf("render --scene spheres --view nosuch --out " + tmp("x.png")), 2, "--view");
    expectCleanError(visbuf("export --scene nosuch --out " + tmp("x.obj")), 2, "unknown scene");
    expectCleanError(visbuf("render --scene spheres --shading nosuch --out " + tmp("x.png")), 2, "--shading");
    expectCleanError(visbuf("bench --shading paper,nosuch --quick --out " + tmp("b")), 2, "--shading");
    expectCleanError(visbuf("render --scene spheres-6m --out " + tmp("x.png")), 2,
                     "the material count must be 1 or a multiple of 4");
    expectCleanError(visbuf("render --scene spheres --mesh-processing maybe --out " + tmp("x.png")), 2, "--mesh-processing");
    expectCleanError(visbuf("bench --mesh-processing 1 --quick --out " + tmp("b")), 2, "--mesh-processing");
    expectCleanError(visbuf("view --mesh-processing yes --frames 1"), 2, "--mesh-processing");
    // Patches: a level past the device's maximum, or none.
    const uint32_t over = gpu().info().maxTessellationLevel + 1;
    expectCleanError(visbuf("render --scene tessellated --width 32 --height 18 --tess-level " + std::to_string(over) +
                            " --out " + tmp("x.png")),
                     2, "maxTessellationGenerationLevel");
    expectCleanError(visbuf("render --scene tessellated --width 32 --height 18 --tess-level 0 --out " + tmp("x.png")), 2,
                     "tessellation level 0");
    expectCleanError(visbuf("bench --scenes tessellated --tess-levels 4," + std::to_string(over) + " --quick --out " + tmp("b")),
                     2, "maxTessellationGenerationLevel");
    // A frame larger than the device's memory is refused before anything is
    // allocated (where the device has less than the 16k frame's ~7 GiB).
    if (gpu().info().deviceMemoryBytes < (uint64_t(6) << 30))
        expectCleanError(visbuf("render --scene spheres --width 16384 --height 16384 --out " + tmp("x.png")), 2,
                         "of device memory");
}

// --mesh-processing off shows a file's meshes as stored: simple_skin's 24
// vertices hold 10 distinct ones, which processing (the default) welds.
TEST(Cli, MeshProcessingSwitch) {
    const std::string file = assimpGltf2("simple_skin/simple_skin.gltf");
    if (!std::filesystem::exists(file)) GTEST_SKIP() << "assimp-testmodels not installed";
    auto vertices = [](const std::string& out) {
        size_t at = out.find("unique vertices");
        return at == std::string::npos ? std::string() : std::to_string(std::stoull(out.substr(at + 15)));
    };
    CliRun on = visbuf("scenes " + file), off = visbuf("scenes " + file + " --mesh-processing off");
    ASSERT_EQ(on.status, 0) << on.err;
    ASSERT_EQ(off.status, 0) << off.err;
    EXPECT_EQ(vertices(on.out), "10") << on.out;
    EXPECT_EQ(vertices(off.out), "24") << off.out;
    EXPECT_EQ(vertices(visbuf("scenes " + file + " --mesh-processing on").out), "10");
    std::string stats = tmp("skin.json");
    CliRun r = visbuf("render --validate --scene " + file + " --mesh-processing off --width 32 --height 32 --out " +
                      tmp("skin.png") + " --stats " + stats);
    ASSERT_EQ(r.status, 0) << r.err;
    std::ifstream in(stats);
    std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(json.find("\"mesh_processing\": false"), std::string::npos) << json;
    EXPECT_NE(visbuf("render --help").out.find("--mesh-processing"), std::string::npos);
}

// Every command that takes a scene takes a glTF file, and refuses a bad one
// with one line naming the file, before any GPU work.
TEST(Cli, SceneFilesInEveryCommand) {
    const std::string box = assimpGltf2("BoxTextured-glTF-Binary/BoxTextured.glb");
    const std::string bad = assimpGltf2("wrongTypes/badNumber.gltf");
    if (!std::filesystem::exists(box) || !std::filesystem::exists(bad)) GTEST_SKIP() << "assimp-testmodels not installed";
    std::string empty = tmp("empty.glb");
    std::ofstream(empty).close();
    for (const std::string& file : {bad, empty, tmp("missing.gltf")}) {
        expectCleanError(visbuf("render --validate --scene " + file + " --out " + tmp("x.png")), 2, file);
        expectCleanError(visbuf("bench --validate --quick --scenes " + file + " --out " + tmp("bench")), 2, file);
        expectCleanError(visbuf("scenes " + file), 2, file);
        expectCleanError(visbuf("export --scene " + file + " --out " + tmp("x.obj")), 2, file);
    }
    std::string png = tmp("box.png"), stats = tmp("box.json");
    CliRun r = visbuf("render --validate --scene " + box + " --pipeline all --samples 1 --width 96 --height 64 --out " +
                      png + " --stats " + stats);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(readPng(png).width, 96u * 3);
    std::ifstream in(stats);
    std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // A scene file is untrusted input: robustBufferAccess2 is on wherever the device has it.
    bool hasRobust = visbuf("info").out.find("robustBufferAccess2: yes") != std::string::npos;
    EXPECT_NE(json.find(std::string("\"robust_buffer_access2\": ") + (hasRobust ? "true" : "false")), std::string::npos) << json;
    r = visbuf("bench --validate --quick --scenes " + box + " --out " + tmp("bench_box"));
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(std::filesystem::exists(tmp("bench_box") + "/bench.json"));
    r = visbuf("export --scene " + box + " --out " + tmp("box.obj"));
    EXPECT_EQ(r.status, 0) << r.err;
}

// What a file loses reaches every command's user on stderr: one line per
// kind (visbuf scenes lists them on stdout), or past a few a count.
TEST(Cli, LoadWarningsReachStderr) {
    using namespace vb::test::gltf;
    auto write = [](const std::string& name, const std::vector<std::string>& unread) {
        Bin bin;
        json d = triangleDoc(bin);
        size_t off = bin.add(std::vector<float>(6, 0.5f));
        int uv = addAccessor(d, addView(d, off, 24), kFloat, 3, "VEC2");
        for (const std::string& attribute : unread) d["meshes"][0]["primitives"][0]["attributes"][attribute] = uv;
        d["meshes"][0]["primitives"].push_back(d["meshes"][0]["primitives"][0]);  // the same losses twice
        std::string path = tmp(name);
        std::ofstream(path) << embedded(d, bin);
        return path;
    };
    const std::string few = write("unread.gltf", {"TEXCOORD_2", "TEXCOORD_3"});
    CliRun r = visbuf("render --validate --scene " + few + " --width 32 --height 32 --out " + tmp("unread.png"));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find("warning: " + few + ": ignores TEXCOORD_2 and higher"), std::string::npos) << r.err;
    r = visbuf("export --scene " + few + " --out " + tmp("unread.obj"));
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("ignores TEXCOORD_2 and higher"), std::string::npos) << r.err;
    r = visbuf("scenes " + few);  // lists them itself, on stdout
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("ignores TEXCOORD_2 and higher"), std::string::npos) << r.out;
    EXPECT_EQ(r.err.find("ignores"), std::string::npos) << r.err;

    const std::string many = write("many.gltf", {"_A", "_B", "_C", "_D", "_E", "_F"});
    r = visbuf("render --validate --scene " + many + " --width 32 --height 32 --out " + tmp("many.png"));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find("6 load warnings; `visbuf scenes " + many + "` lists them"), std::string::npos) << r.err;
}

// --transparency oit: the visibility pipeline's per-pixel lists, their
// counters in the report and --stats; one line for a pipeline without it.
TEST(Cli, TransparencyMethods) {
    std::string stats = tmp("oit_stats.json");
    CliRun r = visbuf("render --validate --scene glass --transparency oit --oit-nodes 0.5 --width 160 --height 90 --out " +
                      tmp("oit.png") + " --stats " + stats);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("visibility+oit glass"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("transparent lists:"), std::string::npos) << r.out;
    std::ifstream f(stats);
    std::string json((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    for (const char* key : {"\"transparent_lists\"", "\"node_capacity\": 7200", "\"nodes_dropped_pool_full\"",
                            "\"overflow_pixels\"", "transparent list nodes"})
        EXPECT_NE(json.find(key), std::string::npos) << key;
    EXPECT_EQ(json.find("\"nodes_dropped_pool_full\": 0,"), std::string::npos) << "half a node per pixel cannot hold glass";
    expectCleanError(visbuf("render --scene glass --pipeline gbuffer --transparency oit --out " + tmp("x.png")), 2,
                     "the gbuffer pipeline does not have it");
    expectCleanError(visbuf("render --scene glass --pipeline all --transparency oit --out " + tmp("x.png")), 2,
                     "does not have it");
    expectCleanError(visbuf("render --scene glass --transparency stochastic --out " + tmp("x.png")), 2,
                     "--transparency stochastic needs at least 4 samples per pixel");
    expectCleanError(visbuf("bench --transparency sorted,nosuch --quick --out " + tmp("b")), 2, "--transparency");
}

}  // namespace
}  // namespace vb::test

namespace vb::test {
namespace {

// --culling frustum: the culling pass's counts in --stats, every pipeline
// named with its mode in a bench, one line for a mode that does not exist.
TEST(Cli, CullingModes) {
    std::string stats = tmp("cull_stats.json");
    CliRun r = visbuf("render --validate --scene warehouse --pipeline all --culling frustum --width 160 --height 90 --out " +
                      tmp("cull.png") + " --stats " + stats);
    ASSERT_EQ(r.status, 0) << r.err;
    std::ifstream f(stats);
    std::string json((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    for (const char* key : {"\"mode\": \"frustum\"", "\"clusters\": 46449", "\"triangles\": 559604", "\"drawn_triangles\"",
                            "\"frustum_culled_triangles\"", "\"cone_culled_clusters\"", "\"visibility@frustum\""})
        EXPECT_NE(json.find(key), std::string::npos) << key;
    r = visbuf("bench --scenes spheres --pipelines visibility,depth --shading pixel --samples 1 --culling off,frustum --quick --out " +
               tmp("cull_bench"));
    ASSERT_EQ(r.status, 0) << r.err;
    std::ifstream b(tmp("cull_bench") + "/bench.json");
    std::string bj((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
    for (const char* key : {"\"visibility@frustum\"", "\"depth@frustum\"", "\"mode\": \"off\"", "\"drawn_clusters\""})
        EXPECT_NE(bj.find(key), std::string::npos) << key;
    // Occlusion culling with and without its triangle steps, interleaved: the second under a name of its own.
    r = visbuf("bench --scenes spheres --pipelines depth --samples 1 --triangle-culling on,off --quick --out " +
               tmp("tri_bench"));
    ASSERT_EQ(r.status, 0) << r.err;
    std::ifstream tb(tmp("tri_bench") + "/bench.json");
    bj.assign(std::istreambuf_iterator<char>(tb), std::istreambuf_iterator<char>());
    for (const char* key : {"\"pipeline\": \"depth\"", "\"pipeline\": \"depth@clusters\"", "\"triangle_culling\": true",
                            "\"triangle_culling\": false"})
        EXPECT_NE(bj.find(key), std::string::npos) << key;
    // The default: occlusion culling, the pipeline under its own name; its
    // third frame (two warm-up frames) culls by occlusion.
    r = visbuf("render --validate --scene warehouse --width 160 --height 90 --warmup 2 --out " + tmp("occ.png") +
               " --stats " + stats);
    ASSERT_EQ(r.status, 0) << r.err;
    std::ifstream g(stats);
    json.assign(std::istreambuf_iterator<char>(g), std::istreambuf_iterator<char>());
    for (const char* key : {"\"mode\": \"occlusion\"", "\"pipeline\": \"visibility\"", "\"occlusion_culled_triangles\"",
                            "\"late_drawn_clusters\"", "\"redrawn_clusters\""})
        EXPECT_NE(json.find(key), std::string::npos) << key;
    EXPECT_EQ(json.find("\"occlusion_culled_triangles\": 0,"), std::string::npos) << json;
    expectCleanError(visbuf("render --scene spheres --culling nosuch --out " + tmp("x.png")), 2, "--culling");
    // The compute rasterizer: its counts, its name, and its refusal without culling.
    r = visbuf("render --validate --scene spheres --raster hybrid --width 160 --height 90 --out " + tmp("cr.png") +
               " --stats " + stats);
    ASSERT_EQ(r.status, 0) << r.err;
    std::ifstream h(stats);
    json.assign(std::istreambuf_iterator<char>(h), std::istreambuf_iterator<char>());
    for (const char* key : {"\"raster\": \"hybrid\"", "\"visibility~hybrid\"", "\"compute_rasterized_triangles\""})
        EXPECT_NE(json.find(key), std::string::npos) << key;
    expectCleanError(visbuf("render --scene spheres --culling off --raster compute --out " + tmp("x.png")), 2,
                     "raster 'compute' rasterizes the clusters culling classifies");
}

TEST(Cli, AllPipelinesSideBySideWithDifference) {
    std::string png = tmp("all.png"), diff = tmp("all.diff.png"), stats = tmp("all.json");
    CliRun r = visbuf("render --validate --scene spheres --pipeline all --samples 4 --width 80 --height 48 --out " + png +
                      " --stats " + stats);
    ASSERT_EQ(r.status, 0) << r.err;
    Rgba8Image side = readPng(png), d = readPng(diff);
    EXPECT_EQ(side.width, 3u * 80u);  // visibility | gbuffer | forward
    EXPECT_EQ(side.height, 48u);
    EXPECT_EQ(d.width, 2u * 80u);     // |visibility - gbuffer| | |visibility - forward|
    EXPECT_NE(r.out.find("gbuffer / visibility frame time"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("visibility vs forward: PSNR"), std::string::npos) << r.out;
    std::ifstream f(stats);
    std::stringstream ss;
    ss << f.rdbuf();
    for (const char* key : {"\"gbuffer position\"", "\"comparisons\"", "\"depth\"", "\"forward\"", "\"lighting\""})
        EXPECT_NE(ss.str().find(key), std::string::npos) << key;
}

TEST(Cli, DepthPipelineNeedsNoImage) {
    CliRun r = visbuf("render --validate --scene spheres --pipeline depth --samples 4 --width 64 --height 48");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("depth spheres"), std::string::npos) << r.out;
    expectCleanError(visbuf("render --scene spheres --pipeline gbuffer --view ids --out " + tmp("x.png")), 2,
                     "--pipeline visibility");
    expectCleanError(visbuf("render --scene spheres --pipeline deferred --out " + tmp("x.png")), 2, "--pipeline");
}

}  // namespace
}  // namespace vb::test
