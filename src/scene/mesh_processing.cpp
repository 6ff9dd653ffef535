#include "scene/mesh_processing.h"

#include <vector>

#include <meshoptimizer.h>

namespace vb {

// Vertex, VertexExtra and the colors have no padding, so equal bytes mean equal attributes (meshoptimizer
// compares vertices with memcmp).
static_assert(sizeof(Vertex) == 8 * sizeof(float));
static_assert(sizeof(VertexExtra) == 6 * sizeof(float));
static_assert(sizeof(glm::vec4) == 4 * sizeof(float));

MeshProcessingStats processMesh(Mesh& mesh) {
    MeshProcessingStats stats;
    stats.verticesBefore = mesh.vertices.size();
    if (mesh.indices.empty() || mesh.vertices.empty()) return stats;
    const size_t indexCount = mesh.indices.size(), vertexCount = mesh.vertices.size();
    const bool extras = !mesh.extras.empty(), colors = !mesh.colors.empty();

    // Weld: one vertex per distinct value of every stream (the extra and
    // color streams too, where there are); unreferenced vertices get ~0 and are dropped.
    std::vector<unsigned int> remap(vertexCount);
    std::vector<meshopt_Stream> streams = {{mesh.vertices.data(), sizeof(Vertex), sizeof(Vertex)}};
    if (extras) streams.push_back({mesh.extras.data(), sizeof(VertexExtra), sizeof(VertexExtra)});
    if (colors) streams.push_back({mesh.colors.data(), sizeof(glm::vec4), sizeof(glm::vec4)});
    size_t unique = meshopt_generateVertexRemapMulti(remap.data(), mesh.indices.data(), indexCount, vertexCount,
                                                     streams.data(), streams.size());
    std::vector<uint32_t> indices(indexCount);
    meshopt_remapIndexBuffer(indices.data(), mesh.indices.data(), indexCount, remap.data());
    std::vector<Vertex> vertices(unique);
    meshopt_remapVertexBuffer(vertices.data(), mesh.vertices.data(), vertexCount, sizeof(Vertex), remap.data());
    std::vector<VertexExtra> extra(extras ? unique : 0);
    if (extras) meshopt_remapVertexBuffer(extra.data(), mesh.extras.data(), vertexCount, sizeof(VertexExtra), remap.data());
    std::vector<glm::vec4> color(colors ? unique : 0);
    if (colors) meshopt_remapVertexBuffer(color.data(), mesh.colors.data(), vertexCount, sizeof(glm::vec4), remap.data());

    // Triangle order for the post-transform cache (Forsyth-style, meshoptimizer's
    // optimizeVertexCache), then vertices in the order the triangles first use them.
    meshopt_optimizeVertexCache(mesh.indices.data(), indices.data(), indexCount, unique);
    std::vector<unsigned int> order(unique);
    size_t used = meshopt_optimizeVertexFetchRemap(order.data(), mesh.indices.data(), indexCount, unique);
    meshopt_remapIndexBuffer(mesh.indices.data(), mesh.indices.data(), indexCount, order.data());
    mesh.vertices.resize(used);
    meshopt_remapVertexBuffer(mesh.vertices.data(), vertices.data(), unique, sizeof(Vertex), order.data());
    if (extras) {
        mesh.extras.resize(used);
        meshopt_remapVertexBuffer(mesh.extras.data(), extra.data(), unique, sizeof(VertexExtra), order.data());
    }
    if (colors) {
        mesh.colors.resize(used);
        meshopt_remapVertexBuffer(mesh.colors.data(), color.data(), unique, sizeof(glm::vec4), order.data());
    }
    stats.verticesAfter = used;
    return stats;
}

MeshProcessingStats processMeshes(Scene& scene) {
    MeshProcessingStats total;
    for (Mesh& mesh : scene.meshes) {
        MeshProcessingStats s = processMesh(mesh);
        total.verticesBefore += s.verticesBefore;
        total.verticesAfter += s.verticesAfter;
    }
    return total;
}

}  // namespace vb
