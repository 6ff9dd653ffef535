#version 460
// Cluster culling, shared by every raster pass (visibility, depth prepass,
// G-buffer, forward): one invocation per draw slot (an instance's cluster)
// decides whether the cluster is drawn: not where its bounding sphere lies
// outside the view frustum or its normal cone faces away from the camera
// (meshopt_computeMeshletBounds; the test as in zeux's niagara and
// meshoptimizer's documentation). cluster_runs.comp.glsl then turns each
// instance's kept clusters into draws.
#include "common.glsl"
#include "shared/cluster.h"
#include "shared/foliage.h"

layout(local_size_x = kClusterCullGroup) in;
layout(set = kSetPass, binding = kBindClusterClusters, scalar) readonly buffer Clusters { Cluster clusters[]; };
layout(set = kSetPass, binding = kBindClusterSlots, scalar) readonly buffer Slots { ClusterSlot slots[]; };
layout(set = kSetPass, binding = kBindClusterVisible, scalar) writeonly buffer Visible { uint visible[]; };
layout(set = kSetPass, binding = kBindClusterStats, scalar) buffer Stats { CullStats stats; };
layout(push_constant, scalar) uniform Push { uint slotCount; };

// A cosine margin on the cone test: a triangle almost edge-on to the camera
// may still come out front-facing once the rasterizer snaps its vertices.
const float kConeMargin = 1e-3;

// Outside one of the clip volume's planes (Vulkan: -w <= x, y <= w, 0 <= z <= w),
// by the sphere's radius (Gribb and Hartmann's planes from the matrix rows).
bool outsideFrustum(vec3 centre, float radius) {
    mat4 m = transpose(frame.viewProj);
    vec4 planes[6] = vec4[6](m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1], m[2], m[3] - m[2]);
    bool outside = false;
    for (int i = 0; i < 6; ++i)
        outside = outside || dot(planes[i].xyz, centre) + planes[i].w < -radius * length(planes[i].xyz);
    return outside;
}

void main() {
    uint slot = gl_GlobalInvocationID.x;
    if (slot >= slotCount) return;
    ClusterSlot s = slots[slot];
    Cluster c = clusters[s.cluster];
    GpuInstance inst = instances[s.instance];
    GpuMaterial mat = materials[inst.material];
    mat3 linear = mat3(inst.objectToWorld);
    vec3 centre = linear * c.center + inst.objectToWorld[3];
    float scale = max(max(length(linear[0]), length(linear[1])), length(linear[2]));
    float radius = c.radius * scale;
    if (mat.vertexShader == kVertexFoliage) {
        // foliageOffset's largest displacement at the cluster's highest point.
        float sway = max(c.center.y + c.radius, 0.0);
        radius += abs(mat.vertexParams.x) * sway * sway * 1.17;  // |(1, 0.6)| < 1.17
    }
    bool frustum = outsideFrustum(centre, radius);
    // The cone in object space, with the camera taken there: a triangle's
    // facing is the sign of a triple product, which an invertible linear map
    // keeps (or flips for all alike, as the pipeline's front face does).
    vec3 eye = transpose(inst.normalToWorld) * (frame.cameraPos - inst.objectToWorld[3]);
    bool cone = !frustum && (s.flags & kSlotConeTest) != 0u && c.coneCutoff < 1.0 &&
                dot(normalize(c.coneApex - eye), c.coneAxis) >= c.coneCutoff + kConeMargin;
    bool drawn = !frustum && !cone;
    visible[slot] = drawn ? 1u : 0u;
    atomicAdd(stats.clusters, 1u);
    atomicAdd(stats.triangles, c.triangleCount);
    if (frustum) {
        atomicAdd(stats.frustumClusters, 1u);
        atomicAdd(stats.frustumTriangles, c.triangleCount);
    } else if (cone) {
        atomicAdd(stats.coneClusters, 1u);
        atomicAdd(stats.coneTriangles, c.triangleCount);
    } else {
        atomicAdd(stats.drawnClusters, 1u);
        atomicAdd(stats.drawnTriangles, c.triangleCount);
    }
}
