// Clusters (scene/clusters.h): every mesh's triangles in runs of at most
// kClusterTriangles triangles and kClusterVertices vertices, regrouped
// without losing or turning a triangle,
// with bounds that hold their vertices and normal cones that cull only
// triangles facing away.
#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>

#include <gtest/gtest.h>
#include <unistd.h>

#include "gltf_writer.h"
#include "scene/clusters.h"
#include "scene/gltf_loader.h"
#include "scene/load.h"
#include "scene/procedural.h"

namespace vb {
namespace {

// A triangle's indices rotated so the smallest comes first: the same
// triangle with the same winding, whichever corner the buffer starts at.
std::vector<std::array<uint32_t, 3>> triangles(const Mesh& m) {
    std::vector<std::array<uint32_t, 3>> out;
    for (uint32_t t = 0; t < m.triangleCount(); ++t) {
        std::array<uint32_t, 3> k{m.indices[3 * t], m.indices[3 * t + 1], m.indices[3 * t + 2]};
        std::rotate(k.begin(), std::min_element(k.begin(), k.end()), k.end());
        out.push_back(k);
    }
    std::sort(out.begin(), out.end());
    return out;
}

// A bumpy grid: triangles facing many ways, so cones are narrow and wide.
Mesh bumpyGrid(int n) {
    Mesh m;
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> h(-0.4f, 0.4f);
    for (int y = 0; y <= n; ++y)
        for (int x = 0; x <= n; ++x) m.vertices.push_back(Vertex{{float(x), h(rng), float(y)}, {0, 1, 0}, {0, 0}});
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            uint32_t a = y * (n + 1) + x, b = a + 1, c = a + n + 1, d = c + 1;
            m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
        }
    return m;
}

// The clusters cover the triangles in order, within the limits, and each
// counts the vertices it uses and holds them in its sphere.
void expectWellFormed(const Mesh& m, const std::string& what) {
    ASSERT_FALSE(m.clusters.empty()) << what;
    uint32_t next = 0;
    for (const vbgl::Cluster& c : m.clusters) {
        ASSERT_EQ(c.firstTriangle, next) << what;
        ASSERT_GE(c.triangleCount, 1u) << what;
        ASSERT_LE(c.triangleCount, vbgl::kClusterTriangles) << what;
        std::set<uint32_t> used;
        for (uint32_t t = c.firstTriangle; t < c.firstTriangle + c.triangleCount; ++t)
            for (int k = 0; k < 3; ++k) {
                const uint32_t v = m.indices[3 * t + k];
                used.insert(v);
                const float d = glm::distance(m.vertices[v].position, c.center);
                ASSERT_LE(d, c.radius * (1 + 1e-5f) + 1e-6f) << what << ": a vertex outside its cluster's sphere";
            }
        EXPECT_EQ(c.vertexCount, used.size()) << what;
        EXPECT_LE(c.vertexCount, vbgl::kClusterVertices) << what;
        next += c.triangleCount;
    }
    EXPECT_EQ(next, m.triangleCount()) << what;
}

TEST(Clusters, RegroupingKeepsEveryTriangleAndItsWinding) {
    Mesh m = bumpyGrid(40);  // 3200 triangles
    const auto before = triangles(m);
    const std::vector<uint32_t> order = m.indices;
    buildClusters(m, ClusterOrder::Reorder);
    expectWellFormed(m, "reordered grid");
    EXPECT_TRUE(triangles(m) == before);
    EXPECT_FALSE(m.indices == order);  // regrouped (the grid's rows are not meshlets)
    EXPECT_GE(m.clusters.size(), size_t(3200 / vbgl::kClusterTriangles));
    Mesh kept = bumpyGrid(40);
    buildClusters(kept, ClusterOrder::Keep);
    expectWellFormed(kept, "kept grid");
    EXPECT_TRUE(kept.indices == order);  // the scan leaves the order alone
}

// meshoptimizer's cone test, from camera points all around: where it says a
// cluster faces away, every triangle in it does (dot(normal, corner -
// camera) >= 0 with counter-clockwise fronts), and it says so for some.
TEST(Clusters, ConesCullOnlyTrianglesFacingAway) {
    Mesh m = bumpyGrid(40);
    buildClusters(m, ClusterOrder::Reorder);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-60.0f, 60.0f);
    uint64_t culled = 0, tested = 0;
    for (int i = 0; i < 400; ++i) {
        const glm::vec3 eye(u(rng) + 20.0f, u(rng), u(rng) + 20.0f);
        for (const vbgl::Cluster& c : m.clusters) {
            tested++;
            if (c.coneCutoff >= 1.0f || glm::dot(glm::normalize(c.coneApex - eye), c.coneAxis) < c.coneCutoff) continue;
            culled++;
            for (uint32_t t = c.firstTriangle; t < c.firstTriangle + c.triangleCount; ++t) {
                const glm::vec3 a = m.vertices[m.indices[3 * t]].position, b = m.vertices[m.indices[3 * t + 1]].position,
                                d = m.vertices[m.indices[3 * t + 2]].position;
                const glm::vec3 n = glm::cross(b - a, d - a);
                ASSERT_GE(glm::dot(n, a - eye), -1e-4f * glm::length(n)) << "a front face in a culled cluster";
            }
        }
    }
    EXPECT_GT(culled, tested / 20) << "the cones never cull";
}

TEST(Clusters, ProceduralScenesAreClustered) {
    for (const char* name : {"spheres", "glass", "tessellated"}) {
        Scene s = makeProceduralScene(name);
        for (size_t i = 0; i < s.meshes.size(); ++i) expectWellFormed(s.meshes[i], std::string(name) + " mesh " + std::to_string(i));
        EXPECT_NO_THROW(validateScene(s)) << name;
        const SceneStats st = computeStats(s);
        EXPECT_GT(st.rasterizedClusters, st.rasterizedTriangles / vbgl::kClusterTriangles) << name;
    }
}

// Scene files: regrouped with mesh processing; without it, runs of the
// file's own triangle order.
TEST(Clusters, SceneFilesFollowMeshProcessing) {
    test::gltf::Bin bin;
    auto path = std::filesystem::temp_directory_path() / ("visbuf_clusters_" + std::to_string(::getpid()) + ".gltf");
    std::ofstream(path) << test::gltf::embedded(test::gltf::soupGridDoc(bin, 24), bin);
    Scene on = loadScene(path.string());
    Scene off = loadScene(path.string(), {.meshProcessing = false});
    Scene raw = loadGltf(path.string());
    std::filesystem::remove(path);
    expectWellFormed(on.meshes[0], "processed file");
    expectWellFormed(off.meshes[0], "unprocessed file");
    EXPECT_TRUE(off.meshes[0].indices == raw.meshes[0].indices);
    EXPECT_TRUE(raw.meshes[0].clusters.empty());
}

}  // namespace
}  // namespace vb
