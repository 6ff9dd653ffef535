#include <fmt/core.h>

#include "app/commands.h"
#include "scene/id_layout.h"
#include "scene/layer_stats.h"
#include "scene/load.h"
#include "scene/procedural.h"

namespace vb::app {

namespace {
std::string versus(uint64_t ours, std::optional<uint64_t> paper) {
    if (!paper) return fmt::format("{:>12}", ours);
    double dev = *paper ? 100.0 * (double(ours) - double(*paper)) / double(*paper) : 0.0;
    return fmt::format("{:>12} {:>12} {:>+7.1f}%", ours, *paper, dev);
}
}  // namespace

int runScenes(const CommonOptions& common, const std::vector<std::string>& names) {
    const std::vector<std::string>& list = names.empty() ? proceduralSceneNames() : names;
    for (const std::string& name : list) {
        Scene scene = loadScene(common, name, /*reportWarnings=*/false);  // listed below, on stdout
        validateScene(scene);
        SceneStats s = computeStats(scene);
        auto paper = paperStats(scene.name);
        IdLayout ids = chooseIdLayout(s.instances, s.maxMeshTriangles, s.patches > 0);
        auto opt = [&](uint64_t PaperStats::*field) -> std::optional<uint64_t> {
            if (!paper) return std::nullopt;
            return (*paper).*field;
        };
        fmt::print("{}\n", scene.name);
        fmt::print("  {:<22} {:>12} {:>12} {:>8}\n", "", "visbuf", paper ? "paper" : "", paper ? "diff" : "");
        fmt::print("  {:<22} {}\n", "unique vertices", versus(s.uniqueVertices, opt(&PaperStats::uniqueVertices)));
        fmt::print("  {:<22} {}\n", "unique triangles", versus(s.uniqueTriangles, opt(&PaperStats::uniqueTriangles)));
        fmt::print("  {:<22} {}\n", "rasterized triangles", versus(s.rasterizedTriangles, opt(&PaperStats::rasterizedTriangles)));
        fmt::print("  {:<22} {:>12}\n", "instances", s.instances);
        fmt::print("  {:<22} {:>12}  (unique; {} rasterized, at most {} triangles and {} vertices each)\n", "clusters",
                   s.clusters, s.rasterizedClusters, vbgl::kClusterTriangles, vbgl::kClusterVertices);
        if (s.patches) {
            const float l = float(kDefaultTessLevel);
            fmt::print("  {:<22} {:>12}  (rasterized, of the triangles above)\n", "patches", s.patches);
            fmt::print("  {:<22} {:>12}\n", "control points", s.controlPoints);
            fmt::print("  {:<22} {:>12}  (level {}: {} a patch, from the spec's ring counts; measured by "
                       "`visbuf render --stats`)\n", "generated triangles", s.patches * patchTriangleCount(l, l, l, l, 64),
                       kDefaultTessLevel, patchTriangleCount(l, l, l, l, 64));
        }
        if (s.transparentInstances) {
            fmt::print("  {:<22} {:>12}\n", "  transparent", s.transparentInstances);
            // At a quarter of 1080p: the distribution, not the exact pixels.
            LayerStats layers = transparentLayerStats(scene, 480, 270);
            fmt::print("  {:<22} mean {:.2f} per covered pixel, max {} (CPU raster, {}x{}, the scene's camera)\n",
                       "transparent layers", layers.meanLayersPerCoveredPixel(), layers.maxLayers(), layers.width,
                       layers.height);
            std::string dist;
            uint64_t over = 0;
            for (size_t k = 0; k < layers.histogram.size(); ++k) {
                if (k < 8) dist += fmt::format(" {}: {:.1f}%", k, 100.0 * layers.histogram[k] / layers.coveredPixels);
                else over += layers.histogram[k];
            }
            if (layers.histogram.size() > 8) dist += fmt::format(" 8+: {:.1f}%", 100.0 * over / layers.coveredPixels);
            fmt::print("  {:<22}{}\n", "  covered pixels with", dist);
        }
        fmt::print("  {:<22} {:>12}\n", "materials", s.materials);
        fmt::print("  {:<22} {:>12}\n", "textures", s.textures);
        if (paper)
            fmt::print("  {:<22} {:>12} {:>12}  (lights per covered pixel: measure with `visbuf render --stats`)\n",
                       "lights", s.lights, fmt::format("{} / px", paper->lightsPerPixel));
        else
            fmt::print("  {:<22} {:>12}\n", "lights", s.lights);
        fmt::print("  {:<22} {}{}\n", "visibility ID", ids.describe(),
                   ids.wide && !ids.patchUv ? " -- too many instances x triangles for 32 bits, switched to 64-bit IDs" : "");
        for (const std::string& w : scene.loadWarnings) fmt::print("  skipped: {}\n", w);
    }
    return 0;
}

}  // namespace vb::app
