// Set 0: the scene and frame resources every pass binds (render/gpu_scene.cpp).
#ifndef VB_COMMON_GLSL
#define VB_COMMON_GLSL
#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_buffer_reference_uvec2 : require

#include "shared/gpu_types.h"
#include "shared/id_encoding.h"
#include "shared/bindings.h"
#include "shared/scene_types.h"
#include "shared/pbr.h"

layout(set = kSetScene, binding = kBindFrame, scalar) uniform FrameBlock { FrameConstants frame; };
layout(set = kSetScene, binding = kBindInstances, scalar) readonly buffer Instances { GpuInstance instances[]; };
layout(set = kSetScene, binding = kBindMaterials, scalar) readonly buffer Materials { GpuMaterial materials[]; };
// The scene's vertices and indices: storage buffers where they fit
// maxStorageBufferRange, else through frame.vertexAddress and
// frame.indexAddress (any size); shade_record.glsl picks by a
// specialization constant. Every index was checked against its mesh's
// vertex count on the CPU.
layout(set = kSetScene, binding = kBindVertices, scalar) readonly buffer Vertices { Vertex vertices[]; };
layout(set = kSetScene, binding = kBindIndices, scalar) readonly buffer Indices { uint indices[]; };
layout(set = kSetScene, binding = kBindPositions, scalar) readonly buffer Positions { vec3 positions[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) readonly buffer VertexArray { Vertex v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) readonly buffer IndexArray { uint i[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) readonly buffer PositionArray { vec3 p[]; };
// The extra stream (frame.vertexExtraAddress), parallel to the vertices: read
// only under a material's kMapUv1 or kMapTangents, whose meshes have it.
layout(buffer_reference, scalar, buffer_reference_align = 4) readonly buffer VertexExtraArray { VertexExtra v[]; };
VertexExtra loadVertexExtra(uint vertex) { return VertexExtraArray(frame.vertexExtraAddress).v[vertex]; }
// The color stream (frame.vertexColorAddress), parallel to the vertices:
// read only for kMapVertexColors materials, whose meshes have it.
layout(buffer_reference, scalar, buffer_reference_align = 4) readonly buffer VertexColorArray { vec4 c[]; };
vec4 loadVertexColor(uint vertex) { return VertexColorArray(frame.vertexColorAddress).c[vertex]; }
layout(set = kSetScene, binding = kBindLights, scalar) readonly buffer Lights { GpuLight lights[]; };
layout(set = kSetScene, binding = kBindLightBlock, scalar) uniform LightBlock { GpuLight lightBlock[kMaxLights]; };
layout(constant_id = kSpecLightBlock) const bool kLightBlock = false;
// Light `i` of the scene, for the light loops.
GpuLight sceneLight(uint i) {
    if (kLightBlock) return lightBlock[i];
    return lights[i];
}

// Storage buffers, or device addresses for geometry past
// maxStorageBufferRange (slower loads on some devices, llvmpipe among them,
// so only where needed).
layout(constant_id = kSpecGeometryByAddress) const bool GEOMETRY_BY_ADDRESS = false;
uint sceneIndex(uint i) {
    if (GEOMETRY_BY_ADDRESS) return IndexArray(frame.indexAddress).i[i];
    return indices[i];
}
Vertex sceneVertex(uint i) {
    if (GEOMETRY_BY_ADDRESS) return VertexArray(frame.vertexAddress).v[i];
    return vertices[i];
}
// Vertex i's position alone, from the compact stream (kBindPositions).
vec3 scenePosition(uint i) {
    if (GEOMETRY_BY_ADDRESS) return PositionArray(frame.positionAddress).p[i];
    return positions[i];
}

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
