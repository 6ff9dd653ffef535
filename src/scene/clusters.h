// Clusters (meshlets) of every mesh, built at load with meshoptimizer
// (Arseny Kapoulkine, github.com/zeux/meshoptimizer; Debian libmeshoptimizer):
// meshopt_buildMeshlets groups triangles that share vertices and face alike,
// the mesh's triangles are reordered so each cluster's are contiguous, and
// meshopt_computeMeshletBounds gives each its bounding sphere and normal
// cone. The visibility ID stays (instance, triangle): a triangle's number is
// its place in the reordered index buffer, which every pass and oracle reads.
#pragma once

#include <vector>

#include "scene/scene.h"
#include "shared/cluster.h"

namespace vb {

enum class ClusterOrder {
    Reorder,  // meshopt_buildMeshlets: the triangles regrouped by cluster
    Keep,     // meshopt_buildMeshletsScan: runs of the triangles as they are
};

// Fills mesh.clusters; with Reorder, rewrites mesh.indices cluster by
// cluster (each triangle keeps its vertices and winding).
void buildClusters(Mesh& mesh, ClusterOrder order);

// buildClusters on every mesh of the scene.
void buildClusters(Scene& scene, ClusterOrder order);

}  // namespace vb
