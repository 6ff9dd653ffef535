// The SPIR-V files the build makes, one constant each (vb::spv::<pass>_<stage>
// [_<variant>], generated from src/shaders/shaders.cmake), so naming a shader
// the build does not make is a compile error rather than a failure at run time.
#pragma once

namespace vb {

struct ShaderName {
    const char* file;  // relative to shaderDir()
};

namespace spv {
#include "shader_names.inc"
}  // namespace spv

}  // namespace vb
