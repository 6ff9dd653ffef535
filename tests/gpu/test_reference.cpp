// Every pipeline against the CPU reference renderer (tests/support/
// reference_renderer.h): an independent restatement of the shading the
// pipelines share, so a change to ambient, falloff, BRDF, texture LOD or
// light culling that all pipelines make together still fails a test.
//
// Metrics, on the sRGB 8-bit images (what readColorRGBA8 returns):
//  - PSNR over RGB and the fraction of pixels with a channel more than
//    kThreshold/255 apart: local disagreements (edges, highlights).
//  - Mean signed error (GPU minus reference, in 1/255): a uniform bias that
//    PSNR barely sees (a 2% falloff change is -0.5..-1/255 on lit pixels), on
//    lit pixels and, separately, on covered pixels no light reaches (there
//    the image is the ambient term alone, so a 10% ambient change is ~+2/255).
#include <chrono>
#include <map>
#include <set>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu_test.h"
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

ref::Settings referenceSettings(const FrameSettings& s) {
    ref::Settings r;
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

class ReferenceImageTest : public GpuTest, public ::testing::WithParamInterface<SceneCase> {};

TEST_P(ReferenceImageTest, EveryPipelineMatchesTheReference) {
    const SceneCase c = GetParam();
    if (!supports(c.samples)) GTEST_SKIP() << c.samples << " samples unsupported";
    const Scene& scene = paperScene(c.scene);
    FrameSettings s = smallFrame(scene, c.samples);
    auto t0 = std::chrono::steady_clock::now();
    ref::Frame expected = reference(c.scene).render(referenceSettings(s));
    double refMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[reference] %s %u spp: reference frame in %.0f ms\n", c.scene.c_str(), c.samples, refMs);
    GpuScene gs(gpu(), scene);
    for (PipelineKind kind : {PipelineKind::Visibility, PipelineKind::GBuffer, PipelineKind::Forward}) {
        const std::string label = c.scene + " " + std::to_string(c.samples) + "spp " + pipelineName(kind);
        PipelineImage img = renderWith(kind, gs, s);
        Agreement a = compare(img.image, expected);
        print(label, a);
        EXPECT_GE(a.psnr, kMinPsnr) << label;
        EXPECT_LE(a.fractionOver, kMaxFractionOver) << label;
        EXPECT_LE(std::abs(a.meanSigned), kMaxMeanSigned) << label;
        EXPECT_LE(std::abs(a.meanSignedLit), kMaxMeanSigned) << label;
        EXPECT_LE(std::abs(a.meanSignedUnlit), kMaxMeanSignedUnlit) << label;
    }
    EXPECT_GT(compare(expected.srgb, expected).litPixels, uint64_t(s.width) * s.height / 10) << "too little is lit to test falloff";
}

INSTANTIATE_TEST_SUITE_P(Reference, ReferenceImageTest,
                         ::testing::Values(SceneCase{"warehouse", 1}, SceneCase{"warehouse", 4},
                                           SceneCase{"ecosystem", 1}, SceneCase{"ecosystem", 4},
                                           SceneCase{"spheres", 1}, SceneCase{"spheres", 4}),
                         caseName<SceneCase>);

}  // namespace
}  // namespace vb::test
