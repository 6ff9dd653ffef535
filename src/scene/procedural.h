// The paper's three evaluation scenes (Table 1), generated deterministically.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.h"

namespace vb {

const std::vector<std::string>& proceduralSceneNames();  // warehouse, ecosystem, spheres
// The material-count sweep (`visbuf bench --material-sweep`): the spheres
// picture with 1, 4, ..., 1024 materials ("spheres-<N>m" for any N that is 1
// or a multiple of 4 up to kMaxMaterials).
const std::vector<std::string>& materialSweepSceneNames();
// Also "glass" (transparency: an opaque room, tinted panes, soft particles),
// "tessellated" (patches), and real content: "atrium" (an interior of 25
// PBR materials) and "props" (a few PBR objects on an empty background).
bool isProceduralScene(const std::string& name);
// The scene, its meshes clustered (clusters.h, triangles regrouped). Throws
// vb::Error naming the known scenes if `name` is not one of them.
Scene makeProceduralScene(const std::string& name);

}  // namespace vb
