#include "scene/mesh_processing.h"

#include <vector>

#include <meshoptimizer.h>

namespace vb {

// Vertex has no padding, so equal bytes mean equal attributes (meshoptimizer
// compares vertices with memcmp).
static_assert(sizeof(Vertex) == 8 * sizeof(float));

MeshProcessingStats processMesh(Mesh& mesh) {
    MeshProcessingStats stats;
    stats.verticesBefore = mesh.vertices.size();
    if (mesh.indices.empty() || mesh.vertices.empty()) return stats;
    const size_t indexCount = mesh.indices.size(), vertexCount = mesh.vertices.size();

    // Weld: one vertex per distinct value; unreferenced vertices get ~0 and are dropped.
    std::vector<unsigned int> remap(vertexCount);
    size_t unique = meshopt_generateVertexRemap(remap.data(), mesh.indices.data(), indexCount, mesh.vertices.data(),
                                                vertexCount, sizeof(Vertex));
    std::vector<uint32_t> indices(indexCount);
    meshopt_remapIndexBuffer(indices.data(), mesh.indices.data(), indexCount, remap.data());
    std::vector<Vertex> vertices(unique);
    meshopt_remapVertexBuffer(vertices.data(), mesh.vertices.data(), vertexCount, sizeof(Vertex), remap.data());

    // Triangle order for the post-transform cache (Forsyth-style, meshoptimizer's
    // optimizeVertexCache), then vertices in the order the triangles first use them.
    meshopt_optimizeVertexCache(mesh.indices.data(), indices.data(), indexCount, unique);
    mesh.vertices.resize(unique);
    size_t used = meshopt_optimizeVertexFetch(mesh.vertices.data(), mesh.indices.data(), indexCount, vertices.data(),
                                              unique, sizeof(Vertex));
    mesh.vertices.resize(used);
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
