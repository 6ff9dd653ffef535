// Scene limits: buffers past the device's maxBufferSize, more
// materials than a worklist holds and more lights than a light list's
// bitmask holds are refused with one clear line; a tile that more lights
// reach than its list holds keeps the first kMaxTileLights and counts the
// rest in droppedLights; many
// textured materials (more than a stage could bind at once) render, since
// each material's dispatch or draw binds only its own texture.
#include <algorithm>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu_test.h"

namespace vb::test {
namespace {

std::string errorOf(const Scene& scene) {
    try {
        GpuScene gs(gpu(), scene);
    } catch (const Error& e) {
        EXPECT_EQ(e.exitCode, 2);
        return e.what();
    }
    return {};
}

Scene quadScene() {
    Scene scene;
    scene.name = "limits";
    scene.meshes.push_back(unitQuad(0.5f));
    scene.lights.push_back({{0, 0, 6}, 40.0f, glm::vec3(40.0f)});
    scene.camera.position = {0, 0, 12};
    scene.camera.target = {0, 0, 0};
    scene.camera.fovYDegrees = 60;
    return scene;
}

// Past maxStorageBufferRange the scene's geometry renders (test_oracle.cpp);
// past the device's largest buffer it is refused before any allocation.
TEST_F(GpuTest, BufferPastMaxBufferSizeIsRefused) {
    const uint64_t limit = gpu().info().maxBufferSize;
    ASSERT_GE(limit, uint64_t(1) << 30);  // Vulkan's minimum for maintenance4's maxBufferSize
    std::string m;
    try {
        Buffer b(gpu(), limit + 1, VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, Memory::Device, "vertices");
    } catch (const Error& e) {
        EXPECT_EQ(e.exitCode, 2);
        m = e.what();
    }
    EXPECT_NE(m.find("maxBufferSize"), std::string::npos) << m;
    EXPECT_NE(m.find(std::to_string(limit)), std::string::npos) << m;
    EXPECT_NE(m.find("vertices"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

TEST_F(GpuTest, MoreMaterialsThanAWorklistHoldsAreRefused) {
    Scene scene = quadScene();
    scene.materials.resize(vbgl::kMaxMaterials + 1);
    for (uint32_t i = 0; i < scene.materials.size(); ++i) scene.instances.push_back({glm::mat4(1.0f), 0, i});
    std::string m = errorOf(scene);
    EXPECT_NE(m.find("1025 materials"), std::string::npos) << m;
    EXPECT_NE(m.find("at most 1024"), std::string::npos) << m;
}

// 300 materials, each with its own texture: past a 128-per-stage binding
// limit, and every pipeline draws the same picture.
TEST_F(GpuTest, HundredsOfTexturedMaterialsRenderInEveryPipeline) {
    Scene scene = quadScene();
    const uint32_t n = 300, side = 20;
    for (uint32_t i = 0; i < n; ++i) {
        Texture t;
        t.name = "t" + std::to_string(i);
        t.width = t.height = 4;
        t.mips.emplace_back(4 * 4 * 4);
        for (uint32_t p = 0; p < 16; ++p) {
            uint8_t* px = &t.mips[0][p * 4];
            px[0] = uint8_t(40 + (i * 37) % 200), px[1] = uint8_t(40 + (i * 91) % 200), px[2] = uint8_t((p % 2) ? 230 : 60), px[3] = 255;
        }
        generateMips(t);
        scene.textures.push_back(t);
        Material m;
        m.name = "m" + std::to_string(i);
        m.surface = SurfaceShader::Textured;
        m.texture = int32_t(i);
        m.diffuse = glm::vec3(1.0f);
        scene.materials.push_back(m);
        float x = float(i % side) - side / 2.0f + 0.5f, y = float(i / side) - 7.5f;
        scene.instances.push_back({glm::translate(glm::mat4(1.0f), {x * 1.05f, y * 1.05f, 0}), 0, i});
    }
    scene.camera.position = {0, 0, 18};
    expectSamePictures(scene, 1, "300 textured materials");
}

TEST_F(GpuTest, MoreLightsThanALightListHoldsAreRefused) {
    Scene scene = quadScene();
    scene.materials.resize(1);
    scene.instances.push_back({glm::mat4(1.0f), 0, 0});
    scene.lights.resize(vbgl::kMaxLights + 1, scene.lights[0]);
    std::string m = errorOf(scene);
    EXPECT_NE(m.find("1025 lights"), std::string::npos) << m;
    EXPECT_NE(m.find("at most 1024"), std::string::npos) << m;
    scene.lights.resize(vbgl::kMaxLights);
    EXPECT_EQ(errorOf(scene), "");
}

// Every light reaches every tile of a quad that fills the view: each list is
// cut at kMaxTileLights, keeps the lowest indices (lists are in ascending
// order), and the cut entries are counted; at exactly the cap nothing drops.
TEST_F(GpuTest, FullTileLightListsKeepTheFirstAndCountTheRest) {
    for (uint32_t lights : {vbgl::kMaxTileLights + 44, vbgl::kMaxTileLights}) {
        Scene scene = quadScene();
        scene.meshes[0] = unitQuad(30.0f);
        scene.materials.resize(1);
        scene.instances.push_back({glm::mat4(1.0f), 0, 0});
        scene.lights.clear();
        for (uint32_t i = 0; i < lights; ++i)
            scene.lights.push_back({{float(i % 20) - 10.0f, float(i / 20) - 7.0f, 2.0f}, 100.0f, glm::vec3(0.01f)});
        RenderedFrame f = renderVisibility(scene, smallFrame(scene, 1, 160, 96));
        const FrameReadback& r = f.readback;
        const uint32_t tiles = r.tilesX * r.tilesY;
        uint32_t full = 0, ascending = 0;
        for (uint32_t t = 0; t < tiles; ++t) {
            const uint32_t* list = &r.tileLights[size_t(t) * vbgl::kTileLightStride];
            full += list[0] == vbgl::kMaxTileLights;
            bool firstOnes = true;
            for (uint32_t k = 0; k < std::min(list[0], vbgl::kMaxTileLights); ++k) firstOnes = firstOnes && list[vbgl::kTileLightHeader + k] == k;
            ascending += firstOnes;
        }
        EXPECT_EQ(full, tiles) << lights << " lights";
        EXPECT_EQ(ascending, tiles) << lights << " lights: lists do not hold lights 0.." << vbgl::kMaxTileLights - 1;
        EXPECT_EQ(r.droppedLights, (lights - vbgl::kMaxTileLights) * tiles) << lights << " lights";
    }
}

}  // namespace
}  // namespace vb::test
