// libFuzzer target for the glTF loader and the load-time mesh processing and
// clustering: arbitrary bytes as a .glb or .gltf file (chosen by the first
// byte) must load or fail with vb::Error, never crash, hang or read out of
// bounds (built with ASan and UBSan).
#include <cstdint>
#include <cstdio>
#include <string>

#include <unistd.h>

#include "core/error.h"
#include "scene/clusters.h"
#include "scene/gltf_loader.h"
#include "scene/mesh_processing.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string dir = [] {
        char tmpl[] = "/tmp/visbuf-fuzz-XXXXXX";
        return std::string(mkdtemp(tmpl));
    }();
    bool binary = size > 0 && (data[0] == 'g' || (data[0] & 1));
    std::string path = dir + (binary ? "/input.glb" : "/input.gltf");
    if (FILE* f = std::fopen(path.c_str(), "wb")) {
        std::fwrite(data, 1, size, f);
        std::fclose(f);
    }
    try {
        // What loadScene does with a file: the mesh processing and the
        // clusters run on whatever the loader accepted.
        vb::Scene scene = vb::loadGltf(path);
        vb::processMeshes(scene);
        vb::buildClusters(scene, vb::ClusterOrder::Reorder);
    } catch (const vb::Error&) {
    }
    return 0;
}
