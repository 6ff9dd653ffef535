#include "scene/procedural.h"

#include <fmt/format.h>

#include "core/error.h"
#include "scene/clusters.h"
#include "scene/procgen.h"
#include "shared/gpu_types.h"

namespace vb {

const std::vector<std::string>& proceduralSceneNames() {
    static const std::vector<std::string> names{"warehouse", "ecosystem", "spheres"};
    return names;
}

const std::vector<std::string>& materialSweepSceneNames() {
    static const std::vector<std::string> names{"spheres-1m", "spheres-4m", "spheres-16m",
                                                "spheres-64m", "spheres-256m", "spheres-1024m"};
    return names;
}

namespace {
// "spheres-<N>m": N materials, 1 or a multiple of 4 up to kMaxMaterials; 0 when the name is another.
uint32_t sweepMaterials(const std::string& name) {
    const std::string prefix = "spheres-";
    if (name.size() < prefix.size() + 2 || name.rfind(prefix, 0) != 0 || name.back() != 'm') return 0;
    const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - 1);
    if (digits.size() > 5 || digits.find_first_not_of("0123456789") != std::string::npos || digits[0] == '0') return 0;
    const uint32_t n = uint32_t(std::stoul(digits));
    if (n != 1 && (n % 4 != 0 || n > vbgl::kMaxMaterials))
        throw Error(fmt::format("scene '{}': the material count must be 1 or a multiple of 4 up to {}", name,
                                vbgl::kMaxMaterials));
    return n;
}
}  // namespace

bool isProceduralScene(const std::string& name) {
    for (const std::string& n : proceduralSceneNames())
        if (n == name) return true;
    if (name == "glass" || name == "tessellated" || name == "atrium" || name == "props") return true;
    try {
        return sweepMaterials(name) != 0;
    } catch (const Error&) {
        return true;  // a sweep scene with a bad count: makeProceduralScene names the problem
    }
}

namespace {

Scene generate(const std::string& name) {
    if (name == "warehouse") return procgen::makeWarehouse();
    if (name == "ecosystem") return procgen::makeEcosystem();
    if (name == "spheres") return procgen::makeSpheres();
    if (name == "glass") return procgen::makeGlass();
    if (name == "tessellated") return procgen::makeTessellated();
    if (name == "atrium") return procgen::makeAtrium();
    if (name == "props") return procgen::makeProps();
    if (uint32_t n = sweepMaterials(name)) {
        Scene s = procgen::makeSpheres(n);
        s.name = name;
        return s;
    }
    throw Error(fmt::format("unknown scene '{}' (known: {}, glass, tessellated, atrium, props, spheres-<N>m with N materials)", name,
                            fmt::join(proceduralSceneNames(), ", ")));
}

}  // namespace

Scene makeProceduralScene(const std::string& name) {
    Scene s = generate(name);
    buildClusters(s, ClusterOrder::Reorder);
    return s;
}

}  // namespace vb
