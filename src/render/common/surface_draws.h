// Draws every instance with its material's surface shader, batched by
// material (a G-buffer or forward pass must switch shaders and textures per
// material; paper §1, §5). One graphics pipeline per (surface shader, vertex
// shader) kernel, the material's texture bound per batch.
#pragma once

#include <map>
#include <optional>
#include <tuple>

#include "render/gpu_scene.h"

namespace vb {

struct SurfaceDrawsDesc {
    ShaderName fragment{nullptr};
    std::vector<VkFormat> colorFormats;
    VkFormat depthFormat = VK_FORMAT_UNDEFINED;
    uint32_t samples = 1;
    VkCompareOp depthCompare = VK_COMPARE_OP_LESS_OR_EQUAL;
    bool depthWrite = true;
    std::vector<BindingDesc> passSet;  // the pass's own descriptor set (set 1), may be empty
    bool alphaTest = false;            // alpha-masked materials discard their cut-out fragments here
    // The scene's transparent instances (GpuScene::transparentInstances), in
    // the order record() is given, instead of its opaque ones.
    bool transparent = false;
    std::optional<VkPipelineColorBlendAttachmentState> blend;
};

class SurfaceDraws {
public:
    SurfaceDraws(const Context& ctx, const GpuScene& scene, const SurfaceDrawsDesc& desc);

    // Inside vkCmdBeginRendering; binds and draws every opaque instance in
    // GpuScene::drawOrder, or the transparent ones in `order`.
    // With `cluster` draws, what the culling pass kept (drawInstance).
    void record(VkCommandBuffer cmd, VkDescriptorSet passSet, ClusterDraws cluster = {}) const;
    void record(VkCommandBuffer cmd, VkDescriptorSet passSet, const std::vector<uint32_t>& order,
                ClusterDraws cluster = {}) const;
    VkDescriptorSetLayout passSetLayout() const { return kernels_.begin()->second.setLayout(vbgl::kSetPass); }

private:
    std::tuple<MaterialKernel, bool> kernelKey(const Material& m) const;

    const GpuScene& scene_;
    bool alphaTest_;
    std::map<std::tuple<MaterialKernel, bool>, Pipeline> kernels_;
};

}  // namespace vb
