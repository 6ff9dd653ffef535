// Draws every instance with its material's surface shader, batched by
// material (a G-buffer or forward pass must switch shaders and textures per
// material; paper §1, §5). One graphics pipeline per (surface shader, vertex
// shader) kernel, the material's texture bound per batch.
#pragma once

#include <map>
#include <tuple>

#include "render/gpu_scene.h"

namespace vb {

class SurfaceDraws {
public:
    // `set1` is the pass's own descriptor set layout (may be empty).
    // alphaTest: alpha-masked materials discard their cut-out fragments here.
    SurfaceDraws(const Context& ctx, const GpuScene& scene, const std::string& fragmentSpv,
                 const std::vector<VkFormat>& colorFormats, VkFormat depthFormat, uint32_t samples,
                 VkCompareOp depthCompare, bool depthWrite, const std::vector<BindingDesc>& set1, bool alphaTest);

    // Inside vkCmdBeginRendering; binds and draws everything.
    void record(VkCommandBuffer cmd, VkDescriptorSet set1) const;
    VkDescriptorSetLayout set1Layout() const { return kernels_.begin()->second.setLayout(1); }

private:
    std::tuple<uint32_t, uint32_t, bool> kernelKey(const Material& m) const;

    const GpuScene& scene_;
    bool alphaTest_;
    std::map<std::tuple<uint32_t, uint32_t, bool>, Pipeline> kernels_;
};

}  // namespace vb
