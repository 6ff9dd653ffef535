// The paper's three evaluation scenes (Table 1), generated deterministically.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.h"

namespace vb {

const std::vector<std::string>& proceduralSceneNames();  // warehouse, ecosystem, spheres
bool isProceduralScene(const std::string& name);
// Throws vb::Error naming the known scenes if `name` is not one of them.
Scene makeProceduralScene(const std::string& name);

}  // namespace vb
