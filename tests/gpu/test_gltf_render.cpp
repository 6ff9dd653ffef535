// glTF material state in every pipeline: single-sided surfaces are back-face
// culled (mirrored instances too) and emission is added alike.
#include <filesystem>

#include <glm/gtc/matrix_transform.hpp>

#include "core/image_compare.h"
#include "gpu_test.h"
#include "scene/load.h"

namespace vb::test {
namespace {

const std::string kBoxTextured = assimpGltf2("BoxTextured-glTF/BoxTextured.gltf");

std::vector<uint8_t> renderPipeline(PipelineKind kind, const Scene& scene, const FrameSettings& s) {
    GpuScene gs(gpu(), scene);
    return renderWith(kind, gs, s).image.pixels;
}

uint64_t coveredSamples(const FrameReadback& f) {
    uint64_t n = 0;
    for (uint32_t y = 0; y < f.height; ++y)
        for (uint32_t x = 0; x < f.width; ++x)
            for (uint32_t k = 0; k < f.samples; ++k) n += f.id(x, y, k).x != vbgl::kBackgroundId;
    return n;
}

class GltfRenderTest : public GpuTest {
protected:
    void SetUp() override {
        GpuTest::SetUp();
        if (!std::filesystem::exists(kBoxTextured)) GTEST_SKIP() << kBoxTextured << " missing: install assimp-testmodels";
        box_ = loadScene(kBoxTextured);
    }
    Scene box_;
};

// BoxTextured's material is single-sided (glTF's default): seen from inside
// the closed box every face is a back face, so nothing is drawn.
TEST_F(GltfRenderTest, SingleSidedBoxIsEmptyFromInside) {
    for (auto& m : box_.materials) ASSERT_FALSE(m.doubleSided) << m.name;
    FrameSettings s = smallFrame(box_, 1, 96, 64);
    s.camera.position = {0.05f, 0.02f, 0.03f};
    s.camera.target = {1.0f, 0.3f, 0.2f};
    s.camera.nearPlane = 0.01f;
    s.camera.fovYDegrees = 100.0f;
    RenderedFrame f = renderVisibility(box_, s);
    EXPECT_EQ(coveredSamples(f.readback), 0u) << "back faces drawn";
    for (PipelineKind k : {PipelineKind::Visibility, PipelineKind::GBuffer, PipelineKind::Forward}) {
        std::vector<uint8_t> img = renderPipeline(k, box_, s);
        size_t other = 0;
        for (size_t i = 0; i < img.size(); i += 4) other += !std::equal(&img[i], &img[i + 4], &img[0]);
        EXPECT_EQ(other, 0u) << pipelineName(k) << ": pixels that are not background";
    }
    // The same box double-sided covers the whole view.
    for (auto& m : box_.materials) m.doubleSided = true;
    RenderedFrame g = renderVisibility(box_, s);
    EXPECT_EQ(coveredSamples(g.readback), uint64_t(s.width) * s.height);
}

// From outside, culling removes only hidden faces: the same IDs as two-sided,
// also for an instance mirrored by a negative scale (its winding flips).
TEST_F(GltfRenderTest, SingleSidedBoxFromOutsideMatchesTwoSided) {
    for (bool mirrored : {false, true}) {
        Scene single = box_;
        if (mirrored)
            for (auto& inst : single.instances) inst.transform = glm::scale(glm::mat4(1.0f), {-1.0f, 1.0f, 1.0f}) * inst.transform;
        Scene twoSided = single;
        for (auto& m : twoSided.materials) m.doubleSided = true;
        FrameSettings s = smallFrame(single, supports(4) ? 4 : 1, 160, 90);
        RenderedFrame a = renderVisibility(single, s), b = renderVisibility(twoSided, s);
        uint64_t covered = coveredSamples(a.readback), differing = 0;
        for (uint32_t y = 0; y < s.height; ++y)
            for (uint32_t x = 0; x < s.width; ++x)
                for (uint32_t k = 0; k < s.samples; ++k) differing += a.readback.id(x, y, k) != b.readback.id(x, y, k);
        EXPECT_GT(covered, uint64_t(s.width) * s.height * s.samples / 20) << "box too small to test";
        // Only samples exactly on a silhouette edge may differ: there a back
        // face has the front face's depth and, drawn later, wins when drawn.
        EXPECT_LE(differing, covered / 1000) << (mirrored ? "mirrored" : "plain") << ": culling removed a visible face";
        expectSamePictures(single, smallFrame(single, s.samples), mirrored ? "mirrored single-sided box" : "single-sided box",
                           kGrazingBoxTop);
    }
}

// An emissive quad with no light reaching it: every pipeline shows its
// emission plus the ambient term.
// A quad 2 units in front of a 60-degree camera, out of its one light's reach.
Scene unlitQuad(const std::string& name) {
    Scene scene;
    scene.name = name;
    scene.meshes.push_back(unitQuad());
    scene.instances.push_back({glm::mat4(1.0f), 0, 0});
    scene.lights.push_back({{100, 100, 100}, 1.0f, glm::vec3(1.0f)});  // its radius ends far from the quad
    scene.camera.position = {0, 0, 2};
    scene.camera.target = {0, 0, 0};
    scene.camera.fovYDegrees = 60;
    return scene;
}

TEST_F(GpuTest, EmissionIsAddedInEveryPipeline) {
    Scene scene = unlitQuad("emissive");
    Material m;
    m.name = "glow";
    m.diffuse = {0.5f, 0.5f, 0.5f};
    m.emissive = {0.6f, 0.25f, 0.05f};
    m.doubleSided = false;
    scene.materials.push_back(m);
    FrameSettings s = smallFrame(scene, 1, 64, 64);
    for (PipelineKind k : {PipelineKind::Visibility, PipelineKind::GBuffer, PipelineKind::Forward}) {
        std::vector<uint8_t> img = renderPipeline(k, scene, s);
        const uint8_t* centre = &img[(32 * 64 + 32) * 4];
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(int(centre[c]), int(linearToSrgb8(m.emissive[c] + 0.03f * m.diffuse[c])), 2) << pipelineName(k) << " channel " << c;
    }
}

// Emission times an emissive texture: in the G-buffer pipeline through the
// extra emissive texel target, which only such scenes allocate.
TEST_F(GpuTest, EmissiveTexturesInEveryPipeline) {
    Scene scene = unlitQuad("emissive-texture");
    Texture t;
    t.name = "glow";
    t.width = t.height = 8;
    t.mips.emplace_back(8 * 8 * 4);
    const int texels[2][3] = {{188, 128, 255}, {255, 40, 90}};  // left and right half of the texture, sRGB
    for (uint32_t p = 0; p < 64; ++p) {
        uint8_t* px = &t.mips[0][p * 4];
        const int* c = texels[(p % 8) / 4];
        px[0] = uint8_t(c[0]), px[1] = uint8_t(c[1]), px[2] = uint8_t(c[2]), px[3] = 255;
    }
    generateMips(t);
    scene.textures.push_back(t);
    Material m;
    m.name = "glow";
    m.diffuse = {0.5f, 0.5f, 0.5f};
    m.emissive = {1.0f, 0.5f, 0.25f};
    m.emissiveTexture = 0;
    scene.materials.push_back(m);
    FrameSettings s = smallFrame(scene, 1, 64, 64);
    auto toLinear = [](int c) { float v = c / 255.0f; return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); };
    for (PipelineKind k : {PipelineKind::Visibility, PipelineKind::GBuffer, PipelineKind::Forward}) {
        std::vector<uint8_t> img = renderPipeline(k, scene, s);
        // Pixels 16 and 48 of 64 see uv.x = 0.21 and 0.79: the two halves.
        for (int half = 0; half < 2; ++half) {
            const uint8_t* px = &img[(32 * 64 + (half ? 48 : 16)) * 4];
            for (int c = 0; c < 3; ++c) {
                float expected = std::min(1.0f, m.emissive[c] * toLinear(texels[half][c]) + 0.03f * m.diffuse[c]);
                EXPECT_NEAR(int(px[c]), int(linearToSrgb8(expected)), 2) << pipelineName(k) << " half " << half << " channel " << c;
            }
        }
    }
    expectSamePictures(scene, 1, "emissive texture 1spp");
    if (supports(4)) expectSamePictures(scene, 4, "emissive texture 4spp");

    GpuScene with(gpu(), scene);
    auto gb = makeRenderer(PipelineKind::GBuffer, gpu(), with, s);
    uint64_t emissiveBytes = 0;
    for (auto& r : gb->resources()) emissiveBytes += r.name == "gbuffer emissive" ? r.bytes : 0;
    EXPECT_EQ(emissiveBytes, 64u * 64u * 4u);
    scene.materials[0].emissiveTexture = -1;
    GpuScene without(gpu(), scene);
    for (auto& r : makeRenderer(PipelineKind::GBuffer, gpu(), without, s)->resources()) EXPECT_NE(r.name, "gbuffer emissive");
}

}  // namespace
}  // namespace vb::test
