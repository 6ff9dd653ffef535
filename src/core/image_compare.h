// Comparing images of the same scene from different pipelines.
#pragma once

#include "core/image_io.h"

namespace vb {

struct ImageDifference {
    double psnr = 0;              // dB over RGB; infinity when identical
    double fractionOver = 0;      // pixels whose largest channel difference exceeds the threshold
    int maxChannelDiff = 0;
};

// `threshold` in 8-bit steps (a pixel counts when any channel differs by more).
ImageDifference compareImages(const Rgba8Image& a, const Rgba8Image& b, int threshold);
// |a - b| per channel, multiplied by `gain`, for looking at where they differ.
Rgba8Image differenceImage(const Rgba8Image& a, const Rgba8Image& b, int gain);
// Images of equal height side by side, left to right.
Rgba8Image sideBySide(const std::vector<const Rgba8Image*>& images);

}  // namespace vb
