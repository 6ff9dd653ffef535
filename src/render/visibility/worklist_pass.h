// Worklist pass (paper §2, §3.2): (tile, material) records from "visibility
// IDs", then the counting sort into one packed "tile list" with per-material
// offsets ("worklist counters") and the shading pass's "dispatch arguments".
// The OIT source builds the same from the transparent layers' per-pixel
// lists into its own "transparent ..." buffers. For the bins shading
// strategy it also counts, lays out and fills the "shading bins" (every
// shading record packed by rank and material) and their "bin dispatch
// arguments".
#pragma once

#include "render/scene_pass.h"

namespace vb {

enum class WorklistSource { VisibilityIds, OitLists };

class WorklistPass : public ScenePass {
public:
    WorklistPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings,
                 WorklistSource source = WorklistSource::VisibilityIds);
    void declare(FrameGraph& graph) override;
    void build(const FrameGraph& graph) override;

    // Worst case: every tile holds every material it can (at most one per
    // sample, or per layer of the lists).
    static uint32_t recordCapacity(const GpuScene& scene, const FrameSettings& settings,
                                   WorklistSource source = WorklistSource::VisibilityIds);

    // The buffers' names for a source.
    struct Names {
        const char *counters, *records, *tileList, *dispatchArgs, *drawArgs;
    };
    static Names names(WorklistSource source);

private:
    WorklistSource source_;
    Names names_;
    bool bins_;
    uint32_t tilesX_, tilesY_;
    vbgl::WorklistPush push_{};
    Pipeline build_, sort_, scatter_;
    DescriptorPool pool_;
    VkDescriptorSet buildSet_ = VK_NULL_HANDLE, sortSet_ = VK_NULL_HANDLE, scatterSet_ = VK_NULL_HANDLE;
};

}  // namespace vb
