// Resolves a --scene argument to a scene.
#pragma once

#include <string>

#include "scene/scene.h"

namespace vb {

// A path ending in .gltf or .glb (any case) loads a glTF 2.0 file
// (gltf_loader.h); anything else is a procedural scene name (warehouse,
// ecosystem, spheres). Throws vb::Error naming the known scenes otherwise.
Scene loadScene(const std::string& nameOrPath);

// True when `nameOrPath` names a scene file (untrusted input) rather than a
// procedural scene.
bool isSceneFile(const std::string& nameOrPath);

}  // namespace vb
