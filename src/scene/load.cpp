#include "scene/load.h"

#include "scene/gltf_loader.h"
#include "scene/procedural.h"

namespace vb {

Scene loadScene(const std::string& nameOrPath) {
    if (isGltfPath(nameOrPath)) return loadGltf(nameOrPath);
    return makeProceduralScene(nameOrPath);
}

bool isSceneFile(const std::string& nameOrPath) { return isGltfPath(nameOrPath); }

}  // namespace vb
