// What every built-in pass is made from: the device, the uploaded scene and
// the frame's settings (resolution, samples, test hooks).
#pragma once

#include "render/frame_graph.h"
#include "render/gpu_scene.h"

namespace vb {

class ScenePass : public Pass {
protected:
    ScenePass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings)
        : ctx_(ctx), scene_(scene), settings_(settings) {}

    const Context& ctx_;
    const GpuScene& scene_;
    FrameSettings settings_;
};

}  // namespace vb
