#include "scene/procedural.h"

#include <fmt/format.h>

#include "core/error.h"
#include "scene/procgen.h"

namespace vb {

const std::vector<std::string>& proceduralSceneNames() {
    static const std::vector<std::string> names{"warehouse", "ecosystem", "spheres"};
    return names;
}

bool isProceduralScene(const std::string& name) {
    for (const std::string& n : proceduralSceneNames())
        if (n == name) return true;
    return false;
}

Scene makeProceduralScene(const std::string& name) {
    if (name == "warehouse") return procgen::makeWarehouse();
    if (name == "ecosystem") return procgen::makeEcosystem();
    if (name == "spheres") return procgen::makeSpheres();
    throw Error(fmt::format("unknown scene '{}' (known: {})", name, fmt::join(proceduralSceneNames(), ", ")));
}

}  // namespace vb
