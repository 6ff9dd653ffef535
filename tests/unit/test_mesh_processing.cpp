// Load-time mesh processing (scene/mesh_processing.h): welding, vertex-cache
// and vertex-fetch order keep every triangle, and only scene files get it.
#include <algorithm>
#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <meshoptimizer.h>
#include <unistd.h>

#include "gltf_writer.h"
#include "scene/gltf_loader.h"
#include "scene/load.h"
#include "scene/mesh_processing.h"
#include "scene/procedural.h"

namespace vb {
namespace {

using namespace test::gltf;

constexpr int kGrid = 12;  // 12 x 12 quads: 864 soup vertices, 169 grid points

std::string writeSoupGrid() {
    Bin bin;
    json d = soupGridDoc(bin, kGrid);
    auto path = std::filesystem::temp_directory_path() / ("visbuf_soup_" + std::to_string(::getpid()) + ".gltf");
    std::ofstream(path) << embedded(d, bin);
    return path.string();
}

// A triangle as the bytes of its three vertices, rotated so the smallest comes
// first (same triangle, same winding, whichever corner the index buffer starts at).
using TriangleKey = std::array<std::array<uint8_t, sizeof(Vertex)>, 3>;
std::vector<TriangleKey> triangleMultiset(const Mesh& m) {
    std::vector<TriangleKey> out;
    for (uint32_t t = 0; t < m.triangleCount(); ++t) {
        TriangleKey k;
        for (int c = 0; c < 3; ++c) std::memcpy(k[c].data(), &m.vertices.at(m.indices[3 * t + c]), sizeof(Vertex));
        std::rotate(k.begin(), std::min_element(k.begin(), k.end()), k.end());
        out.push_back(k);
    }
    std::sort(out.begin(), out.end());
    return out;
}

TEST(MeshProcessing, SoupWeldsToGridPointsAndKeepsEveryTriangle) {
    const std::string path = writeSoupGrid();
    Scene raw = loadScene(path, {.meshProcessing = false});
    Scene processed = loadScene(path);  // on by default
    std::filesystem::remove(path);
    ASSERT_EQ(raw.meshes.size(), 1u);
    ASSERT_EQ(processed.meshes.size(), 1u);
    const Mesh &a = raw.meshes[0], &b = processed.meshes[0];
    // Off: the file's 3 vertices per triangle; on: one per distinct grid point.
    EXPECT_EQ(a.vertices.size(), size_t(6 * kGrid * kGrid));
    EXPECT_EQ(b.vertices.size(), size_t((kGrid + 1) * (kGrid + 1)));
    ASSERT_EQ(b.triangleCount(), a.triangleCount());
    EXPECT_NO_THROW(validateScene(processed));
    // The same triangles (positions, normals, uvs, winding), in another order.
    EXPECT_TRUE(triangleMultiset(a) == triangleMultiset(b));
    EXPECT_FALSE(a.indices == b.indices);
    // No two vertices left with the same value.
    std::vector<std::array<uint8_t, sizeof(Vertex)>> values(b.vertices.size());
    for (size_t i = 0; i < values.size(); ++i) std::memcpy(values[i].data(), &b.vertices[i], sizeof(Vertex));
    std::sort(values.begin(), values.end());
    EXPECT_EQ(std::adjacent_find(values.begin(), values.end()), values.end());
    // Everything but the meshes is as loaded.
    EXPECT_EQ(processed.instances.size(), raw.instances.size());
    EXPECT_EQ(processed.materials.size(), raw.materials.size());
    EXPECT_EQ(processed.camera.position, raw.camera.position);
}

TEST(MeshProcessing, LoadGltfAloneLeavesMeshesAsStored) {
    const std::string path = writeSoupGrid();
    Scene direct = loadGltf(path);
    Scene off = loadScene(path, {.meshProcessing = false});
    std::filesystem::remove(path);
    EXPECT_TRUE(direct.meshes[0].indices == off.meshes[0].indices);
    EXPECT_EQ(direct.meshes[0].vertices.size(), off.meshes[0].vertices.size());
}

// Triangles shuffled out of any useful order: processing puts them back in
// post-transform-cache order and the vertices in the order they are first used.
TEST(MeshProcessing, CacheAndFetchOrder) {
    const std::string path = writeSoupGrid();
    Mesh m = loadScene(path).meshes[0];
    std::filesystem::remove(path);
    std::vector<uint32_t> order(m.triangleCount());
    for (uint32_t t = 0; t < order.size(); ++t) order[t] = t;
    std::shuffle(order.begin(), order.end(), std::mt19937(7));
    Mesh shuffled = m;
    for (uint32_t t = 0; t < order.size(); ++t)
        for (int c = 0; c < 3; ++c) shuffled.indices[3 * t + c] = m.indices[3 * order[t] + c];
    std::reverse(shuffled.vertices.begin(), shuffled.vertices.end());
    for (uint32_t& i : shuffled.indices) i = uint32_t(shuffled.vertices.size() - 1 - i);
    const auto before = triangleMultiset(shuffled);

    auto acmr = [](const Mesh& x) {
        return meshopt_analyzeVertexCache(x.indices.data(), x.indices.size(), x.vertices.size(), 16, 0, 0).acmr;
    };
    const float shuffledAcmr = acmr(shuffled);
    MeshProcessingStats st = processMesh(shuffled);
    EXPECT_EQ(st.verticesBefore, st.verticesAfter);  // already welded
    EXPECT_TRUE(triangleMultiset(shuffled) == before);
    std::printf("[mesh] ACMR (16-entry FIFO) shuffled %.3f, processed %.3f\n", shuffledAcmr, acmr(shuffled));
    EXPECT_LT(acmr(shuffled), 0.8f * shuffledAcmr);
    // Fetch order: vertex k is first used before vertex k + 1.
    uint32_t next = 0;
    for (uint32_t i : shuffled.indices) {
        ASSERT_LE(i, next) << "vertex " << i << " used before vertex " << next;
        if (i == next) ++next;
    }
    EXPECT_EQ(next, shuffled.vertices.size());
}

TEST(MeshProcessing, DropsUnusedVerticesAndTakesEmptyMeshes) {
    Mesh m;
    m.vertices = {{{0, 0, 0}, {0, 0, 1}, {0, 0}}, {{9, 9, 9}, {0, 0, 1}, {0, 0}},  // vertex 1: no triangle uses it
                  {{1, 0, 0}, {0, 0, 1}, {1, 0}}, {{0, 1, 0}, {0, 0, 1}, {0, 1}}, {{1, 0, 0}, {0, 0, 1}, {1, 0}}};
    m.indices = {0, 2, 3, 4, 3, 0};  // vertex 4 equals vertex 2
    MeshProcessingStats st = processMesh(m);
    EXPECT_EQ(st.verticesBefore, 5u);
    EXPECT_EQ(st.verticesAfter, 3u);
    EXPECT_EQ(m.vertices.size(), 3u);
    EXPECT_EQ(m.indices.size(), 6u);
    for (uint32_t i : m.indices) EXPECT_LT(i, 3u);
    Mesh empty;
    EXPECT_EQ(processMesh(empty).verticesAfter, 0u);
    EXPECT_TRUE(empty.vertices.empty());
}

// The extra stream (TANGENT, TEXCOORD_1) welds with the vertices: equal
// vertices with different extras stay apart, and every vertex keeps its own.
TEST(MeshProcessing, ExtrasWeldWithTheirVerticesAndStayParallel) {
    Mesh m;
    m.vertices = {{{0, 0, 0}, {0, 0, 1}, {0, 0}}, {{1, 0, 0}, {0, 0, 1}, {1, 0}}, {{0, 1, 0}, {0, 0, 1}, {0, 1}},
                  {{1, 0, 0}, {0, 0, 1}, {1, 0}}, {{1, 0, 0}, {0, 0, 1}, {1, 0}}, {{1, 1, 0}, {0, 0, 1}, {1, 1}}};
    // Vertices 1, 3 and 4 are equal; 1 and 3 share their extras, 4 has a mirrored tangent.
    m.extras = {{{1, 0, 0, 1}, {0.1f, 0.2f}}, {{1, 0, 0, 1}, {0.3f, 0.4f}}, {{1, 0, 0, 1}, {0.5f, 0.6f}},
                {{1, 0, 0, 1}, {0.3f, 0.4f}}, {{1, 0, 0, -1}, {0.3f, 0.4f}}, {{1, 0, 0, -1}, {0.7f, 0.8f}}};
    m.indices = {0, 1, 2, 3, 5, 2, 4, 5, 2};
    const Mesh before = m;
    processMesh(m);
    EXPECT_EQ(m.vertices.size(), 5u);
    ASSERT_EQ(m.extras.size(), m.vertices.size());
    ASSERT_EQ(m.indices.size(), before.indices.size());
    // The same triangles, each corner with its own extras (the order may change).
    auto corners = [](const Mesh& x) {
        std::vector<std::array<float, 14>> out;
        for (uint32_t i : x.indices) {
            std::array<float, 14> c;
            std::memcpy(c.data(), &x.vertices[i], sizeof(Vertex));
            std::memcpy(c.data() + 8, &x.extras[i], sizeof(VertexExtra));
            out.push_back(c);
        }
        std::sort(out.begin(), out.end());
        return out;
    };
    EXPECT_EQ(corners(m), corners(before));
}

// The color stream (COLOR_0) welds the same way: equal vertices of
// different colors stay apart, and every corner keeps its color.
TEST(MeshProcessing, ColorsWeldWithTheirVerticesAndStayParallel) {
    Mesh m;
    m.vertices = {{{0, 0, 0}, {0, 0, 1}, {0, 0}}, {{1, 0, 0}, {0, 0, 1}, {1, 0}}, {{0, 1, 0}, {0, 0, 1}, {0, 1}},
                  {{1, 0, 0}, {0, 0, 1}, {1, 0}}, {{1, 0, 0}, {0, 0, 1}, {1, 0}}, {{1, 1, 0}, {0, 0, 1}, {1, 1}}};
    // Vertices 1, 3 and 4 are equal; 1 and 3 share their color, 4 is blue.
    m.colors = {{1, 0, 0, 1}, {0, 1, 0, 1}, {1, 1, 1, 0.5f}, {0, 1, 0, 1}, {0, 0, 1, 1}, {0.2f, 0.3f, 0.4f, 1}};
    m.indices = {0, 1, 2, 3, 5, 2, 4, 5, 2};
    const Mesh before = m;
    processMesh(m);
    EXPECT_EQ(m.vertices.size(), 5u);
    ASSERT_EQ(m.colors.size(), m.vertices.size());
    auto corners = [](const Mesh& x) {
        std::vector<std::array<float, 12>> out;
        for (uint32_t i : x.indices) {
            std::array<float, 12> c;
            std::memcpy(c.data(), &x.vertices[i], sizeof(Vertex));
            std::memcpy(c.data() + 8, &x.colors[i], sizeof(glm::vec4));
            out.push_back(c);
        }
        std::sort(out.begin(), out.end());
        return out;
    };
    EXPECT_EQ(corners(m), corners(before));
}

// The procedural paper scenes are never processed (their Table 1 counts and
// benchmark numbers stay), whatever the option says.
TEST(MeshProcessing, ProceduralScenesUntouched) {
    Scene generated = makeProceduralScene("spheres");
    Scene loaded = loadScene("spheres", {.meshProcessing = true});
    ASSERT_EQ(loaded.meshes.size(), generated.meshes.size());
    for (size_t m = 0; m < generated.meshes.size(); ++m) {
        EXPECT_TRUE(loaded.meshes[m].indices == generated.meshes[m].indices) << m;
        EXPECT_EQ(loaded.meshes[m].vertices.size(), generated.meshes[m].vertices.size()) << m;
    }
}

}  // namespace
}  // namespace vb
