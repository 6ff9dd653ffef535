// How a pipeline draws transparent (Material::blend) surfaces over its
// opaque frame. Listed once here with their command-line names.
#pragma once

#include <string>
#include <vector>

#include "render/targets.h"

namespace vb {

enum class TransparencyMethod {
    // Every pipeline: instances sorted back to front on the CPU, forward-shaded
    // and blended (common/transparent_pass).
    Sorted,
    // The visibility pipeline: per-pixel linked lists of (depth, ID), shaded
    // through a worklist, composited in depth order (visibility/oit_*).
    Oit,
    // The visibility and G-buffer pipelines at 4 samples or more: transparent
    // fragments cover a hashed subset of their samples by alpha and land in
    // the visibility buffer or G-buffer like opaque ones (Enderton et al. 2010).
    Stochastic,
};

const std::vector<std::string>& transparencyNames();
std::string transparencyName(TransparencyMethod m);
TransparencyMethod parseTransparency(const std::string& name);  // throws vb::Error listing the names
// Whether `kind` has `m`: sorted everywhere a color is drawn, oit in the
// visibility pipeline only (a G-buffer's 24-byte sample cannot be listed per
// layer cheaply), stochastic in the visibility and G-buffer pipelines (the
// forward pipeline shades fragments, not samples).
bool pipelineHasTransparency(PipelineKind kind, TransparencyMethod m);
// ... and at `samples` per pixel (stochastic: 4 or more).
bool pipelineHasTransparency(PipelineKind kind, TransparencyMethod m, uint32_t samples);
// Throws vb::Error (exit 2) naming the method and pipeline or sample count where it lacks it.
void requireTransparency(PipelineKind kind, TransparencyMethod m, uint32_t samples = 0);

}  // namespace vb
