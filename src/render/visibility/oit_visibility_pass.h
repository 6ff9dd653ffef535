// Order-independent transparency, the transparent visibility pass: after the
// opaque visibility pass, every transparent instance is rasterized against
// the opaque "depth" (tested, not written) and each fragment in front of it
// appends (depth, visibility ID, coverage, alpha) to its pixel's linked list:
// "transparent list heads" (a uint per pixel), "transparent list nodes" (the
// OitNode pool) and "transparent list counters". Needs
// fragmentStoresAndAtomics and the 32-bit ID layout.
#pragma once

#include "render/scene_pass.h"

namespace vb {

// The per-pixel lists (heads, node pool, counters) in set 1 of the passes
// that build them (OitVisibilityPass) and resolve them (OitResolvePass).
std::vector<BindingDesc> oitListBindings();
DescriptorWriter& writeOitLists(DescriptorWriter& writer, const FrameGraph& graph);

class OitVisibilityPass : public ScenePass {
public:
    OitVisibilityPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings);
    void declare(FrameGraph& graph) override;
    void build(const FrameGraph& graph) override;

    // Nodes in the pool: FrameSettings::oitNodesPerPixel per pixel, at least
    // one, at most what one storage-buffer binding reaches.
    static uint32_t capacity(const DeviceInfo& device, const FrameSettings& settings);

private:
    void record(VkCommandBuffer cmd, const FrameGraph& graph) const;

    uint32_t capacity_;
    Pipeline pipeline_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace vb
