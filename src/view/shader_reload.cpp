#include "view/shader_reload.h"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <sys/wait.h>

#include <fmt/format.h>

namespace vb::view {

CommandResult runCommand(const std::string& command) {
    CommandResult r;
    FILE* p = popen((command + " 2>&1").c_str(), "r");
    if (!p) {
        r.output = fmt::format("cannot run '{}'", command);
        return r;
    }
    std::array<char, 4096> buf;
    size_t n;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
    int st = pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
}

std::string defaultShaderBuildCommand() {
    const char* env = std::getenv("VISBUF_SHADER_DIR");
    if (env && *env) return "";
    return fmt::format("cmake --build '{}' --target visbuf_shaders", VB_BINARY_DIR);
}

}  // namespace vb::view
