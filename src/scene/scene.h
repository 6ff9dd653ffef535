// The scene model shared by every pipeline: meshes, instances, materials
// (a vertex shader, a surface shader and a BRDF from the shading fragments,
// plus parameters and a texture), point lights and a pinhole camera.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "shared/cluster.h"
#include "shared/gpu_types.h"
#include "shared/scene_types.h"

namespace vb {

// 32 bytes, the paper's "32-byte vertex" (§2).
using Vertex = vbgl::Vertex;  // one definition for the host and the shaders
using VertexExtra = vbgl::VertexExtra;

struct Mesh {
    std::string name;
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;  // triangle list; triangle i = indices[3i..3i+2]
    // Empty, or one per vertex: glTF TANGENT and TEXCOORD_1, for the materials that use them.
    std::vector<VertexExtra> extras;
    // Empty, or one per vertex: glTF COLOR_0 as linear RGBA (alpha 1 for
    // VEC3), for the materials with Material::vertexColors.
    std::vector<glm::vec4> colors;
    // Its triangles in runs for culling (scene/clusters.h), built at load;
    // empty for a mesh made by hand.
    std::vector<vbgl::Cluster> clusters;
    uint32_t triangleCount() const { return uint32_t(indices.size() / 3); }
};

// RGBA8 texture with its full mip chain (level 0 first), generated at load.
struct Texture {
    std::string name;
    uint32_t width = 0, height = 0;
    std::vector<std::vector<uint8_t>> mips;
    // Sampler state (glTF samplers); the default is repeat with trilinear filtering.
    enum class Wrap : uint32_t { Repeat, ClampToEdge, MirroredRepeat };
    Wrap wrapU = Wrap::Repeat, wrapV = Wrap::Repeat;
    bool magNearest = false, minNearest = false;
    bool mipNearest = false;  // nearest mip level instead of blending two
    bool useMips = true;      // false: glTF minFilter NEAREST or LINEAR, level 0 only
    // Color data (base color, emissive) is sRGB-encoded: mips are filtered in
    // linear light and the GPU samples it as _SRGB. false: linear data (normal,
    // metallic-roughness, occlusion maps), filtered and sampled as stored (_UNORM).
    bool srgb = true;
};

// Shading-fragment selectors (src/shaders/fragments), listed once in
// src/shaders/shared/scene_types.h for the host and the shaders.
#define VB_ENUM_ENTRY(name, value, what) name = value,
enum class VertexShader : uint32_t { VB_VERTEX_SHADERS(VB_ENUM_ENTRY) };
enum class SurfaceShader : uint32_t { VB_SURFACE_SHADERS(VB_ENUM_ENTRY) Count };
#undef VB_ENUM_ENTRY
enum class Brdf : uint32_t { BlinnPhong = 0 };

// Affine texture-coordinate transform (glTF KHR_texture_transform): rows of a
// 2x3 matrix applied to (u, v, 1).
struct UvTransform {
    glm::vec3 row0{1, 0, 0}, row1{0, 1, 0};
    uint32_t texCoord = 0;  // which texture coordinates: 0 Vertex::uv, 1 VertexExtra::uv1
};

struct Material {
    std::string name;
    VertexShader vertex = VertexShader::Static;
    SurfaceShader surface = SurfaceShader::Constant;
    Brdf brdf = Brdf::BlinnPhong;
    glm::vec3 diffuse{0.8f};
    glm::vec3 specular{0.04f};
    float exponent = 32.0f;     // Blinn-Phong exponent
    glm::vec4 params{1.0f};     // surface-shader parameters (see SurfaceShader)
    glm::vec2 vertexParams{0};  // foliage: amplitude, frequency
    int32_t texture = -1;       // index into Scene::textures, or -1
    // Alpha testing (glTF alphaMode MASK): where opacity * texture alpha is
    // below alphaCutoff the surface is absent, in every pipeline's raster pass.
    float opacity = 1.0f;
    float alphaCutoff = -1.0f;  // < 0: opaque
    // glTF alphaMode BLEND: transparent, with opacity * texture alpha as its
    // coverage. Not in the opaque passes; every pipeline composites its
    // instances over the opaque frame, back to front (TransparentPass).
    bool blend = false;
    // Affine texture-coordinate transform (glTF KHR_texture_transform), rows of
    // a 2x3 matrix applied to (u, v, 1) before the surface shader's params.xy.
    glm::vec3 uvRow0{1, 0, 0}, uvRow1{0, 1, 0};
    uint32_t baseTexCoord = 0;  // the texture's coordinates: 0 Vertex::uv, 1 VertexExtra::uv1
    // Light the surface emits (glTF emissiveFactor x KHR_materials_emissive_strength),
    // times the emissive texture's sRGB color where there is one (untransformed uv).
    glm::vec3 emissive{0.0f};
    int32_t emissiveTexture = -1;  // index into Scene::textures, or -1
    UvTransform emissiveUv;
    // glTF metallic-roughness (SurfaceShader::Pbr, shared/pbr.h): `diffuse` is
    // the base color factor; metallic and roughness are factors on the
    // metallic-roughness map's B and G.
    float metallic = 0.0f, roughness = 1.0f;
    int32_t metalRoughTexture = -1;  // linear texture, or -1
    UvTransform metalRoughUv;
    // Ambient occlusion (R, 1 + strength * (R - 1)) on the ambient term, any surface shader.
    int32_t occlusionTexture = -1;   // linear texture, or -1
    float occlusionStrength = 1.0f;
    UvTransform occlusionUv;
    // Tangent-space normal map (linear), x and y times normalScale, any surface shader.
    int32_t normalTexture = -1;
    float normalScale = 1.0f;
    UvTransform normalUv;
    // The normal map's frame from the mesh's tangents (glTF TANGENT, in
    // Mesh::extras) instead of the one derived per pixel from uv differences.
    bool vertexTangents = false;
    // The base color times the mesh's COLOR_0 and the alpha times its alpha
    // (glTF 2.0, "Metallic-Roughness Material"), in every surface shader.
    // Its meshes must have colors; a material without it reads none.
    bool vertexColors = false;
    // Whether a texture the material samples reads TEXCOORD_1 (VertexExtra::uv1).
    bool readsTexCoord1() const {
        auto reads = [](int32_t t, uint32_t texCoord) { return t >= 0 && texCoord == 1; };
        return reads(texture, baseTexCoord) || reads(emissiveTexture, emissiveUv.texCoord) ||
               reads(metalRoughTexture, metalRoughUv.texCoord) || reads(occlusionTexture, occlusionUv.texCoord) ||
               reads(normalTexture, normalUv.texCoord);
    }
    // Whether the material reads Mesh::extras: its meshes must have them.
    bool usesVertexExtras() const { return (vertexTangents && normalTexture >= 0) || readsTexCoord1(); }
    // Single-sided surfaces (glTF doubleSided false) are back-face culled in
    // every raster pass; the procedural scenes' surfaces are two-sided.
    bool doubleSided = true;
    bool alphaMasked() const { return alphaCutoff >= 0.0f; }
    // Patches (paper §5.1; shared/patch.h): each triangle of the material's
    // meshes is a patch, its vertices the control points, tessellated in
    // every raster pass. Opaque, static, no vertex extras or colors (validateScene).
    bool patches = false;
    int32_t heightTexture = -1;  // linear; R is the height in [0, 1]; -1: none
    float displacement = 0.0f;   // object units at height 1
    float phongShape = 0.0f;     // Phong tessellation: 0 flat patches, 0.75 rounded
};

struct Instance {
    glm::mat4 transform{1.0f};  // object to world
    uint32_t mesh = 0;
    uint32_t material = 0;
};

// glTF KHR_lights_punctual: point, spot and directional lights.
enum class LightType : uint32_t { Point = vbgl::kLightPoint, Spot = vbgl::kLightSpot, Directional = vbgl::kLightDirectional };

// A scene lists its lights ordered by type, point first, then spot, then
// directional (validateScene checks): the tile light lists keep that order
// and the shading loops take each type in its own loop.
struct Light {
    glm::vec3 position{0};
    float radius = 10.0f;  // point and spot: influence ends here; light lists cull with it
    glm::vec3 color{1.0f};
    LightType type = LightType::Point;
    glm::vec3 direction{0, 0, -1};  // spot and directional: the way the light shines
    // Spot cone half-angles in radians, 0 <= inner < outer <= pi/2 (glTF defaults).
    float innerCone = 0.0f, outerCone = 0.7853982f;
};

// Pinhole camera; image row 0 is the top. Same fields as the camera JSON file.
struct Camera {
    glm::vec3 position{0, 0, 5};
    glm::vec3 target{0};
    glm::vec3 up{0, 1, 0};
    float fovYDegrees = 60.0f;
    float nearPlane = 0.1f;
    float farPlane = 1000.0f;
};

struct Scene {
    std::string name;
    std::vector<Mesh> meshes;
    std::vector<Instance> instances;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<Light> lights;
    Camera camera;
    glm::vec3 clearColor{0.02f, 0.02f, 0.03f};
    // Non-fatal problems met while loading a file (glTF: skipped primitives,
    // ignored features), one line each; empty for procedural scenes.
    std::vector<std::string> loadWarnings;
};

struct SceneStats {
    uint64_t uniqueVertices = 0;
    uint64_t uniqueTriangles = 0;
    uint64_t rasterizedTriangles = 0;
    uint64_t instances = 0;
    uint64_t transparentInstances = 0;  // of Material::blend materials
    uint64_t materials = 0;
    uint64_t textures = 0;
    uint64_t lights = 0;
    uint32_t maxMeshTriangles = 0;
    uint64_t patches = 0;        // rasterized patches (instances of patch materials)
    uint64_t controlPoints = 0;  // their control points, three a patch
    uint64_t clusters = 0;       // of the meshes (not instanced)
    uint64_t rasterizedClusters = 0;  // of every instance
};
SceneStats computeStats(const Scene& scene);

// Paper Table 1 values for the procedural scenes (nullopt for other names).
struct PaperStats {
    uint64_t uniqueVertices, uniqueTriangles, rasterizedTriangles;
    double lightsPerPixel, shadingSamplesPerCoveredPixel;
};
std::optional<PaperStats> paperStats(const std::string& sceneName);

// Checks indices, NaNs, material/mesh/texture references, mip chains and the
// camera. Throws vb::Error with one line naming the first problem.
void validateScene(const Scene& scene);

// Finite values, 0 < fov < 180, 0 < near < far, position != target, up not
// parallel to the view direction. Throws vb::Error naming the problem.
void validateCamera(const Camera& camera);

// Axis-aligned box, empty until a point is added.
struct Bounds {
    glm::vec3 lo{std::numeric_limits<float>::max()};
    glm::vec3 hi{-std::numeric_limits<float>::max()};
    bool empty() const { return lo.x > hi.x; }
    void add(const glm::vec3& p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    glm::vec3 centre() const { return 0.5f * (lo + hi); }
    // The box around this (non-empty) box's eight corners under `m`.
    Bounds transformed(const glm::mat4& m) const;
};
Bounds meshBounds(const Mesh& mesh);  // of its vertex positions

// World-space position of a vertex of an instance at `time`, running the
// material's vertex shader on the CPU (same code as the GPU, foliage.h).
glm::vec3 worldPosition(const Scene& scene, const Instance& inst, const Vertex& v, float time);

// Triangles the tessellator generates for one triangle patch at these levels
// (Vulkan spec, triangle tessellation, equal spacing: levels clamped to
// [1, maxLevel] and rounded up; an inner level of 1 with an outer one above 1
// counts as 2). The count follows from the rings' vertex counts alone, so it
// holds whichever triangulation an implementation picks between two rings: a
// triangulated annulus has as many triangles as its two rings have vertices.
// The tessellation level of patches unless --tess-level names another.
inline constexpr uint32_t kDefaultTessLevel = 8;
uint64_t patchTriangleCount(float outer0, float outer1, float outer2, float inner, uint32_t maxLevel);

// Levels of a full mip chain down to 1x1: floor(log2(max(w, h))) + 1.
uint32_t mipLevelCount(uint32_t width, uint32_t height);

// Box-filtered mip chain for an RGBA8 level-0 image (fills tex.mips[1..]).
// With tex.srgb the color channels are decoded to linear, filtered and
// encoded again; alpha is always linear.
void generateMips(Texture& tex);

}  // namespace vb
