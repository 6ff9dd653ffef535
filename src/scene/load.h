// Resolves a --scene argument to a scene.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace vb {

struct LoadOptions {
    // Scene files only: weld, vertex-cache and vertex-fetch order every mesh
    // (mesh_processing.h), then regroup its triangles by cluster
    // (clusters.h); off, the clusters are runs of the file's triangles. The
    // procedural scenes are clustered (makeProceduralScene), nothing else.
    bool meshProcessing = true;
    // Print what the file lost (Scene::loadWarnings) on stderr: one line per
    // distinct warning, or past kListedLoadWarnings of them a count and a
    // pointer to `visbuf scenes`. Each line once per process, so a command
    // that loads a scene twice reports it once.
    bool reportWarnings = false;
};
inline constexpr size_t kListedLoadWarnings = 5;

// The lines reportWarnings prints for `scene`, loaded from `nameOrPath`.
std::vector<std::string> loadWarningSummary(const Scene& scene, const std::string& nameOrPath);

// A path ending in .gltf or .glb (any case) loads a glTF 2.0 file
// (gltf_loader.h); anything else is a procedural scene name (warehouse,
// ecosystem, spheres). Throws vb::Error naming the known scenes otherwise.
Scene loadScene(const std::string& nameOrPath, const LoadOptions& options = {});

// True when `nameOrPath` names a scene file (untrusted input) rather than a
// procedural scene.
bool isSceneFile(const std::string& nameOrPath);

}  // namespace vb
