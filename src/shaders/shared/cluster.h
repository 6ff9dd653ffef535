// A cluster (meshlet) of a mesh: a run of at most kClusterTriangles of its
// triangles, contiguous in its index buffer, touching at most
// kClusterVertices vertices, with the bounds culling tests use
// (meshoptimizer's meshopt_computeMeshletBounds; scene/clusters.h builds
// them). Object space, as the mesh's vertices.
#ifndef VB_CLUSTER_H
#define VB_CLUSTER_H
#include "prelude.h"

VB_NAMESPACE_BEGIN

// Chosen by measurement (docs/results/llvmpipe-2core/culling/README.md, its
// earlier run 52e3034):
// 32 vertices and 32 triangles, half meshoptimizer's 64 and 124 for mesh
// shaders. The culling is finer (a drawn cluster's hidden triangles are
// what the raster passes pay for), which saved more than the culling pass's
// extra slots cost on every paper scene.
VB_CONST uint kClusterVertices = 32u;
// At most 32: occlusion culling keeps a bit per triangle of a cluster in a uint.
VB_CONST uint kClusterTriangles = 32u;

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
    // Its vertices' box: tighter than the sphere for flat and long clusters
    // (the occlusion test and the screen rectangle of static instances).
    vec3 boxMin;
    uint pad0;
    vec3 boxMax;
    uint pad1;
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

// The runs step (cluster_runs.comp.glsl) walks an instance's slots in spans
// of at most kClusterSpanSlots, an invocation and a draw count each: llvmpipe
// ends a shader's loop after 65535 iterations (an instance of the 0.25 px^2
// triangle grid has 65,643 slots), and one invocation walking thousands of
// slots would leave a GPU idle.
VB_CONST uint kClusterSpanSlots = 1024u;
struct ClusterSpan {
    uint instance;
    uint firstSlot;
    uint slotCount;
};

// A draw slot: one cluster of one instance (GpuScene numbers them instance
// by instance, clusters in order, so the culled draws keep the draw order).
VB_CONST uint kSlotConeTest = 1u;  // single-sided and static: the normal cone may cull it
VB_CONST uint kSlotComputeRaster = 2u;  // opaque, not alpha-tested: the compute rasterizer may draw it
VB_CONST uint kSlotBackfaceCull = 4u;   // single-sided: back faces are not drawn
VB_CONST uint kSlotMirrored = 8u;       // the instance transform mirrors: front faces wind clockwise
struct ClusterSlot {
    uint instance;
    uint cluster;  // into the scene's cluster array
    uint flags;
    uint rank;     // its place in the draw order (GpuScene::drawOrder, clusters in order)
    // Occlusion culling: where its triangles' indices start in the culled
    // index buffer, which holds every slotted instance's triangles in mesh
    // order, instance after instance (so an instance's consecutive slots are
    // consecutive there too, as in its mesh).
    uint indexBase;
};

// What a frame's culling counted (cluster_cull.comp.glsl): clusters =
// frustum + cone + occlusion + drawn, and the same for triangles.
struct CullStats {
    uint clusters;
    uint triangles;
    uint frustumClusters;   // culled outside the frustum
    uint frustumTriangles;
    uint coneClusters;      // culled facing away
    uint coneTriangles;
    uint drawnClusters;     // drawn, in either phase
    uint drawnTriangles;
    uint occlusionClusters;  // culled behind the early phase's depth pyramid
    uint occlusionTriangles;
    uint lateClusters;       // of the drawn, those the late phase drew
    uint lateTriangles;
    uint redrawnClusters;    // drawn early and again late, to keep the draw order's ties (cluster_runs.comp.glsl)
    uint redrawnTriangles;
    uint computeClusters;    // of the drawn, those the compute rasterizer drew
    uint computeTriangles;
    // slotCount - the least rank the late phase drew (0: it drew none); the
    // late draws redraw what the early phase drew from that rank on.
    uint lateRankBound;
    // Occlusion: of the drawn clusters' triangles, those the triangle steps
    // left out (triangle_cull.comp.glsl): clusters = frustum + cone +
    // occlusion + drawn; triangles = frustum + cone + occlusion + drawn + hidden.
    uint hiddenTriangles;
    uint listedClusters[2];  // the triangle steps' lists per phase (early, late): their lengths
    uint listedTriangles;    // the late triangle test's list: its length
    uint frame;              // the renderer's frames before this one (written by the CPU): whose turn to refresh
};

// A slot's word in "cluster visibility": which phase draws it this frame.
// The runs step (cluster_runs.comp.glsl) draws the slots with a bit of its mask.
VB_CONST uint kSlotDrawnEarly = 1u;
VB_CONST uint kSlotDrawnLate = 2u;
VB_CONST uint kSlotInView = 4u;  // passed the frustum and cone tests (the late phase tests only these)
VB_CONST uint kSlotCompute = 8u;  // drawn by the compute rasterizer, not by the raster passes' draws
VB_CONST uint kSlotComputeLate = 16u;  // the late phase may draw it in compute (the late triangle step decides)
VB_CONST uint kSlotRetest = 32u;  // drawn late the frame before: its triangles drawn early are tested again
// The late phase tests the triangles the early phase drew, which only
// prunes the history, in one frame of kHistoryRefreshFrames for each slot
// (and the frame after a late draw, which was tested against less than the
// frame's depth); every other triangle of a slot it tests, every frame.
VB_CONST uint kHistoryRefreshFrames = 4u;
// The late triangle test's list holds a triangle as slot * kClusterTriangles
// + its index in the cluster: occlusion culling takes at most this many slots.
VB_CONST uint kTriangleTestMaxSlots = 1u << 27;
// The triangle steps' workgroups at most (of kClusterCullGroup invocations),
// walking the phase's list: a fixed number, as the list's length is known
// only on the GPU. Measured on lavapipe, where a workgroup costs some
// microseconds whatever it does: 1024 made the late test of the spheres
// (60,000 triangles) take 9.2 ms against 6.3, and the warehouse's 13.8
// against 11.4, where the ecosystem's (780,000) took the same.
VB_CONST uint kTriangleCullGroups = 256u;

// The culling step's phase (ClusterCullPush::phase).
VB_CONST uint kCullPhaseFrustum = 0u;  // one phase: frustum and cone tests only
VB_CONST uint kCullPhaseEarly = 1u;    // frustum and cone; drawn if visible the frame before
VB_CONST uint kCullPhaseLate = 2u;     // the rest of the view against the depth pyramid; keeps visibility for the next frame

struct ClusterCullPush {
    uint slotCount;
    uint phase;
    uint pyramidWidth;   // the depth pyramid's level 0 (half the frame, rounded up)
    uint pyramidHeight;
    uint pyramidLevels;
    uint raster;         // vb::Raster: 0 hardware, 1 compute, 2 hybrid
    float computeArea;   // hybrid: largest screen rectangle per triangle (pixels) drawn in compute
    uint triangles;      // occlusion: 1 where the triangle steps run (FrameSettings::triangleCulling)
    // How far (pixels) a vertex the rasterizer snaps may land from where the
    // culling steps place it: two steps of the device's subpixel grid.
    float snapMargin;
};

// The compute rasterizer (compute_raster.comp.glsl): one workgroup per
// cluster, one invocation per triangle. A cluster it draws has a screen
// rectangle at most this many pixels each way, so its triangles' edge
// functions fit 32-bit integers at 8 subpixel bits.
VB_CONST uint kComputeRasterMaxExtent = 64u;
// The late triangle test (triangle_cull.comp.glsl) tests a triangle texel by
// texel at the finest of the pixels and the pyramid's levels where its box
// spans at most kTriangleTestTexels texels each way (chosen by measurement:
// 4 drew 9% more of the ecosystem's triangles in the same time). Its edge
// functions in float are exact enough within kTriangleEdgeTestExtent pixels.
VB_CONST int kTriangleTestTexels = 5;
VB_CONST float kTriangleEdgeTestExtent = 4096.0f;
VB_CONST uint kComputeRasterGroup = kClusterTriangles;  // an invocation per triangle
// "compute raster arguments": a VkDispatchIndirectCommand per phase (early
// or frustum, late), kComputeRasterArgsStride uints apart; x counts the
// phase's clusters in "compute raster list" (slotCount entries per phase).
VB_CONST uint kComputeRasterArgsStride = 4u;
struct ComputeRasterPush {
    uint phase;      // 0: the first phase's list, 1: the late phase's
    uint slotCount;
    uint subpixelBits;
    uint pad;
};

// The depth pyramid (common/depth_pyramid_pass.h): a float buffer of levels,
// level 0 the largest depth of each 2x2 pixels' samples, each next level the
// largest of 2x2 texels of the one before (a texel past the edge is left
// out), down to 1x1. Level l is ceil(w0 / 2^l) x ceil(h0 / 2^l) texels from
// depthPyramidOffset(l); a texel at level l covers 2^(l+1) pixels square.
VB_CONST uint kDepthPyramidGroup = 16u;  // invocations a workgroup, each way
VB_CONST uint kDepthPyramidFirstLevels = 3u;  // levels the first dispatch makes (0, 1 and 2)
// Level 0's texels along a frame side of `pixels`.
VB_INLINE uint depthPyramidBase(uint pixels) { return (pixels + 1u) / 2u; }
VB_INLINE uint depthPyramidSize(uint w0, uint level) { return (w0 + (1u << level) - 1u) >> level; }
VB_INLINE uint depthPyramidOffset(uint w0, uint h0, uint level) {
    uint offset = 0u;
    for (uint l = 0u; l < level; ++l) offset += depthPyramidSize(w0, l) * depthPyramidSize(h0, l);
    return offset;
}

// Levels down to 1x1 from a level 0 of w0 x h0.
VB_INLINE uint depthPyramidLevels(uint w0, uint h0) {
    uint levels = 1u;
    while (depthPyramidSize(w0, levels - 1u) > 1u || depthPyramidSize(h0, levels - 1u) > 1u) levels++;
    return levels;
}
// Above 1 spp, after the last level, the frame's pixels row by row, each
// its farthest sample: the late triangle step tests a small triangle
// against the pixels it may cover, then their samples in the depth itself
// (triangle_cull.comp.glsl; at 1 spp a pixel is its one sample).
VB_INLINE uint depthPyramidPixels(uint w0, uint h0) { return depthPyramidOffset(w0, h0, depthPyramidLevels(w0, h0)); }

struct DepthPyramidPush {
    uint width;        // level 0's texels
    uint height;
    uint frameWidth;   // the frame's pixels
    uint frameHeight;
    uint levels;
    uint firstLevel;   // the second dispatch's first level
    uint fromDepth;    // 1: the first dispatch (levels 0 to 2 from the depth buffer)
};

VB_NAMESPACE_END
#endif
