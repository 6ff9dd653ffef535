#include "gpu/shader_reflection.h"

#include <memory>

#include <fmt/format.h>
#include <spirv_cross_c.h>

#include "core/error.h"
#include "gpu/pipeline.h"

namespace vb {

namespace {

const char* typeName(VkDescriptorType t) {
    switch (t) {
        case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER: return "uniform buffer";
        case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER: return "storage buffer";
        case VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER: return "combined image sampler";
        case VK_DESCRIPTOR_TYPE_STORAGE_IMAGE: return "storage image";
        case VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE: return "sampled image";
        case VK_DESCRIPTOR_TYPE_SAMPLER: return "sampler";
        default: return "other descriptor";
    }
}

}  // namespace

ShaderInterface reflectShader(const std::string& name, const std::vector<uint32_t>& spirv) {
    spvc_context raw = nullptr;
    if (spvc_context_create(&raw) != SPVC_SUCCESS) throw Error("spirv-cross: cannot create a context", 1);
    std::unique_ptr<spvc_context_s, void (*)(spvc_context)> ctx(raw, &spvc_context_destroy);
    auto fail = [&](const char* what) {
        return Error(fmt::format("{}: {} ({})", name, what, spvc_context_get_last_error_string(ctx.get())), 1);
    };
    spvc_parsed_ir ir = nullptr;
    if (spvc_context_parse_spirv(ctx.get(), spirv.data(), spirv.size(), &ir) != SPVC_SUCCESS) throw fail("invalid SPIR-V");
    spvc_compiler compiler = nullptr;
    if (spvc_context_create_compiler(ctx.get(), SPVC_BACKEND_NONE, ir, SPVC_CAPTURE_MODE_TAKE_OWNERSHIP, &compiler) !=
        SPVC_SUCCESS)
        throw fail("cannot reflect");
    spvc_resources res = nullptr;
    if (spvc_compiler_create_shader_resources(compiler, &res) != SPVC_SUCCESS) throw fail("cannot list resources");

    ShaderInterface out;
    auto list = [&](spvc_resource_type type, auto&& each) {
        const spvc_reflected_resource* r = nullptr;
        size_t n = 0;
        spvc_resources_get_resource_list_for_type(res, type, &r, &n);
        for (size_t i = 0; i < n; ++i) each(r[i]);
    };
    const std::pair<spvc_resource_type, VkDescriptorType> descriptorTypes[] = {
        {SPVC_RESOURCE_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER},
        {SPVC_RESOURCE_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
        {SPVC_RESOURCE_TYPE_SAMPLED_IMAGE, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
        {SPVC_RESOURCE_TYPE_STORAGE_IMAGE, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
        {SPVC_RESOURCE_TYPE_SEPARATE_IMAGE, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE},
        {SPVC_RESOURCE_TYPE_SEPARATE_SAMPLERS, VK_DESCRIPTOR_TYPE_SAMPLER}};
    for (auto [rt, vt] : descriptorTypes)
        list(rt, [&](const spvc_reflected_resource& r) {
            out.bindings.push_back({spvc_compiler_get_decoration(compiler, r.id, SpvDecorationDescriptorSet),
                                    spvc_compiler_get_decoration(compiler, r.id, SpvDecorationBinding), vt, r.name});
        });
    list(SPVC_RESOURCE_TYPE_PUSH_CONSTANT, [&](const spvc_reflected_resource& r) {
        size_t size = 0;
        spvc_compiler_get_declared_struct_size(compiler, spvc_compiler_get_type_handle(compiler, r.base_type_id), &size);
        out.pushBytes = uint32_t(size);
    });
    list(SPVC_RESOURCE_TYPE_STAGE_INPUT, [&](const spvc_reflected_resource& r) {
        out.inputLocations.push_back(spvc_compiler_get_decoration(compiler, r.id, SpvDecorationLocation));
    });
    return out;
}

void checkShaderInterface(const std::string& name, const ShaderInterface& shader,
                          const std::vector<std::vector<BindingDesc>>& sets, uint32_t pushBytes,
                          const std::vector<VkVertexInputAttributeDescription>* attributes) {
    for (const auto& b : shader.bindings) {
        const BindingDesc* host = nullptr;
        if (b.set < sets.size())
            for (const BindingDesc& d : sets[b.set])
                if (d.binding == b.binding) host = &d;
        if (!host)
            throw Error(fmt::format("{}: '{}' (set {}, binding {}) is not in the pipeline layout", name, b.name, b.set,
                                    b.binding), 1);
        if (host->type != b.type)
            throw Error(fmt::format("{}: '{}' (set {}, binding {}) is a {} in the shader but a {} in the pipeline layout",
                                    name, b.name, b.set, b.binding, typeName(b.type), typeName(host->type)), 1);
    }
    if (shader.pushBytes && shader.pushBytes != pushBytes)
        throw Error(fmt::format("{}: the push-constant block is {} bytes, the pipeline layout has {}", name,
                                shader.pushBytes, pushBytes), 1);
    if (attributes)
        for (uint32_t loc : shader.inputLocations) {
            bool found = false;
            for (const auto& a : *attributes) found = found || a.location == loc;
            if (!found) throw Error(fmt::format("{}: vertex input location {} has no vertex attribute", name, loc), 1);
        }
}

}  // namespace vb
