// glTF export (scene/gltf_export.h): a scene written as .gltf or .glb and
// loaded back draws the same picture in the visibility and G-buffer
// pipelines, with nothing reported lost, for Debian's assimp-testmodels
// files and for a scene made here with every material input, sampler and
// light type the loader reads, and for the atrium and props scenes. A paper scene's procedural surfaces are
// reported as written by their base color, and the file still loads.
#include <cctype>
#include <cstring>
#include <filesystem>

#include <fmt/format.h>
#include <unistd.h>

#include "gpu_test.h"
#include "scene/gltf_export.h"
#include "scene/load.h"
#include "shared/pbr.h"

namespace vb::test {
namespace {

namespace fs = std::filesystem;

std::string exportPath(const std::string& name, const char* ext) {
    return (fs::temp_directory_path() / fmt::format("visbuf_export_{}_{}{}", ::getpid(), name, ext)).string();
}

// The picture of `scene` and of its export loaded back, in two pipelines, at 1 and 4 spp.
void expectSameAfterRoundTrip(const Scene& scene, const std::string& name, const char* ext) {
    const std::string path = exportPath(name, ext);
    const std::vector<std::string> losses = exportGltf(scene, path);
    EXPECT_TRUE(losses.empty()) << name << ": " << (losses.empty() ? "" : losses.front());
    Scene back = loadScene(path);
    EXPECT_TRUE(back.loadWarnings.empty()) << name << ": " << (back.loadWarnings.empty() ? "" : back.loadWarnings.front());
    EXPECT_EQ(back.materials.size(), scene.materials.size()) << name;
    EXPECT_EQ(back.lights.size(), scene.lights.size()) << name;
    EXPECT_EQ(back.instances.size(), scene.instances.size()) << name;
    fs::remove(path);
    fs::remove(fs::path(path).replace_extension(".bin"));
    GpuScene a(gpu(), scene), b(gpu(), back);
    for (uint32_t spp : {1u, 4u}) {
        if (!gpu().info().supportsSamples(spp)) continue;
        FrameSettings s = smallFrame(scene, spp);
        for (PipelineKind kind : {PipelineKind::Visibility, PipelineKind::GBuffer}) {
            ImageDifference d = compareImages(renderWith(kind, a, s).image, renderWith(kind, b, s).image, kChannelThreshold);
            std::printf("[export] %s%s %s %u spp: PSNR %.1f dB, %.4f%% over %d/255\n", name.c_str(), ext,
                        pipelineName(kind).c_str(), spp, d.psnr, 100.0 * d.fractionOver, kChannelThreshold);
            // The same file content by another route: the pictures agree to the general cross-pipeline bound.
            EXPECT_TRUE(PictureBound{}.holds(d)) << name << ext << " " << pipelineName(kind) << " " << spp << " spp: PSNR "
                                                 << d.psnr << " dB, " << 100.0 * d.fractionOver << "% over";
        }
    }
}

class ExportFilesTest : public GpuTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(ExportFilesTest, LoadsBackToTheSamePicture) {
    const std::string path = assimpGltf2(GetParam());
    if (!fs::exists(path)) GTEST_SKIP() << path << " missing: install assimp-testmodels (scripts/setup.sh)";
    Scene scene = loadScene(path);
    const std::string name = fs::path(GetParam()).stem().string();
    expectSameAfterRoundTrip(scene, name, ".gltf");
    expectSameAfterRoundTrip(scene, name, ".glb");
}

INSTANTIATE_TEST_SUITE_P(Assimp, ExportFilesTest,
                         ::testing::Values("2CylinderEngine-glTF-Binary/2CylinderEngine.glb", "BoxTextured-glTF/BoxTextured.gltf",
                                           "BoxTexcoords-glTF/boxTexcoords.gltf", "ClearCoat-glTF/ClearCoatTest.gltf",
                                           "cameras/Cameras.gltf", "textureTransform/TextureTransformTest.gltf"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                             std::string n = fs::path(info.param).stem().string();
                             for (char& c : n) c = std::isalnum(uint8_t(c)) ? c : '_';
                             return n;
                         });

// An RGBA8 texture of a pattern, mip-mapped as a file's would be.
Texture pattern(const std::string& name, bool srgb, glm::u8vec4 a, glm::u8vec4 b, bool alphaRamp = false) {
    Texture t;
    t.name = name;
    t.width = t.height = 32;
    t.srgb = srgb;
    t.mips.emplace_back(32 * 32 * 4);
    for (uint32_t y = 0; y < 32; ++y)
        for (uint32_t x = 0; x < 32; ++x) {
            glm::u8vec4 c = ((x / 4) + (y / 4)) % 2 ? a : b;
            if (alphaRamp) c.a = uint8_t(x * 8);
            std::memcpy(&t.mips[0][(y * 32 + x) * 4], &c, 4);
        }
    generateMips(t);
    return t;
}

// Every material input, sampler and light type the loader reads, as the loader would have made them.
Scene everyInput() {
    Scene s;
    s.name = "export-inputs";
    Mesh quad = unitQuad(0.45f);
    quad.extras.resize(quad.vertices.size());
    for (size_t v = 0; v < quad.vertices.size(); ++v)
        quad.extras[v] = {glm::vec4(1, 0, 0, 1), quad.vertices[v].uv * 2.0f};  // tangent +x, TEXCOORD_1
    Mesh colored = unitQuad(0.45f);
    colored.colors = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {1, 1, 1, 0.5f}};
    s.meshes = {quad, colored};
    s.textures = {pattern("base", true, {200, 120, 40, 255}, {40, 90, 200, 255}, true),
                  pattern("normal", false, {160, 128, 230, 255}, {100, 128, 230, 255}),
                  pattern("metal-rough", false, {255, 60, 0, 255}, {120, 200, 255, 255}),
                  pattern("emissive", true, {255, 255, 255, 255}, {30, 30, 30, 255})};
    s.textures[1].wrapU = Texture::Wrap::ClampToEdge;
    s.textures[1].wrapV = Texture::Wrap::MirroredRepeat;
    s.textures[2].magNearest = true;
    s.textures[2].mipNearest = true;
    s.textures[3].useMips = false;
    Material pbr;
    pbr.name = "pbr";
    pbr.surface = SurfaceShader::Pbr;
    pbr.diffuse = {0.9f, 0.8f, 0.7f};
    pbr.metallic = 0.6f;
    pbr.roughness = 0.35f;
    pbr.texture = 0;
    pbr.params = glm::vec4(1.0f);
    const float c = std::cos(0.4f), sn = std::sin(0.4f);
    pbr.uvRow0 = {c * 2.0f, sn * 1.5f, 0.25f};  // KHR_texture_transform rotation 0.4, scale (2, 1.5)
    pbr.uvRow1 = {-sn * 2.0f, c * 1.5f, -0.1f};
    pbr.metalRoughTexture = 2;
    pbr.metalRoughUv.texCoord = 1;
    pbr.normalTexture = 1;
    pbr.normalScale = 0.7f;
    pbr.vertexTangents = true;
    pbr.occlusionTexture = 2;
    pbr.occlusionStrength = 0.5f;
    pbr.emissive = {2.0f, 1.0f, 0.5f};  // past 1: KHR_materials_emissive_strength
    pbr.emissiveTexture = 3;
    Material masked = pbr;
    masked.name = "masked";
    masked.alphaCutoff = 0.4f;
    masked.doubleSided = false;
    masked.emissive = glm::vec3(0.0f);
    masked.emissiveTexture = -1;
    Material blended = masked;
    blended.name = "blended";
    blended.alphaCutoff = -1.0f;
    blended.blend = true;
    blended.opacity = 0.6f;
    // A factors-only material as the loader maps it onto Blinn-Phong (base, metallic 0.5, roughness 0.4).
    Material plain;
    plain.name = "plain";
    const glm::vec3 base(0.3f, 0.5f, 0.7f);
    plain.diffuse = base * 0.5f;
    plain.specular = glm::mix(glm::vec3(vbgl::kDielectricF0), base, 0.5f);
    plain.exponent = vbgl::exponentFromRoughness(0.4f);
    Material colors = plain;
    colors.name = "vertex colors";
    colors.vertexColors = true;
    s.materials = {pbr, masked, blended, plain, colors};
    for (uint32_t m = 0; m < 5; ++m) {
        const glm::vec3 at(-1.0f + 0.5f * float(m), 0.1f * float(m % 2), -0.2f * float(m == 2));
        s.instances.push_back({glm::translate(glm::mat4(1.0f), at), m == 4 ? 1u : 0u, m});
    }
    Light point{{0.5f, 0.5f, 1.5f}, 6.0f, glm::vec3(3.0f, 2.5f, 2.0f)};
    Light spot{{-0.5f, 0.2f, 1.2f}, 5.0f, glm::vec3(4.0f), LightType::Spot, glm::normalize(glm::vec3(0.2f, -0.1f, -1.0f)),
               0.2f, 0.6f};
    Light sun{{0, 0, 0}, 1.0f, glm::vec3(0.6f, 0.6f, 0.5f), LightType::Directional,
              glm::normalize(glm::vec3(-0.3f, -0.5f, -1.0f))};
    s.lights = {point, spot, sun};
    s.camera.position = {0, 0.3f, 2.2f};
    s.camera.target = {0, 0, 0};
    s.camera.fovYDegrees = 55;
    s.camera.nearPlane = 0.1f;
    s.camera.farPlane = 20.0f;
    return s;
}

TEST_F(GpuTest, ExportOfEveryInputLoadsBackToTheSamePicture) {
    const Scene s = everyInput();
    validateScene(s);
    expectSameAfterRoundTrip(s, "inputs", ".gltf");
    expectSameAfterRoundTrip(s, "inputs", ".glb");
}

// The real-content scenes are exportable whole: other renderers can draw them.
TEST_F(GpuTest, ExportOfTheRealContentScenesLoadsBackToTheSamePicture) {
    for (const char* name : {"atrium", "props"}) expectSameAfterRoundTrip(paperScene(name), name, ".glb");
}

TEST_F(GpuTest, ExportOfAPaperSceneSaysWhatGltfCannotHold) {
    const std::string path = exportPath("spheres", ".glb");
    const std::vector<std::string> losses = exportGltf(paperScene("spheres"), path);
    bool procedural = false;
    for (const std::string& l : losses) procedural = procedural || l.find("procedural surface shaders") != std::string::npos;
    EXPECT_TRUE(procedural) << losses.size() << " losses";
    Scene back = loadScene(path);
    fs::remove(path);
    EXPECT_EQ(back.instances.size(), paperScene("spheres").instances.size());
    EXPECT_EQ(back.lights.size(), paperScene("spheres").lights.size());
}

}  // namespace
}  // namespace vb::test
