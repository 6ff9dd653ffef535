// Cluster culling before the raster passes (common/cluster_cull_pass.h),
// the same for every pipeline. Listed once here with their command-line names.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "gpu/context.h"

namespace vb {

enum class Culling {
    Off,      // every triangle of every instance
    Frustum,  // clusters outside the view frustum or facing away are not drawn
    // And those hidden behind the depth, in two phases: what was visible the
    // frame before, then the rest tested against its depth pyramid.
    Occlusion,
};
// Which of a frame's cluster draws a raster step draws. Without occlusion
// culling there is one set, All.
enum class ClusterPhase {
    Early,  // occlusion: the clusters visible the frame before (and still in the frustum)
    Late,   // occlusion: those that pass the depth pyramid of the early phase and were not drawn early
    All,    // what the frame draws: both phases' clusters (forward's colour pass)
};
// The frame graph's draws and draw counts a phase draws from (resource_names.h).
std::pair<const char*, const char*> clusterDrawNames(Culling c, ClusterPhase phase);
// The visibility pass's rasterizer (visibility/compute_raster_pass.h). Only
// a visibility buffer can rasterize in compute: a sample is one 32-bit ID
// and a depth, which one 64-bit atomic max writes; a G-buffer sample cannot.
enum class Raster {
    Hardware,  // every cluster through the fixed-function rasterizer
    Compute,   // every cluster that can (on screen, small, opaque untextured visibility) in compute
    Hybrid,    // in compute those whose triangles are small (FrameSettings::computeRasterArea)
};
// Raster::Hybrid's default threshold, chosen by the bench's triangle-size sweep (docs/bench.md).
inline constexpr float kDefaultComputeRasterArea = 4.0f;
// FrameSettings::triangleCulling's default, chosen by measurement
// (docs/results/llvmpipe-2core/culling/README.md, its earlier run 03e9129: faster frames on 16 of
// the 32 paper-scene frames, slower on 8).
inline constexpr bool kDefaultTriangleCulling = true;
const std::vector<std::string>& rasterNames();
std::string rasterName(Raster r);
Raster parseRaster(const std::string& name);  // throws vb::Error listing the names
// Throws vb::Error (exit 2) naming what the device or the settings lack for
// raster mode `r`: cluster culling to classify clusters, 64-bit integer
// atomics, sample-rate shading above 1 sample, 32-bit IDs.
void checkRaster(const DeviceInfo& device, Raster r, Culling c, uint32_t samples, bool narrowIds);

const std::vector<std::string>& cullingNames();
std::string cullingName(Culling c);
Culling parseCulling(const std::string& name);  // throws vb::Error listing the names
// What the command line uses without --culling: occlusion where the device can cull, else off.
Culling defaultCulling(const DeviceInfo& device);
// Throws vb::Error (exit 2) naming what the device lacks for culling `c`.
void checkCulling(const DeviceInfo& device, Culling c);

}  // namespace vb
