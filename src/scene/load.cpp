#include "scene/load.h"

#include "scene/clusters.h"
#include "scene/gltf_loader.h"
#include "scene/mesh_processing.h"
#include "scene/procedural.h"

namespace vb {

Scene loadScene(const std::string& nameOrPath, const LoadOptions& options) {
    if (isGltfPath(nameOrPath)) {
        Scene scene = loadGltf(nameOrPath);
        if (options.meshProcessing) processMeshes(scene);
        // Off: the triangles stay in the file's order, in runs of it.
        buildClusters(scene, options.meshProcessing ? ClusterOrder::Reorder : ClusterOrder::Keep);
        return scene;
    }
    return makeProceduralScene(nameOrPath);
}

bool isSceneFile(const std::string& nameOrPath) { return isGltfPath(nameOrPath); }

}  // namespace vb
