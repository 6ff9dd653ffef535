// One error type for every user-facing failure: a message that names the
// problem and the process exit status (2 = bad input or unsupported request).
#pragma once

#include <stdexcept>
#include <string>

namespace vb {

struct Error : std::runtime_error {
    int exitCode;
    explicit Error(const std::string& message, int exitCode = 2) : std::runtime_error(message), exitCode(exitCode) {}
};

}  // namespace vb
