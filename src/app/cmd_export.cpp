#include <filesystem>

#include <fmt/core.h>

#include "app/commands.h"
#include "scene/gltf_export.h"
#include "scene/load.h"
#include "scene/scene_io.h"

namespace vb::app {

int runExport(const CommonOptions& common, const std::string& sceneName, const std::string& out) {
    const std::string ext = std::filesystem::path(out).extension().string();
    if (ext != ".gltf" && ext != ".glb" && ext != ".obj")
        throw Error(fmt::format("{}: export writes .gltf, .glb or .obj files", out));
    Scene scene = loadScene(common, sceneName);
    validateScene(scene);
    if (ext == ".gltf" || ext == ".glb") {
        // What glTF cannot say is written as the nearest it can, and said.
        for (const std::string& loss : exportGltf(scene, out)) fmt::print(stderr, "note: {}: {}\n", out, loss);
        fmt::print("wrote {} ({} meshes, {} materials, {} textures, {} lights, a camera)\n", out, scene.meshes.size(),
                   scene.materials.size(), scene.textures.size(), scene.lights.size());
        return 0;
    }
    exportObj(scene, common.time, out);
    fmt::print("wrote {} ({} objects) and its camera\n", out, scene.instances.size());
    return 0;
}

Camera cameraFor(const Scene& scene, const std::string& cameraFile) {
    return cameraFile.empty() ? scene.camera : readCameraFile(cameraFile);
}

}  // namespace vb::app
