// Shared fixture of the GPU tests: a Vulkan context on the default device
// (lavapipe here) under the Khronos validation layer. Every test fails on any
// validation error it caused.
#pragma once

#include <array>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <memory>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include "core/image_compare.h"
#include "core/image_io.h"
#include "gpu/context.h"
#include "render/renderer.h"
#include "render/gpu_scene.h"
#include "render/visibility/readback.h"
#include "scene/procedural.h"

// At the top of a test that needs `samples` per pixel: skips where the device
// lacks them (scripts/test.sh counts the skips), fails under --all-samples.
#define VB_REQUIRE_SAMPLES(samples)                                                                          \
    do {                                                                                                     \
        if (!supports(samples)) {                                                                            \
            if (allSamplesRequired()) FAIL() << (samples) << " samples unsupported on " << gpu().info().name; \
            GTEST_SKIP() << (samples) << " samples unsupported on " << gpu().info().name;                    \
        }                                                                                                    \
    } while (0)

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

// Debian's assimp-testmodels glTF 2.0 files (scripts/setup.sh installs them).
inline std::string assimpGltf2(const std::string& relative) { return "/usr/share/assimp/models/glTF2/" + relative; }

// A parameterized case: a scene at a sample count, printed "spheres 4 spp",
// named "spheres_4spp" (caseName).
struct SceneCase {
    std::string scene;
    uint32_t samples;
};
inline void PrintTo(const SceneCase& c, std::ostream* os) { *os << c.scene << " " << c.samples << " spp"; }
// The paper's three scenes at every sample count of the paper (1, 2, 4, 8);
// the counts a device lacks skip (VB_REQUIRE_SAMPLES).
inline std::vector<SceneCase> paperSceneCases() {
    std::vector<SceneCase> out;
    for (const char* scene : {"warehouse", "ecosystem", "spheres"})
        for (uint32_t spp : {1u, 2u, 4u, 8u}) out.push_back({scene, spp});
    return out;
}
template <class C>
std::string caseName(const ::testing::TestParamInfo<C>& info) {
    return info.param.scene + "_" + std::to_string(info.param.samples) + "spp";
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
    // scripts/test.sh --all-samples (VISBUF_ALL_SAMPLES=1): a sample count the
    // device lacks fails the test instead of skipping it (for runs on a GPU).
    static bool allSamplesRequired() { return std::getenv("VISBUF_ALL_SAMPLES") != nullptr; }

private:
    uint32_t errorsBefore_ = 0;
};

// Renders one frame of the visibility pipeline and reads everything back.
struct RenderedFrame {
    std::unique_ptr<GpuScene> scene;
    std::unique_ptr<Renderer> pipeline;
    FrameReadback readback;
    std::vector<uint8_t> color;  // sRGB RGBA8
};

inline RenderedFrame renderVisibility(const Scene& scene, FrameSettings s) {
    RenderedFrame f;
    f.scene = std::make_unique<GpuScene>(gpu(), scene);
    f.pipeline = makeRenderer(PipelineKind::Visibility, gpu(), *f.scene, s);
    f.pipeline->render();
    f.readback = readFrame(gpu(), *f.pipeline);
    f.color = readColorRGBA8(gpu(), f.pipeline->color());
    return f;
}

// What names a sample's shading record (id_encoding.h): its ID and, in
// scenes with patches, its patch UV.
inline std::array<uint32_t, 3> recordKey(const FrameReadback& r, uint32_t x, uint32_t y, uint32_t s) {
    const glm::uvec2 id = r.id(x, y, s);
    const size_t i = (size_t(y) * r.width + x) * r.samples + s;
    return {id.x, id.y, r.patchUv.empty() ? 0u : glm::packHalf2x16(r.patchUv[i])};
}

// Per pixel, the number of distinct visibility IDs among its samples (paper
// §3.3: the shading records a pixel must get), recomputed from the read-back IDs.
inline std::vector<uint32_t> cpuUniqueIdCounts(const FrameReadback& r) {
    std::vector<uint32_t> out(size_t(r.width) * r.height);
    for (uint32_t y = 0; y < r.height; ++y)
        for (uint32_t x = 0; x < r.width; ++x) {
            std::set<std::array<uint32_t, 3>> unique;
            for (uint32_t s = 0; s < r.samples; ++s)
                if (r.id(x, y, s).x != vbgl::kBackgroundId) unique.insert(recordKey(r, x, y, s));
            out[size_t(y) * r.width + x] = uint32_t(unique.size());
        }
    return out;
}

// A steep checkerboard at grazing angles: mip selection from the visibility
// pipeline's analytic differentials must match the hardware derivatives.
inline Scene grazingCheckerboard() {
    Scene scene;
    scene.name = "grazing-checkerboard";
    Mesh plane;
    const float extent = 200.0f;
    plane.vertices = {{{-extent, 0, -extent}, {0, 1, 0}, {0, 0}}, {{extent, 0, -extent}, {0, 1, 0}, {100, 0}},
                      {{extent, 0, extent}, {0, 1, 0}, {100, 100}}, {{-extent, 0, extent}, {0, 1, 0}, {0, 100}}};
    plane.indices = {0, 2, 1, 0, 3, 2};
    scene.meshes.push_back(plane);
    Texture tex;
    tex.name = "checker";
    tex.width = tex.height = 256;
    tex.mips.emplace_back(256 * 256 * 4);
    for (uint32_t y = 0; y < 256; ++y)
        for (uint32_t x = 0; x < 256; ++x) {
            bool white = ((x / 8) + (y / 8)) % 2 == 0;
            uint8_t* p = &tex.mips[0][(y * 256 + x) * 4];
            p[0] = white ? 240 : 20, p[1] = white ? 240 : 40, p[2] = white ? 240 : 90, p[3] = 255;
        }
    generateMips(tex);
    scene.textures.push_back(tex);
    Material m;
    m.name = "checker";
    m.surface = SurfaceShader::Textured;
    m.texture = 0;
    m.diffuse = glm::vec3(1.0f);
    m.params = glm::vec4(1.0f);
    scene.materials.push_back(m);
    // Tilted a little about z so the checker lines cross pixels diagonally too.
    scene.instances.push_back({glm::rotate(glm::mat4(1.0f), 0.2f, glm::vec3(0, 1, 0)), 0, 0});
    for (int i = 0; i < 8; ++i)
        scene.lights.push_back({{-60.0f + 20.0f * i, 6.0f, -40.0f + 10.0f * (i % 3)}, 150.0f, glm::vec3(600.0f)});
    scene.camera.position = {0, 1.5f, 30};
    scene.camera.target = {0, 0, -100};  // about 1 degree above the horizon far away: grazing
    scene.camera.fovYDegrees = 50;
    scene.camera.farPlane = 2000;
    scene.clearColor = {0.3f, 0.4f, 0.6f};
    return scene;
}

// The golden images (tests/golden/<name>.png) and their tolerance: a pixel
// differs when any channel differs by more than 5/255; at most 0.1% may.
// Renders are deterministic on one driver: the tolerance absorbs driver and
// rasterizer differences (edge coverage, transcendental precision).
constexpr int kGoldenChannelTolerance = 5;
constexpr double kGoldenMaxDifferingFraction = 0.001;
inline std::string goldenPath(const std::string& name) {
    return std::string(VB_SOURCE_DIR) + "/tests/golden/" + name + ".png";
}
// Fails the test where `img` is outside the tolerance of golden `name`, and writes it beside the temp files.
inline void expectMatchesGolden(const std::string& name, const Rgba8Image& img) {
    const std::string golden = goldenPath(name);
    ASSERT_TRUE(std::filesystem::exists(golden)) << golden << " missing (VISBUF_UPDATE_GOLDEN=1 writes it)";
    Rgba8Image ref = readPng(golden);
    ASSERT_EQ(ref.width, img.width);
    ASSERT_EQ(ref.height, img.height);
    uint64_t differing = 0;
    int maxDiff = 0;
    for (size_t i = 0; i < size_t(img.width) * img.height; ++i) {
        int d = 0;
        for (int ch = 0; ch < 3; ++ch) d = std::max(d, std::abs(int(img.pixels[4 * i + ch]) - int(ref.pixels[4 * i + ch])));
        differing += d > kGoldenChannelTolerance;
        maxDiff = std::max(maxDiff, d);
    }
    double fraction = double(differing) / double(uint64_t(img.width) * img.height);
    EXPECT_LE(fraction, kGoldenMaxDifferingFraction) << name << ": " << differing << " pixels differ by more than "
                                                     << kGoldenChannelTolerance << "/255 (max " << maxDiff << ")";
    if (fraction > kGoldenMaxDifferingFraction) {
        std::string out = std::filesystem::temp_directory_path() / (name + "_actual.png");
        writePng(out, img);
        ADD_FAILURE() << "actual image written to " << out;
    }
}

// The square [-1, 1]^2 in the z = 0 plane, facing +z, uv (0, 0) at its top left.
inline Mesh unitQuad(float half = 1.0f) {
    Mesh quad;
    quad.vertices = {{{-half, -half, 0}, {0, 0, 1}, {0, 1}}, {{half, -half, 0}, {0, 0, 1}, {1, 1}},
                     {{half, half, 0}, {0, 0, 1}, {1, 0}}, {{-half, half, 0}, {0, 0, 1}, {0, 0}}};
    quad.indices = {0, 1, 2, 0, 2, 3};
    return quad;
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

// Cross-pipeline tolerance: PictureBound (core/image_compare.h). A case that
// cannot meet it passes its own, measured PictureBound and says why beside it.
// BoxTextured seen from its own camera has its top face at a grazing angle:
// in a strip of rows 39-43 (at 320x180) the texture LOD from quad differences
// and from ray differentials differs, and the logo's adjacent mips (filtered
// in linear light, so they differ most at its high-contrast edges) differ by
// 5-8/255 there: 22-24 pixels (0.0382-0.0417%) in every variant of the file.
constexpr PictureBound kGrazingBoxTop{kMinPsnr, 0.0005};

struct PipelineImage {
    Rgba8Image image;
    std::vector<uint32_t> shadingCounts;
};

inline PipelineImage renderWith(PipelineKind kind, GpuScene& scene, const FrameSettings& s) {
    auto r = makeRenderer(kind, gpu(), scene, s);
    r->render();
    PipelineImage out{{s.width, s.height, readColorRGBA8(gpu(), r->color())}, {}};
    if (const Buffer* counts = r->shadingCounts()) out.shadingCounts = readBufferAs<uint32_t>(gpu(), *counts);
    return out;
}

// The cross-pipeline bound (tests/gpu/test_pipelines.cpp says what it absorbs).
inline void expectSamePictures(GpuScene& gs, const FrameSettings& s, const std::string& label, PictureBound bound = {}) {
    PipelineImage vis = renderWith(PipelineKind::Visibility, gs, s);
    PipelineImage gb = renderWith(PipelineKind::GBuffer, gs, s);
    PipelineImage fw = renderWith(PipelineKind::Forward, gs, s);
    struct Pair { const char* name; const Rgba8Image* a; const Rgba8Image* b; };
    for (Pair p : {Pair{"visibility-gbuffer", &vis.image, &gb.image}, Pair{"visibility-forward", &vis.image, &fw.image},
                   Pair{"gbuffer-forward", &gb.image, &fw.image}}) {
        ImageDifference d = compareImages(*p.a, *p.b, kChannelThreshold);
        std::printf("[pipelines] %s %s: PSNR %.2f dB, %.4f%% over %d/255 (max %d)\n", label.c_str(), p.name, d.psnr,
                    100.0 * d.fractionOver, kChannelThreshold, d.maxChannelDiff);
        EXPECT_GE(d.psnr, bound.minPsnr) << label << " " << p.name;
        EXPECT_LE(d.fractionOver, bound.maxFractionOver) << label << " " << p.name;
    }
    // The G-buffer's worklist-free lighting and the per-material dispatches
    // shade the same records: one per unique ID per pixel.
    ASSERT_EQ(vis.shadingCounts.size(), gb.shadingCounts.size());
    // Shading records with patches are fragments, which each pipeline tells
    // apart by what it stores (the visibility buffer's UV, the G-buffer's
    // position and normal); two fragments that store the same are one
    // record, so the counts differ where fragments of a patch nearly agree.
    if (gs.stats().patches == 0) {
        EXPECT_TRUE(vis.shadingCounts == gb.shadingCounts) << label << ": shading-sample counts differ";
    }
    uint64_t total = 0;
    for (uint32_t c : vis.shadingCounts) total += c;
    EXPECT_GT(total, 0u);
}

inline void expectSamePictures(const Scene& scene, const FrameSettings& s, const std::string& label,
                               PictureBound bound = {}) {
    GpuScene gs(gpu(), scene);
    expectSamePictures(gs, s, label, bound);
}

inline void expectSamePictures(const Scene& scene, uint32_t samples, const std::string& label,
                               const Camera* camera = nullptr, PictureBound bound = {}) {
    FrameSettings s = smallFrame(scene, samples);
    if (camera) s.camera = *camera;
    expectSamePictures(scene, s, label, bound);
}

}  // namespace vb::test
