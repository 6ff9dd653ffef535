// The visbuf command-line program: one function per subcommand.
#pragma once

#include <string>
#include <vector>

#include "gpu/context.h"
#include "scene/scene.h"

namespace vb::app {

struct CommonOptions {
    std::string device;
    bool validate = false;
    bool robust = false;
    float time = 0;
};

struct RenderOptions {
    std::string scene = "warehouse";
    std::string pipeline = "visibility";
    uint32_t samples = 1, width = 1920, height = 1080;
    std::string out, camera, view, dumpIds, stats;
    uint32_t warmup = 0, frames = 1;
};

int runInfo(const CommonOptions& common);
int runScenes(const CommonOptions& common, const std::vector<std::string>& names);
int runRender(const CommonOptions& common, const RenderOptions& options);
int runExport(const CommonOptions& common, const std::string& scene, const std::string& out);

// Shared by commands: the scene's camera, or the --camera file.
Camera cameraFor(const Scene& scene, const std::string& cameraFile);
ContextOptions contextOptions(const CommonOptions& common);

}  // namespace vb::app
