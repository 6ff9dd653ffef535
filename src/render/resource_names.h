// The names passes share resources by (render/frame_graph.h). Targets take
// the names render/targets.h gives them, so memory accounting, the graph and
// reports agree.
#pragma once

namespace vb::res {

// Render targets (render/targets.cpp).
inline constexpr const char* kDepth = "depth";
inline constexpr const char* kVisibilityIds = "visibility IDs";
inline constexpr const char* kColor = "color";                      // resolved, one sample per pixel
inline constexpr const char* kColorMultisampled = "color (multisampled)";
inline constexpr const char* kGbufferPosition = "gbuffer position";
inline constexpr const char* kGbufferNormal = "gbuffer normal";
inline constexpr const char* kGbufferDiffuse = "gbuffer diffuse";
inline constexpr const char* kGbufferSpecular = "gbuffer specular";
inline constexpr const char* kGbufferIds = "gbuffer IDs";
inline constexpr const char* kGbufferEmissive = "gbuffer emissive";

// Buffers.
// Cluster culling (common/cluster_cull_pass): every raster pass draws from them.
inline constexpr const char* kClusterDraws = "cluster draws";  // ClusterDrawArgs, room for one per draw slot
inline constexpr const char* kClusterDrawCounts = "cluster draw counts";  // uint per span (ClusterSpan)
inline constexpr const char* kClusterVisible = "cluster visibility";      // uint per draw slot: kSlot* bits
// Occlusion culling's late phase, and both phases' draws together (forward's colour pass).
inline constexpr const char* kClusterLateDraws = "late cluster draws";
inline constexpr const char* kClusterLateDrawCounts = "late cluster draw counts";
inline constexpr const char* kClusterAllDraws = "all cluster draws";
inline constexpr const char* kClusterAllDrawCounts = "all cluster draw counts";
inline constexpr const char* kClusterHistory = "cluster history";  // uint per draw slot: its triangles visible the frame before
// Occlusion culling's triangle steps (common/cluster_cull_pass.h).
inline constexpr const char* kCulledIndices = "culled indices";  // uint32 indices, ClusterSlot::indexBase
inline constexpr const char* kClusterMasks = "cluster triangle masks";  // uint per draw slot: what its culled indices draw
inline constexpr const char* kTriangleCullList = "triangle cull list";  // slots per phase (slotCount each)
inline constexpr const char* kTriangleTestList = "triangle test list";  // the late test's triangles (slot, index)
inline constexpr const char* kTriangleTestSeen = "triangle test seen";  // uint per draw slot: its triangles found visible
inline constexpr const char* kDepthPyramid = "depth pyramid";      // float levels (shared/cluster.h)
// The compute rasterizer (visibility/compute_raster_pass): the clusters it draws per phase, its dispatches, its samples.
inline constexpr const char* kComputeRasterList = "compute raster list";
inline constexpr const char* kComputeRasterArgs = "compute raster arguments";
inline constexpr const char* kComputeRasterSamples = "compute raster samples";  // uint64 per sample
inline constexpr const char* kCullStats = "cull stats";        // CullStats
// Per tile: count, point and spot counts, then indices (kTileLightStride);
// where the scene has transparent surfaces, every tile's list for them follows.
inline constexpr const char* kTileLights = "tile light lists";
inline constexpr const char* kLightStats = "light list stats";   // uint: lights dropped by full lists
// uint per tile, from the light lists' depth read: 1 where an opaque sample
// covers the tile, 0 where it is background only, so the worklist skips it.
inline constexpr const char* kTileCoverage = "tile coverage";
inline constexpr const char* kWorklistCounters = "worklist counters";  // WorklistHeader + MaterialWork[materials]
inline constexpr const char* kWorklistRecords = "worklist records";    // (tile, material) pairs
inline constexpr const char* kTileList = "tile list";                  // tiles packed by material
inline constexpr const char* kDispatchArgs = "dispatch arguments";     // DispatchArgs per material
inline constexpr const char* kDrawArgs = "draw arguments";             // MaterialDraw per material (material-depth shading)
// The bins shading strategy's (worklist_pass with bins, shading_pass).
inline constexpr const char* kBinWork = "shading bins";                 // BinWork per (rank, material)
inline constexpr const char* kBinRecords = "shading bin records";       // uint per record, packed by bin
inline constexpr const char* kBinDispatchArgs = "bin dispatch arguments"; // DispatchArgs per bin
inline constexpr const char* kBinStaging = "shading bin staging";       // per tile, its records in scan order
inline constexpr const char* kBinTileRecords = "shading bin tile counts"; // per tile, first and further records staged
// The material-depth shading strategy's targets (visibility/material_depth_pass, shading_raster_pass).
inline constexpr const char* kMaterialDepth = "material depth";                // D32 per sample: the sample's material
inline constexpr const char* kShadingColorMultisampled = "shading color (multisampled)";
// Transparent surfaces over the opaque frame (common/transparent_pass).
inline constexpr const char* kTransparentLayers = "transparent layers";  // RGBA16F: what they add, transmittance
inline constexpr const char* kTransparentLayersMultisampled = "transparent layers (multisampled)";
// Order-independent transparency (visibility/oit_*): per-pixel lists of the
// transparent layers, and the worklist of their materials.
inline constexpr const char* kOitHeads = "transparent list heads";   // uint per pixel
inline constexpr const char* kOitNodes = "transparent list nodes";   // OitNode pool
inline constexpr const char* kOitCounters = "transparent list counters";  // OitCounters
inline constexpr const char* kOitWorklistCounters = "transparent worklist counters";
inline constexpr const char* kOitWorklistRecords = "transparent worklist records";
inline constexpr const char* kOitTileList = "transparent tile list";
inline constexpr const char* kOitDispatchArgs = "transparent dispatch arguments";
inline constexpr const char* kOitDrawArgs = "transparent draw arguments";
inline constexpr const char* kShadingCounts = "shading-sample counts"; // uint per pixel (FrameSettings::shadingStats)
inline constexpr const char* kBarycentrics = "barycentrics";           // vec2 per pixel (FrameSettings::barycentrics)

}  // namespace vb::res
