// Host/GLSL prelude: lets one header declare a struct or function for both C++
// (glm) and GLSL. Structs use scalar block layout, uint32_t, explicit padding.
#ifndef VB_PRELUDE_H
#define VB_PRELUDE_H

#ifdef __cplusplus
#include <cstdint>
#include <glm/glm.hpp>
namespace vbgl {
using namespace glm;
using uint = uint32_t;
}  // namespace vbgl
#define VB_NAMESPACE_BEGIN namespace vbgl {
#define VB_NAMESPACE_END }
#define VB_INLINE inline
#define VB_CONST constexpr
#else
#define VB_NAMESPACE_BEGIN
#define VB_NAMESPACE_END
#define VB_INLINE
#define VB_CONST const
#endif

#endif
