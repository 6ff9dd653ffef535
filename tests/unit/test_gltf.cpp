// glTF 2.0 loader (src/scene/gltf_loader.h): small files written by the test
// itself (.gltf + .bin, data URIs, .glb), the conversions the scene model
// needs, and every refused input with its one-line message. A last test loads
// the glTF2 models of Debian's assimp-testmodels when they are installed.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "gltf_writer.h"
#include "scene/gltf_loader.h"
#include "scene/load.h"
#include "scene/scene.h"

namespace vb {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

using namespace vb::test::gltf;

enum class Storage { External, DataUri, Glb };

class GltfLoader : public ::testing::Test {
protected:
    fs::path dir;

    void SetUp() override {
        static std::atomic<int> counter{0};
        dir = fs::temp_directory_path() / fmt::format("visbuf_gltf_{}_{}", ::getpid(), counter++);
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    void TearDown() override { fs::remove_all(dir); }

    fs::path writeBytes(const std::string& name, const std::vector<uint8_t>& bytes) {
        fs::path p = dir / name;
        std::ofstream out(p, std::ios::binary);
        out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
        return p;
    }
    fs::path writeText(const std::string& name, const std::string& text) {
        return writeBytes(name, std::vector<uint8_t>(text.begin(), text.end()));
    }

    // Writes `d` with `bin` as buffer 0, stored as asked; returns the path.
    fs::path write(const std::string& stem, json d, const Bin& bin, Storage storage = Storage::External) {
        if (storage == Storage::Glb) {
            if (!bin.bytes.empty()) d["buffers"] = json::array({{{"byteLength", bin.bytes.size()}}});
            return writeBytes(stem + ".glb", glbBytes(d, bin.bytes));
        }
        if (!bin.bytes.empty()) {
            std::string uri;
            if (storage == Storage::DataUri) {
                uri = "data:application/octet-stream;base64," + base64(bin.bytes);
            } else {
                uri = stem + ".bin";
                writeBytes(uri, bin.bytes);
            }
            d["buffers"] = json::array({{{"byteLength", bin.bytes.size()}, {"uri", uri}}});
        }
        return writeText(stem + ".gltf", d.dump(1));
    }

    static void expectError(const fs::path& file, const std::string& phrase) {
        try {
            loadGltf(file.string());
            ADD_FAILURE() << "no error for " << file;
        } catch (const Error& e) {
            std::string m = e.what();
            EXPECT_NE(m.find(file.filename().string()), std::string::npos) << m;
            EXPECT_NE(m.find(phrase), std::string::npos) << "expected '" << phrase << "' in: " << m;
            EXPECT_EQ(m.find('\n'), std::string::npos) << m;
            EXPECT_EQ(e.exitCode, 2);
        }
    }
};

void expectVec(const glm::vec3& a, const glm::vec3& b, float eps = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}

TEST(GltfPath, ExtensionsAreCaseInsensitive) {
    EXPECT_TRUE(isGltfPath("a/b.gltf"));
    EXPECT_TRUE(isGltfPath("B.GLB"));
    EXPECT_TRUE(isGltfPath("x.GlTf"));
    EXPECT_FALSE(isGltfPath("spheres"));
    EXPECT_FALSE(isGltfPath("x.gltf.bak"));
    EXPECT_FALSE(isGltfPath("glb"));
}

TEST_F(GltfLoader, LoadSceneDispatchesOnTheExtension) {
    try {
        loadScene((dir / "nothing.GLB").string());
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("nothing.GLB: file not found"), std::string::npos) << e.what();
    }
}

TEST_F(GltfLoader, TriangleInEveryStorage) {
    for (Storage storage : {Storage::External, Storage::DataUri, Storage::Glb}) {
        Bin bin;
        json d = triangleDoc(bin);
        fs::path p = write(fmt::format("tri{}", int(storage)), d, bin, storage);
        Scene s = loadGltf(p.string());
        EXPECT_EQ(s.name, p.stem().string());
        ASSERT_EQ(s.meshes.size(), 1u);
        ASSERT_EQ(s.instances.size(), 1u);
        const Mesh& m = s.meshes[0];
        ASSERT_EQ(m.triangleCount(), 1u);
        ASSERT_EQ(m.vertices.size(), 3u);
        expectVec(m.vertices[m.indices[1]].position, {1, 0, 0});
        for (const Vertex& v : m.vertices) {
            expectVec(v.normal, {0, 0, 1});  // flat normal of a CCW triangle
            EXPECT_EQ(v.uv, glm::vec2(0.0f));
        }
        ASSERT_EQ(s.materials.size(), 1u);  // the default material
        EXPECT_EQ(s.materials[0].surface, SurfaceShader::Constant);
        EXPECT_EQ(s.lights.size(), 8u);  // generated around the bounds
        EXPECT_NO_THROW(validateCamera(s.camera));
        EXPECT_TRUE(s.loadWarnings.empty()) << s.loadWarnings.front();
        // The framed camera sees the centre of the bounds.
        glm::vec3 toCentre = glm::normalize(glm::vec3(0.5f, 0.5f, 0.0f) - s.camera.position);
        glm::vec3 view = glm::normalize(s.camera.target - s.camera.position);
        EXPECT_GT(glm::dot(toCentre, view), 0.999f);
    }
}

TEST_F(GltfLoader, IndexedQuadWithUShortAndUByteIndices) {
    for (int type : {kUShort, kUByte, kUInt}) {
        Bin bin;
        json d = doc();
        size_t pos = bin.add(std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
        size_t idx = type == kUShort  ? bin.add(std::vector<uint16_t>{0, 1, 2, 0, 2, 3})
                     : type == kUByte ? bin.add(std::vector<uint8_t>{0, 1, 2, 0, 2, 3})
                                      : bin.add(std::vector<uint32_t>{0, 1, 2, 0, 2, 3});
        size_t idxBytes = type == kUShort ? 12 : type == kUByte ? 6 : 24;
        int pa = addAccessor(d, addView(d, pos, 48), kFloat, 4, "VEC3");
        int ia = addAccessor(d, addView(d, idx, idxBytes), type, 6, "SCALAR");
        size_t normals = bin.add(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1});
        int na = addAccessor(d, addView(d, normals, 48), kFloat, 4, "VEC3");
        addSingleMesh(d, {{"attributes", {{"POSITION", pa}, {"NORMAL", na}}}, {"indices", ia}});
        Scene s = loadGltf(write(fmt::format("quad{}", type), d, bin).string());
        ASSERT_EQ(s.meshes.size(), 1u);
        EXPECT_EQ(s.meshes[0].vertices.size(), 4u);  // with normals: no unwelding
        EXPECT_EQ(s.meshes[0].indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
    }
}

TEST_F(GltfLoader, StridedInterleavedBuffer) {
    Bin bin;
    json d = doc();
    // position, normal, uv: 32 bytes per vertex.
    std::vector<float> v = {0, 0, 0, 0, 0, 1, 0.0f, 0.0f,  //
                            2, 0, 0, 0, 0, 1, 1.0f, 0.0f,  //
                            0, 3, 0, 0, 0, 1, 0.0f, 1.0f};
    size_t off = bin.add(v);
    int view = addView(d, off, v.size() * 4, 32);
    int pa = addAccessor(d, view, kFloat, 3, "VEC3", 0);
    int na = addAccessor(d, view, kFloat, 3, "VEC3", 12);
    int ta = addAccessor(d, view, kFloat, 3, "VEC2", 24);
    addSingleMesh(d, {{"attributes", {{"POSITION", pa}, {"NORMAL", na}, {"TEXCOORD_0", ta}}}});
    Scene s = loadGltf(write("interleaved", d, bin).string());
    const Mesh& m = s.meshes.at(0);
    ASSERT_EQ(m.vertices.size(), 3u);
    expectVec(m.vertices[1].position, {2, 0, 0});
    expectVec(m.vertices[2].position, {0, 3, 0});
    expectVec(m.vertices[2].normal, {0, 0, 1});
    EXPECT_EQ(m.vertices[1].uv, glm::vec2(1, 0));
    EXPECT_EQ(m.vertices[2].uv, glm::vec2(0, 1));
}

TEST_F(GltfLoader, NormalizedUByteTexcoords) {
    Bin bin;
    json d = doc();
    size_t pos = bin.add(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0});
    size_t uv = bin.add(std::vector<uint8_t>{255, 0, 0, 255, 51, 102});
    int pa = addAccessor(d, addView(d, pos, 36), kFloat, 3, "VEC3");
    int ta = addAccessor(d, addView(d, uv, 6), kUByte, 3, "VEC2", 0, true);
    addSingleMesh(d, {{"attributes", {{"POSITION", pa}, {"TEXCOORD_0", ta}}}});
    Scene s = loadGltf(write("uv8", d, bin).string());
    std::vector<glm::vec2> uvs;
    for (const Vertex& v : s.meshes.at(0).vertices) uvs.push_back(v.uv);
    ASSERT_EQ(uvs.size(), 3u);  // flat normals keep one vertex per corner, in order here
    EXPECT_NEAR(uvs[0].x, 1.0f, 1e-6f);
    EXPECT_NEAR(uvs[0].y, 0.0f, 1e-6f);
    EXPECT_NEAR(uvs[1].y, 1.0f, 1e-6f);
    EXPECT_NEAR(uvs[2].x, 0.2f, 1e-6f);
    EXPECT_NEAR(uvs[2].y, 0.4f, 1e-6f);
}

TEST_F(GltfLoader, EveryComponentTypeForPositions) {
    // KHR_mesh_quantization-style positions: integers, normalized or not.
    struct Case {
        int type;
        bool normalized;
        std::vector<uint8_t> raw;  // three VEC3 elements, padded to 4-byte elements
        glm::vec3 second;
    };
    auto shorts = [](std::vector<int16_t> v) {
        std::vector<uint8_t> b(v.size() * 2);
        std::memcpy(b.data(), v.data(), b.size());
        return b;
    };
    std::vector<Case> cases = {
        {kByte, false, {0, 0, 0, 0, 5, 0, 0, 0, 0, 5, 0, 0}, {5, 0, 0}},
        {kByte, true, {0, 0, 0, 0, 127, 0, 0, 0, 0, 127, 0, 0}, {1, 0, 0}},
        {kByte, true, {0, 0, 0, 0, 0x80, 0, 0, 0, 0, 127, 0, 0}, {-1, 0, 0}},  // -128 clamps to -1
        {kUByte, false, {0, 0, 0, 0, 200, 0, 0, 0, 0, 200, 0, 0}, {200, 0, 0}},
        {kUByte, true, {0, 0, 0, 0, 255, 0, 0, 0, 0, 255, 0, 0}, {1, 0, 0}},
        {kShort, false, shorts({0, 0, 0, 0, -300, 0, 0, 0, 0, 300, 0, 0}), {-300, 0, 0}},
        {kShort, true, shorts({0, 0, 0, 0, 32767, 0, 0, 0, 0, 32767, 0, 0}), {1, 0, 0}},
        {kUShort, false, shorts({0, 0, 0, 0, 1000, 0, 0, 0, 0, 1000, 0, 0}), {1000, 0, 0}},
        {kUShort, true, shorts({0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0, 0}), {1, 0, 0}},
    };
    int i = 0;
    for (const Case& c : cases) {
        Bin bin;
        json d = doc();
        size_t off = bin.add(c.raw);
        size_t elem = c.raw.size() / 3;
        int pa = addAccessor(d, addView(d, off, c.raw.size(), elem), c.type, 3, "VEC3", 0, c.normalized);
        addSingleMesh(d, {{"attributes", {{"POSITION", pa}}}});
        Scene s = loadGltf(write(fmt::format("quant{}", i++), d, bin).string());
        expectVec(s.meshes.at(0).vertices.at(1).position, c.second);
    }
}

TEST_F(GltfLoader, SparseAccessorReplacesElements) {
    Bin bin;
    json d = doc();
    size_t pos = bin.add(std::vector<float>{0, 0, 0, 9, 9, 9, 0, 1, 0});
    size_t idx = bin.add(std::vector<uint16_t>{1, 0});
    size_t val = bin.add(std::vector<float>{1, 0, 0});
    int pv = addView(d, pos, 36), iv = addView(d, idx, 2), vv = addView(d, val, 12);
    int pa = addAccessor(d, pv, kFloat, 3, "VEC3");
    d["accessors"][pa]["sparse"] = {{"count", 1},
                                    {"indices", {{"bufferView", iv}, {"componentType", kUShort}}},
                                    {"values", {{"bufferView", vv}}}};
    addSingleMesh(d, {{"attributes", {{"POSITION", pa}}}});
    Scene s = loadGltf(write("sparse", d, bin).string());
    expectVec(s.meshes.at(0).vertices.at(1).position, {1, 0, 0});
}

TEST_F(GltfLoader, SharedMeshInTwoNodeHierarchy) {
    Bin bin;
    json d = triangleDoc(bin);
    float h = std::sqrt(0.5f);
    d["nodes"] = json::array({
        {{"translation", {1, 0, 0}}, {"children", {1}}},
        {{"mesh", 0}, {"rotation", {0, 0, h, h}}, {"scale", {2, 2, 2}}},  // 90 degrees about +z
        {{"mesh", 0}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 5, 0, 1}}},
    });
    d["scenes"] = json::array({{{"nodes", {0, 2}}}});
    Scene s = loadGltf(write("hierarchy", d, bin).string());
    ASSERT_EQ(s.meshes.size(), 1u);
    ASSERT_EQ(s.instances.size(), 2u);
    EXPECT_EQ(s.instances[0].mesh, 0u);
    EXPECT_EQ(s.instances[1].mesh, 0u);
    expectVec(glm::vec3(s.instances[0].transform * glm::vec4(1, 0, 0, 1)), {1, 2, 0});
    expectVec(glm::vec3(s.instances[1].transform * glm::vec4(1, 0, 0, 1)), {1, 5, 0});
}

TEST_F(GltfLoader, StripsAndFansBecomeTriangleLists) {
    Bin bin;
    json d = doc();
    size_t strip = bin.add(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0});
    size_t fan = bin.add(std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, -1, 1, 0, -1, 0, 0});
    int sa = addAccessor(d, addView(d, strip, 60), kFloat, 5, "VEC3");
    int fa = addAccessor(d, addView(d, fan, 72), kFloat, 6, "VEC3");
    size_t line = bin.add(std::vector<float>{0, 0, 0, 1, 1, 1});
    int la = addAccessor(d, addView(d, line, 24), kFloat, 2, "VEC3");
    d["meshes"] = json::array({{{"primitives",
                                 {{{"attributes", {{"POSITION", sa}}}, {"mode", 5}},
                                  {{"attributes", {{"POSITION", fa}}}, {"mode", 6}},
                                  {{"attributes", {{"POSITION", la}}}, {"mode", 1}}}}}});
    d["nodes"] = json::array({{{"mesh", 0}}});
    d["scenes"] = json::array({{{"nodes", {0}}}});
    Scene s = loadGltf(write("stripfan", d, bin).string());
    ASSERT_EQ(s.meshes.size(), 2u);  // the line primitive is skipped
    EXPECT_EQ(s.meshes[0].triangleCount(), 3u);
    EXPECT_EQ(s.meshes[1].triangleCount(), 4u);
    EXPECT_EQ(s.instances.size(), 2u);
    // Every converted triangle keeps the counter-clockwise winding (+z normal).
    for (const Mesh& m : s.meshes)
        for (const Vertex& v : m.vertices) expectVec(v.normal, {0, 0, 1});
    ASSERT_EQ(s.loadWarnings.size(), 1u);
    EXPECT_NE(s.loadWarnings[0].find("skipped 1 point or line primitives"), std::string::npos) << s.loadWarnings[0];
}

TEST_F(GltfLoader, CameraNode) {
    Bin bin;
    json d = triangleDoc(bin);
    float h = std::sqrt(0.5f);
    d["cameras"] = json::array({{{"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.1}, {"zfar", 100}}}}});
    d["nodes"].push_back({{"camera", 0}, {"translation", {0, 1, 10}}, {"rotation", {0, h, 0, h}}});  // 90 deg about +y
    d["scenes"][0]["nodes"].push_back(1);
    Scene s = loadGltf(write("camera", d, bin).string());
    expectVec(s.camera.position, {0, 1, 10});
    expectVec(glm::normalize(s.camera.target - s.camera.position), {-1, 0, 0});  // -z turned to -x
    expectVec(s.camera.up, {0, 1, 0});
    EXPECT_NEAR(s.camera.fovYDegrees, glm::degrees(0.8f), 1e-4f);
    EXPECT_NEAR(s.camera.nearPlane, 0.1f, 1e-6f);
    EXPECT_NEAR(s.camera.farPlane, 100.0f, 1e-4f);
}

TEST_F(GltfLoader, PunctualPointLights) {
    Bin bin;
    json d = triangleDoc(bin);
    d["extensionsUsed"] = {"KHR_lights_punctual"};
    d["extensions"] = {{"KHR_lights_punctual",
                        {{"lights",
                          {{{"type", "point"}, {"color", {1, 0.5, 0.25}}, {"intensity", 10}, {"range", 7}},
                           {{"type", "point"}}}}}}};
    d["nodes"].push_back({{"translation", {2, 3, 4}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    d["nodes"].push_back({{"translation", {0, 0, 1}}, {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}});
    d["scenes"][0]["nodes"] = {0, 1, 2};
    Scene s = loadGltf(write("lights", d, bin).string());
    ASSERT_EQ(s.lights.size(), 2u);
    expectVec(s.lights[0].position, {2, 3, 4});
    expectVec(s.lights[0].color, {10, 5, 2.5});
    EXPECT_FLOAT_EQ(s.lights[0].radius, 7.0f);
    expectVec(s.lights[1].position, {0, 0, 1});
    expectVec(s.lights[1].color, {1, 1, 1});
    EXPECT_GT(s.lights[1].radius, 1.0f);  // no range: reaches the whole bounds
}

TEST_F(GltfLoader, TexturedMaterialWithEmbeddedPng) {
    std::vector<uint8_t> rgba(8 * 4 * 4);
    for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = uint8_t(i * 7);
    std::vector<uint8_t> png = pngBytes(8, 4, rgba);
    ASSERT_FALSE(png.empty());
    for (Storage storage : {Storage::DataUri, Storage::Glb, Storage::External}) {
        Bin bin;
        json d = triangleDoc(bin);
        size_t uv = bin.add(std::vector<float>{0, 0, 1, 0, 0, 1});
        int ta = addAccessor(d, addView(d, uv, 24), kFloat, 3, "VEC2");
        d["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = ta;
        d["meshes"][0]["primitives"][0]["material"] = 0;
        if (storage == Storage::Glb) {
            size_t off = bin.add(png);
            d["images"] = json::array({{{"bufferView", addView(d, off, png.size())}, {"mimeType", "image/png"}}});
        } else if (storage == Storage::DataUri) {
            d["images"] = json::array({{{"uri", "data:image/png;base64," + base64(png)}}});
        } else {
            writeBytes("tex.png", png);
            d["images"] = json::array({{{"uri", "tex.png"}}});
        }
        d["textures"] = json::array({{{"source", 0}}});
        d["materials"] = json::array({{{"name", "painted"},
                                       {"pbrMetallicRoughness",
                                        {{"baseColorFactor", {1, 0.5, 0.25, 1}},
                                         {"baseColorTexture", {{"index", 0}}},
                                         {"metallicFactor", 0.5},
                                         {"roughnessFactor", 0.5}}}}});
        Scene s = loadGltf(write(fmt::format("textured{}", int(storage)), d, bin, storage).string());
        ASSERT_EQ(s.textures.size(), 1u);
        const Texture& t = s.textures[0];
        EXPECT_EQ(t.width, 8u);
        EXPECT_EQ(t.height, 4u);
        ASSERT_EQ(t.mips.size(), mipLevelCount(8, 4));
        EXPECT_EQ(t.mips[0], rgba);
        EXPECT_EQ(t.mips.back().size(), 4u);
        ASSERT_EQ(s.materials.size(), 1u);
        const Material& m = s.materials[0];
        // A textured metallic-roughness material is evaluated per texel: the
        // factors are kept apart for the Pbr surface shader.
        EXPECT_EQ(m.surface, SurfaceShader::Pbr);
        EXPECT_EQ(m.texture, 0);
        EXPECT_TRUE(t.srgb);
        expectVec(m.diffuse, {1.0f, 0.5f, 0.25f});
        EXPECT_FLOAT_EQ(m.metallic, 0.5f);
        EXPECT_FLOAT_EQ(m.roughness, 0.5f);
        EXPECT_EQ(m.metalRoughTexture, -1);
        EXPECT_EQ(s.instances.at(0).material, 0u);
    }
}

// JPEG base color textures (lossy: compared within a tolerance), from a file
// and from a GLB buffer view.
TEST_F(GltfLoader, JpegTexture) {
    std::vector<uint8_t> rgba(16 * 16 * 4);
    for (size_t p = 0; p < 16 * 16; ++p) rgba[4 * p] = 200, rgba[4 * p + 1] = 100, rgba[4 * p + 2] = 50, rgba[4 * p + 3] = 255;
    std::vector<uint8_t> jpg = jpegBytes(16, 16, rgba);
    ASSERT_GT(jpg.size(), 2u);
    ASSERT_EQ(jpg[0], 0xFF);
    ASSERT_EQ(jpg[1], 0xD8);
    for (Storage storage : {Storage::External, Storage::Glb}) {
        Bin bin;
        json d = triangleDoc(bin);
        size_t uv = bin.add(std::vector<float>{0, 0, 1, 0, 0, 1});
        d["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = addAccessor(d, addView(d, uv, 24), kFloat, 3, "VEC2");
        d["meshes"][0]["primitives"][0]["material"] = 0;
        if (storage == Storage::Glb) {
            size_t off = bin.add(jpg);
            d["images"] = json::array({{{"bufferView", addView(d, off, jpg.size())}, {"mimeType", "image/jpeg"}}});
        } else {
            writeBytes("tex.jpg", jpg);
            d["images"] = json::array({{{"uri", "tex.jpg"}}});
        }
        d["textures"] = json::array({{{"source", 0}}});
        d["materials"] = json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}});
        Scene s = loadGltf(write(fmt::format("jpeg{}", int(storage)), d, bin, storage).string());
        ASSERT_EQ(s.textures.size(), 1u);
        const Texture& t = s.textures[0];
        ASSERT_EQ(t.width, 16u);
        ASSERT_EQ(t.mips.size(), mipLevelCount(16, 16));
        for (size_t p = 0; p < 16 * 16; ++p)
            for (int c = 0; c < 4; ++c) ASSERT_NEAR(int(t.mips[0][4 * p + c]), int(rgba[4 * p + c]), 6) << p << " " << c;
        EXPECT_EQ(s.materials.at(0).surface, SurfaceShader::Pbr);
    }
}

TEST_F(GltfLoader, UndecodableImageOnlyLosesTheTexture) {
    Bin bin;
    json d = triangleDoc(bin);
    d["meshes"][0]["primitives"][0]["material"] = 0;
    d["images"] = json::array({{{"uri", "data:image/png;base64," + base64({1, 2, 3, 4, 5, 6, 7, 8})}}});
    d["textures"] = json::array({{{"source", 0}}});
    d["materials"] = json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}});
    Scene s = loadGltf(write("badimage", d, bin).string());
    EXPECT_TRUE(s.textures.empty());
    EXPECT_EQ(s.materials.at(0).surface, SurfaceShader::Constant);
    EXPECT_FALSE(s.loadWarnings.empty());
}

// ---- refused inputs -------------------------------------------------------------

TEST_F(GltfLoader, RefusesTruncatedGlb) {
    Bin bin;
    std::vector<uint8_t> bytes = glbBytes(triangleDoc(bin), bin.bytes);
    bytes.resize(bytes.size() / 2);
    expectError(writeBytes("half.glb", bytes), "truncated GLB");
    bytes.resize(7);
    expectError(writeBytes("tiny.glb", bytes), "truncated GLB");
}

TEST_F(GltfLoader, RefusesWrongGlbChunkLength) {
    Bin bin;
    json d = triangleDoc(bin);
    d["buffers"] = json::array({{{"byteLength", bin.bytes.size()}}});
    std::vector<uint8_t> bytes = glbBytes(d, bin.bytes);
    bytes[12] = 0xF0;  // JSON chunk length far past the end
    bytes[13] = 0xFF;
    expectError(writeBytes("chunk.glb", bytes), "runs past the end of the file");
    // A BIN chunk length 4 bytes too long.
    bytes = glbBytes(d, bin.bytes);
    uint32_t jsonLength;
    std::memcpy(&jsonLength, &bytes[12], 4);
    uint32_t binLength;
    std::memcpy(&binLength, &bytes[20 + jsonLength], 4);
    binLength += 4;
    std::memcpy(&bytes[20 + jsonLength], &binLength, 4);
    expectError(writeBytes("binchunk.glb", bytes), "runs past the end of the file");
}

TEST_F(GltfLoader, RefusesAccessorPastItsBufferView) {
    Bin bin;
    json d = triangleDoc(bin);
    d["accessors"][0]["count"] = 4;
    expectError(write("pastview", d, bin), "accessor 0 reads past its buffer view 0");
    d["accessors"][0]["count"] = 3;
    d["accessors"][0]["byteOffset"] = 4;
    expectError(write("pastview2", d, bin), "accessor 0 reads past its buffer view 0");
}

TEST_F(GltfLoader, DoubleSidedAndEmissiveMaterials) {
    Bin bin;
    json d = triangleDoc(bin);
    d["materials"] = json::array({
        {{"doubleSided", true}, {"emissiveFactor", {1.0, 0.5, 0.25}}},
        {{"emissiveFactor", {0.5, 0.5, 0.5}}, {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4.0}}}}}},
    });
    d["meshes"].push_back({{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"material", 1}}}}});
    d["meshes"].push_back({{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}});  // the default material
    d["meshes"][0]["primitives"][0]["material"] = 0;
    d["nodes"] = json::array({{{"mesh", 0}}, {{"mesh", 1}}, {{"mesh", 2}}});
    d["scenes"] = json::array({{{"nodes", {0, 1, 2}}}});
    Scene s = loadGltf(write("materials", d, bin).string());
    ASSERT_EQ(s.instances.size(), 3u);
    const Material &a = s.materials[s.instances[0].material], &b = s.materials[s.instances[1].material],
                   &c = s.materials[s.instances[2].material];
    EXPECT_TRUE(a.doubleSided);
    expectVec(a.emissive, {1.0f, 0.5f, 0.25f});
    EXPECT_FALSE(b.doubleSided);  // glTF's default
    expectVec(b.emissive, {2.0f, 2.0f, 2.0f});
    EXPECT_FALSE(c.doubleSided);  // the default material is single-sided too
    expectVec(c.emissive, {0.0f, 0.0f, 0.0f});

    d["materials"][0]["emissiveFactor"] = {1.0, -0.5, 0.0};
    expectError(write("negative", d, bin), "emissiveFactor x emissiveStrength must be finite and non-negative");
}

TEST_F(GltfLoader, RefusesPropertiesOfTheWrongType) {
    Bin bin;
    json good = triangleDoc(bin);
    auto refused = [&](const char* stem, auto edit, const std::string& phrase) {
        json d = good;
        edit(d);
        expectError(write(stem, d, bin), phrase);
    };
    refused("nodeMatrix", [](json& d) { d["nodes"][0]["matrix"] = {1, 0, 0}; }, "nodes[0].matrix must hold 16 values (it holds 3)");
    refused("nodeMesh", [](json& d) { d["nodes"][0]["mesh"] = 0.5; }, "nodes[0].mesh must be a non-negative integer (it is a fraction)");
    refused("children", [](json& d) { d["nodes"][0]["children"] = {"a"}; }, "nodes[0].children[0] must be a non-negative integer (it is a string)");
    refused("count", [](json& d) { d["accessors"][0]["count"] = "3"; }, "accessors[0].count must be a non-negative integer (it is a string)");
    refused("normalized", [](json& d) { d["accessors"][0]["normalized"] = 1; }, "accessors[0].normalized must be a boolean (it is a number)");
    refused("doubleSided", [](json& d) { d["materials"] = json::array({{{"doubleSided", "yes"}}}); }, "materials[0].doubleSided must be a boolean (it is a string)");
    refused("emissive", [](json& d) { d["materials"] = json::array({{{"emissiveFactor", {1, 1}}}}); }, "materials[0].emissiveFactor must hold 3 values (it holds 2)");
    refused("extension", [](json& d) { d["nodes"][0]["extensions"] = {{"KHR_lights_punctual", 3}}; }, "nodes[0].extensions.KHR_lights_punctual must be an object (it is a number)");
    refused("nullName", [](json& d) { d["meshes"][0]["name"] = nullptr; }, "meshes[0].name must be a string (it is null)");
    refused("integralFloat", [](json& d) { d["nodes"][0]["mesh"] = 0.0; }, "nodes[0].mesh must be a non-negative integer (it is a number)");
    json d = good;
    d["extras"] = {{"anything", {1, "two"}}};
    EXPECT_NO_THROW(loadGltf(write("lenient", d, bin).string()));
}

TEST_F(GltfLoader, RefusesBufferViewPastItsBuffer) {
    Bin bin;
    json d = triangleDoc(bin);
    d["bufferViews"][0]["byteLength"] = 40;
    expectError(write("pastbuffer", d, bin), "buffer view 0 reads past its buffer 0");
    d["bufferViews"][0]["byteLength"] = 36;
    d["bufferViews"][0]["byteOffset"] = 4;
    expectError(write("pastbuffer2", d, bin, Storage::Glb), "buffer view 0 reads past its buffer 0");
}

TEST_F(GltfLoader, RefusesStrideSmallerThanTheElement) {
    Bin bin;
    json d = triangleDoc(bin);
    d["bufferViews"][0]["byteStride"] = 8;
    expectError(write("stride", d, bin), "byte stride 8 of buffer view 0 is smaller than its 12-byte element");
}

TEST_F(GltfLoader, RefusesIndexBeyondTheVertices) {
    Bin bin;
    json d = triangleDoc(bin);
    size_t idx = bin.add(std::vector<uint16_t>{0, 1, 3, 0});
    int ia = addAccessor(d, addView(d, idx, 6), kUShort, 3, "SCALAR");
    d["meshes"][0]["primitives"][0]["indices"] = ia;
    expectError(write("badindex", d, bin), "index 3 (at position 2) is >= the vertex count 3");
}

TEST_F(GltfLoader, RefusesCountsThatOverflow32Bits) {
    Bin bin;
    json d = triangleDoc(bin);
    // 1431655766 * 12 = 2^34 + 8: wraps to 8 bytes in 32-bit arithmetic.
    d["accessors"][0]["count"] = 1431655766ull;
    expectError(write("wrap", d, bin), "accessor 0 reads past its buffer view 0");
    d["accessors"][0]["count"] = 4294967299ull;  // 2^32 + 3
    expectError(write("huge", d, bin), "count 4294967299 exceeds the 32-bit limit");
}

TEST_F(GltfLoader, RefusesNonFinitePositions) {
    Bin bin;
    json d = doc();
    float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    size_t off = bin.add(std::vector<float>{0, 0, 0, 1, nan, 0, 0, 1, 0});
    int pa = addAccessor(d, addView(d, off, 36), kFloat, 3, "VEC3");
    addSingleMesh(d, {{"attributes", {{"POSITION", pa}}}});
    expectError(write("nan", d, bin), "vertex 1 has a non-finite position");
    Bin bin2;
    off = bin2.add(std::vector<float>{0, 0, 0, 1, 0, 0, 0, inf, 0});
    expectError(write("inf", d, bin2), "vertex 2 has a non-finite position");
}

TEST_F(GltfLoader, RefusesCyclicNodes) {
    Bin bin;
    json d = triangleDoc(bin);
    d["nodes"] = json::array({{{"mesh", 0}, {"children", {1}}}, {{"children", {0}}}});
    expectError(write("cycle", d, bin), "node graph has a cycle");
    d["nodes"] = json::array({{{"mesh", 0}, {"children", {0}}}});
    expectError(write("selfcycle", d, bin), "node graph has a cycle");
    d["nodes"] = json::array({{{"mesh", 0}, {"children", {1}}}, {{"children", {2}}}, {{"children", {1}}}});
    d.erase("scenes");
    d.erase("scene");
    expectError(write("cycle3", d, bin), "node graph has a cycle");
}

TEST_F(GltfLoader, BoundsRecursionDepth) {
    Bin bin;
    json d = triangleDoc(bin);
    d["nodes"] = json::array();
    for (int i = 0; i < 600; ++i) d["nodes"].push_back({{"children", {i + 1}}});
    d["nodes"].push_back({{"mesh", 0}});
    expectError(write("deep", d, bin), "node hierarchy is deeper than 512 levels");
}

TEST_F(GltfLoader, RefusesUrisThatEscapeTheFolder) {
    Bin bin;
    json d = triangleDoc(bin);
    fs::path sub = dir / "sub";
    fs::create_directories(sub);
    fs::path outside = write("outside", d, bin);  // writes outside.bin next to it
    for (std::string uri : {"../outside.bin", "/etc/passwd", "..%2Foutside.bin", "a/../../outside.bin",
                            "file:///etc/passwd", "C:\\x.bin"}) {
        d["buffers"] = json::array({{{"byteLength", bin.bytes.size()}, {"uri", uri}}});
        std::ofstream(sub / "escape.gltf") << d.dump();
        expectError(sub / "escape.gltf", "escapes the file's folder");
    }
    d["buffers"] = json::array({{{"byteLength", bin.bytes.size()}, {"uri", "outside.bin"}}});
    d["images"] = json::array({{{"uri", "../tex.png"}}});
    std::ofstream(dir / "imgescape.gltf") << d.dump();
    expectError(dir / "imgescape.gltf", "image 0 uri '../tex.png' escapes the file's folder");
}

TEST_F(GltfLoader, RefusesEmptyDirectoryAndMissingFiles) {
    expectError(writeBytes("empty.gltf", {}), "is empty (0 bytes)");
    expectError(writeBytes("empty.glb", {}), "is empty (0 bytes)");
    fs::create_directories(dir / "folder.gltf");
    expectError(dir / "folder.gltf", "is a directory");
    expectError(dir / "missing.glb", "file not found");
    // A missing .bin is an error too (images only lose their texture).
    Bin bin;
    json d = triangleDoc(bin);
    d["buffers"] = json::array({{{"byteLength", bin.bytes.size()}, {"uri", "gone.bin"}}});
    std::ofstream(dir / "nobin.gltf") << d.dump();
    expectError(dir / "nobin.gltf", "gone.bin");
}

// KHR_draco_mesh_compression: the assimp sample decodes (its degenerate
// triangles dropped by the encoder); corrupt compressed data is one error line.
TEST_F(GltfLoader, DracoPrimitivesDecodeAndCorruptDataIsRefused) {
    const fs::path src = "/usr/share/assimp/models/glTF2/draco";
    if (!fs::exists(src / "2CylinderEngine.gltf")) GTEST_SKIP() << "assimp-testmodels missing";
    Scene s = loadGltf((src / "2CylinderEngine.gltf").string());
    uint64_t tris = 0;
    for (const Mesh& m : s.meshes) tris += m.triangleCount();
    EXPECT_EQ(tris, 65311u);
    fs::copy_file(src / "2CylinderEngine.gltf", dir / "engine.gltf");
    std::ifstream in(src / "2CylinderEngine.bin", std::ios::binary);
    std::vector<uint8_t> bin((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(bin.size(), 7048u);
    for (size_t i = 16; i < 7048; ++i) bin[i] = uint8_t(i * 131u + 7u);  // mesh 0's compressed bytes, past the header
    writeBytes("2CylinderEngine.bin", bin);
    expectError(dir / "engine.gltf", "Draco could not decode it");
}

TEST_F(GltfLoader, RefusesGltf1AndUnsupportedRequiredExtensions) {
    expectError(writeText("old.gltf", R"({"asset":{"version":"1.0"},"meshes":{}})"), "glTF 1.0 is not supported");
    expectError(writeText("old2.gltf", R"({"asset":{"version":"1.0"}})"), "glTF 1.0 is not supported");
    std::vector<uint8_t> glb1 = {'g', 'l', 'T', 'F', 1, 0, 0, 0, 20, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    expectError(writeBytes("old.glb", glb1), "glTF 1.0 is not supported");
    Bin bin;
    json d = triangleDoc(bin);
    d["extensionsUsed"] = {"KHR_texture_basisu"};
    d["extensionsRequired"] = {"KHR_texture_basisu"};
    expectError(write("basisu", d, bin), "requires extension KHR_texture_basisu, which visbuf does not support");
    expectError(write("basisuglb", d, bin, Storage::Glb),
                "requires extension KHR_texture_basisu, which visbuf does not support");
    expectError(writeText("notjson.gltf", "{\"asset\": "), "invalid JSON");
}

// ---- vertex colors and unread attributes --------------------------------------------

// COLOR_0 in each format glTF 2.0 allows: VEC3 or VEC4 of FLOAT, normalized
// UNSIGNED_BYTE (c / 255) or normalized UNSIGNED_SHORT (c / 65535); RGB gets
// alpha 1. The primitive's material becomes a vertex-color variant.
TEST_F(GltfLoader, VertexColorsInEveryAcceptedFormat) {
    const std::vector<glm::vec4> expectRgba = {{1, 0, 0, 0.2f}, {0, 1, 0.4f, 0.6f}, {0.2f, 0.4f, 1, 1}};
    struct Case {
        int type;
        const char* vec;
    };
    for (Case c : {Case{kFloat, "VEC4"}, Case{kFloat, "VEC3"}, Case{kUByte, "VEC4"}, Case{kUByte, "VEC3"},
                   Case{kUShort, "VEC4"}, Case{kUShort, "VEC3"}}) {
        SCOPED_TRACE(fmt::format("component type {} {}", c.type, c.vec));
        const int comps = std::string(c.vec) == "VEC4" ? 4 : 3;
        Bin bin;
        json d = doc();
        size_t pos = bin.add(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0});
        size_t nrm = bin.add(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1});
        // Each element padded to 4 bytes, as glTF aligns vertex attributes (VEC3 of bytes or shorts).
        const size_t cbytes = c.type == kFloat ? 4 : c.type == kUByte ? 1 : 2;
        const size_t stride = (cbytes * comps + 3) / 4 * 4;
        std::vector<uint8_t> raw(3 * stride, 0);
        for (size_t i = 0; i < 3; ++i)
            for (int k = 0; k < comps; ++k) {
                uint8_t* at = raw.data() + i * stride + size_t(k) * cbytes;
                double x = expectRgba[i][k];
                if (c.type == kFloat) {
                    float f = float(x);
                    std::memcpy(at, &f, 4);
                } else if (c.type == kUByte) {
                    *at = uint8_t(std::lround(x * 255.0));
                } else {
                    uint16_t u = uint16_t(std::lround(x * 65535.0));
                    std::memcpy(at, &u, 2);
                }
            }
        size_t off = bin.add(raw);
        int pa = addAccessor(d, addView(d, pos, 36), kFloat, 3, "VEC3");
        int na = addAccessor(d, addView(d, nrm, 36), kFloat, 3, "VEC3");
        int ca = addAccessor(d, addView(d, off, raw.size(), stride == cbytes * comps ? 0 : stride), c.type, 3, c.vec, 0,
                             c.type != kFloat);
        addSingleMesh(d, {{"attributes", {{"POSITION", pa}, {"NORMAL", na}, {"COLOR_0", ca}}}});
        Scene s = loadGltf(write(fmt::format("color{}{}", c.type, comps), d, bin).string());
        EXPECT_TRUE(s.loadWarnings.empty()) << s.loadWarnings.front();
        const Mesh& m = s.meshes.at(0);
        ASSERT_EQ(m.colors.size(), 3u);
        const float eps = c.type == kUByte ? 0.5f / 255.0f : 1e-5f;
        for (size_t i = 0; i < 3; ++i) {
            for (int k = 0; k < 3; ++k) EXPECT_NEAR(m.colors[i][k], expectRgba[i][k], eps) << i;
            EXPECT_NEAR(m.colors[i].a, comps == 4 ? expectRgba[i].a : 1.0f, eps) << i;
        }
        ASSERT_EQ(s.instances.size(), 1u);
        EXPECT_TRUE(s.materials.at(s.instances[0].material).vertexColors);
        EXPECT_NO_THROW(validateScene(s));
    }
}

// One glTF material used with and without COLOR_0 becomes two scene
// materials: only the colored primitive's reads the stream. Mesh processing
// (loadScene) keeps each corner's color.
TEST_F(GltfLoader, VertexColorsGetTheirOwnMaterialVariant) {
    Bin bin;
    json d = quadDoc(bin);
    d["materials"] = json::array({{{"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.5, 0.5, 1}}}}}});
    size_t col = bin.add(std::vector<float>{1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1, 1, 1, 1, 1});
    int ca = addAccessor(d, addView(d, col, 64), kFloat, 4, "VEC4");
    json plain = d["meshes"][0]["primitives"][0];
    json colored = plain;
    colored["attributes"]["COLOR_0"] = ca;
    d["meshes"][0]["primitives"] = json::array({plain, colored});
    Scene s = loadScene(write("variants", d, bin).string());
    ASSERT_EQ(s.instances.size(), 2u);
    const Material &a = s.materials.at(s.instances[0].material), &b = s.materials.at(s.instances[1].material);
    EXPECT_NE(s.instances[0].material, s.instances[1].material);
    EXPECT_FALSE(a.vertexColors);
    EXPECT_TRUE(b.vertexColors);
    EXPECT_EQ(a.diffuse, b.diffuse);
    EXPECT_TRUE(s.meshes.at(s.instances[0].mesh).colors.empty());
    const Mesh& m = s.meshes.at(s.instances[1].mesh);
    ASSERT_EQ(m.colors.size(), m.vertices.size());
    // quadDoc's corners by position: (-1,-1) red, (1,-1) green, (1,1) blue, (-1,1) white.
    for (size_t i = 0; i < m.vertices.size(); ++i) {
        glm::vec3 p = m.vertices[i].position;
        glm::vec4 want = p.x < 0 ? (p.y < 0 ? glm::vec4(1, 0, 0, 1) : glm::vec4(1)) : (p.y < 0 ? glm::vec4(0, 1, 0, 1) : glm::vec4(0, 0, 1, 1));
        EXPECT_EQ(m.colors[i], want) << i;
    }
}

TEST_F(GltfLoader, RefusesBadVertexColors) {
    auto withColor = [&](const std::string& stem, int type, const char* vec, uint64_t count, bool normalized) {
        Bin bin;
        json d = triangleDoc(bin);
        size_t off = bin.add(std::vector<float>(16, 0.5f));
        int ca = addAccessor(d, addView(d, off, 64), type, count, vec, 0, normalized);
        d["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = ca;
        return write(stem, d, bin);
    };
    expectError(withColor("vec2", kFloat, "VEC2", 3, false), "attribute COLOR_0 (accessor 1) has type VEC2; expected VEC3 or VEC4");
    expectError(withColor("ubyte", kUByte, "VEC4", 3, false), "expected FLOAT or normalized UNSIGNED_BYTE or UNSIGNED_SHORT");
    expectError(withColor("short", kShort, "VEC4", 3, true), "expected FLOAT or normalized UNSIGNED_BYTE or UNSIGNED_SHORT");
    expectError(withColor("count", kFloat, "VEC4", 2, false), "attribute COLOR_0 has 2 elements but POSITION has 3");
    Bin bin;
    json d = triangleDoc(bin);
    size_t off = bin.add(std::vector<float>{1, 0, 0, 1, std::numeric_limits<float>::quiet_NaN(), 0, 0, 1, 0, 0, 1, 1});
    d["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = addAccessor(d, addView(d, off, 48), kFloat, 3, "VEC4");
    expectError(write("nan", d, bin), "vertex 1 has a non-finite COLOR_0");
}

// Every attribute the loader does not read is named in a warning, once per
// kind however many primitives carry it.
TEST_F(GltfLoader, UnreadAttributesAreWarnedOnce) {
    Bin bin;
    json d = triangleDoc(bin);
    size_t off = bin.add(std::vector<float>(12, 0.25f));
    int v2 = addAccessor(d, addView(d, off, 24), kFloat, 3, "VEC2");
    int v4 = addAccessor(d, addView(d, off, 48), kFloat, 3, "VEC4");
    json& attrs = d["meshes"][0]["primitives"][0]["attributes"];
    attrs["TEXCOORD_2"] = v2;
    attrs["COLOR_1"] = v4;
    attrs["JOINTS_0"] = v4;
    attrs["WEIGHTS_0"] = v4;
    attrs["_TEMPERATURE"] = v2;
    d["meshes"][0]["primitives"].push_back(d["meshes"][0]["primitives"][0]);
    Scene s = loadGltf(write("unread", d, bin).string());
    ASSERT_EQ(s.instances.size(), 2u);
    auto count = [&](const std::string& phrase) {
        return std::count_if(s.loadWarnings.begin(), s.loadWarnings.end(),
                             [&](const std::string& w) { return w.find(phrase) != std::string::npos; });
    };
    EXPECT_EQ(count("ignores TEXCOORD_2 and higher"), 1);
    EXPECT_EQ(count("ignores COLOR_1 and higher"), 1);
    EXPECT_EQ(count("JOINTS_n and WEIGHTS_n"), 1);
    EXPECT_EQ(count("ignores vertex attribute _TEMPERATURE"), 1);
    EXPECT_EQ(s.loadWarnings.size(), 4u) << fmt::format("{}", fmt::join(s.loadWarnings, " | "));
    for (const std::string& w : s.loadWarnings) EXPECT_NE(w.find("unread.gltf"), std::string::npos) << w;
}

// What `visbuf render` and the other commands print: the distinct lines, or
// past kListedLoadWarnings a count pointing at `visbuf scenes`.
TEST(LoadWarningSummary, ListsFewAndCountsMany) {
    Scene s;
    s.loadWarnings = {"a.gltf: ignores skins", "a.gltf: ignores skins", "a.gltf: ignores animations"};
    EXPECT_EQ(loadWarningSummary(s, "a.gltf"), (std::vector<std::string>{"a.gltf: ignores skins", "a.gltf: ignores animations"}));
    s.loadWarnings.clear();
    for (size_t i = 0; i <= kListedLoadWarnings; ++i) s.loadWarnings.push_back(fmt::format("a.gltf: loss {}", i));
    EXPECT_EQ(loadWarningSummary(s, "a.gltf"),
              (std::vector<std::string>{fmt::format("{} load warnings; `visbuf scenes a.gltf` lists them", kListedLoadWarnings + 1)}));
}

// ---- Debian's assimp-testmodels -------------------------------------------------------

TEST(GltfAssimpModels, LoadOrRefuseCleanly) {
    fs::path root = "/usr/share/assimp/models/glTF2";
    if (!fs::is_directory(root)) GTEST_SKIP() << root << " is absent (apt-get install assimp-testmodels)";
    for (const char* good : {"BoxTextured-glTF/BoxTextured.gltf", "BoxTextured-glTF-Binary/BoxTextured.glb",
                             "BoxTextured-glTF-Embedded/BoxTextured.gltf",
                             "BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf",
                             "2CylinderEngine-glTF-Binary/2CylinderEngine.glb", "BoxTexcoords-glTF/boxTexcoords.gltf",
                             "draco/2CylinderEngine.gltf"}) {
        fs::path p = root / good;
        if (!fs::exists(p)) continue;
        SCOPED_TRACE(p.string());
        Scene s;
        ASSERT_NO_THROW(s = loadGltf(p.string()));
        EXPECT_FALSE(s.instances.empty());
        if (p.string().find("BoxTextured") != std::string::npos) {
            ASSERT_EQ(s.textures.size(), 1u);
            bool specGloss = p.string().find("pbrSpecularGlossiness") != std::string::npos;
            EXPECT_EQ(s.materials.at(s.instances.at(0).material).surface,
                      specGloss ? SurfaceShader::Textured : SurfaceShader::Pbr);
        }
    }
    // The techniqueWebGL variant requires KHR_technique_webgl, which visbuf
    // cannot honour: refused, as glTF asks of a loader without the extension.
    fs::path technique = root / "BoxTextured-glTF-techniqueWebGL/BoxTextured.gltf";
    if (fs::exists(technique)) {
        try {
            loadGltf(technique.string());
            ADD_FAILURE() << technique;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("requires extension KHR_technique_webgl"), std::string::npos);
        }
    }
    // ClearCoatTest labels its rows with emissive textures.
    if (fs::path cc = root / "ClearCoat-glTF/ClearCoatTest.gltf"; fs::exists(cc)) {
        Scene s = loadGltf(cc.string());
        int emissive = 0;
        for (const Material& m : s.materials) emissive += m.emissiveTexture >= 0 && m.emissive != glm::vec3(0.0f);
        EXPECT_GT(emissive, 0);
    }
    // The package's malformed files: each refused, naming the file and the problem.
    const std::vector<std::pair<const char*, const char*>> malformed = {
        {"wrongTypes/badArray.gltf", "meshes[0].primitives must be an array (it is an object)"},
        {"wrongTypes/badExtension.gltf", "baseColorTexture.extensions.KHR_texture_transform must be an object (it is a string)"},
        {"wrongTypes/badNumber.gltf", "materials[0].normalTexture.scale must be a number (it is a string)"},
        {"wrongTypes/badObject.gltf", "materials[0].pbrMetallicRoughness must be an object (it is an array)"},
        {"wrongTypes/badString.gltf", "scenes[0].name must be a string (it is a number)"},
        {"wrongTypes/badUint.gltf", "baseColorTexture.index must be a non-negative integer (it is a negative integer)"},
        {"SchemaFailures/sceneWrongType.gltf", "scene must be a non-negative integer (it is a string)"},
        {"IndexOutOfRange/IndexOutOfRange.gltf", "index 255 (at position 0) is >= the vertex count 24"},
        {"IndexOutOfRange/AllIndicesOutOfRange.gltf", "index 65535 (at position 0) is >= the vertex count 24"},
        {"MissingBin/BoxTextured.gltf", "File not found"},
        {"RecursiveNodes/RecursiveNodes.gltf", "node graph has a cycle"},
        {"BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "non-finite position"},
        {"IncorrectVertexArrays/Cube.gltf", "reads past its buffer"},
    };
    for (auto [file, phrase] : malformed) {
        fs::path p = root / file;
        if (!fs::exists(p)) continue;
        try {
            loadGltf(p.string());
            ADD_FAILURE() << p << " loaded";
        } catch (const Error& e) {
            std::string m = e.what();
            EXPECT_NE(m.find(p.string() + ": "), std::string::npos) << m;
            EXPECT_NE(m.find(phrase), std::string::npos) << "expected '" << phrase << "' in: " << m;
            EXPECT_EQ(e.exitCode, 2);
        }
    }
    // Everything else, broken files included: a scene or a one-line vb::Error.
    int files = 0;
    for (const auto& entry : fs::recursive_directory_iterator(root)) {
        std::string ext = entry.path().extension().string();
        if (!entry.is_regular_file() || (ext != ".gltf" && ext != ".glb")) continue;
        ++files;
        SCOPED_TRACE(entry.path().string());
        try {
            Scene s = loadGltf(entry.path().string());
            EXPECT_NO_THROW(validateScene(s));
        } catch (const Error& e) {
            std::string m = e.what();
            EXPECT_EQ(m.find('\n'), std::string::npos) << m;
            EXPECT_NE(m.find(entry.path().filename().string()), std::string::npos) << m;
        }
    }
    EXPECT_GT(files, 10);
}

// KHR_texture_transform, as Khronos' TextureTransformTest defines it (its
// rendered arrows hit the green marks with this orientation, checked by eye).
TEST(GltfAssimpModels, TextureTransform) {
    const std::string path = "/usr/share/assimp/models/glTF2/textureTransform/TextureTransformTest.gltf";
    if (!fs::exists(path)) GTEST_SKIP() << path << " is absent (apt-get install assimp-testmodels)";
    Scene scene = loadGltf(path);
    auto material = [&](const std::string& name) -> const Material& {
        for (auto& m : scene.materials)
            if (m.name == name) return m;
        throw std::runtime_error("no material " + name);
    };
    EXPECT_EQ(material("Offset UV").uvRow0, glm::vec3(1, 0, 0.5f));
    EXPECT_EQ(material("Offset UV").uvRow1, glm::vec3(0, 1, 0.5f));
    const float r = 0.39269908169872414f;
    const Material& rot = material("Rotation");
    EXPECT_NEAR(rot.uvRow0.x, std::cos(r), 1e-6);
    EXPECT_NEAR(rot.uvRow0.y, std::sin(r), 1e-6);
    EXPECT_NEAR(rot.uvRow1.x, -std::sin(r), 1e-6);
    EXPECT_NEAR(rot.uvRow1.y, std::cos(r), 1e-6);
    EXPECT_EQ(material("Scale").uvRow0, glm::vec3(1.5f, 0, 0));
    for (auto& w : scene.loadWarnings) EXPECT_EQ(w.find("KHR_texture_transform"), std::string::npos) << w;
}

// glTF samplers become the texture's sampler state (BoxTextured: MIRRORED_REPEAT
// x CLAMP_TO_EDGE, NEAREST_MIPMAP_LINEAR; TextureTransformTest: LINEAR, no mips).
TEST(GltfAssimpModels, SamplerStates) {
    const std::string box = "/usr/share/assimp/models/glTF2/BoxTextured-glTF/BoxTextured.gltf";
    const std::string tt = "/usr/share/assimp/models/glTF2/textureTransform/TextureTransformTest.gltf";
    if (!fs::exists(box) || !fs::exists(tt)) GTEST_SKIP() << "assimp-testmodels absent";
    Scene b = loadGltf(box);
    ASSERT_EQ(b.textures.size(), 1u);
    EXPECT_EQ(b.textures[0].wrapU, Texture::Wrap::MirroredRepeat);
    EXPECT_EQ(b.textures[0].wrapV, Texture::Wrap::ClampToEdge);
    EXPECT_TRUE(b.textures[0].minNearest);
    EXPECT_FALSE(b.textures[0].mipNearest);
    EXPECT_TRUE(b.textures[0].useMips);
    EXPECT_FALSE(b.textures[0].magNearest);
    Scene t = loadGltf(tt);
    ASSERT_FALSE(t.textures.empty());
    EXPECT_EQ(t.textures[0].wrapU, Texture::Wrap::ClampToEdge);
    EXPECT_FALSE(t.textures[0].useMips);
}

}  // namespace
}  // namespace vb
