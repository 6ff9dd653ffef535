// One pipeline's image against the CPU reference renderer, for the small
// probes of the glTF feature tests (the paper scenes' bounds are in
// test_reference.cpp).
#pragma once

#include <string>

#include "core/image_compare.h"
#include "gpu_test.h"
#include "reference_renderer.h"

namespace vb::test {

// The reference differentiates uv as the pipeline does: neighbouring rays in
// the visibility pipeline, 2x2 quads in the raster ones.
inline void expectNearReference(const ref::Renderer& reference, const Rgba8Image& img, const FrameSettings& s,
                                PipelineKind kind, const std::string& label, double minPsnr = 40.0) {
    ref::Settings rs;
    rs.width = s.width, rs.height = s.height, rs.samples = s.samples;
    rs.camera = s.camera;
    rs.time = s.time;
    if (kind != PipelineKind::Visibility) rs.derivatives = ref::Settings::Derivatives::QuadFine;
    ImageDifference d = compareImages(img, reference.render(rs).srgb, 8);
    std::printf("[reference] %s: PSNR %.2f dB, %.4f%% over 8/255 (max %d)\n", label.c_str(), d.psnr,
                100.0 * d.fractionOver, d.maxChannelDiff);
    EXPECT_GE(d.psnr, minPsnr) << label;
}

}  // namespace vb::test
