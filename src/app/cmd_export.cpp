#include <fmt/core.h>

#include "app/commands.h"
#include "scene/load.h"
#include "scene/scene_io.h"

namespace vb::app {

int runExport(const CommonOptions& common, const std::string& sceneName, const std::string& out) {
    Scene scene = loadScene(common, sceneName);
    validateScene(scene);
    exportObj(scene, common.time, out);
    fmt::print("wrote {} ({} objects) and its camera\n", out, scene.instances.size());
    return 0;
}

Camera cameraFor(const Scene& scene, const std::string& cameraFile) {
    return cameraFile.empty() ? scene.camera : readCameraFile(cameraFile);
}

}  // namespace vb::app
