// A cluster (meshlet) of a mesh: a run of at most kClusterTriangles of its
// triangles, contiguous in its index buffer, touching at most
// kClusterVertices vertices, with the bounds culling tests use
// (meshoptimizer's meshopt_computeMeshletBounds; scene/clusters.h builds
// them). Object space, as the mesh's vertices.
#ifndef VB_CLUSTER_H
#define VB_CLUSTER_H
#include "prelude.h"

VB_NAMESPACE_BEGIN

// meshoptimizer's advice for GPU culling: 64 vertices, 124 triangles (a
// multiple of 4 below 128).
VB_CONST uint kClusterVertices = 64u;
VB_CONST uint kClusterTriangles = 124u;

struct Cluster {
    vec3 center;     // bounding sphere of the cluster's vertices
    float radius;
    // Normal cone: seen from a point p, every triangle faces away when
    // dot(normalize(coneApex - p), coneAxis) >= coneCutoff (a cutoff of 1
    // or more: the cone is too wide to cull).
    vec3 coneApex;
    float coneCutoff;
    vec3 coneAxis;
    uint firstTriangle;  // the mesh's triangles [firstTriangle, firstTriangle + triangleCount)
    uint triangleCount;
    uint vertexCount;    // distinct vertices its triangles use
    uint pad0, pad1;
};

// One draw as the raster passes read it (VkDrawIndexedIndirectCommand): a
// run of consecutive clusters of an instance that culling kept, which are
// consecutive triangles of its mesh. firstInstance carries the run's first
// triangle in the mesh, which the vertex stage passes on (gl_InstanceIndex)
// and the fragment stage adds to gl_PrimitiveID, which counts from each
// draw's start: the visibility ID stays the mesh's triangle.
struct ClusterDrawArgs {
    uint indexCount;
    uint instanceCount;
    uint firstIndex;
    int vertexOffset;
    uint firstInstance;
};

// A draw slot: one cluster of one instance (GpuScene numbers them instance
// by instance, clusters in order, so the culled draws keep the draw order).
VB_CONST uint kSlotConeTest = 1u;  // single-sided and static: the normal cone may cull it
struct ClusterSlot {
    uint instance;
    uint cluster;  // into the scene's cluster array
    uint flags;
    uint pad;
};

// What one culling pass counted (cluster_cull.comp.glsl).
struct CullStats {
    uint clusters;
    uint triangles;
    uint frustumClusters;   // culled outside the frustum
    uint frustumTriangles;
    uint coneClusters;      // culled facing away
    uint coneTriangles;
    uint drawnClusters;
    uint drawnTriangles;
};

VB_NAMESPACE_END
#endif
