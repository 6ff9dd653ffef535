// Every pipeline against the CPU reference renderer (tests/support/
// reference_renderer.h): an independent restatement of the shading the
// pipelines share, so a change to ambient, falloff, BRDF, texture LOD or
// light culling that all pipelines make together still fails a test.
//
// Metrics, on the sRGB 8-bit images (what readColorRGBA8 returns):
//  - PSNR over RGB and the fraction of pixels with a channel more than
//    kThreshold/255 apart: local disagreements (edges, highlights).
//  - Mean signed error (GPU minus reference, in 1/255): a uniform bias that
//    PSNR barely sees (a 2% falloff change is -0.2..-0.7/255 on the paper
//    scenes' lit pixels), on lit pixels and, separately, on covered pixels no
//    light reaches (there the image is the ambient term alone: a 10% ambient
//    change is +1.8/255 on the falloff probe's).
#include <cctype>
#include <chrono>
#include <filesystem>
#include <map>
#include <set>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu_test.h"
#include "scene/load.h"
#include "reference_renderer.h"

namespace vb::test {
namespace {

// One reference renderer (its Embree scene) per procedural scene per process.
const ref::Renderer& reference(const std::string& name) {
    static std::map<std::string, std::unique_ptr<ref::Renderer>> cache;
    auto& r = cache[name];
    if (!r) r = std::make_unique<ref::Renderer>(paperScene(name), 0.0f);
    return *r;
}

// The reference for one pipeline: the visibility pipeline differentiates uv
// by neighbouring rays, the raster ones by 2x2 quads.
ref::Settings referenceSettings(const FrameSettings& s, PipelineKind kind = PipelineKind::Visibility) {
    ref::Settings r;
    if (kind != PipelineKind::Visibility)
        r.derivatives = ref::Settings::Derivatives::QuadFine;
    r.width = s.width, r.height = s.height, r.samples = s.samples;
    r.camera = s.camera;
    r.time = s.time;
    return r;
}

constexpr int kThreshold = 8;  // 8/255: a pixel "differs" past this

struct Agreement {
    double psnr = 0, fractionOver = 0;
    double meanSigned = 0;         // all pixels, RGB
    double meanSignedLit = 0;      // pixels some light reaches
    double meanSignedUnlit = 0;    // covered pixels no light reaches (ambient only)
    uint64_t litPixels = 0, unlitPixels = 0;
    int maxDiff = 0;
};

Agreement compare(const Rgba8Image& gpuImage, const ref::Frame& f) {
    Agreement a;
    ImageDifference d = compareImages(gpuImage, f.srgb, kThreshold);
    a.psnr = d.psnr, a.fractionOver = d.fractionOver, a.maxDiff = d.maxChannelDiff;
    double all = 0, lit = 0, unlit = 0;
    for (size_t p = 0; p < size_t(f.width) * f.height; ++p) {
        double e = 0;
        for (int c = 0; c < 3; ++c) e += double(gpuImage.pixels[4 * p + c]) - double(f.srgb.pixels[4 * p + c]);
        e /= 3.0;
        all += e;
        bool covered = false;
        for (uint32_t k = 0; k < f.samples; ++k) covered = covered || f.ids[p * f.samples + k].x != ref::kNone;
        if (f.lightReached[p]) lit += e, a.litPixels++;
        else if (covered) unlit += e, a.unlitPixels++;
    }
    a.meanSigned = all / double(f.width * f.height);
    a.meanSignedLit = a.litPixels ? lit / double(a.litPixels) : 0.0;
    a.meanSignedUnlit = a.unlitPixels ? unlit / double(a.unlitPixels) : 0.0;
    return a;
}

void print(const std::string& label, const Agreement& a) {
    std::printf("[reference] %s: PSNR %.2f dB, %.4f%% over %d/255 (max %d), mean signed %+.3f/255 "
                "(lit %+.3f on %llu px, ambient-only %+.3f on %llu px)\n",
                label.c_str(), a.psnr, 100.0 * a.fractionOver, kThreshold, a.maxDiff, a.meanSigned, a.meanSignedLit,
                (unsigned long long)a.litPixels, a.meanSignedUnlit, (unsigned long long)a.unlitPixels);
}

// Bounds for the paper scenes, every pipeline, 1 and 4 samples. What they absorb:
//  - fp32 vs double: hashes and value noise at cell edges, hard-edged surface
//    shaders (brick mortar, stripes) a ulp either side of their step.
//  - Coverage: raster rules (top-left, fixed-point snapping) vs ray casting
//    at the same sample locations; a few edge pixels change triangle.
//  - Texture LOD: raster pipelines take 2x2-quad uv differences, the visibility
//    pipeline and the reference the neighbouring rays on the plane; llvmpipe
//    filters with 8-bit weights.
//  - G-buffer storage (half positions, 2x16-bit normals, 8-bit colours and
//    exponent): highlights move a little.
//  - Half-precision colour target and record colours: < 0.1/255 of bias.
constexpr double kMinPsnr = 36.0;
constexpr double kMaxFractionOver = 0.01;
constexpr double kMaxMeanSigned = 0.25;       // 1/255 units, on lit pixels and on all
constexpr double kMaxMeanSignedUnlit = 0.4;   // 1/255, ambient-only pixels (fewer, darker: sRGB steps are coarse)

struct Bounds {
    double minPsnr, maxFractionOver, maxMeanSigned, maxMeanSignedUnlit;
};
constexpr Bounds kPaperBounds{kMinPsnr, kMaxFractionOver, kMaxMeanSigned, kMaxMeanSignedUnlit};

// Every pipeline's image of `scene` against the reference (its uv
// differentials as that pipeline takes them).
void expectPipelinesMatch(const Scene& scene, const ref::Renderer& renderer, const FrameSettings& s, const Bounds& b) {
    GpuScene gs(gpu(), scene);
    std::map<ref::Settings::Derivatives, ref::Frame> expected;
    for (PipelineKind kind : {PipelineKind::Visibility, PipelineKind::GBuffer, PipelineKind::Forward}) {
        const std::string label = scene.name + " " + std::to_string(s.samples) + "spp " + pipelineName(kind);
        ref::Settings rs = referenceSettings(s, kind);
        if (!expected.count(rs.derivatives)) expected[rs.derivatives] = renderer.render(rs);
        const ref::Frame& e = expected[rs.derivatives];
        Agreement a = compare(renderWith(kind, gs, s).image, e);
        print(label, a);
        EXPECT_GE(a.psnr, b.minPsnr) << label;
        EXPECT_LE(a.fractionOver, b.maxFractionOver) << label;
        EXPECT_LE(std::abs(a.meanSigned), b.maxMeanSigned) << label;
        EXPECT_LE(std::abs(a.meanSignedLit), b.maxMeanSigned) << label;
        EXPECT_LE(std::abs(a.meanSignedUnlit), b.maxMeanSignedUnlit) << label;
    }
}

class ReferenceImageTest : public GpuTest, public ::testing::WithParamInterface<SceneCase> {};

TEST_P(ReferenceImageTest, EveryPipelineMatchesTheReference) {
    const SceneCase c = GetParam();
    VB_REQUIRE_SAMPLES(c.samples);
    const Scene& scene = paperScene(c.scene);
    FrameSettings s = smallFrame(scene, c.samples);
    auto t0 = std::chrono::steady_clock::now();
    ref::Frame lit = reference(c.scene).render(referenceSettings(s));
    double refMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[reference] %s %u spp: reference frame in %.0f ms\n", c.scene.c_str(), c.samples, refMs);
    ASSERT_GT(compare(lit.srgb, lit).litPixels, uint64_t(s.width) * s.height / 10) << "too little is lit to test falloff";
    expectPipelinesMatch(scene, reference(c.scene), s, kPaperBounds);
}

INSTANTIATE_TEST_SUITE_P(Reference, ReferenceImageTest,
                         ::testing::ValuesIn(paperSceneCases()),
                         caseName<SceneCase>);
// Real content the project owns (scene_atrium.cpp, scene_props.cpp).
INSTANTIATE_TEST_SUITE_P(RealContent, ReferenceImageTest,
                         ::testing::Values(SceneCase{"atrium", 1}, SceneCase{"atrium", 4}, SceneCase{"props", 1},
                                           SceneCase{"props", 4}),
                         caseName<SceneCase>);

// A floor plane under one broad light (uv metres, repeating), seen at a low
// angle so the texture's footprint grows from under a texel to the whole
// texture: every level of the chain is selected somewhere.
Scene probeScene(const std::string& name, int32_t texture, glm::vec3 diffuse, SurfaceShader surface) {
    Scene scene;
    scene.name = name;
    Mesh floor;
    const float half = 60.0f;
    floor.vertices = {{{-half, 0, -half}, {0, 1, 0}, {0, 0}}, {{half, 0, -half}, {0, 1, 0}, {2 * half, 0}},
                      {{half, 0, half}, {0, 1, 0}, {2 * half, 2 * half}}, {{-half, 0, half}, {0, 1, 0}, {0, 2 * half}}};
    floor.indices = {0, 2, 1, 0, 3, 2};
    scene.meshes.push_back(floor);
    Material m;
    m.name = "probe";
    m.surface = surface;
    m.diffuse = diffuse;
    m.specular = glm::vec3(0.0f);
    m.texture = texture;
    scene.materials.push_back(m);
    scene.instances.push_back({glm::mat4(1.0f), 0, 0});
    scene.camera.position = {0.0f, 1.2f, 10.0f};
    scene.camera.target = {0.0f, 0.0f, -30.0f};
    scene.camera.fovYDegrees = 60.0f;
    scene.clearColor = {0.1f, 0.1f, 0.1f};
    return scene;
}

// Level i of a 256x256 chain is one solid colour, different from its
// neighbours': the image shows lambda and the blend of the two levels
// trilinear filtering takes, so a one-level shift recolours most of it.
Texture mipColourTexture() {
    const glm::u8vec3 colours[] = {{200, 40, 40}, {40, 200, 40},  {40, 40, 200},  {200, 200, 40}, {200, 40, 200},
                                   {40, 200, 200}, {230, 230, 230}, {120, 60, 20}, {20, 60, 120}};
    Texture t;
    t.name = "mip colours";
    t.width = t.height = 256;
    for (uint32_t level = 0, size = 256; level < mipLevelCount(256, 256); ++level, size = std::max(1u, size / 2)) {
        std::vector<uint8_t>& texels = t.mips.emplace_back(size_t(size) * size * 4);
        for (size_t i = 0; i < size_t(size) * size; ++i)
            texels[4 * i] = colours[level].r, texels[4 * i + 1] = colours[level].g, texels[4 * i + 2] = colours[level].b,
            texels[4 * i + 3] = 255;
    }
    return t;
}

class ReferenceProbeTest : public GpuTest, public ::testing::WithParamInterface<uint32_t> {};

// Texture LOD and trilinear filtering (Vulkan spec rule) on the mip-colour floor.
TEST_P(ReferenceProbeTest, MipSelectionFollowsTheVulkanRule) {
    const uint32_t samples = GetParam();
    VB_REQUIRE_SAMPLES(samples);
    Scene scene = probeScene("mip-probe", 0, glm::vec3(1.0f), SurfaceShader::Textured);
    scene.textures.push_back(mipColourTexture());
    scene.lights.push_back({{0.0f, 40.0f, -20.0f}, 400.0f, glm::vec3(3000.0f)});
    FrameSettings s = smallFrame(scene, samples);
    ref::Renderer renderer(scene, 0.0f);
    // Bounds: lambda differs between the reference's exact rho and the
    // rasterizer's quad differences (raster pipelines) by a few hundredths
    // of a level, which blends two solid colours a few percent differently
    // (<= 2/255 where the colours differ most); the horizon's last rows, where
    // a pixel spans many texels, add edge pixels.
    constexpr double kProbePsnr = 40.0, kProbeOver = 0.01, kProbeMeanSigned = 0.3;
    expectPipelinesMatch(scene, renderer, s, {kProbePsnr, kProbeOver, kProbeMeanSigned, kProbeMeanSigned});
    // Negative control: the reference itself with lambda one level up must
    // fall outside these bounds, or the bounds could not see a mip shift.
    ref::Settings rs = referenceSettings(s);
    ref::Frame expected = renderer.render(rs);
    rs.lodShift = 1.0;
    Agreement shifted = compare(renderer.render(rs).srgb, expected);
    print("mip-probe reference with lambda + 1 (must fail)", shifted);
    EXPECT_TRUE(shifted.psnr < kProbePsnr && shifted.fractionOver > kProbeOver)
        << "the bounds do not see a one-level mip shift";
}

// Ambient and falloff: a checkered floor lit by two lights of small radius,
// so the near floor is lit through the whole window and the far floor by
// the ambient term alone.
TEST_P(ReferenceProbeTest, AmbientAndFalloffMatch) {
    const uint32_t samples = GetParam();
    VB_REQUIRE_SAMPLES(samples);
    Scene scene = probeScene("falloff-probe", -1, glm::vec3(0.8f, 0.7f, 0.6f), SurfaceShader::Checker);
    scene.materials[0].specular = glm::vec3(0.3f);
    scene.materials[0].exponent = 16.0f;
    // High above the floor, so 1 + d^2 is mostly d^2 (a falloff change shows
    // in full), and dim enough that nothing saturates (a clipped pixel cannot
    // show a bias).
    scene.lights.push_back({{-2.0f, 4.0f, 3.0f}, 8.0f, glm::vec3(30.0f, 26.0f, 21.0f)});
    scene.lights.push_back({{3.0f, 4.5f, -3.0f}, 8.5f, glm::vec3(22.0f, 27.0f, 36.0f)});
    FrameSettings s = smallFrame(scene, samples);
    ref::Renderer renderer(scene, 0.0f);
    ref::Frame expected = renderer.render(referenceSettings(s));
    Agreement self = compare(expected.srgb, expected);
    ASSERT_GT(self.litPixels, 5000u) << self.litPixels;
    ASSERT_GT(self.unlitPixels, 3000u) << self.unlitPixels;
    // Bounds: a smooth, untextured scene: what remains is fp32 vs double and
    // the checker's filter width (quad differences vs rays) at the horizon
    // (|bias| <= 0.04/255 measured), and on ambient-only pixels the G-buffer's
    // 8-bit sRGB diffuse (+0.15/255 measured on these dark pixels). A 2%
    // falloff change moves lit pixels by -0.26..-0.31/255, a 10% ambient
    // change ambient-only ones by ~1/255.
    expectPipelinesMatch(scene, renderer, s, {40.0, 0.005, 0.15, 0.3});
}

INSTANTIATE_TEST_SUITE_P(Reference, ReferenceProbeTest, ::testing::Values(1u, 2u, 4u, 8u),
                         [](const auto& info) { return std::to_string(info.param) + "spp"; });

// Tile light lists against the light-cull rule recomputed on the CPU from the
// read-back visibility IDs (each sample's depth on its triangle's plane), and
// against what the lists are for: every light whose window is open at a
// covered sample of a tile is in that tile's list.
class ReferenceLightListTest : public GpuTest, public ::testing::WithParamInterface<SceneCase> {};

TEST_P(ReferenceLightListTest, TileListsFollowTheCullRule) {
    const SceneCase c = GetParam();
    VB_REQUIRE_SAMPLES(c.samples);
    const Scene& scene = paperScene(c.scene);
    FrameSettings s = smallFrame(scene, c.samples);
    s.shadingStats = false;
    RenderedFrame f = renderVisibility(scene, s);
    const FrameReadback& rb = f.readback;
    ASSERT_EQ(rb.droppedLights, 0u);
    const uint32_t stride = vbgl::kTileLightStride;
    ASSERT_EQ(rb.tileLights.size(), size_t(rb.tilesX) * rb.tilesY * stride);
    const ref::Renderer& renderer = reference(c.scene);
    const ref::CameraRays rays(s.camera, s.width, s.height);
    const auto locations = ref::standardSampleLocations(s.samples);
    std::vector<double> depth(size_t(s.width) * s.height * s.samples, 0.0);
    std::vector<glm::dvec3> point(depth.size());
    for (uint32_t y = 0; y < s.height; ++y)
        for (uint32_t x = 0; x < s.width; ++x)
            for (uint32_t k = 0; k < s.samples; ++k) {
                glm::uvec2 id = rb.id(x, y, k);
                if (id.x == vbgl::kBackgroundId) continue;
                size_t i = (size_t(y) * s.width + x) * s.samples + k;
                point[i] = renderer.planePoint(rays, glm::dvec2(x, y) + locations[k], id.x, id.y);
                depth[i] = glm::dot(point[i] - rays.origin, rays.forward);
            }
    // Margins for borderline lights and depth cells (fp32 on the GPU, double
    // here): the GPU linearizes D32 depth as n f / (f - d (f - n)), which
    // cancels: ~1e-5 relative at 20 m with the paper cameras' near/far, and
    // the tile box and sphere tests inherit it. So a sphere within 1e-3 of its
    // radius and a sample within 1e-4 of its depth may go either way (the
    // warehouse at 1 spp has one light 2e-4 of its radius from a tile's box).
    auto exact = ref::cullTileLights(scene, rays, s.samples, depth, 1.0, 0.0);
    auto must = ref::cullTileLights(scene, rays, s.samples, depth, 1.0 - 1e-3, -1e-4);
    auto may = ref::cullTileLights(scene, rays, s.samples, depth, 1.0 + 1e-3, 1e-4);
    uint64_t equal = 0, missing = 0, extra = 0, unreached = 0, listed = 0, needed = 0;
    for (uint32_t t = 0; t < rb.tilesX * rb.tilesY; ++t) {
        const uint32_t* g = &rb.tileLights[size_t(t) * stride];
        std::vector<uint32_t> gpuList(g + vbgl::kTileLightHeader, g + vbgl::kTileLightHeader + std::min(g[0], vbgl::kMaxTileLights));
        std::set<uint32_t> gpuSet(gpuList.begin(), gpuList.end());
        listed += gpuList.size();
        equal += gpuList == exact[t];
        for (uint32_t l : must[t]) missing += !gpuSet.count(l);
        std::set<uint32_t> maySet(may[t].begin(), may[t].end());
        for (uint32_t l : gpuList) extra += !maySet.count(l);
        // What the list is for: lights reaching a covered sample of the tile.
        uint32_t tx = t % rb.tilesX, ty = t / rb.tilesX;
        std::set<uint32_t> reach;
        for (uint32_t y = ty * 8; y < std::min(s.height, ty * 8 + 8); ++y)
            for (uint32_t x = tx * 16; x < std::min(s.width, tx * 16 + 16); ++x)
                for (uint32_t k = 0; k < s.samples; ++k) {
                    size_t i = (size_t(y) * s.width + x) * s.samples + k;
                    if (depth[i] <= 0) continue;
                    for (uint32_t l = 0; l < scene.lights.size(); ++l) {
                        glm::dvec3 d = glm::dvec3(scene.lights[l].position) - point[i];
                        double r = scene.lights[l].radius * (1.0 - 1e-4);
                        if (glm::dot(d, d) < r * r) reach.insert(l);
                    }
                }
        needed += reach.size();
        for (uint32_t l : reach) unreached += !gpuSet.count(l);
    }
    const double tiles = double(rb.tilesX * rb.tilesY);
    std::printf("[reference] %s %u spp light lists: %.2f%% of %u tiles equal the CPU rule; %llu must-have lights "
                "missing, %llu listed beyond the may-have margin; %llu light-tile pairs reach a sample, %llu of them "
                "unlisted; %.1f lights per tile listed of %zu\n",
                c.scene.c_str(), c.samples, 100.0 * equal / tiles, rb.tilesX * rb.tilesY, (unsigned long long)missing,
                (unsigned long long)extra, (unsigned long long)needed, (unsigned long long)unreached, listed / tiles,
                scene.lights.size());
    EXPECT_EQ(unreached, 0u) << "a light that reaches a sample is missing from its tile's list";
    EXPECT_EQ(missing, 0u) << "the cull rule keeps a light the GPU list lacks";
    EXPECT_EQ(extra, 0u) << "the GPU list holds a light the cull rule rejects";
    // Exact equality absorbs borderline spheres and cells the margins cover
    // (measured: every tile equal, but 2 of 460 in the warehouse at 1 spp).
    EXPECT_GE(equal / tiles, 0.99);
    EXPECT_GT(needed, 0u);
    EXPECT_LT(listed / tiles, double(scene.lights.size())) << "nothing was culled";
}

INSTANTIATE_TEST_SUITE_P(Reference, ReferenceLightListTest,
                         ::testing::ValuesIn(paperSceneCases()),
                         caseName<SceneCase>);

// What the raster passes leave out, in the reference too: an alpha-masked
// quad (a checker of alpha 0 and 255, bilinear: the cut-out edge falls
// inside texels, where the filtered alpha crosses the cutoff), a single-sided
// quad seen from behind (culled), and a single-sided quad mirrored by its
// transform seen from the front (kept: the mirror flips the front face).
TEST_P(ReferenceProbeTest, AlphaMaskAndSingleSidedMatch) {
    const uint32_t samples = GetParam();
    VB_REQUIRE_SAMPLES(samples);
    Scene scene;
    scene.name = "cutout probe";
    scene.meshes.push_back(unitQuad());
    Texture tex;
    tex.name = "cutout";
    tex.width = tex.height = 16;
    tex.mips.emplace_back(16 * 16 * 4);
    for (uint32_t y = 0; y < 16; ++y)
        for (uint32_t x = 0; x < 16; ++x) {
            uint8_t* p = &tex.mips[0][(y * 16 + x) * 4];
            p[0] = 230, p[1] = 120, p[2] = 40, p[3] = ((x / 4) + (y / 4)) % 2 ? 0 : 255;
        }
    generateMips(tex);
    scene.textures.push_back(tex);
    Material cutout;
    cutout.name = "cutout";
    cutout.surface = SurfaceShader::Textured;
    cutout.texture = 0;
    cutout.alphaCutoff = 0.5f;
    Material back;
    back.name = "back";
    back.diffuse = {0.2f, 0.5f, 0.9f};
    Material single;
    single.name = "single-sided";
    single.diffuse = {0.9f, 0.9f, 0.2f};
    single.doubleSided = false;
    scene.materials = {cutout, back, single};
    const glm::mat4 I(1.0f);
    scene.instances.push_back({glm::translate(I, {-1.1f, 0, 0}), 0, 0});
    scene.instances.push_back({glm::translate(I, {0, 0, -1.0f}) * glm::scale(I, glm::vec3(4.0f)), 0, 1});
    scene.instances.push_back({glm::translate(I, {1.1f, 0.55f, 0}) * glm::scale(I, glm::vec3(0.5f)) *
                                   glm::rotate(I, glm::radians(180.0f), {0, 1, 0}), 0, 2});  // faces away
    scene.instances.push_back({glm::translate(I, {1.1f, -0.55f, 0}) * glm::scale(I, {-0.5f, 0.5f, 0.5f}), 0, 2});  // mirrored
    scene.lights.push_back({{0, 0, 3}, 30.0f, glm::vec3(30.0f)});
    scene.camera.position = {0, 0, 4};
    scene.camera.target = {0, 0, 0};
    ref::Renderer renderer(scene, 0.0f);
    FrameSettings s = smallFrame(scene, samples);
    ref::Frame f = renderer.render(referenceSettings(s, PipelineKind::Forward));
    // The reference itself: which instance each region shows.
    std::map<uint32_t, uint32_t> seen;
    for (auto& id : f.ids) seen[id.x]++;
    EXPECT_GT(seen[0], 0u) << "the cutout quad";
    EXPECT_EQ(seen[2], 0u) << "a single-sided quad seen from behind is culled";
    EXPECT_GT(seen[3], 0u) << "a mirrored single-sided quad seen from the front is kept";
    // Measured: 53.4 dB (G-buffer) to 64.9 dB, no pixel over 8/255, mean signed within 0.15/255.
    expectPipelinesMatch(scene, renderer, s, {50.0, 0.0001, 0.2, 0.4});
}

// Real glTF files (Debian's assimp-testmodels): textures with their samplers
// and KHR_texture_transform, emissive textures, single-sided materials,
// mirrored nodes, alpha masks, metallic-roughness mapped onto the BRDF.
struct FileCase {
    std::string file;
    uint32_t samples;
    Bounds bounds;
};
void PrintTo(const FileCase& c, std::ostream* os) { *os << c.file << " " << c.samples << " spp"; }

class ReferenceFilesTest : public GpuTest, public ::testing::WithParamInterface<FileCase> {};

TEST_P(ReferenceFilesTest, EveryPipelineMatchesTheReference) {
    const FileCase c = GetParam();
    VB_REQUIRE_SAMPLES(c.samples);
    const std::string path = assimpGltf2(c.file);
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " missing: install assimp-testmodels (scripts/setup.sh)";
    Scene scene = loadScene(path);
    ref::Renderer renderer(scene, 0.0f);
    expectPipelinesMatch(scene, renderer, smallFrame(scene, c.samples), c.bounds);
}

// Measured on lavapipe at 320x180, 1 and 4 spp, every pipeline: the small
// textured files 62.5-76 dB, at most 0.005% of pixels over 8/255, mean signed
// errors within 0.14/255. 2CylinderEngine (metal: specular-dominated
// pixels, coplanar duplicate faces whose edges resolve differently from a
// ray cast) 38.9-43.8 dB, 0.16-0.29% over, lit mean signed down to -0.46/255
// in the G-buffer (its 8-bit specular and exponent), -0.24 elsewhere.
constexpr Bounds kSmallFileBounds{60.0, 0.0001, 0.15, 0.4};
constexpr Bounds kEngineBounds{38.0, 0.0035, 0.5, 0.4};

std::vector<FileCase> fileCases() {
    std::vector<FileCase> out;
    for (uint32_t spp : {1u, 4u}) {
        out.push_back({"2CylinderEngine-glTF-Binary/2CylinderEngine.glb", spp, kEngineBounds});
        for (const char* f : {"BoxTextured-glTF/BoxTextured.gltf", "BoxTexcoords-glTF/boxTexcoords.gltf",
                              "ClearCoat-glTF/ClearCoatTest.gltf", "cameras/Cameras.gltf",
                              "textureTransform/TextureTransformTest.gltf"})
            out.push_back({f, spp, kSmallFileBounds});
    }
    return out;
}

INSTANTIATE_TEST_SUITE_P(Assimp, ReferenceFilesTest, ::testing::ValuesIn(fileCases()), [](const auto& info) {
    std::string n = info.param.file.substr(0, info.param.file.find('/'));
    for (char& ch : n) ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
    return n + "_" + std::to_string(info.param.samples) + "spp";
});

}  // namespace
}  // namespace vb::test
