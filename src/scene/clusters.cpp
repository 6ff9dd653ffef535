#include "scene/clusters.h"

#include <limits>

#include <meshoptimizer.h>

namespace vb {

void buildClusters(Mesh& mesh, ClusterOrder order) {
    mesh.clusters.clear();
    const size_t indexCount = mesh.indices.size(), vertexCount = mesh.vertices.size();
    if (indexCount == 0) return;
    const size_t bound = meshopt_buildMeshletsBound(indexCount, vbgl::kClusterVertices, vbgl::kClusterTriangles);
    std::vector<meshopt_Meshlet> meshlets(bound);
    std::vector<unsigned int> meshletVertices(bound * vbgl::kClusterVertices);
    std::vector<unsigned char> meshletTriangles(bound * vbgl::kClusterTriangles * 3);
    const float* positions = &mesh.vertices[0].position.x;
    // Cone weight 0.25: clusters a little less compact for narrower normal
    // cones, as meshoptimizer suggests where cones are used for culling.
    const size_t count =
        order == ClusterOrder::Reorder
            ? meshopt_buildMeshlets(meshlets.data(), meshletVertices.data(), meshletTriangles.data(),
                                    mesh.indices.data(), indexCount, positions, vertexCount, sizeof(Vertex),
                                    vbgl::kClusterVertices, vbgl::kClusterTriangles, 0.25f)
            : meshopt_buildMeshletsScan(meshlets.data(), meshletVertices.data(), meshletTriangles.data(),
                                        mesh.indices.data(), indexCount, vertexCount, vbgl::kClusterVertices,
                                        vbgl::kClusterTriangles);
    std::vector<uint32_t> indices;
    indices.reserve(indexCount);
    mesh.clusters.reserve(count);
    for (size_t m = 0; m < count; ++m) {
        const meshopt_Meshlet& ml = meshlets[m];
        const unsigned int* verts = &meshletVertices[ml.vertex_offset];
        const unsigned char* tris = &meshletTriangles[ml.triangle_offset];
        vbgl::Cluster c{};
        c.firstTriangle = uint32_t(indices.size() / 3);
        c.triangleCount = ml.triangle_count;
        c.vertexCount = ml.vertex_count;
        for (size_t i = 0; i < size_t(ml.triangle_count) * 3; ++i) indices.push_back(verts[tris[i]]);
        const meshopt_Bounds b =
            meshopt_computeMeshletBounds(verts, tris, ml.triangle_count, positions, vertexCount, sizeof(Vertex));
        c.center = glm::vec3(b.center[0], b.center[1], b.center[2]);
        c.radius = b.radius;
        c.coneApex = glm::vec3(b.cone_apex[0], b.cone_apex[1], b.cone_apex[2]);
        c.coneAxis = glm::vec3(b.cone_axis[0], b.cone_axis[1], b.cone_axis[2]);
        c.coneCutoff = b.cone_cutoff;
        c.boxMin = glm::vec3(std::numeric_limits<float>::max());
        c.boxMax = glm::vec3(std::numeric_limits<float>::lowest());
        for (size_t v = 0; v < ml.vertex_count; ++v) {
            c.boxMin = glm::min(c.boxMin, mesh.vertices[verts[v]].position);
            c.boxMax = glm::max(c.boxMax, mesh.vertices[verts[v]].position);
        }
        mesh.clusters.push_back(c);
    }
    // The scan keeps the order; the meshlets' local indices give it back.
    mesh.indices = std::move(indices);
}

void buildClusters(Scene& scene, ClusterOrder order) {
    for (Mesh& mesh : scene.meshes) buildClusters(mesh, order);
}

}  // namespace vb
