// The visibility, G-buffer and forward pipelines draw the same pictures.
//
// Tolerance (every pair, each scene, 1 and 4 samples): PSNR >= 50 dB and at
// most 0.02% of pixels (11 of 320x180) with a channel more than 4/255 apart
// (gpu_test.h). Measured on lavapipe: 52.7-77 dB; 0 to 0.0191% over, except
// the two cases below with their own stated bound. What remains:
//  - G-buffer storage: positions in half precision (refined by w, see
//    gbuffer_layout.glsl), sphere-map normals in two halves, colors and the
//    specular exponent in 8 bits: small shifts of sharp highlights.
//  - Texture LOD: the visibility pipeline takes uv differentials from the
//    neighbouring pixels' rays on the triangle's plane; raster pipelines take
//    2x2-quad differences, which at triangle edges come from helper lanes and
//    within a quad are one-sided. Trilinear filtering hides most of it.
//  - Forward shades with hardware MSAA (at the pixel centre, like the others)
//    and resolves by averaging in RGBA16F; the others blend records.
#include <cctype>
#include <filesystem>

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>

#include "core/image_compare.h"

#include "gpu_test.h"
#include "scene/load.h"

namespace vb::test {
namespace {

using Case = SceneCase;

class SamePicturesTest : public GpuTest, public ::testing::WithParamInterface<Case> {};

// Spheres at 1 spp: the checker spheres' box filter (filteredChecker) widens
// with the uv footprint, so the visibility pipeline's ray differentials and
// the raster pipelines' one-sided 2x2-quad differences give it different
// widths on the small, curved checks: 22 isolated pixels (0.0382%) differ by
// 5-11/255 between visibility and G-buffer, 17 (0.0295%) against forward;
// with the checker made flat, 2 (0.0035%). At 4 spp the resolve averages it
// to 0.0191%, within the general bound.
constexpr PictureBound kSpheres1spp{kMinPsnr, 0.0005};

// Atrium, 1 and 4 spp: the nave floor's grout lines (2 texels of its 256
// wide tiles) seen at a grazing angle, where the floor's triangle edges lie
// on them: in row 121 (at 320x180), about 7 m away, where adjacent mips of
// the thin dark lines differ most, ray differentials and 2x2-quad
// differences pick levels apart: 14-18 pixels (0.0243-0.0312%) at their
// crossings differ by 5-9/255 between visibility and the raster pipelines
// (G-buffer and forward agree within the general bound), and one leaf edge.
constexpr PictureBound kAtriumGrout{kMinPsnr, 0.0005};

TEST_P(SamePicturesTest, VisibilityGBufferForwardAgree) {
    const Case c = GetParam();
    VB_REQUIRE_SAMPLES(c.samples);
    PictureBound bound = c.scene == "spheres" && c.samples == 1 ? kSpheres1spp
                         : c.scene == "atrium"                  ? kAtriumGrout
                                                                : PictureBound{};
    expectSamePictures(paperScene(c.scene), c.samples, c.scene + " " + std::to_string(c.samples) + "spp", nullptr, bound);
}

INSTANTIATE_TEST_SUITE_P(Scenes, SamePicturesTest, ::testing::ValuesIn(paperSceneCases()),
                         caseName<Case>);
// Real content the project owns: glTF PBR maps (normal, metal-rough,
// occlusion, emissive), alpha-masked leaves, point, spot and directional lights.
INSTANTIATE_TEST_SUITE_P(RealContent, SamePicturesTest,
                         ::testing::Values(Case{"atrium", 1}, Case{"atrium", 4}, Case{"props", 1}, Case{"props", 4}),
                         caseName<Case>);

// At a second animation time: the ecosystem's foliage sways, and the
// G-buffer and forward pipelines must move it as the visibility pipeline does.
// The sway changes far more pixels between time 0 and 1.7 than the bound
// lets differ, so a pipeline that ignored the time would fail.
TEST_F(GpuTest, PipelinesAgreeWhileFoliageSways) {
    const Scene& scene = paperScene("ecosystem");
    FrameSettings s = smallFrame(scene, 1);
    GpuScene gs(gpu(), scene);
    Rgba8Image still = renderWith(PipelineKind::Visibility, gs, s).image;
    s.time = 1.7f;
    const FrameSettings swayedSettings = s;
    Rgba8Image swayed = renderWith(PipelineKind::Visibility, gs, s).image;
    ImageDifference moved = compareImages(still, swayed, kChannelThreshold);
    std::printf("[pipelines] ecosystem time 0 vs 1.7: %.3f%% of pixels over %d/255\n", 100.0 * moved.fractionOver,
                kChannelThreshold);
    EXPECT_GT(moved.fractionOver, 10 * kMaxFractionOver) << "the sway hardly shows: the test would not see a pipeline ignore time";
    // One sample: the sway is in the vertex stage, which sample counts do not
    // change (SamePicturesTest covers 4 spp at time 0).
    expectSamePictures(gs, swayedSettings, "ecosystem time 1.7 1spp");
}

// The reverse view: surfaces facing world -z face the camera, the one
// direction a world-space sphere-map normal encoding cannot hold.
TEST_F(GpuTest, ReverseViewAgrees) {
    const Scene& scene = paperScene("warehouse");
    Camera c = scene.camera;
    c.target = c.position + (c.position - c.target);
    expectSamePictures(scene, 1, "warehouse reverse view 1spp", &c);
}

// The light loops read the lights from a uniform block where the device's
// maxUniformBufferRange holds them, else from the storage buffer: both give
// every light-shading pass the same picture, to the bit.
TEST_F(GpuTest, LightsFromTheUniformBlockAndTheStorageBufferAgree) {
    struct Case { const char* scene; PipelineKind kind; ShadingStrategy shading; TransparencyMethod method; };
    const Case cases[] = {
        {"warehouse", PipelineKind::Forward, ShadingStrategy::Paper, TransparencyMethod::Sorted},
        {"warehouse", PipelineKind::Visibility, ShadingStrategy::Pixel, TransparencyMethod::Sorted},
        {"warehouse", PipelineKind::Visibility, ShadingStrategy::Bins, TransparencyMethod::Sorted},
        {"warehouse", PipelineKind::Visibility, ShadingStrategy::MaterialDepth, TransparencyMethod::Sorted},
        {"glass", PipelineKind::GBuffer, ShadingStrategy::Paper, TransparencyMethod::Sorted},  // transparent pass
        {"glass", PipelineKind::Visibility, ShadingStrategy::Pixel, TransparencyMethod::Oit},
    };
    for (const Case& c : cases) {
        const Scene& scene = paperScene(c.scene);
        FrameSettings s = smallFrame(scene, 1, 160, 90);
        s.shading = c.shading;
        s.transparency = c.method;
        GpuScene block(gpu(), scene), storage(gpu(), scene);
        if (!block.lightBlock()) GTEST_SKIP() << "maxUniformBufferRange does not hold the " << c.scene << "'s lights";
        storage.readLightsFromStorage();
        auto a = makeRenderer(c.kind, gpu(), block, s), b = makeRenderer(c.kind, gpu(), storage, s);
        a->render();
        b->render();
        const std::string label = fmt::format("{} {}", c.scene, a->name());
        EXPECT_EQ(readColorRGBA8(gpu(), a->color()), readColorRGBA8(gpu(), b->color())) << label;
    }
}

// Alpha testing (glTF MASK): a quad whose texture alpha is a checker of 0 and
// 255 in front of an opaque one. Cut-out cells must show the back quad in the
// visibility buffer, and all pipelines must agree.
TEST_F(GpuTest, AlphaMaskCutsOutInEveryPipeline) {
    Scene scene;
    scene.name = "alpha-mask";
    scene.meshes.push_back(unitQuad());
    Texture tex;
    tex.name = "cutout";
    tex.width = tex.height = 64;
    tex.mips.emplace_back(64 * 64 * 4);
    for (uint32_t y = 0; y < 64; ++y)
        for (uint32_t x = 0; x < 64; ++x) {
            uint8_t* p = &tex.mips[0][(y * 64 + x) * 4];
            p[0] = 230, p[1] = 120, p[2] = 40, p[3] = ((x / 16) + (y / 16)) % 2 ? 0 : 255;
        }
    generateMips(tex);
    scene.textures.push_back(tex);
    Material front;
    front.name = "cutout";
    front.surface = SurfaceShader::Textured;
    front.texture = 0;
    front.alphaCutoff = 0.5f;
    Material back;
    back.name = "back";
    back.diffuse = {0.2f, 0.5f, 0.9f};
    scene.materials = {front, back};
    scene.instances.push_back({glm::mat4(1.0f), 0, 0});
    scene.instances.push_back({glm::translate(glm::mat4(1.0f), {0, 0, -0.5f}) * glm::scale(glm::mat4(1.0f), glm::vec3(3.0f)), 0, 1});
    scene.lights.push_back({{0, 0, 3}, 30.0f, glm::vec3(30.0f)});
    scene.camera.position = {0, 0, 3};
    scene.camera.target = {0, 0, 0};
    scene.camera.fovYDegrees = 60;
    expectSamePictures(scene, 1, "alpha mask 1spp");
    if (supports(4)) expectSamePictures(scene, 4, "alpha mask 4spp");

    // Texel cells are 16 texels, a quarter of the quad; cell (0,0) is opaque,
    // (1,0) cut out. The front quad is 3 units from a 60-degree camera.
    RenderedFrame f = renderVisibility(scene, smallFrame(scene, 1));
    auto idAtCell = [&](float cu, float cv) {
        // uv (cu, cv) on the front quad -> world (2cu-1, 1-2cv, 0) -> pixel via the camera
        float wx = 2 * cu - 1, wy = 1 - 2 * cv;
        float t = 1.0f / std::tan(glm::radians(30.0f));
        float px = 160.0f + wx / 3.0f * t * 90.0f, py = 90.0f - wy / 3.0f * t * 90.0f;
        return f.readback.id(uint32_t(px), uint32_t(py), 0).x;
    };
    EXPECT_EQ(idAtCell(0.125f, 0.125f), 0u);  // opaque cell: the front quad
    EXPECT_EQ(idAtCell(0.375f, 0.125f), 1u);  // cut-out cell: the quad behind
    EXPECT_EQ(idAtCell(0.375f, 0.375f), 0u);
    EXPECT_EQ(idAtCell(0.625f, 0.375f), 1u);
}

TEST_F(GpuTest, GrazingCheckerboardLodMatchesHardwareDerivatives) {
    Scene scene = grazingCheckerboard();
    expectSamePictures(scene, 1, "grazing checkerboard 1spp");
    if (supports(4)) expectSamePictures(scene, 4, "grazing checkerboard 4spp");
}

// Real files no one here wrote (Debian's assimp-testmodels, installed by
// scripts/setup.sh), at their own cameras or framed from their bounds.
class RealFilesTest : public GpuTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(RealFilesTest, PipelinesAgree) {
    const std::string path = assimpGltf2(GetParam());
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " missing: install assimp-testmodels (scripts/setup.sh)";
    Scene scene = loadScene(path);
    PictureBound bound = GetParam().find("BoxTextured") != std::string::npos ? kGrazingBoxTop : PictureBound{};
    expectSamePictures(scene, 1, GetParam() + " 1spp", nullptr, bound);
    if (supports(4)) expectSamePictures(scene, 4, GetParam() + " 4spp", nullptr, bound);
}

INSTANTIATE_TEST_SUITE_P(
    Assimp, RealFilesTest,
    ::testing::Values("2CylinderEngine-glTF-Binary/2CylinderEngine.glb", "BoxTextured-glTF/BoxTextured.gltf",
                      "BoxTextured-glTF-Binary/BoxTextured.glb", "BoxTextured-glTF-Embedded/BoxTextured.gltf",
                      "BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf", "BoxTexcoords-glTF/boxTexcoords.gltf",
                      "ClearCoat-glTF/ClearCoatTest.gltf", "cameras/Cameras.gltf",
                      "textureTransform/TextureTransformTest.gltf", "draco/2CylinderEngine.gltf",
                      "BoxBadNormals-glTF-Binary/BoxBadNormals.glb",
                      "glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf",
                      "issue_3269/texcoord_crash.gltf", "simple_skin/simple_skin.gltf",
                      "glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_04.gltf",
                      "glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_05.gltf",
                      "glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_06.gltf",
                      "glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_11.gltf",
                      "glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_12.gltf",
                      "glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_13.gltf",
                      "glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_14.gltf",
                      "glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_15.gltf"),
    [](const auto& info) {
        // The folder, or the file where folders hold several (Mesh_PrimitiveMode_04, ...) or repeat (draco).
        std::string n = info.param.substr(0, info.param.find('/'));
        if (n == "glTF-Asset-Generator" || n == "draco" || n == "glTF-Sample-Models")
            n = info.param.substr(0, 5) + "_" + info.param.substr(info.param.rfind('/') + 1);
        for (char& c : n) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
        return n;
    });

}  // namespace
}  // namespace vb::test
