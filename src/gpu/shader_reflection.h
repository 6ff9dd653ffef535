// Reads a shader's interface from its SPIR-V (spirv-cross reflection) and
// checks it against the pipeline layout built on the host, so a binding, a
// descriptor type, a push-constant block or a vertex input that disagrees
// with shared/bindings.h or shared/gpu_types.h is an error when the pipeline
// is made, never a silently wrong binding.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace vb {

struct ShaderInterface {
    struct Binding {
        uint32_t set, binding;
        VkDescriptorType type;
        std::string name;
    };
    std::vector<Binding> bindings;
    uint32_t pushBytes = 0;                  // 0: no push-constant block
    std::vector<uint32_t> inputLocations;    // vertex stage inputs
};

ShaderInterface reflectShader(const std::string& name, const std::vector<uint32_t>& spirv);

struct BindingDesc;

// Throws vb::Error naming the shader and the mismatch.
void checkShaderInterface(const std::string& name, const ShaderInterface& shader,
                          const std::vector<std::vector<BindingDesc>>& sets, uint32_t pushBytes,
                          const std::vector<VkVertexInputAttributeDescription>* attributes);

}  // namespace vb
