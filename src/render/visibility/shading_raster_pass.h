// Shading pass, material-depth strategy: per material one indirect draw of its
// worklist tiles as rectangles at the material's depth, depth-tested for
// equality against "material depth"; each fragment shades its pixel's records
// of the material. Reads "visibility IDs", the tile list, the draw arguments,
// "tile light lists" and "material depth"; writes "color" (through a
// multisampled target and its resolve at more than 1 sample per pixel),
// "shading-sample counts" and "barycentrics". Same records and fragments as
// the compute strategies.
#pragma once

#include <map>
#include <tuple>

#include "render/scene_pass.h"

namespace vb {

class ShadingRasterPass : public ScenePass {
public:
    ShadingRasterPass(const Context& ctx, const GpuScene& scene, const FrameSettings& settings);
    void declare(FrameGraph& graph) override;
    void build(const FrameGraph& graph) override;

private:
    void record(VkCommandBuffer cmd, const FrameGraph& g) const;

    std::map<MaterialKernel, Pipeline> kernels_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace vb
