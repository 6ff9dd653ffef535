#include "core/image_compare.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace vb {

ImageDifference compareImages(const Rgba8Image& a, const Rgba8Image& b, int threshold) {
    if (a.width != b.width || a.height != b.height) throw Error("compareImages: sizes differ", 1);
    ImageDifference d;
    double sse = 0;
    uint64_t over = 0, n = uint64_t(a.width) * a.height;
    for (uint64_t i = 0; i < n; ++i) {
        int worst = 0;
        for (int c = 0; c < 3; ++c) {
            int e = std::abs(int(a.pixels[4 * i + c]) - int(b.pixels[4 * i + c]));
            sse += double(e) * e;
            worst = std::max(worst, e);
        }
        over += worst > threshold;
        d.maxChannelDiff = std::max(d.maxChannelDiff, worst);
    }
    double mse = sse / double(3 * n);
    d.psnr = mse == 0 ? std::numeric_limits<double>::infinity() : 10.0 * std::log10(255.0 * 255.0 / mse);
    d.fractionOver = double(over) / double(n);
    return d;
}

Rgba8Image differenceImage(const Rgba8Image& a, const Rgba8Image& b, int gain) {
    Rgba8Image out{a.width, a.height, std::vector<uint8_t>(a.pixels.size(), 255)};
    for (size_t i = 0; i < a.pixels.size(); i += 4)
        for (int c = 0; c < 3; ++c)
            out.pixels[i + c] = uint8_t(std::min(255, gain * std::abs(int(a.pixels[i + c]) - int(b.pixels[i + c]))));
    return out;
}

Rgba8Image sideBySide(const std::vector<const Rgba8Image*>& images) {
    Rgba8Image out;
    out.height = images.empty() ? 0 : images[0]->height;
    for (auto* img : images) out.width += img->width;
    out.pixels.assign(size_t(out.width) * out.height * 4, 255);
    uint32_t x0 = 0;
    for (auto* img : images) {
        for (uint32_t y = 0; y < img->height && y < out.height; ++y)
            std::copy_n(&img->pixels[size_t(y) * img->width * 4], img->width * 4,
                        &out.pixels[(size_t(y) * out.width + x0) * 4]);
        x0 += img->width;
    }
    return out;
}

}  // namespace vb
