// Load-time mesh processing for meshes read from files (glTF), after
// meshoptimizer (Arseny Kapoulkine, github.com/zeux/meshoptimizer; Debian
// libmeshoptimizer): identical vertices are welded, then triangles are put in
// vertex-cache order and vertices in first-use (fetch) order. The procedural
// paper scenes are built indexed and are left as they are. Clustering
// (clusters.h) comes after, for every scene.
#pragma once

#include <cstdint>

#include "scene/scene.h"

namespace vb {

struct MeshProcessingStats {
    uint64_t verticesBefore = 0, verticesAfter = 0;
};

// Welds vertices equal in every byte of vb::Vertex (position, normal, uv) and
// of the extra and color streams where the mesh has them,
// drops vertices no triangle uses, reorders the triangles for the post-transform
// vertex cache (meshopt_optimizeVertexCache) and the vertices for fetch locality
// (meshopt_optimizeVertexFetch). Every triangle keeps its three vertex values and
// its winding; only the order of the triangles and of the vertices changes.
MeshProcessingStats processMesh(Mesh& mesh);

// processMesh on every mesh of the scene; the counts are summed.
MeshProcessingStats processMeshes(Scene& scene);

}  // namespace vb
