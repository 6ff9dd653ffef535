// The CPU reference renderer's building blocks against values worked out by
// hand from their definitions (Vulkan spec sections cited in
// tests/support/reference_renderer.cpp), so the GPU comparison tests rest on
// a reference that is itself checked.
#include <cmath>

#include <gtest/gtest.h>

#include "reference_renderer.h"
#include "shared/sample_locations.h"

namespace vb::test {
namespace {

// 8x8, level i one grey value 10 + 30 i (sRGB-encoded), alpha 255.
Texture levelTexture() {
    Texture t;
    t.name = "levels";
    t.width = t.height = 8;
    for (uint32_t level = 0, size = 8; level < 4; ++level, size /= 2) {
        auto& texels = t.mips.emplace_back(size_t(size) * size * 4, uint8_t(10 + 30 * level));
        for (size_t i = 3; i < texels.size(); i += 4) texels[i] = 255;
    }
    return t;
}

TEST(ReferenceRenderer, StandardSampleLocationsAreTheSpecsTable) {
    EXPECT_EQ(ref::standardSampleLocations(1), (std::vector<glm::dvec2>{{0.5, 0.5}}));
    EXPECT_EQ(ref::standardSampleLocations(4),
              (std::vector<glm::dvec2>{{0.375, 0.125}, {0.875, 0.375}, {0.125, 0.625}, {0.625, 0.875}}));
    for (uint32_t n : {2u, 8u, 16u}) {
        auto l = ref::standardSampleLocations(n);
        ASSERT_EQ(l.size(), n);
        glm::dvec2 mean(0);
        for (auto p : l) mean += p / double(n);
        EXPECT_NEAR(mean.x, 0.5, 0.07) << n;  // each pattern spreads around the centre
        EXPECT_NEAR(mean.y, 0.5, 0.07) << n;
    }
    EXPECT_THROW(ref::standardSampleLocations(3), std::invalid_argument);
}

// The shaders' packed copy (shared/sample_locations.h) against the table.
TEST(ReferenceRenderer, SharedSampleLocationsAreTheTable) {
    for (uint32_t n : {1u, 2u, 4u, 8u, 16u}) {
        const auto l = ref::standardSampleLocations(n);
        for (uint32_t s = 0; s < n; ++s) {
            EXPECT_EQ(glm::dvec2(vbgl::standardSampleLocation(n, s)), l[s]) << n << " samples, sample " << s;
        }
    }
}

TEST(ReferenceRenderer, LodIsLog2OfTheLongerGradientInTexels) {
    Texture t = levelTexture();  // 8 texels per uv unit
    EXPECT_DOUBLE_EQ(ref::lodLambda(t, {1.0 / 8, 0}, {0, 1.0 / 8}), 0.0);
    EXPECT_DOUBLE_EQ(ref::lodLambda(t, {4.0 / 8, 0}, {0, 1.0 / 8}), 2.0);  // anisotropic: the longer axis
    EXPECT_NEAR(ref::lodLambda(t, {3.0 / 8, 4.0 / 8}, {0, 0}), std::log2(5.0), 1e-12);  // Euclidean length
}

TEST(ReferenceRenderer, TrilinearBlendsTheTwoLevelsAroundLambda) {
    Texture t = levelTexture();
    auto grey = [](int level) { return ref::decodeSrgb8(uint8_t(10 + 30 * level)); };
    auto at = [&](double lambda) {
        double rho = std::exp2(lambda) / 8.0;
        return ref::sampleTextureGrad(t, {0.3, 0.6}, {rho, 0}, {0, rho}).r;
    };
    EXPECT_NEAR(at(1.0), grey(1), 1e-12);
    EXPECT_NEAR(at(1.25), 0.75 * grey(1) + 0.25 * grey(2), 1e-12);  // blended in linear, after sRGB decoding
    EXPECT_NEAR(at(-2.0), grey(0), 1e-12);                          // magnified: level 0
    EXPECT_NEAR(at(9.0), grey(3), 1e-12);                           // clamped to the last level
    EXPECT_NEAR(ref::sampleTextureGrad(t, {0.3, 0.6}, {0.25, 0}, {0, 0.25}, 1.0).r, grey(2), 1e-12);  // lodShift
    t.mipNearest = true;
    EXPECT_NEAR(at(1.4), grey(1), 1e-12);
    EXPECT_NEAR(at(1.6), grey(2), 1e-12);
    t.mipNearest = false;
    t.useMips = false;  // maxLod 0
    EXPECT_NEAR(at(2.5), grey(0), 1e-12);
}

TEST(ReferenceRenderer, BilinearAndWrapWithinALevel) {
    Texture t;
    t.width = 2, t.height = 1;
    t.mips = {{0, 0, 0, 0, 255, 255, 255, 255}, {128, 128, 128, 128}};
    const glm::dvec2 tiny(1e-3, 0);  // magnified
    // Texel centres return the texel; halfway between them the mean; the left
    // edge under repeat blends with the last texel, under clamp it does not.
    EXPECT_NEAR(ref::sampleTextureGrad(t, {0.25, 0.5}, tiny, tiny).r, 0.0, 1e-12);
    EXPECT_NEAR(ref::sampleTextureGrad(t, {0.75, 0.5}, tiny, tiny).r, 1.0, 1e-12);
    EXPECT_NEAR(ref::sampleTextureGrad(t, {0.5, 0.5}, tiny, tiny).r, 0.5, 1e-12);
    EXPECT_NEAR(ref::sampleTextureGrad(t, {0.0, 0.5}, tiny, tiny).r, 0.5, 1e-12);
    EXPECT_NEAR(ref::sampleTextureGrad(t, {1.25, 0.5}, tiny, tiny).r, 0.0, 1e-12);
    t.wrapU = Texture::Wrap::ClampToEdge;
    EXPECT_NEAR(ref::sampleTextureGrad(t, {0.0, 0.5}, tiny, tiny).r, 0.0, 1e-12);
    t.magNearest = true;
    EXPECT_NEAR(ref::sampleTextureGrad(t, {0.55, 0.5}, tiny, tiny).r, 1.0, 1e-12);
    EXPECT_NEAR(ref::sampleTextureGrad(t, {0.45, 0.5}, tiny, tiny).a, 0.0, 1e-12);  // alpha stays linear
}

TEST(ReferenceRenderer, SrgbRoundTripsEveryCode) {
    for (int v = 0; v < 256; ++v) EXPECT_EQ(ref::encodeSrgb8(ref::decodeSrgb8(uint8_t(v))), v);
    EXPECT_EQ(ref::encodeSrgb8(-1.0), 0);
    EXPECT_EQ(ref::encodeSrgb8(2.0), 255);
    EXPECT_EQ(ref::encodeSrgb8(NAN), 0);
    EXPECT_NEAR(ref::decodeSrgb8(188), 0.5, 0.003);  // sRGB mid grey
}

// One quad facing the camera, one light on the axis: the pixel at the image
// centre, worked out by hand from the fragment definitions.
TEST(ReferenceRenderer, CentrePixelOfALitQuadByHand) {
    Scene scene;
    Mesh quad;
    quad.vertices = {{{-1, -1, 0}, {0, 0, 1}, {0, 1}}, {{1, -1, 0}, {0, 0, 1}, {1, 1}},
                     {{1, 1, 0}, {0, 0, 1}, {1, 0}}, {{-1, 1, 0}, {0, 0, 1}, {0, 0}}};
    quad.indices = {0, 1, 2, 0, 2, 3};
    scene.meshes.push_back(quad);
    Material m;
    m.diffuse = glm::vec3(0.5f);
    m.specular = glm::vec3(0.25f);
    m.exponent = 8.0f;
    scene.materials.push_back(m);
    scene.instances.push_back({glm::mat4(1.0f), 0, 0});
    scene.lights.push_back({{0, 0, 2}, 4.0f, {10, 10, 10}});
    scene.camera.position = {0, 0, 3};
    scene.camera.target = {0, 0, 0};
    ref::Renderer r(scene, 0.0f);
    ref::Settings s;
    s.camera = scene.camera;
    s.width = s.height = 1;  // one pixel: its centre's ray is the camera axis
    ref::Frame f = r.render(s);
    // d = 2, window = 1 - 4/16 = 0.75, intensity = 10 * 0.75^2 / 5 = 1.125;
    // n.l = n.h = 1: 0.5/pi + 0.25 * (8+8)/(8 pi) = (0.5 + 0.5)/pi; ambient 0.015.
    const double expected = 0.015 + (1.0 / 3.14159265358979) * 1.125;
    EXPECT_NEAR(f.linear[0].r, expected, 1e-9);
    EXPECT_EQ(f.ids[0].x, 0u);  // on the quad's diagonal: either triangle (the same plane)
    EXPECT_EQ(f.lightReached[0], 1);
}

// The coverage-weighted resolve at every sample count: a quad's edge through
// one pixel at x = 0.6 covers the standard sample locations left of it (1 of
// 1, 1 of 2, 2 of 4, 5 of 8), and the pixel is that share of the fully
// covered pixel's colour plus the rest of the clear colour.
TEST(ReferenceRenderer, EdgePixelIsTheCoveredShareAtEverySampleCount) {
    Scene scene;
    scene.clearColor = {0.2f, 0.4f, 0.6f};
    scene.camera.position = {0, 0, 3};
    scene.camera.target = {0, 0, 0};
    const double tanHalf = std::tan(double(scene.camera.fovYDegrees) * 3.14159265358979 / 360.0);
    const float edge = float((2.0 * 0.6 - 1.0) * tanHalf * 3.0);  // world x of the rays through pixel x = 0.6
    auto quad = [](float right) {
        Mesh m;
        m.vertices = {{{-10, -10, 0}, {0, 0, 1}, {0, 1}}, {{right, -10, 0}, {0, 0, 1}, {1, 1}},
                      {{right, 10, 0}, {0, 0, 1}, {1, 0}}, {{-10, 10, 0}, {0, 0, 1}, {0, 0}}};
        m.indices = {0, 1, 2, 0, 2, 3};
        return m;
    };
    scene.meshes = {quad(edge), quad(10.0f)};
    scene.materials.resize(1);
    scene.materials[0].diffuse = glm::vec3(0.9f, 0.5f, 0.1f);
    Scene full = scene;
    scene.instances.push_back({glm::mat4(1.0f), 0, 0});
    full.instances.push_back({glm::mat4(1.0f), 1, 0});
    ref::Renderer partial(scene, 0.0f), covered(full, 0.0f);
    const std::pair<uint32_t, uint32_t> expected[] = {{1, 1}, {2, 1}, {4, 2}, {8, 5}};
    for (auto [n, k] : expected) {
        ref::Settings s;
        s.camera = scene.camera;
        s.width = s.height = 1;
        s.samples = n;
        glm::dvec3 c = covered.render(s).linear[0], p = partial.render(s).linear[0];
        glm::dvec3 want = (double(k) / n) * c + (1.0 - double(k) / n) * glm::dvec3(scene.clearColor);
        for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(p[ch], want[ch], 1e-6) << n << " samples, channel " << ch;
        EXPECT_GT(glm::length(c - glm::dvec3(scene.clearColor)), 0.1);
    }
}

}  // namespace
}  // namespace vb::test
