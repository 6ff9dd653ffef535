// Per-tile light lists from the tile's depth bounds and the lights' ranges,
// shared by every pipeline (paper §3: both renderers shade from per-tile
// light lists). Reads "depth"; writes "tile light lists" (per tile: count,
// then up to kMaxTileLights indices) and "light list stats". Where the scene
// has transparent surfaces, each tile also gets a list for them: every light
// between the near plane and the tile's farthest opaque depth (the far plane
// over background), without the occupied-cell test.
#pragma once

#include "render/scene_pass.h"

namespace vb {

class LightCullPass : public ScenePass {
public:
    LightCullPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings);
    void declare(FrameGraph& graph) override;
    void build(const FrameGraph& graph) override;

private:
    bool transparentLists() const;  // a second list per tile for transparent surfaces
    uint32_t tilesX_, tilesY_;
    Pipeline pipeline_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace vb
