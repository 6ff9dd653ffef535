#include "scene/load.h"

#include "scene/procedural.h"

namespace vb {

Scene loadScene(const std::string& nameOrPath) { return makeProceduralScene(nameOrPath); }

}  // namespace vb
