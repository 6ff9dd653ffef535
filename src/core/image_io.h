// PNG files through stb (Debian libstb-dev).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vb {

struct Rgba8Image {
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> pixels;  // row-major, row 0 at the top
};

void writePng(const std::string& path, const Rgba8Image& image);  // throws vb::Error naming the path
Rgba8Image readPng(const std::string& path);

}  // namespace vb
