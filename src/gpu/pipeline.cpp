#include "gpu/pipeline.h"

#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <string_view>
#include <utility>

#include <fmt/format.h>

#include "gpu/shader_reflection.h"

namespace vb {

std::string shaderDir() {
    const char* env = std::getenv("VISBUF_SHADER_DIR");
    return env && *env ? env : VB_SHADER_DIR;
}

std::vector<uint32_t> readSpirv(ShaderName shader) {
    std::string path = shaderDir() + "/" + shader.file;
    std::ifstream f(path, std::ios::binary | std::ios::ate);
    if (!f) throw Error(fmt::format("{}: cannot open compiled shader (set VISBUF_SHADER_DIR?)", path), 1);
    std::vector<uint32_t> code(size_t(f.tellg()) / 4);
    f.seekg(0);
    f.read(reinterpret_cast<char*>(code.data()), std::streamsize(code.size() * 4));
    return code;
}

VkShaderModule Pipeline::module(ShaderName shader, const std::vector<VkVertexInputAttributeDescription>* attributes) const {
    std::vector<uint32_t> code = readSpirv(shader);
    checkShaderInterface(shader.file, reflectShader(shader.file, code), sets_, pushBytes_, attributes);
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    ci.codeSize = code.size() * 4;
    ci.pCode = code.data();
    VkShaderModule m;
    VK_CHECK(vkCreateShaderModule(device_, &ci, nullptr, &m));
    return m;
}

VkDescriptorSetLayout makeSetLayout(VkDevice device, const std::vector<BindingDesc>& descs) {
    std::vector<VkDescriptorSetLayoutBinding> bindings;
    for (auto& b : descs) bindings.push_back({b.binding, b.type, 1, VK_SHADER_STAGE_ALL, nullptr});
    VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    ci.bindingCount = uint32_t(bindings.size());
    ci.pBindings = bindings.data();
    VkDescriptorSetLayout layout;
    VK_CHECK(vkCreateDescriptorSetLayout(device, &ci, nullptr, &layout));
    return layout;
}

namespace {

// Every input of a layout or pipeline, as bytes: equal keys make equal objects.
class Key {
public:
    Key& word(uint64_t v) {
        bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
        return *this;
    }
    Key& text(std::string_view t) {
        word(t.size());
        bytes_.append(t);
        return *this;
    }
    template <class T>
    Key& array(const std::vector<T>& v) {  // T: Vulkan structs of 32- and 64-bit fields, no padding
        word(v.size());
        bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
        return *this;
    }
    const std::string& str() const { return bytes_; }

private:
    std::string bytes_;
};

std::string layoutKey(const std::vector<std::vector<BindingDesc>>& sets, uint32_t pushBytes) {
    Key k;
    k.word(pushBytes);
    for (const auto& set : sets) k.array(set);
    return k.str();
}

}  // namespace

struct Pipeline::Layout {
    VkDevice device = VK_NULL_HANDLE;
    std::vector<VkDescriptorSetLayout> sets;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    Layout() = default;
    Layout(const Layout&) = delete;  // owns its handles
    ~Layout() {
        if (layout) vkDestroyPipelineLayout(device, layout, nullptr);
        for (auto l : sets) vkDestroyDescriptorSetLayout(device, l, nullptr);
    }
};

struct Pipeline::Compiled {
    VkDevice device = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;
    std::shared_ptr<const Layout> layout;  // the one it was made with
    Compiled() = default;
    Compiled(const Compiled&) = delete;  // owns its handle
    ~Compiled() { vkDestroyPipeline(device, pipeline, nullptr); }
};

namespace {
struct DeviceCache {
    std::map<std::string, std::shared_ptr<const Pipeline::Layout>> layouts;
    std::map<std::string, std::shared_ptr<const Pipeline::Compiled>> pipelines;
};
std::mutex gCacheMutex;
// Never destroyed: a context released at exit may still reach it.
std::map<VkDevice, DeviceCache>& caches() {
    static auto* c = new std::map<VkDevice, DeviceCache>;
    return *c;
}
}  // namespace

void releasePipelines(VkDevice device) {
    DeviceCache gone;
    {
        std::lock_guard lock(gCacheMutex);
        auto it = caches().find(device);
        if (it == caches().end()) return;
        gone = std::move(it->second);
        caches().erase(it);
    }
    gone.pipelines.clear();  // before the layouts they were made with
}

size_t pipelineCount(VkDevice device) {
    std::lock_guard lock(gCacheMutex);
    auto it = caches().find(device);
    return it == caches().end() ? 0 : it->second.pipelines.size();
}

Pipeline::Pipeline(VkDevice device, const std::vector<std::vector<BindingDesc>>& sets, uint32_t pushBytes)
    : device_(device), sets_(sets), pushBytes_(pushBytes) {
    const std::string key = layoutKey(sets, pushBytes);
    std::lock_guard lock(gCacheMutex);
    auto& slot = caches()[device].layouts[key];
    if (slot) {
        layout_ = slot;
        return;
    }
    auto l = std::make_shared<Layout>();
    l->device = device;
    for (auto& set : sets) l->sets.push_back(makeSetLayout(device, set));
    VkPushConstantRange range{VK_SHADER_STAGE_ALL, 0, pushBytes};
    VkPipelineLayoutCreateInfo ci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    ci.setLayoutCount = uint32_t(l->sets.size());
    ci.pSetLayouts = l->sets.data();
    ci.pushConstantRangeCount = pushBytes ? 1 : 0;
    ci.pPushConstantRanges = &range;
    VK_CHECK(vkCreatePipelineLayout(device, &ci, nullptr, &l->layout));
    slot = layout_ = std::move(l);
}

VkPipeline Pipeline::handle() const { return pipeline_ ? pipeline_->pipeline : VK_NULL_HANDLE; }
VkPipelineLayout Pipeline::layout() const { return layout_ ? layout_->layout : VK_NULL_HANDLE; }
VkDescriptorSetLayout Pipeline::setLayout(uint32_t i) const { return layout_->sets.at(i); }

// The device's pipeline for `key`, made by `make` (with this pipeline's layout) the first time.
template <class Make>
static std::shared_ptr<const Pipeline::Compiled> sharedPipeline(VkDevice device, const std::string& key,
                                                                const std::shared_ptr<const Pipeline::Layout>& layout,
                                                                Make&& make) {
    std::lock_guard lock(gCacheMutex);
    auto& pipelines = caches()[device].pipelines;
    if (auto it = pipelines.find(key); it != pipelines.end()) return it->second;
    auto c = std::make_shared<Pipeline::Compiled>();
    c->device = device;
    c->layout = layout;
    c->pipeline = make();
    return pipelines[key] = std::move(c);
}

void Pipeline::createCompute(ShaderName shader, const SpecConstants& spec) {
    const std::string key = Key()
                                .text("compute")
                                .text(layoutKey(sets_, pushBytes_))
                                .text(shaderDir())
                                .text(shader.file)
                                .array(spec.entries)
                                .array(spec.data)
                                .str();
    pipeline_ = sharedPipeline(device_, key, layout_, [&] {
        VkShaderModule module = this->module(shader, nullptr);
        VkSpecializationInfo si = spec.info();
        VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
        ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
        ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
        ci.stage.module = module;
        ci.stage.pName = "main";
        ci.stage.pSpecializationInfo = spec.entries.empty() ? nullptr : &si;
        ci.layout = layout();
        VkPipeline pipeline;
        VkResult r = vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &ci, nullptr, &pipeline);
        vkDestroyShaderModule(device_, module, nullptr);
        VK_CHECK(r);
        return pipeline;
    });
    bindPoint_ = VK_PIPELINE_BIND_POINT_COMPUTE;
}

void Pipeline::createGraphics(const GraphicsDesc& d) {
    Key key;
    key.text("graphics").text(layoutKey(sets_, pushBytes_)).text(shaderDir());
    for (ShaderName s : {d.vertex, d.tessControl, d.tessEval, d.fragment}) key.text(s.file ? s.file : "");
    key.array(d.colorFormats).word(d.depthFormat).word(d.samples).word(d.depthCompare).word(d.depthWrite);
    key.array(d.blend ? std::vector{*d.blend} : std::vector<VkPipelineColorBlendAttachmentState>{});
    key.array(d.vertexBindings).array(d.vertexAttributes).array(d.spec.entries).array(d.spec.data);
    pipeline_ = sharedPipeline(device_, key.str(), layout_, [&] { return makeGraphics(d); });
    bindPoint_ = VK_PIPELINE_BIND_POINT_GRAPHICS;
}

VkPipeline Pipeline::makeGraphics(const GraphicsDesc& d) const {
    VkSpecializationInfo si = d.spec.info();
    std::vector<VkPipelineShaderStageCreateInfo> stages;
    auto destroyModules = [&] {
        for (auto& s : stages) vkDestroyShaderModule(device_, s.module, nullptr);
    };
    auto addStage = [&](VkShaderStageFlagBits stage, ShaderName shader) {
        VkPipelineShaderStageCreateInfo s{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
        s.stage = stage;
        try {
            s.module = module(shader, stage == VK_SHADER_STAGE_VERTEX_BIT ? &d.vertexAttributes : nullptr);
        } catch (...) {
            destroyModules();
            throw;
        }
        s.pName = "main";
        s.pSpecializationInfo = d.spec.entries.empty() ? nullptr : &si;
        stages.push_back(s);
    };
    addStage(VK_SHADER_STAGE_VERTEX_BIT, d.vertex);
    const bool tess = d.tessControl.file != nullptr;
    if (tess) {
        addStage(VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT, d.tessControl);
        addStage(VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT, d.tessEval);
    }
    if (d.fragment.file) addStage(VK_SHADER_STAGE_FRAGMENT_BIT, d.fragment);

    VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    vi.vertexBindingDescriptionCount = uint32_t(d.vertexBindings.size());
    vi.pVertexBindingDescriptions = d.vertexBindings.data();
    vi.vertexAttributeDescriptionCount = uint32_t(d.vertexAttributes.size());
    vi.pVertexAttributeDescriptions = d.vertexAttributes.data();
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = tess ? VK_PRIMITIVE_TOPOLOGY_PATCH_LIST : VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPipelineTessellationStateCreateInfo ts{VK_STRUCTURE_TYPE_PIPELINE_TESSELLATION_STATE_CREATE_INFO};
    ts.patchControlPoints = 3;
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    vp.viewportCount = 1;
    vp.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.polygonMode = VK_POLYGON_MODE_FILL;
    rs.cullMode = VK_CULL_MODE_NONE;
    rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    rs.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    ms.rasterizationSamples = d.samples;
    VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    ds.depthTestEnable = VK_TRUE;
    ds.depthWriteEnable = d.depthWrite;
    ds.depthCompareOp = d.depthCompare;
    std::vector<VkPipelineColorBlendAttachmentState> blends(d.colorFormats.size());
    for (auto& b : blends) {
        if (d.blend) b = *d.blend;
        b.colorWriteMask = 0xF;
    }
    VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    cb.attachmentCount = uint32_t(blends.size());
    cb.pAttachments = blends.data();
    VkDynamicState dyn[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR, VK_DYNAMIC_STATE_CULL_MODE,
                            VK_DYNAMIC_STATE_FRONT_FACE};
    VkPipelineDynamicStateCreateInfo dy{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dy.dynamicStateCount = 4;
    dy.pDynamicStates = dyn;
    VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    ri.colorAttachmentCount = uint32_t(d.colorFormats.size());
    ri.pColorAttachmentFormats = d.colorFormats.data();
    ri.depthAttachmentFormat = d.depthFormat;

    VkGraphicsPipelineCreateInfo ci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &ri};
    ci.stageCount = uint32_t(stages.size());
    ci.pStages = stages.data();
    ci.pTessellationState = tess ? &ts : nullptr;
    ci.pVertexInputState = &vi;
    ci.pInputAssemblyState = &ia;
    ci.pViewportState = &vp;
    ci.pRasterizationState = &rs;
    ci.pMultisampleState = &ms;
    ci.pDepthStencilState = &ds;
    ci.pColorBlendState = &cb;
    ci.pDynamicState = &dy;
    ci.layout = layout();
    VkPipeline pipeline;
    VkResult r = vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &ci, nullptr, &pipeline);
    for (auto& s : stages) vkDestroyShaderModule(device_, s.module, nullptr);
    VK_CHECK(r);
    return pipeline;
}

DescriptorPool::DescriptorPool(VkDevice device, uint32_t maxSets) : device_(device) {
    VkDescriptorPoolSize sizes[] = {
        {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, maxSets * 16},
        {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, maxSets * 2},
        {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, maxSets * 8},
        {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, maxSets * 4},
    };
    VkDescriptorPoolCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    ci.maxSets = maxSets;
    ci.poolSizeCount = 4;
    ci.pPoolSizes = sizes;
    VK_CHECK(vkCreateDescriptorPool(device, &ci, nullptr, &pool_));
}

DescriptorPool::~DescriptorPool() {
    if (pool_) vkDestroyDescriptorPool(device_, pool_, nullptr);
}

DescriptorPool& DescriptorPool::operator=(DescriptorPool&& o) noexcept {
    std::swap(device_, o.device_);
    std::swap(pool_, o.pool_);
    return *this;
}

VkDescriptorSet DescriptorPool::allocate(VkDescriptorSetLayout layout) {
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    ai.descriptorPool = pool_;
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = &layout;
    VkDescriptorSet set;
    VK_CHECK(vkAllocateDescriptorSets(device_, &ai, &set));
    return set;
}

DescriptorWriter& DescriptorWriter::storage(uint32_t binding, const Buffer& b) {
    buffers_.push_back({b.handle(), 0, VK_WHOLE_SIZE});
    pending_.push_back({binding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, buffers_.size() - 1});
    return *this;
}
DescriptorWriter& DescriptorWriter::uniform(uint32_t binding, const Buffer& b) { return uniform(binding, b, 0, VK_WHOLE_SIZE); }
DescriptorWriter& DescriptorWriter::uniform(uint32_t binding, const Buffer& b, VkDeviceSize offset, VkDeviceSize range) {
    buffers_.push_back({b.handle(), offset, range});
    pending_.push_back({binding, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, buffers_.size() - 1});
    return *this;
}
DescriptorWriter& DescriptorWriter::sampled(uint32_t binding, VkImageView view, VkImageLayout layout, VkSampler sampler) {
    images_.push_back({sampler, view, layout});
    pending_.push_back({binding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, images_.size() - 1});
    return *this;
}
DescriptorWriter& DescriptorWriter::storageImage(uint32_t binding, VkImageView view) {
    images_.push_back({VK_NULL_HANDLE, view, VK_IMAGE_LAYOUT_GENERAL});
    pending_.push_back({binding, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, images_.size() - 1});
    return *this;
}

void DescriptorWriter::update(VkDevice device) {
    std::vector<VkWriteDescriptorSet> writes;
    for (auto& p : pending_) {
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstSet = set_;
        w.dstBinding = p.binding;
        w.descriptorCount = 1;
        w.descriptorType = p.type;
        if (p.type == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER || p.type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER)
            w.pBufferInfo = &buffers_[p.index];
        else
            w.pImageInfo = &images_[p.index];
        writes.push_back(w);
    }
    vkUpdateDescriptorSets(device, uint32_t(writes.size()), writes.data(), 0, nullptr);
}

void bindSets(VkCommandBuffer cmd, const Pipeline& p, std::initializer_list<VkDescriptorSet> sets) {
    vkCmdBindPipeline(cmd, p.bindPoint(), p.handle());
    vkCmdBindDescriptorSets(cmd, p.bindPoint(), p.layout(), 0, uint32_t(sets.size()), sets.begin(), 0, nullptr);
}

}  // namespace vb
