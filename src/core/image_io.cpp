#include "core/image_io.h"

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <fmt/format.h>

#include "core/error.h"

namespace vb {

void writePng(const std::string& path, const Rgba8Image& image) {
    if (!stbi_write_png(path.c_str(), int(image.width), int(image.height), 4, image.pixels.data(), int(image.width * 4)))
        throw Error(fmt::format("{}: cannot write PNG", path));
}

Rgba8Image readPng(const std::string& path) {
    int w = 0, h = 0, n = 0;
    uint8_t* data = stbi_load(path.c_str(), &w, &h, &n, 4);
    if (!data) throw Error(fmt::format("{}: cannot read image ({})", path, stbi_failure_reason()));
    Rgba8Image out{uint32_t(w), uint32_t(h), std::vector<uint8_t>(data, data + size_t(w) * h * 4)};
    stbi_image_free(data);
    return out;
}

}  // namespace vb
