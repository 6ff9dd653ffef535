// Shader modules, descriptor sets and pipelines. SPIR-V is compiled at build
// time into VB_SHADER_DIR (override with $VISBUF_SHADER_DIR).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gpu/resources.h"
#include "gpu/shaders.h"

namespace vb {

std::string shaderDir();
std::vector<uint32_t> readSpirv(ShaderName shader);

struct SpecConstants {
    std::vector<VkSpecializationMapEntry> entries;
    std::vector<uint32_t> data;
    SpecConstants& set(uint32_t id, uint32_t value) {
        entries.push_back({id, uint32_t(data.size() * 4), 4});
        data.push_back(value);
        return *this;
    }
    VkSpecializationInfo info() const {
        return {uint32_t(entries.size()), entries.data(), data.size() * 4, data.data()};
    }
};

struct BindingDesc {
    uint32_t binding;
    VkDescriptorType type;
};

// One descriptor per binding, visible to every stage.
VkDescriptorSetLayout makeSetLayout(VkDevice device, const std::vector<BindingDesc>& bindings);

// A pipeline with its layout: set layouts (one per entry of `sets`) and one
// push-constant range visible to every stage. Each shader's SPIR-V is checked
// against this layout when the pipeline is made (gpu/shader_reflection.h).
//
// Layouts and pipelines are shared per device: one made again with the same
// bindings, shaders, specialization and state is the one made before, so a
// renderer built beside another (the viewer switching strategies, the bench
// sweeping configurations) compiles only what is new. They live until
// releasePipelines(device), which the context calls before the device goes.
class Pipeline {
public:
    struct Layout;
    struct Compiled;

    Pipeline() = default;
    Pipeline(VkDevice device, const std::vector<std::vector<BindingDesc>>& sets, uint32_t pushBytes);

    void createCompute(ShaderName shader, const SpecConstants& spec = {});
    struct GraphicsDesc {
        ShaderName vertex{nullptr}, fragment{nullptr};  // no fragment shader: depth only
        // Both or neither: patches of three control points (paper §5.1).
        ShaderName tessControl{nullptr}, tessEval{nullptr};
        std::vector<VkFormat> colorFormats;
        VkFormat depthFormat = VK_FORMAT_UNDEFINED;
        VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
        // LESS_OR_EQUAL: of coplanar triangles the last drawn wins, which is
        // what a forward pass's "equal" test after a prepass also keeps.
        VkCompareOp depthCompare = VK_COMPARE_OP_LESS_OR_EQUAL;
        bool depthWrite = true;
        // Blending of every color target; none: fragments replace what is there.
        std::optional<VkPipelineColorBlendAttachmentState> blend;
        // Cull mode and front face are dynamic: every draw sets them
        // (vkCmdSetCullMode/FrontFace, core 1.3; see CullState in gpu_scene.h).
        std::vector<VkVertexInputBindingDescription> vertexBindings;
        std::vector<VkVertexInputAttributeDescription> vertexAttributes;
        SpecConstants spec;
    };
    void createGraphics(const GraphicsDesc& desc);

    VkPipeline handle() const;
    VkPipelineLayout layout() const;
    VkDescriptorSetLayout setLayout(uint32_t i) const;
    VkPipelineBindPoint bindPoint() const { return bindPoint_; }

private:
    VkShaderModule module(ShaderName shader, const std::vector<VkVertexInputAttributeDescription>* attributes) const;
    VkPipeline makeGraphics(const GraphicsDesc& desc) const;

    VkDevice device_ = VK_NULL_HANDLE;
    std::vector<std::vector<BindingDesc>> sets_;
    uint32_t pushBytes_ = 0;
    std::shared_ptr<const Layout> layout_;
    std::shared_ptr<const Compiled> pipeline_;
    VkPipelineBindPoint bindPoint_ = VK_PIPELINE_BIND_POINT_COMPUTE;
};

// Destroys the device's shared layouts and pipelines (none may be in use).
void releasePipelines(VkDevice device);
// How many pipelines the device holds.
size_t pipelineCount(VkDevice device);

// Descriptor pool with room for everything a renderer allocates once.
class DescriptorPool {
public:
    DescriptorPool() = default;
    DescriptorPool(VkDevice device, uint32_t maxSets);
    ~DescriptorPool();
    DescriptorPool(DescriptorPool&& o) noexcept { *this = std::move(o); }
    DescriptorPool& operator=(DescriptorPool&& o) noexcept;
    VkDescriptorSet allocate(VkDescriptorSetLayout layout);

private:
    VkDevice device_ = VK_NULL_HANDLE;
    VkDescriptorPool pool_ = VK_NULL_HANDLE;
};

// Batches descriptor writes for one set.
class DescriptorWriter {
public:
    explicit DescriptorWriter(VkDescriptorSet set) : set_(set) {}
    DescriptorWriter& storage(uint32_t binding, const Buffer& buffer);
    DescriptorWriter& uniform(uint32_t binding, const Buffer& buffer);
    DescriptorWriter& uniform(uint32_t binding, const Buffer& buffer, VkDeviceSize offset, VkDeviceSize range);
    DescriptorWriter& sampled(uint32_t binding, VkImageView view, VkImageLayout layout, VkSampler sampler);
    DescriptorWriter& storageImage(uint32_t binding, VkImageView view);
    void update(VkDevice device);

private:
    VkDescriptorSet set_;
    std::vector<VkDescriptorBufferInfo> buffers_;
    std::vector<VkDescriptorImageInfo> images_;
    struct Pending { uint32_t binding; VkDescriptorType type; size_t index; };
    std::vector<Pending> pending_;
};

void bindSets(VkCommandBuffer cmd, const Pipeline& p, std::initializer_list<VkDescriptorSet> sets);
template <class T>
void pushConstants(VkCommandBuffer cmd, const Pipeline& p, const T& value) {
    vkCmdPushConstants(cmd, p.layout(), VK_SHADER_STAGE_ALL, 0, sizeof(T), &value);
}

}  // namespace vb
