#include "scene/load.h"

#include <algorithm>
#include <cstdio>
#include <mutex>
#include <set>

#include <fmt/format.h>

#include "scene/clusters.h"
#include "scene/gltf_loader.h"
#include "scene/mesh_processing.h"
#include "scene/procedural.h"

namespace vb {

std::vector<std::string> loadWarningSummary(const Scene& scene, const std::string& nameOrPath) {
    std::vector<std::string> lines;
    for (const std::string& w : scene.loadWarnings)
        if (std::find(lines.begin(), lines.end(), w) == lines.end()) lines.push_back(w);
    if (lines.size() <= kListedLoadWarnings) return lines;
    return {fmt::format("{} load warnings; `visbuf scenes {}` lists them", lines.size(), nameOrPath)};
}

namespace {
void reportLoadWarnings(const Scene& scene, const std::string& nameOrPath) {
    static std::mutex mutex;
    static std::set<std::string> printed;
    std::lock_guard lock(mutex);
    for (const std::string& line : loadWarningSummary(scene, nameOrPath))
        if (printed.insert(line).second) fmt::print(stderr, "warning: {}\n", line);
}
}  // namespace

Scene loadScene(const std::string& nameOrPath, const LoadOptions& options) {
    if (isGltfPath(nameOrPath)) {
        Scene scene = loadGltf(nameOrPath);
        if (options.reportWarnings) reportLoadWarnings(scene, nameOrPath);
        if (options.meshProcessing) processMeshes(scene);
        // Off: the triangles stay in the file's order, in runs of it.
        buildClusters(scene, options.meshProcessing ? ClusterOrder::Reorder : ClusterOrder::Keep);
        return scene;
    }
    return makeProceduralScene(nameOrPath);
}

bool isSceneFile(const std::string& nameOrPath) { return isGltfPath(nameOrPath); }

}  // namespace vb
