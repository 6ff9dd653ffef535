// Resolves a --scene argument to a scene.
#pragma once

#include <string>

#include "scene/scene.h"

namespace vb {

struct LoadOptions {
    // Scene files only: weld, vertex-cache and vertex-fetch order every mesh
    // (mesh_processing.h), then regroup its triangles by cluster
    // (clusters.h); off, the clusters are runs of the file's triangles. The
    // procedural scenes are clustered (makeProceduralScene), nothing else.
    bool meshProcessing = true;
};

// A path ending in .gltf or .glb (any case) loads a glTF 2.0 file
// (gltf_loader.h); anything else is a procedural scene name (warehouse,
// ecosystem, spheres). Throws vb::Error naming the known scenes otherwise.
Scene loadScene(const std::string& nameOrPath, const LoadOptions& options = {});

// True when `nameOrPath` names a scene file (untrusted input) rather than a
// procedural scene.
bool isSceneFile(const std::string& nameOrPath);

}  // namespace vb
