// Transparent surfaces (glTF alphaMode BLEND) composited back to front over
// the opaque frame in every pipeline: against an Embree oracle that finds
// every surface along each sample's ray and composites them on the CPU
// (unlit, emissive materials, so the expected color is exact), against the
// pipelines' own opaque renders where lights matter, and from glTF files.
#include <algorithm>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>

#include "core/image_compare.h"
#include "gltf_writer.h"
#include "gpu_test.h"
#include "raycast.h"
#include "reference_check.h"
#include "reference_renderer.h"
#include "scene/gltf_loader.h"
#include "transparency_oracle.h"

namespace vb::test {
namespace {

// An opaque wall filling the view behind four overlapping tinted panes, so
// pixels see 0 to 4 layers. The panes are listed nearest first: drawn in
// scene order, the composite would come out wrong wherever two overlap.
// The last pane's opacity is halved by its texture's alpha (0.5).
Scene paneStack() {
    Scene s;
    s.name = "pane stack";
    s.meshes = {unitQuad(14.0f), unitQuad(1.6f)};
    s.materials.push_back(unlit("wall", {0.10f, 0.30f, 0.60f}, 1.0f, false));
    const glm::vec3 tints[] = {{0.9f, 0.2f, 0.1f}, {0.1f, 0.8f, 0.2f}, {0.8f, 0.8f, 0.1f}, {0.7f, 0.1f, 0.9f}};
    const float opacity[] = {0.35f, 0.5f, 0.65f, 0.8f};
    const glm::vec3 at[] = {{-1.2f, 0.5f, 1.0f}, {-0.3f, -0.4f, 0.0f}, {0.6f, 0.3f, -1.0f}, {1.4f, -0.2f, -2.0f}};
    Texture half{"half alpha", 1, 1, {{255, 255, 255, 128}}};
    half.srgb = true;
    s.textures.push_back(half);
    addInstance(s, 0, 0, {0, 0, -4});
    for (int i = 0; i < 4; ++i) {
        s.materials.push_back(unlit(fmt::format("pane {}", i), tints[i], opacity[i], true));
        addInstance(s, 1, uint32_t(i + 1), at[i]);
    }
    s.materials.back().texture = 0;
    s.camera = cameraOnZ(6.0f, 30.0f);
    s.clearColor = {0.0f, 0.0f, 0.0f};
    return s;
}

void expectMatchesOracle(const Scene& scene, uint32_t samples) {
    FrameSettings f = smallFrame(scene, samples);
    uint32_t maxLayers = 0;
    Rgba8Image want = oracleImage(scene, f, &maxLayers);
    EXPECT_EQ(maxLayers, 4u) << "the stack should hold pixels behind all four panes";
    GpuScene gs(gpu(), scene);
    for (PipelineKind kind : {PipelineKind::Visibility, PipelineKind::GBuffer, PipelineKind::Forward}) {
        expectMatches(want, renderWith(kind, gs, f).image,
                      fmt::format("{} {} spp vs oracle", pipelineName(kind), samples));
    }
}

TEST_F(GpuTest, TransparentLayersCompositeBackToFrontLikeTheRayCastOracle) {
    Scene scene = paneStack();
    validateScene(scene);
    expectMatchesOracle(scene, 1);
}

TEST_F(GpuTest, TransparentLayersCompositeLikeTheOracleAtFourSamples) {
    VB_REQUIRE_SAMPLES(4);
    expectMatchesOracle(paneStack(), 4);
}

// A lit pane with one light in front of it whose range ends well before the
// wall: the opaque surfaces' light lists cull it, so only the transparent
// surfaces' lists bring it to the pane. Without `wallBehind` the wall is a
// small square in a corner and the pane stands over the background.
Scene litPane(bool blend, bool withPane, bool wallBehind) {
    Scene s;
    s.name = "lit pane";
    s.meshes = {unitQuad(wallBehind ? 14.0f : 1.0f), unitQuad(1.6f)};
    Material wall;
    wall.name = "wall";
    wall.diffuse = {0.5f, 0.5f, 0.5f};
    s.materials.push_back(wall);
    Material pane;
    pane.name = "pane";
    pane.diffuse = {0.9f, 0.6f, 0.2f};
    pane.opacity = 0.4f;
    pane.blend = blend;
    s.materials.push_back(pane);
    addInstance(s, 0, 0, wallBehind ? glm::vec3(0, 0, -4) : glm::vec3(-8, 4, -4));
    if (withPane) addInstance(s, 1, 1, {0, 0, 0});
    Light near;
    near.position = {0.3f, 0.2f, 1.0f};
    near.radius = 2.0f;
    near.color = glm::vec3(6.0f);
    Light far;  // lights the wall, and the pane faintly
    far.position = {-3.0f, 2.0f, 2.0f};
    far.radius = 12.0f;
    far.color = glm::vec3(4.0f);
    s.lights = {near, far};
    s.camera = cameraOnZ(6.0f, 30.0f);
    return s;
}

double linearAt(const Rgba8Image& img, uint32_t x, uint32_t y, int c) {
    return ref::decodeSrgb8(img.pixels[(size_t(y) * img.width + x) * 4 + c]);
}

TEST_F(GpuTest, TransparentSurfacesGetTheLightsInFrontOfTheOpaqueDepth) {
    for (bool wallBehind : {true, false}) {
        const Scene blended = litPane(true, true, wallBehind), opaque = litPane(false, true, wallBehind);
        const Scene bare = litPane(false, false, wallBehind);
        const Scene unlitPane = [&] {
            Scene s = litPane(false, true, wallBehind);
            s.lights.erase(s.lights.begin());  // without the near light
            return s;
        }();
        validateScene(blended);
        for (uint32_t samples : {1u, 4u}) {
            if (!supports(samples)) continue;
            FrameSettings f = smallFrame(blended, samples);
            GpuScene gb(gpu(), blended), go(gpu(), opaque), gn(gpu(), bare), gu(gpu(), unlitPane);
            for (PipelineKind kind : {PipelineKind::Visibility, PipelineKind::GBuffer, PipelineKind::Forward}) {
                const std::string label =
                    fmt::format("{} {} spp, {}", pipelineName(kind), samples, wallBehind ? "wall behind" : "over background");
                Rgba8Image b = renderWith(kind, gb, f).image, o = renderWith(kind, go, f).image;
                Rgba8Image n = renderWith(kind, gn, f).image, u = renderWith(kind, gu, f).image;
                // Pixels on the pane near the light and far from it; each is the
                // pane's lit color over what is behind it without the pane.
                for (glm::uvec2 p : {glm::uvec2(164, 86), glm::uvec2(150, 100), glm::uvec2(176, 96)}) {
                    double gain = linearAt(o, p.x, p.y, 0) - linearAt(u, p.x, p.y, 0);
                    EXPECT_GT(gain, 0.05) << label << ": the near light should light the pane at " << p.x << "," << p.y;
                    for (int c = 0; c < 3; ++c) {
                        double want = 0.4 * linearAt(o, p.x, p.y, c) + 0.6 * linearAt(n, p.x, p.y, c);
                        EXPECT_NEAR(int(b.pixels[(size_t(p.y) * f.width + p.x) * 4 + c]), int(linearToSrgb8(float(want))), 3)
                            << label << " pixel " << p.x << "," << p.y << " channel " << c;
                    }
                }
            }
            expectSamePictures(gb, f, fmt::format("lit pane {} spp{}", samples, wallBehind ? "" : " over background"));
        }
    }
}

// glTF: alphaMode BLEND materials are transparent with the base color's
// alpha, a textured one with its texture's too; MASK stays alpha-tested.
TEST_F(GpuTest, GltfBlendMaterialsAreTransparentInEveryPipeline) {
    using namespace vb::test::gltf;
    Bin bin;
    json d = quadDoc(bin, 1.0f);
    // A second node: the same quad behind, opaque and larger.
    d["nodes"].push_back({{"mesh", 1}, {"translation", {0, 0, -1}}, {"scale", {3, 3, 3}}});
    d["scenes"][0]["nodes"].push_back(int(d["nodes"].size() - 1));
    json second = d["meshes"][0];
    second["primitives"][0]["material"] = 1;
    d["meshes"].push_back(second);
    d["meshes"][0]["primitives"][0]["material"] = 0;
    d["materials"] = json::array(
        {{{"name", "glass"}, {"alphaMode", "BLEND"},
          {"pbrMetallicRoughness", {{"baseColorFactor", {0.2, 0.9, 0.3, 0.5}}, {"metallicFactor", 0.0}}},
          {"emissiveFactor", {0.0, 0.5, 0.0}}},
         {{"name", "back"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.1, 0.1, 1.0}}, {"metallicFactor", 0.0}}},
          {"emissiveFactor", {0.6, 0.0, 0.0}}}});
    std::filesystem::path p = std::filesystem::temp_directory_path() / fmt::format("visbuf_blend_{}.gltf", ::getpid());
    std::ofstream(p) << embedded(d, bin);
    Scene scene = loadGltf(p.string());
    std::filesystem::remove(p);
    ASSERT_EQ(scene.materials.size(), 2u);
    const Material& glass = *std::find_if(scene.materials.begin(), scene.materials.end(),
                                          [](const Material& m) { return m.name == "glass"; });
    EXPECT_TRUE(glass.blend);
    EXPECT_FALSE(glass.alphaMasked());
    EXPECT_FLOAT_EQ(glass.opacity, 0.5f);
    for (auto& w : scene.loadWarnings) EXPECT_EQ(w.find("BLEND"), std::string::npos) << w;
    scene.camera = cameraOnZ(4.0f, 20.0f);
    for (uint32_t samples : {1u, 4u}) {
        if (!supports(samples)) continue;
        FrameSettings f = smallFrame(scene, samples);
        GpuScene gs(gpu(), scene);
        ASSERT_EQ(gs.transparentInstances().size(), 1u);
        Rgba8Image img = renderWith(PipelineKind::Forward, gs, f).image;
        // The centre sees the green glass over the red back: both show.
        const uint8_t* c = &img.pixels[(size_t(90) * f.width + 160) * 4];
        EXPECT_GT(c[0], 60) << "the back shows through";
        EXPECT_GT(c[1], 60) << "the glass adds its color";
        expectSamePictures(gs, f, fmt::format("glTF BLEND {} spp", samples));
    }
}

// The benchmark's glass scene (up to 17 layers, textured soft particles, 24
// lights): the pipelines against each other and against the CPU reference.
TEST_F(GpuTest, GlassSceneIsTheSameTransparentPictureInEveryPipelineAndTheReference) {
    const Scene& scene = paperScene("glass");
    ref::Renderer reference(scene, 0.0f);
    for (uint32_t samples : {1u, 4u}) {
        if (!supports(samples)) continue;
        FrameSettings f = smallFrame(scene, samples);
        GpuScene gs(gpu(), scene);
        expectSamePictures(gs, f, fmt::format("glass {} spp", samples), PictureBound{40.0, 0.001});
        for (PipelineKind kind : {PipelineKind::Visibility, PipelineKind::Forward})
            expectNearReference(reference, renderWith(kind, gs, f).image, f, kind,
                                fmt::format("glass {} spp {}", samples, pipelineName(kind)), 40.0);
    }
}

TEST_F(GpuTest, SceneOfOnlyTransparentInstancesIsRefused) {
    Scene s = paneStack();
    s.instances.erase(s.instances.begin());  // the wall
    try {
        validateScene(s);
        FAIL() << "accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("only transparent"), std::string::npos) << e.what();
        EXPECT_EQ(e.exitCode, 2);
    }
}

}  // namespace
}  // namespace vb::test
