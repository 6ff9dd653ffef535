// Every struct shared by the host and the shaders, defined once. Scalar block
// layout on the GPU (GL_EXT_scalar_block_layout); sizes pinned on the host.
#ifndef VB_GPU_TYPES_H
#define VB_GPU_TYPES_H
#include "prelude.h"

VB_NAMESPACE_BEGIN

// Paper §3.1/§3.2: 16x8 pixel tiles for worklists, light lists and lighting.
VB_CONST uint kTileWidth = 16u;
VB_CONST uint kTileHeight = 8u;
VB_CONST uint kTilePixels = kTileWidth * kTileHeight;
VB_CONST uint kMaxSamples = 8u;
VB_CONST uint kMaxLights = 1024u;       // per scene: light lists use a bitmask of this many bits
VB_CONST uint kMaxTileLights = 256u;    // per tile list; more are dropped and counted
// A tile's list: its light count, how many of them are point and spot lights,
// then the indices, ascending; scene lights are ordered point, spot,
// directional, so the list holds them in that order and each type gets its
// own loop (no per-light branch in the shading loops).
VB_CONST uint kTileLightHeader = 3u;
VB_CONST uint kTileLightStride = kMaxTileLights + kTileLightHeader;
VB_CONST uint kMaxMaterials = 1024u;    // per scene: worklist build uses a bitmask of this many bits
// The material-depth shading strategy: material m's depth, exact in D32_SFLOAT
// and below the background's 1.0 for every m < kMaxMaterials.
VB_CONST float kMaterialDepthScale = 1.0 / 2048.0;
// Tile passes run one invocation per tile, this many tiles a workgroup.
VB_CONST uint kCullTilesPerGroup = 64u;

// FrameConstants.flags
VB_CONST uint kFlagShadingStats = 1u;   // write per-pixel shading-sample counts
VB_CONST uint kFlagBarycentrics = 2u;   // write per-pixel barycentrics (1 sample per pixel)
// The device uses the standard sample locations (shared/sample_locations.h).
VB_CONST uint kFlagStandardSamples = 4u;

// One mesh vertex, as the vertex buffer holds it (scene/scene.h uses it as vb::Vertex).
struct Vertex {
    vec3 position;
    vec3 normal;
    vec2 uv;
};

// A vertex's second stream, parallel to the vertex buffer, in scenes whose
// meshes carry glTF TANGENT or TEXCOORD_1 (scene/scene.h Mesh::extras):
// read only by materials whose maps need it (kMapUv1, kMapTangents).
struct VertexExtra {
    vec4 tangent;  // object space, w = bitangent sign (glTF TANGENT); 0 where the mesh has none
    vec2 uv1;      // TEXCOORD_1
};

// Read per shading record: kept compact (100 bytes) since the shading pass
// loads one for every record.
struct GpuInstance {
    mat4x3 objectToWorld;  // columns 0-2 linear part, column 3 translation
    mat3 normalToWorld;    // inverse transpose of the linear part
    uint vertexBase;     // first vertex of the mesh in the vertex buffer
    uint indexBase;      // first index of the mesh in the index buffer
    uint triangleCount;
    uint material;
};

// An affine texture-coordinate transform (glTF KHR_texture_transform): rows
// of a 2x3 matrix applied to (u, v, 1).
struct GpuUvTransform {
    vec3 row0;
    vec3 row1;
    uint texCoord;  // 0: TEXCOORD_0, 1: TEXCOORD_1
};

// The maps a material samples beside its base color (set 2), the
// kSpecMaterialMaps specialization constant of its shaders.
VB_CONST uint kMapMetalRough = 1u;  // metallic (B) and roughness (G), linear
VB_CONST uint kMapOcclusion = 2u;   // ambient occlusion (R), linear
VB_CONST uint kMapNormal = 4u;      // tangent-space normal, linear
VB_CONST uint kMapEmissive = 8u;    // emissive color, sRGB
VB_CONST uint kMapUv1 = 16u;        // some texture reads TEXCOORD_1 (the VertexExtra stream)
VB_CONST uint kMapTangents = 32u;   // the normal map uses the mesh's TANGENT (the VertexExtra stream)
// Not a map: the material's triangles are patches (paper §5.1), tessellated
// in every raster pass and displaced by its height map (shared/patch.h).
VB_CONST uint kMapPatches = 64u;
// The base color and alpha times the mesh's glTF COLOR_0 (the vertex color
// stream, FrameConstants.vertexColorAddress).
VB_CONST uint kMapVertexColors = 128u;

struct GpuMaterial {
    vec3 diffuse;
    float exponent;
    vec3 specular;
    uint surfaceShader;
    vec4 params;
    vec2 vertexParams;
    uint vertexShader;
    uint textured;
    float opacity;
    float alphaCutoff;  // < 0: opaque (alpha testing off)
    vec3 uvRow0;        // affine uv transform, rows of a 2x3 matrix
    vec3 uvRow1;
    uint baseTexCoord;  // the base color texture's texture coordinates (0 or 1)
    vec3 emissive;      // emitted radiance, added to the ambient term
    // glTF metallic-roughness (the Pbr surface shader; diffuse is the base color factor).
    float metallic;
    float roughness;
    float occlusionStrength;
    float normalScale;
    GpuUvTransform emissiveUv;
    GpuUvTransform metalRoughUv;
    GpuUvTransform occlusionUv;
    GpuUvTransform normalUv;
    // Patches (kMapPatches, shared/patch.h): the height map's displacement
    // along the normal, in object units, and the Phong-tessellation shape.
    float displacement;
    float phongShape;
    // 1: kMapVertexColors, for the passes whose pipelines serve several
    // materials (the alpha-tested and transparent visibility passes).
    uint vertexColors;
};

// GpuLight.type (glTF KHR_lights_punctual).
VB_CONST uint kLightPoint = 0u;
VB_CONST uint kLightSpot = 1u;
VB_CONST uint kLightDirectional = 2u;

struct GpuLight {
    vec3 position;
    float radius;            // point and spot: the windowed falloff reaches zero here
    vec3 color;              // times the intensity
    float invRadiusSquared;  // 1 / radius^2, so the light loop divides once
    vec3 direction;          // spot and directional: the way the light shines (unit)
    uint type;               // kLight*
    float spotScale;         // spot: clamp(cos * scale + offset, 0, 1)^2 between the cones
    float spotOffset;
    float cosOuter;          // spot: the outer cone, for culling
    float sinOuter;
};

struct FrameConstants {
    mat4 viewProj;       // Vulkan clip space, y flipped so image row 0 is the top
    mat4 view;
    mat4 proj;
    vec3 cameraPos;
    float time;
    vec3 cameraForward;  // primary ray through NDC (x,y): forward + x*cameraRight + y*cameraDown
    float nearPlane;
    vec3 cameraRight;    // scaled by tan(fov/2)*aspect
    float farPlane;
    vec3 cameraDown;     // scaled by tan(fov/2); NDC y grows downwards in Vulkan
    float tessLevel;     // patches: the fixed tessellation level (shared/patch.h), when tessEdgePixels is 0
    vec4 clearColor;     // linear
    uint width;
    uint height;
    uint samples;
    uint tilesX;
    uint tilesY;
    uint lightCount;
    uint triBits;        // ID split (id_encoding.h)
    uint wideIds;        // the ID mode (id_encoding.h): kIdsNarrow, kIdsWide or kIdsPatch
    uint materialCount;
    uint instanceCount;
    uint flags;
    uint transparencySeed;  // stochastic transparency: this frame's coverage (stochastic_coverage.glsl)
    // Device addresses (low, high word) of the scene's Vertex[] and uint[]
    // index arrays: pointers, not storage-buffer bindings, so a scene's
    // geometry may exceed maxStorageBufferRange.
    uvec2 vertexAddress;
    uvec2 indexAddress;
    uvec2 vertexExtraAddress;  // VertexExtra[], 0 when no mesh has one
    uvec2 positionAddress;     // vec3[], the vertices' positions (kBindPositions)
    uvec2 vertexColorAddress;  // vec4[] linear RGBA (glTF COLOR_0), 0 when no mesh has colors
    float tessEdgePixels;  // patches: > 0, adaptive levels aiming at edges this many pixels long
    float tessMaxLevel;    // the device's maxTessellationGenerationLevel
};

// Push constants of one visibility-pass draw (one instance).
struct VisibilityDraw {
    mat4 objectToWorld;
    uint instance;
    uint vertexShader;
    vec2 vertexParams;
    uint material;  // read by alpha-tested draws only
};

// Push constants of one draw of the G-buffer and forward passes.
struct SurfaceDraw {
    mat4 objectToWorld;
    mat3x4 normalToWorld;  // inverse transpose, columns padded to vec4
    uint instance;
    uint material;
};

// Worklist pass (§3.2): per material, its tile count and where its tiles
// start in the packed tile list (written by the sort).
struct MaterialWork {
    uint tileCount;
    uint tileOffset;
    uint pad0;
    uint pad1;
};

struct WorklistHeader {
    uint recordCount;
    uint pad0;
    uint pad1;
    uint pad2;
};

// One indirect dispatch (VkDispatchIndirectCommand): the shading pass's per material.
struct DispatchArgs {
    uint x;
    uint y;
    uint z;
};

// One indirect draw (VkDrawIndirectCommand): the raster shading strategy's per
// material, an instance per tile of its worklist.
struct DrawArgs {
    uint vertexCount;
    uint instanceCount;
    uint firstVertex;
    uint firstInstance;
};
// A material's draw and its draw count (1 where it has tiles, else 0), read
// by vkCmdDrawIndirectCount: a material without tiles records no draw.
struct MaterialDraw {
    DrawArgs args;
    uint drawCount;
};

// The "bins" shading strategy (Nanite's shading bins): the worklist pass also
// sorts every shading record into a bin per (rank, material), rank the
// record's place among its pixel's records (0 for a pixel's first), so a
// round of per-material dispatches writes each pixel at most once.
VB_CONST uint kBinTileShift = 10u;
VB_CONST uint kBinRunBinShift = 17u;
VB_CONST uint kBinGroupSize = 64u;  // records per workgroup of the bins' shading dispatches
struct BinWork {
    uint count;   // records in the bin (worklist build)
    uint offset;  // where they start in the bin records (worklist sort)
    uint cursor;  // the scatter's next free record, from offset
    uint pad0;
};

// A record, one uint: tile << kBinTileShift | pixel within the tile << 3 |
// the first sample holding its ID.
VB_INLINE uint binRecord(uint tile, uint pixel, uint firstSample) { return (tile << kBinTileShift) | (pixel << 3u) | firstSample; }
VB_INLINE uint binRecordTile(uint record) { return record >> kBinTileShift; }
VB_INLINE uint binRecordPixel(uint record) { return (record >> 3u) & (kTilePixels - 1u); }
VB_INLINE uint binRecordSample(uint record) { return record & 7u; }
// The build stages a tile's records for the scatter as runs of consecutive
// pixels of one bin and first sample: bin << kBinRunBinShift | (pixels - 1)
// << kBinTileShift | its first record's pixel and sample (binRecordPixel and
// binRecordSample read them).
VB_INLINE uint binRun(uint bin, uint pixel, uint firstSample, uint pixels) {
    return (bin << kBinRunBinShift) | ((pixels - 1u) << kBinTileShift) | binRecord(0u, pixel, firstSample);
}
VB_INLINE uint binRunBin(uint run) { return run >> kBinRunBinShift; }
VB_INLINE uint binRunPixels(uint run) { return ((run >> kBinTileShift) & (kTilePixels - 1u)) + 1u; }

// Push constants of both worklist phases.
struct WorklistPush {
    uint recordCapacity;  // records the buffer holds; more are counted, not written
    uint maxGroupsX;      // dispatch width limit of the shading pass
};

// Push constants of one shading-pass dispatch.
struct ShadingPush {
    uint material;
    uint round;  // the bins strategy: the rank of the records this dispatch shades
};

// Order-independent transparency (render/visibility/oit_*): per pixel, a
// linked list of the transparent fragments in front of the opaque depth,
// 8 bytes of depth and ID per layer plus 8 of link, coverage and alpha.
VB_CONST uint kOitEnd = 0xFFFFFFFFu;  // a list's end, and an empty pixel's head
VB_CONST uint kOitMaxLayers = 16u;    // the nearest layers composited per pixel; those behind are dropped, counted
struct OitNode {
    float depth;  // window depth of the fragment
    uint id;      // the packed 32-bit visibility ID (id_encoding.h)
    uint next;    // the pixel's next node, always an older (smaller) index, or kOitEnd
    uint cover;   // bits 0-7: samples covered; bits 16-31: unorm16 alpha, after the resolve its weight in the pixel
};

struct OitCounters {
    uint nodes;           // fragments that asked for a node; those past the pool's capacity were dropped
    uint overflowPixels;  // pixels with more than kOitMaxLayers nodes
    uint maxLayers;       // the most nodes of one pixel
    uint layers;          // nodes in the lists, summed over the pixels
};

VB_NAMESPACE_END

#ifdef __cplusplus
static_assert(sizeof(vbgl::Vertex) == 32);
static_assert(sizeof(vbgl::VertexExtra) == 24);
static_assert(sizeof(vbgl::GpuInstance) == 100);
static_assert(sizeof(vbgl::GpuMaterial) == 252);
static_assert(sizeof(vbgl::GpuLight) == 64);
static_assert(sizeof(vbgl::FrameConstants) == 368);
static_assert(sizeof(vbgl::MaterialWork) == 16);
static_assert(sizeof(vbgl::VisibilityDraw) == 84);
static_assert(sizeof(vbgl::SurfaceDraw) == 120);
static_assert(sizeof(vbgl::DispatchArgs) == 12);
static_assert(sizeof(vbgl::DrawArgs) == 16);
static_assert(sizeof(vbgl::MaterialDraw) == 20);
static_assert(sizeof(vbgl::WorklistPush) == 8);
static_assert(sizeof(vbgl::ShadingPush) == 8);
static_assert(sizeof(vbgl::BinWork) == 16);
static_assert(sizeof(vbgl::OitNode) == 16);
static_assert(sizeof(vbgl::OitCounters) == 16);
#endif
#endif
