// Set 0: the scene and frame resources every pass binds (render/gpu_scene.cpp).
#ifndef VB_COMMON_GLSL
#define VB_COMMON_GLSL
#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require

#include "shared/gpu_types.h"
#include "shared/id_encoding.h"

struct VertexData {
    vec3 position;
    vec3 normal;
    vec2 uv;
};

layout(set = 0, binding = 0, scalar) uniform FrameBlock { FrameConstants frame; };
layout(set = 0, binding = 1, scalar) readonly buffer Instances { GpuInstance instances[]; };
layout(set = 0, binding = 2, scalar) readonly buffer Materials { GpuMaterial materials[]; };
layout(set = 0, binding = 3, scalar) readonly buffer Vertices { VertexData vertices[]; };
layout(set = 0, binding = 4, scalar) readonly buffer Indices { uint indices[]; };
layout(set = 0, binding = 5, scalar) readonly buffer Lights { GpuLight lights[]; };

// Decodes a raw visibility sample; out-of-range IDs (a corrupted buffer) are
// treated as background so no later load leaves its buffer.
uvec2 decodeSample(uvec2 raw) {
    uvec2 id = decodeVisId(raw, frame.triBits, frame.wideIds);
    if (id.x >= frame.instanceCount || id.y >= instances[id.x].triangleCount) return uvec2(kBackgroundId);
    return id;
}

// Primary ray direction (unnormalized) through a pixel position in pixels.
vec3 primaryRay(vec2 pixel) {
    vec2 ndc = pixel / vec2(frame.width, frame.height) * 2.0 - 1.0;
    return frame.cameraForward + ndc.x * frame.cameraRight + ndc.y * frame.cameraDown;
}
#endif
