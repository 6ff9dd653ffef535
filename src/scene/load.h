// Resolves a --scene argument to a scene.
#pragma once

#include <string>

#include "scene/scene.h"

namespace vb {

// A procedural scene name (warehouse, ecosystem, spheres). Throws vb::Error
// naming the known scenes otherwise.
Scene loadScene(const std::string& nameOrPath);

}  // namespace vb
