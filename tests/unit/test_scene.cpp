// CPU scene layer: procedural scenes against the paper's Table 1, validation,
// the foliage vertex shader on the CPU, mips, camera files and OBJ export.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "core/error.h"
#include "scene/procedural.h"
#include "scene/scene.h"
#include "scene/scene_io.h"
#include "foliage_sway.h"

namespace vb {
namespace {

namespace fs = std::filesystem;

struct Generated {
    Scene scene;
    double milliseconds;
};

// One generation per scene per process (ctest runs each test alone, so most
// tests generate at most one scene).
const Generated& generated(const std::string& name) {
    static std::map<std::string, Generated> scenes;
    auto it = scenes.find(name);
    if (it == scenes.end()) {
        auto t0 = std::chrono::steady_clock::now();
        Scene s = makeProceduralScene(name);
        double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        it = scenes.emplace(name, Generated{std::move(s), ms}).first;
    }
    return it->second;
}

const Scene& cached(const std::string& name) { return generated(name).scene; }

uint64_t fnv(uint64_t h, const void* data, size_t size) {
    const auto* p = static_cast<const uint8_t*>(data);
    for (size_t i = 0; i < size; ++i) h = (h ^ p[i]) * 0x100000001B3ull;
    return h;
}

uint64_t sceneHash(const Scene& s) {
    uint64_t h = 0xCBF29CE484222325ull;
    for (const Mesh& m : s.meshes) {
        h = fnv(h, m.vertices.data(), m.vertices.size() * sizeof(Vertex));
        h = fnv(h, m.indices.data(), m.indices.size() * sizeof(uint32_t));
    }
    for (const Instance& i : s.instances) h = fnv(h, &i, sizeof(Instance));
    for (const Texture& t : s.textures)
        for (const auto& level : t.mips) h = fnv(h, level.data(), level.size());
    for (const Light& l : s.lights) h = fnv(h, &l, sizeof(Light));
    return h;
}

// A scratch directory per test, removed afterwards.
struct TempDir {
    fs::path path;
    TempDir() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        path = fs::temp_directory_path() / fmt::format("visbuf_{}_{}_{}", info->test_suite_name(), info->name(),
                                                       std::chrono::steady_clock::now().time_since_epoch().count());
        fs::create_directories(path);
    }
    ~TempDir() { fs::remove_all(path); }
    std::string file(const std::string& name) const { return (path / name).string(); }
};

template <class F>
std::string errorOf(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "<no vb::Error thrown>";
}

// ------------------------------------------------------------ Table 1

class ProceduralScene : public ::testing::TestWithParam<std::string> {};

TEST_P(ProceduralScene, StatsMatchTable1) {
    const Scene& s = cached(GetParam());
    double ms = generated(GetParam()).milliseconds;
    SceneStats st = computeStats(s);
    PaperStats paper = paperStats(GetParam()).value();
    std::printf(
        "%-9s generated in %.0f ms: vertices %lu (paper %lu), unique triangles %lu (%lu), rasterized %lu (%lu), "
        "%lu instances, %lu materials, %lu lights\n",
        GetParam().c_str(), ms, (unsigned long)st.uniqueVertices, (unsigned long)paper.uniqueVertices,
        (unsigned long)st.uniqueTriangles, (unsigned long)paper.uniqueTriangles, (unsigned long)st.rasterizedTriangles,
        (unsigned long)paper.rasterizedTriangles, (unsigned long)st.instances, (unsigned long)st.materials,
        (unsigned long)st.lights);
    auto near = [](uint64_t got, uint64_t want) { return std::abs(double(got) / double(want) - 1.0) <= 0.10; };
    EXPECT_TRUE(near(st.uniqueVertices, paper.uniqueVertices)) << st.uniqueVertices;
    EXPECT_TRUE(near(st.uniqueTriangles, paper.uniqueTriangles)) << st.uniqueTriangles;
    EXPECT_TRUE(near(st.rasterizedTriangles, paper.rasterizedTriangles)) << st.rasterizedTriangles;
    // Rasterized triangles recounted here from the index lists, instance by instance.
    uint64_t rasterized = 0;
    for (const Instance& inst : s.instances) rasterized += s.meshes[inst.mesh].indices.size() / 3;
    EXPECT_EQ(st.rasterizedTriangles, rasterized);
    EXPECT_GT(st.lights, 0u);
}

// computeStats on a scene whose counts are known by construction: mesh 0
// (4 vertices, 2 triangles) drawn three times, mesh 1 (3, 1) once, mesh 2
// (3, 1) never; unique counts take each drawn mesh once.
TEST(Stats, CountsAHandBuiltScene) {
    Scene s;
    Mesh quad, tri;
    quad.vertices.resize(4);
    quad.indices = {0, 1, 2, 0, 2, 3};
    tri.vertices.resize(3);
    tri.indices = {0, 1, 2};
    s.meshes = {quad, tri, tri};
    s.materials.resize(2);
    s.lights.resize(5);
    s.instances = {{glm::mat4(1.0f), 0, 0}, {glm::mat4(1.0f), 0, 1}, {glm::mat4(1.0f), 1, 1}, {glm::mat4(1.0f), 0, 0}};
    SceneStats st = computeStats(s);
    EXPECT_EQ(st.instances, 4u);
    EXPECT_EQ(st.materials, 2u);
    EXPECT_EQ(st.lights, 5u);
    EXPECT_EQ(st.uniqueVertices, 7u);
    EXPECT_EQ(st.uniqueTriangles, 3u);
    EXPECT_EQ(st.rasterizedTriangles, 7u);
    EXPECT_EQ(st.maxMeshTriangles, 2u);
}

TEST_P(ProceduralScene, Validates) { EXPECT_NO_THROW(validateScene(cached(GetParam()))); }

TEST_P(ProceduralScene, Deterministic) {
    Scene again = makeProceduralScene(GetParam());
    EXPECT_EQ(sceneHash(again), sceneHash(cached(GetParam())));
}

// Counter-clockwise winding agrees with the vertex normals, on every triangle.
TEST_P(ProceduralScene, WindingMatchesNormals) {
    const Scene& s = cached(GetParam());
    for (const Mesh& m : s.meshes) {
        size_t bad = 0;
        for (size_t i = 0; i < m.indices.size(); i += 3) {
            const Vertex &a = m.vertices[m.indices[i]], &b = m.vertices[m.indices[i + 1]],
                         &c = m.vertices[m.indices[i + 2]];
            glm::vec3 face = glm::cross(b.position - a.position, c.position - a.position);
            if (glm::length(face) < 1e-12f) continue;
            if (glm::dot(face, a.normal + b.normal + c.normal) <= 0.0f) ++bad;
        }
        EXPECT_EQ(bad, 0u) << m.name;
    }
}

TEST_P(ProceduralScene, CameraIsValid) { EXPECT_NO_THROW(validateCamera(cached(GetParam()).camera)); }

INSTANTIATE_TEST_SUITE_P(Table1, ProceduralScene, ::testing::Values("warehouse", "ecosystem", "spheres"),
                         [](const auto& info) { return info.param; });

TEST(Procedural, NamesAndUnknownScene) {
    EXPECT_EQ(proceduralSceneNames(), (std::vector<std::string>{"warehouse", "ecosystem", "spheres"}));
    EXPECT_TRUE(isProceduralScene("spheres"));
    EXPECT_FALSE(isProceduralScene("Spheres"));
    EXPECT_EQ(errorOf([] { makeProceduralScene("x"); }),
              "unknown scene 'x' (known: warehouse, ecosystem, spheres, glass, tessellated, atrium, props, spheres-<N>m with N materials)");
    EXPECT_FALSE(paperStats("x").has_value());
}

// The material-count sweep: the spheres' geometry, instances and lights, the
// materials split into copies of identical parameters (every one used), and
// the triangles each instance of the paper's scene drew drawn exactly once.
// Patches: opaque, static, no extra stream; a height map only with patches.
TEST(Procedural, PatchMaterialsAreChecked) {
    Scene s = cached("tessellated");
    EXPECT_NO_THROW(validateScene(s));
    EXPECT_GT(computeStats(s).patches, 0u);
    EXPECT_EQ(computeStats(s).controlPoints, 3 * computeStats(s).patches);
    Scene foliage = s;
    foliage.materials[0].vertex = VertexShader::Foliage;
    EXPECT_NE(errorOf([&] { validateScene(foliage); }).find("patches must be opaque, static"), std::string::npos);
    Scene blend = s;
    blend.materials[0].blend = true;
    EXPECT_NE(errorOf([&] { validateScene(blend); }).find("patches must be opaque"), std::string::npos);
    Scene height = s;
    height.materials[0].patches = false;
    EXPECT_NE(errorOf([&] { validateScene(height); }).find("height map but no patches"), std::string::npos);
}

TEST(Procedural, MaterialSweepScenesSplitOnlyTheMaterials) {
    const Scene& base = cached("spheres");
    EXPECT_TRUE(isProceduralScene("spheres-16m"));
    for (const std::string& name : materialSweepSceneNames()) {
        const uint32_t n = uint32_t(std::stoul(name.substr(8)));
        Scene s = makeProceduralScene(name);
        EXPECT_EQ(s.name, name);
        ASSERT_EQ(s.materials.size(), n) << name;
        EXPECT_NO_THROW(validateScene(s)) << name;
        EXPECT_EQ(s.lights.size(), base.lights.size());
        std::vector<uint32_t> used(n, 0);
        std::map<std::pair<float, float>, uint32_t> triangles;  // per sphere (its centre's x, z): triangles drawn
        for (const Instance& inst : s.instances) {
            used[inst.material]++;
            triangles[{inst.transform[3].x, inst.transform[3].z}] += s.meshes[inst.mesh].triangleCount();
            const Material& m = s.materials[inst.material];
            // The copy has its base's parameters: the name up to '#' is the base's.
            const std::string baseName = m.name.substr(0, m.name.find('#'));
            bool known = false;
            for (const Material& b : base.materials)
                if (b.name == baseName) {
                    known = true;
                    EXPECT_EQ(b.diffuse, m.diffuse);
                    EXPECT_EQ(b.surface, m.surface);
                    EXPECT_EQ(b.params, m.params);
                }
            EXPECT_TRUE(known) << m.name;
        }
        for (uint32_t m = 0; m < n; ++m) EXPECT_GT(used[m], 0u) << name << " material " << m << " unused";
        EXPECT_EQ(triangles.size(), base.instances.size()) << name;
        for (auto& [centre, count] : triangles) EXPECT_EQ(count, 760u) << name;
    }
    // 4 materials are the paper's scene itself.
    EXPECT_EQ(makeProceduralScene("spheres-4m").instances.size(), base.instances.size());
    for (const char* bad : {"spheres-3m", "spheres-2048m", "spheres-0m", "spheres-m", "spheres-04m", "spheres-4"})
        EXPECT_THROW(makeProceduralScene(bad), Error) << bad;
    EXPECT_EQ(errorOf([] { makeProceduralScene("spheres-6m"); }),
              "scene 'spheres-6m': the material count must be 1 or a multiple of 4 up to 1024");
}

TEST(Procedural, SpheresExactlyTable1) {
    const Scene& s = cached("spheres");
    ASSERT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(s.meshes[0].vertices.size(), 439u);
    EXPECT_EQ(s.meshes[0].triangleCount(), 760u);
    SceneStats st = computeStats(s);
    EXPECT_EQ(st.uniqueVertices, 439u);
    EXPECT_EQ(st.uniqueTriangles, 760u);
    EXPECT_EQ(st.rasterizedTriangles, 92720u);
    EXPECT_EQ(st.maxMeshTriangles, 760u);
    std::set<SurfaceShader> shaders;
    for (const Material& m : s.materials) shaders.insert(m.surface);
    EXPECT_EQ(shaders.size(), 4u);
    // Faces point away from the sphere centre.
    const Mesh& m = s.meshes[0];
    for (size_t i = 0; i < m.indices.size(); i += 3) {
        glm::vec3 a = m.vertices[m.indices[i]].position, b = m.vertices[m.indices[i + 1]].position,
                  c = m.vertices[m.indices[i + 2]].position;
        EXPECT_GT(glm::dot(glm::cross(b - a, c - a), a + b + c), 0.0f) << "triangle " << i / 3;
    }
}

// Table 1: 32 lights per pixel. Every light reaches every sphere entirely.
TEST(Procedural, SpheresLitByAll32Lights) {
    const Scene& s = cached("spheres");
    ASSERT_EQ(s.lights.size(), 32u);
    for (const Light& l : s.lights)
        for (const Instance& i : s.instances) {
            glm::vec3 center(i.transform[3]);
            float radius = glm::length(glm::vec3(i.transform[0]));
            EXPECT_LE(glm::distance(l.position, center) + radius, l.radius);
        }
}

TEST(Procedural, WarehouseMaterialsAndNoReuse) {
    const Scene& s = cached("warehouse");
    std::set<SurfaceShader> shaders;
    for (const Material& m : s.materials) shaders.insert(m.surface);
    for (SurfaceShader want :
         {SurfaceShader::Constant, SurfaceShader::Textured, SurfaceShader::Checker, SurfaceShader::Brick,
          SurfaceShader::Stripes, SurfaceShader::Rings, SurfaceShader::Noise, SurfaceShader::NormalTint})
        EXPECT_TRUE(shaders.count(want)) << "missing surface shader " << uint32_t(want);
    EXPECT_GE(shaders.size(), 8u);

    int texturedWithMips = 0;
    for (const Material& m : s.materials) {
        if (m.surface != SurfaceShader::Textured) continue;
        ASSERT_GE(m.texture, 0);
        const Texture& t = s.textures[size_t(m.texture)];
        if (t.mips.size() == mipLevelCount(t.width, t.height) && t.mips.back().size() == 4) ++texturedWithMips;
    }
    EXPECT_GE(texturedWithMips, 1);

    // No instancing: each mesh drawn exactly once.
    std::vector<int> uses(s.meshes.size(), 0);
    for (const Instance& i : s.instances) ++uses[i.mesh];
    for (size_t m = 0; m < uses.size(); ++m) EXPECT_EQ(uses[m], 1) << s.meshes[m].name;
}

TEST(Procedural, EcosystemFoliageIsInstanced) {
    const Scene& s = cached("ecosystem");
    size_t foliageInstances = 0;
    for (const Instance& i : s.instances) {
        const Material& m = s.materials[i.material];
        if (m.vertex != VertexShader::Foliage) continue;
        ++foliageInstances;
        EXPECT_EQ(m.surface, SurfaceShader::Leaf);
        ASSERT_GE(m.texture, 0);
        const Texture& t = s.textures[size_t(m.texture)];
        EXPECT_EQ(t.mips.size(), mipLevelCount(t.width, t.height));
        EXPECT_GT(m.vertexParams.x, 0.0f);
        EXPECT_LE(m.vertexParams.x, 0.3f);
        EXPECT_NEAR(m.vertexParams.y, 1.7f, 0.5f);
    }
    EXPECT_GT(foliageInstances, 100u);
    // Everything is triangle soup: 3 vertices per triangle.
    SceneStats st = computeStats(s);
    EXPECT_EQ(st.uniqueVertices, 3 * st.uniqueTriangles);
}

// ------------------------------------------------------------ validation

Scene smallScene() {
    Scene s = makeProceduralScene("spheres");
    s.instances.resize(2);
    return s;
}

// ------------------------------------------------------------ real content

// The atrium and the props: glTF metallic-roughness content the project owns.
class RealContentScene : public ::testing::TestWithParam<std::string> {};

TEST_P(RealContentScene, ValidatesAndIsDeterministic) {
    const Generated& g = generated(GetParam());
    std::printf("%s generated in %.0f ms\n", GetParam().c_str(), g.milliseconds);
    EXPECT_NO_THROW(validateScene(g.scene));
    EXPECT_NO_THROW(validateCamera(g.scene.camera));
    EXPECT_EQ(sceneHash(makeProceduralScene(GetParam())), sceneHash(g.scene));
    EXPECT_TRUE(isProceduralScene(GetParam()));
}

// Every material is what the glTF loader makes of a metallic-roughness
// material with base color, normal and metal-rough maps: the Pbr surface
// shader, factors 1, each map a full mip chain, color sRGB and data linear.
TEST_P(RealContentScene, EveryMaterialHasItsPbrMaps) {
    const Scene& s = cached(GetParam());
    auto fullChain = [&](int32_t t, bool srgb) {
        if (t < 0 || size_t(t) >= s.textures.size()) return false;
        const Texture& tex = s.textures[size_t(t)];
        return tex.srgb == srgb && tex.useMips && tex.width >= 256 && tex.mips.size() == mipLevelCount(tex.width, tex.height) &&
               tex.mips.back().size() == 4;
    };
    for (const Material& m : s.materials) {
        EXPECT_EQ(m.surface, SurfaceShader::Pbr) << m.name;
        EXPECT_TRUE(fullChain(m.texture, true)) << m.name << " base color";
        EXPECT_TRUE(fullChain(m.normalTexture, false)) << m.name << " normal";
        EXPECT_TRUE(fullChain(m.metalRoughTexture, false)) << m.name << " metal-rough";
        if (m.occlusionTexture >= 0) { EXPECT_TRUE(fullChain(m.occlusionTexture, false)) << m.name << " occlusion"; }
        if (m.emissiveTexture >= 0) { EXPECT_TRUE(fullChain(m.emissiveTexture, true)) << m.name << " emissive"; }
        EXPECT_EQ(m.metallic, 1.0f) << m.name;
        EXPECT_EQ(m.roughness, 1.0f) << m.name;
        EXPECT_FALSE(m.blend) << m.name;
    }
    // Ordered point, spot, directional, and the sun among them.
    ASSERT_FALSE(s.lights.empty());
    EXPECT_EQ(s.lights.back().type, LightType::Directional);
    EXPECT_GE(s.lights.size(), 4u);
}

INSTANTIATE_TEST_SUITE_P(Owned, RealContentScene, ::testing::Values("atrium", "props"),
                         [](const auto& info) { return info.param; });

// An interior like a real architectural glTF file: ~250k triangles, 25
// materials, alpha-masked leaves whose texture holds both cut-out and solid
// texels, point and spot lights and one directional.
TEST(Procedural, AtriumIsAnInteriorOf25PbrMaterials) {
    const Scene& s = cached("atrium");
    SceneStats st = computeStats(s);
    std::printf("atrium: %lu triangles, %lu vertices, %lu materials, %lu textures, %lu lights\n",
                (unsigned long)st.uniqueTriangles, (unsigned long)st.uniqueVertices, (unsigned long)st.materials,
                (unsigned long)st.textures, (unsigned long)st.lights);
    EXPECT_GE(st.uniqueTriangles, 230'000u);
    EXPECT_LE(st.uniqueTriangles, 270'000u);
    EXPECT_EQ(st.materials, 25u);
    EXPECT_EQ(st.textures, 75u);
    std::set<uint32_t> used;
    for (const Instance& i : s.instances) used.insert(i.material);
    EXPECT_EQ(used.size(), 25u) << "every material drawn";
    int masked = 0;
    for (const Material& m : s.materials) {
        if (!m.alphaMasked()) continue;
        ++masked;
        const std::vector<uint8_t>& texels = s.textures[size_t(m.texture)].mips[0];
        size_t cut = 0, solid = 0;
        for (size_t i = 3; i < texels.size(); i += 4) cut += texels[i] < m.alphaCutoff * 255.0f, solid += texels[i] == 255;
        EXPECT_GT(cut, texels.size() / 40) << m.name;
        EXPECT_GT(solid, texels.size() / 40) << m.name;
    }
    EXPECT_GE(masked, 1);
    int points = 0, spots = 0, directional = 0;
    for (const Light& l : s.lights)
        (l.type == LightType::Point ? points : l.type == LightType::Spot ? spots : directional)++;
    EXPECT_GT(points, 0);
    EXPECT_GT(spots, 0);
    EXPECT_EQ(directional, 1);
}

// A few objects of tens of thousands of triangles, each with three to five maps.
TEST(Procedural, PropsAreAFewDetailedPbrObjects) {
    const Scene& s = cached("props");
    ASSERT_GE(s.instances.size(), 3u);
    EXPECT_LE(s.instances.size(), 6u);
    int occlusion = 0, emissive = 0;
    for (const Instance& i : s.instances) {
        const Mesh& mesh = s.meshes[i.mesh];
        const Material& m = s.materials[i.material];
        EXPECT_GE(mesh.triangleCount(), 10'000u) << mesh.name;
        EXPECT_LT(mesh.triangleCount(), 100'000u) << mesh.name;
        int maps = 3 + (m.occlusionTexture >= 0) + (m.emissiveTexture >= 0);
        EXPECT_GE(maps, 3) << m.name;
        EXPECT_LE(maps, 5) << m.name;
        occlusion += m.occlusionTexture >= 0, emissive += m.emissiveTexture >= 0;
    }
    EXPECT_GT(occlusion, 0);
    EXPECT_GT(emissive, 0);
}

TEST(Validate, RejectsBrokenScenes) {
    {
        Scene s = smallScene();
        s.meshes[0].indices[7] = 439;
        std::string e = errorOf([&] { validateScene(s); });
        EXPECT_NE(e.find("mesh 0 'sphere'"), std::string::npos) << e;
        EXPECT_NE(e.find("triangle 2"), std::string::npos) << e;
        EXPECT_NE(e.find("439"), std::string::npos) << e;
    }
    {
        Scene s = smallScene();
        s.meshes[0].vertices[5].position.y = std::nanf("");
        std::string e = errorOf([&] { validateScene(s); });
        EXPECT_NE(e.find("vertex 5 has a non-finite position"), std::string::npos) << e;
    }
    {
        Scene s = smallScene();
        s.meshes[0].vertices[3].position.x = INFINITY;
        EXPECT_NE(errorOf([&] { validateScene(s); }).find("non-finite position"), std::string::npos);
    }
    {
        Scene s = smallScene();
        s.instances[1].material = 4;
        std::string e = errorOf([&] { validateScene(s); });
        EXPECT_NE(e.find("instance 1: material index 4 out of range"), std::string::npos) << e;
    }
    {
        Scene s = smallScene();
        s.instances[0].mesh = 1;
        EXPECT_NE(errorOf([&] { validateScene(s); }).find("instance 0: mesh index 1 out of range"), std::string::npos);
    }
    {
        Scene s = smallScene();
        s.meshes[0].indices.pop_back();
        EXPECT_NE(errorOf([&] { validateScene(s); }).find("not a multiple of 3"), std::string::npos);
    }
    {
        Scene s = smallScene();
        s.materials[0].texture = 0;
        EXPECT_NE(errorOf([&] { validateScene(s); }).find("texture index 0 out of range"), std::string::npos);
    }
    {
        Scene s = smallScene();
        s.materials[0].surface = SurfaceShader::Textured;
        EXPECT_NE(errorOf([&] { validateScene(s); }).find("samples a texture but has none"), std::string::npos);
    }
    {
        Scene s = smallScene();
        s.instances.clear();
        EXPECT_NE(errorOf([&] { validateScene(s); }).find("empty"), std::string::npos);
    }
    {
        Scene s = smallScene();
        Texture t{"t", 4, 2, {std::vector<uint8_t>(4 * 2 * 4, 0)}};
        generateMips(t);
        t.mips[1].pop_back();
        s.textures.push_back(t);
        std::string e = errorOf([&] { validateScene(s); });
        EXPECT_NE(e.find("texture 0 't': mip level 1"), std::string::npos) << e;
        s.textures[0].mips.pop_back();
        EXPECT_NE(errorOf([&] { validateScene(s); }).find("has 2 mip levels"), std::string::npos);
    }
    {
        Scene s = smallScene();
        s.camera.target = s.camera.position;
        EXPECT_NE(errorOf([&] { validateScene(s); }).find("position equals target"), std::string::npos);
    }
}

// ------------------------------------------------------------ foliage

TEST(WorldPosition, FoliageSwaysStaticDoesNot) {
    Scene s;
    s.name = "sway";
    Mesh m;
    m.vertices = {{{0.3f, 0.0f, -0.2f}, {0, 1, 0}, {0, 0}}, {{0.1f, 1.0f, 0.2f}, {0, 1, 0}, {0, 1}}};
    s.meshes.push_back(m);
    s.materials.push_back({.name = "static"});
    s.materials.push_back({.name = "leaves", .vertex = VertexShader::Foliage, .vertexParams = {0.15f, 1.7f}});
    glm::mat4 t =
        glm::scale(glm::rotate(glm::translate(glm::mat4(1.0f), {5, 1, -3}), 0.7f, {0, 1, 0}), glm::vec3(12.0f));
    Instance leaves{t, 0, 1}, still{t, 0, 0};
    const Vertex &root = s.meshes[0].vertices[0], &top = s.meshes[0].vertices[1];

    glm::vec3 rootWorld(t * glm::vec4(root.position, 1.0f)), topWorld(t * glm::vec4(top.position, 1.0f));
    // Sway 0 (object-space y = 0): exactly the transformed position, at any time.
    for (float time : {0.0f, 0.8f, 3.1f}) EXPECT_EQ(worldPosition(s, leaves, root, time), rootWorld);
    // Static material ignores time.
    EXPECT_EQ(worldPosition(s, still, top, 2.0f), topWorld);
    // Foliage at sway 1 moves with time, by at most the amplitude, never vertically.
    glm::vec3 a = worldPosition(s, leaves, top, 0.0f), b = worldPosition(s, leaves, top, 1.3f);
    EXPECT_GT(glm::distance(a, b), 1e-3f);
    for (glm::vec3 p : {a, b}) {
        EXPECT_FLOAT_EQ(p.y, topWorld.y);
        EXPECT_LE(glm::distance(p, topWorld), 0.15f * std::sqrt(1.0f + 0.36f) + 1e-5f);
    }
    // The displacement is the wind as the tests define it (foliage_sway.h,
    // written apart from the GPU's foliage.h): to fp32 rounding at |p| ~ 10.
    glm::dvec3 want = glm::dvec3(topWorld) + test::foliageSway(glm::dvec3(topWorld), 1.0, 1.3, 0.15, 1.7);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(b[c], want[c], 1e-5) << "component " << c;
}

// ------------------------------------------------------------ mips

TEST(Mips, FullChainSizes) {
    Texture t{"square", 256, 256, {std::vector<uint8_t>(256 * 256 * 4, 77)}};
    generateMips(t);
    ASSERT_EQ(t.mips.size(), 9u);
    for (size_t l = 0; l < 9; ++l) EXPECT_EQ(t.mips[l].size(), size_t(256 >> l) * (256 >> l) * 4);
    for (uint8_t v : t.mips[8]) EXPECT_EQ(v, 77);  // a constant image stays constant

    // Odd sizes: 5x3, 2x1, 1x1, every source texel contributing (linear data,
    // so the values are plain averages).
    Texture odd{"odd", 5, 3, {std::vector<uint8_t>(5 * 3 * 4)}};
    odd.srgb = false;
    for (size_t i = 0; i < odd.mips[0].size(); ++i) odd.mips[0][i] = uint8_t(i % 4 == 3 ? 255 : (i / 4) * 10);
    Texture bumped = odd;
    bumped.mips[0][(1 * 5 + 4) * 4] += 90;  // column 4 (the odd one out), row 1, red
    generateMips(odd);
    generateMips(bumped);
    ASSERT_EQ(odd.mips.size(), 3u);
    EXPECT_EQ(odd.mips[1].size(), 2u * 1 * 4);
    EXPECT_EQ(odd.mips[2].size(), 4u);
    EXPECT_EQ(mipLevelCount(5, 3), 3u);
    EXPECT_EQ(mipLevelCount(1, 1), 1u);
    EXPECT_EQ(mipLevelCount(1, 16), 5u);
    EXPECT_GT(bumped.mips[1][4], odd.mips[1][4]);  // the last column reaches level 1 ...
    EXPECT_EQ(bumped.mips[1][0], odd.mips[1][0]);  // ... only through the texel that covers it
    EXPECT_GT(bumped.mips[2][0], odd.mips[2][0]);
    for (int t = 0; t < 2; ++t) {
        EXPECT_GE(odd.mips[1][t * 4], 0 + 10 * t) << t;  // within the range of its columns
        EXPECT_LE(odd.mips[1][t * 4], 140) << t;
        EXPECT_EQ(odd.mips[1][t * 4 + 3], 255) << t;
    }
    EXPECT_EQ(odd.mips[2][3], 255);

    Texture tall{"tall", 1, 4, {std::vector<uint8_t>(16, 9)}};
    generateMips(tall);
    EXPECT_EQ(tall.mips.size(), 3u);
    Texture bad{"bad", 4, 4, {std::vector<uint8_t>(10)}};
    EXPECT_THROW(generateMips(bad), Error);
}

// sRGB-encoded color is averaged in linear light: a black/white checker's
// 1x1 mip is sRGB(0.5) = 188, not the 128 that averaging the encoded bytes
// gives (the mip chain of a high-contrast texture would darken with distance).
// Alpha and linear textures (Texture::srgb false) average as stored.
TEST(Mips, SrgbAveragesInLinearLight) {
    auto checker = [](uint32_t size, bool srgb) {
        Texture t{"checker", size, size, {std::vector<uint8_t>(size_t(size) * size * 4)}};
        t.srgb = srgb;
        for (uint32_t y = 0; y < size; ++y)
            for (uint32_t x = 0; x < size; ++x)
                for (int c = 0; c < 4; ++c) t.mips[0][(size_t(y) * size + x) * 4 + c] = (x + y) % 2 ? 255 : 0;
        generateMips(t);
        return t;
    };
    const double half = 1.055 * std::pow(0.5, 1.0 / 2.4) - 0.055;  // sRGB encoding of linear 0.5
    const int srgbHalf = int(std::lround(half * 255.0));
    EXPECT_EQ(srgbHalf, 188);
    for (uint32_t size : {2u, 8u}) {
        Texture color = checker(size, true), data = checker(size, false);
        ASSERT_EQ(color.mips.size(), mipLevelCount(size, size));
        for (size_t l = 1; l < color.mips.size(); ++l)
            for (size_t i = 0; i < color.mips[l].size(); i += 4) {
                for (int c = 0; c < 3; ++c) {
                    EXPECT_NEAR(color.mips[l][i + c], srgbHalf, 1) << size << " level " << l;
                    EXPECT_NEAR(data.mips[l][i + c], 128, 1) << size << " level " << l;
                }
                EXPECT_NEAR(color.mips[l][i + 3], 128, 1) << "alpha stays linear";
                EXPECT_NEAR(data.mips[l][i + 3], 128, 1);
            }
    }
    // A constant sRGB image stays constant through the decode and the encode.
    for (int v : {0, 1, 13, 77, 128, 200, 254, 255}) {
        Texture t{"flat", 4, 4, {std::vector<uint8_t>(4 * 4 * 4, uint8_t(v))}};
        generateMips(t);
        for (uint8_t got : t.mips.back()) EXPECT_EQ(int(got), v);
    }
}

// ------------------------------------------------------------ camera files

TEST(CameraFile, RoundTrip) {
    TempDir dir;
    Camera c{.position = {1.5f, -2.25f, 0.1f},
             .target = {3, 4, 5},
             .up = {0, 0, 1},
             .fovYDegrees = 47.5f,
             .nearPlane = 0.05f,
             .farPlane = 1234.5f};
    writeCameraFile(dir.file("c.json"), c);
    Camera r = readCameraFile(dir.file("c.json"));
    EXPECT_EQ(r.position, c.position);
    EXPECT_EQ(r.target, c.target);
    EXPECT_EQ(r.up, c.up);
    EXPECT_EQ(r.fovYDegrees, c.fovYDegrees);
    EXPECT_EQ(r.nearPlane, c.nearPlane);
    EXPECT_EQ(r.farPlane, c.farPlane);
}

TEST(CameraFile, Errors) {
    TempDir dir;
    const std::string good =
        R"({"position":[0,1,5],"target":[0,0,0],"up":[0,1,0],"fov_y_degrees":60,"near":0.1,"far":100})";
    auto errorFor = [&](const std::string& text) {
        std::string path = dir.file("camera.json");
        std::ofstream(path) << text;
        std::string e = errorOf([&] { readCameraFile(path); });
        EXPECT_EQ(e.rfind(path + ": ", 0), 0u) << "error must start with the path: " << e;
        return e;
    };
    auto replace = [&](const std::string& from, const std::string& to) {
        std::string s = good;
        s.replace(s.find(from), from.size(), to);
        return s;
    };
    EXPECT_NO_THROW({
        std::ofstream(dir.file("ok.json")) << good;
        readCameraFile(dir.file("ok.json"));
    });
    EXPECT_NE(errorOf([&] { readCameraFile(dir.file("absent.json")); }).find("absent.json: cannot open"),
              std::string::npos);
    EXPECT_NE(errorFor("{\"position\": [0,1").find("not valid JSON: "), std::string::npos);
    EXPECT_NE(errorFor(replace(R"("target":[0,0,0],)", "")).find("missing field 'target'"), std::string::npos);
    EXPECT_NE(errorFor(replace("[0,1,5]", "[0,1]")).find("'position' must be an array of 3 numbers"),
              std::string::npos);
    EXPECT_NE(errorFor(replace("[0,1,5]", R"([0,"1",5])")).find("array of 3 numbers"), std::string::npos);
    EXPECT_NE(errorFor(replace("60", R"("60")")).find("'fov_y_degrees' must be a number"), std::string::npos);
    EXPECT_NE(errorFor(replace("[0,1,5]", "[0,1e999,5]")).find("not valid JSON: "), std::string::npos);
    EXPECT_NE(errorFor(replace("[0,1,5]", "[0,1e39,5]")).find("'position' is not finite"), std::string::npos);
    EXPECT_NE(errorFor(replace("100", "1e39")).find("'far' is not finite"), std::string::npos);
    EXPECT_NE(errorFor(replace("60", "0")).find("outside (0, 180)"), std::string::npos);
    EXPECT_NE(errorFor(replace("60", "180")).find("outside (0, 180)"), std::string::npos);
    EXPECT_NE(errorFor(replace("0.1", "0")).find("near 0 must be > 0"), std::string::npos);
    EXPECT_NE(errorFor(replace("0.1", "-1")).find("must be > 0"), std::string::npos);
    EXPECT_NE(errorFor(replace("100", "0.1")).find("far 0.1 must be greater than near 0.1"), std::string::npos);
    EXPECT_NE(errorFor(replace("[0,0,0]", "[0,1,5]")).find("position equals target"), std::string::npos);
    EXPECT_NE(errorFor(replace(R"("up":[0,1,0])", R"("up":[0,2,10])")).find("parallel to the view direction"),
              std::string::npos);
    EXPECT_NE(errorFor(replace(R"("up":[0,1,0])", R"("up":[0,0,0])")).find("zero vector"), std::string::npos);
    EXPECT_NE(errorFor(replace("\"near\"", "\"nearr\"")).find("unknown field 'nearr'"), std::string::npos);
    EXPECT_NE(errorFor("[1,2,3]").find("must be a JSON object"), std::string::npos);
    EXPECT_NE(errorOf([&] { writeCameraFile(dir.file("no/such/dir/c.json"), Camera{}); }).find("cannot write"),
              std::string::npos);
}

// ------------------------------------------------------------ OBJ export

TEST(ObjExport, SpheresReadBack) {
    TempDir dir;
    const Scene& s = cached("spheres");
    std::string obj = dir.file("out.obj");
    exportObj(s, 0.5f, obj);

    std::ifstream in(obj);
    std::string line;
    std::vector<glm::vec3> v;
    size_t objects = 0, faces = 0, normals = 0, uvs = 0;
    std::vector<std::string> firstFace;  // first face line of each object
    std::vector<std::string> usemtl;
    bool wantFace = false;
    while (std::getline(in, line)) {
        if (line.rfind("o ", 0) == 0) {
            EXPECT_EQ(line, fmt::format("o instance_{}", objects));
            ++objects;
            wantFace = true;
        } else if (line.rfind("usemtl ", 0) == 0) {
            usemtl.push_back(line.substr(7));
        } else if (line.rfind("v ", 0) == 0) {
            glm::vec3 p;
            std::istringstream(line.substr(2)) >> p.x >> p.y >> p.z;
            v.push_back(p);
        } else if (line.rfind("vn ", 0) == 0) {
            ++normals;
        } else if (line.rfind("vt ", 0) == 0) {
            ++uvs;
        } else if (line.rfind("f ", 0) == 0) {
            ++faces;
            if (wantFace) firstFace.push_back(line);
            wantFace = false;
        }
    }
    ASSERT_EQ(objects, s.instances.size());
    EXPECT_EQ(faces, computeStats(s).rasterizedTriangles);
    EXPECT_EQ(v.size(), s.instances.size() * 439);
    EXPECT_EQ(normals, v.size());
    EXPECT_EQ(uvs, v.size());
    ASSERT_EQ(firstFace.size(), s.instances.size());
    for (size_t k = 0; k < s.instances.size(); ++k) {
        const Instance& inst = s.instances[k];
        const Mesh& mesh = s.meshes[inst.mesh];
        EXPECT_EQ(usemtl[k], s.materials[inst.material].name);
        std::istringstream f(firstFace[k].substr(2));
        for (int corner = 0; corner < 3; ++corner) {
            std::string ref;
            f >> ref;
            size_t a = std::stoul(ref);
            EXPECT_EQ(ref, fmt::format("{0}/{0}/{0}", a));
            ASSERT_GE(a, 1u);
            ASSERT_LE(a, v.size());
            glm::vec3 want = worldPosition(s, inst, mesh.vertices[mesh.indices[size_t(corner)]], 0.5f);
            EXPECT_LT(glm::distance(v[a - 1], want), 1e-5f) << "instance " << k << " corner " << corner;
        }
    }

    std::string cameraPath = dir.file("out.camera.json");
    ASSERT_TRUE(fs::exists(cameraPath));
    Camera c = readCameraFile(cameraPath);
    EXPECT_EQ(c.position, s.camera.position);
    EXPECT_EQ(c.target, s.camera.target);
    EXPECT_EQ(c.fovYDegrees, s.camera.fovYDegrees);
}

TEST(ObjExport, UnwritablePathNamed) {
    TempDir dir;
    std::string path = dir.file("missing/out.obj");
    std::string e = errorOf([&] { exportObj(smallScene(), 0.0f, path); });
    EXPECT_NE(e.find(path), std::string::npos) << e;
}

}  // namespace
}  // namespace vb
