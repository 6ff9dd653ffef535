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

// When two pictures of one scene count as the same: a PSNR and the fraction
// of pixels with a channel more than kChannelThreshold/255 apart. The tests'
// cross-pipeline bound (tests/gpu/test_pipelines.cpp says what it absorbs);
// 0.02% of 320x180 is 11 pixels.
constexpr double kMinPsnr = 50.0;
constexpr int kChannelThreshold = 4;
constexpr double kMaxFractionOver = 0.0002;
struct PictureBound {
    double minPsnr = kMinPsnr;
    double maxFractionOver = kMaxFractionOver;
    bool holds(const ImageDifference& d) const { return d.psnr >= minPsnr && d.fractionOver <= maxFractionOver; }
};
// What the benchmark requires of every picture it times: the PSNR of the
// loosest cross-pipeline test (shading strategies against the G-buffer, the
// compute rasterizer, glass), and room for the few isolated pixels where ray
// differentials and 2x2-quad derivatives filter small checks differently,
// which grow as a share of the frame as it shrinks (the spheres: 0.14% at
// the quick bench's 160x90, 0.04% at 320x180). A wrong picture (black, a
// missing material, a stale frame) is far outside it: a material missing on
// 0.5% of the frame alone takes the PSNR near 30 dB.
constexpr PictureBound kSamePicture{40.0, 0.0025};
// |a - b| per channel, multiplied by `gain`, for looking at where they differ.
Rgba8Image differenceImage(const Rgba8Image& a, const Rgba8Image& b, int gain);
// Images of equal height side by side, left to right.
Rgba8Image sideBySide(const std::vector<const Rgba8Image*>& images);

}  // namespace vb
