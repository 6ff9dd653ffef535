// R in the viewer: rebuild the SPIR-V with the build's own rule, then the
// viewer recreates its pipelines (pipeline creation reads shaders from disk).
#pragma once

#include <string>

namespace vb::view {

struct CommandResult {
    int status = -1;
    std::string output;  // stdout and stderr together
};

// Runs a shell command, capturing its output.
CommandResult runCommand(const std::string& command);

// `cmake --build <this build> --target visbuf_shaders`; empty where
// $VISBUF_SHADER_DIR points elsewhere (its shaders are then only re-read).
std::string defaultShaderBuildCommand();

}  // namespace vb::view
