// The glTF loader's class, internal to the files that define it, one per
// concern: gltf_loader.cpp (the entry point and the order of work),
// gltf_document.cpp (bytes, the GLB container, JSON pre-checks, tinygltf),
// gltf_accessors.cpp (accessors, KHR_draco_mesh_compression),
// gltf_meshes.cpp, gltf_images.cpp (decoding, textures, samplers),
// gltf_materials.cpp and gltf_nodes.cpp (the node graph, instances, camera
// and lights).
#pragma once

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
// Debian's libtinygltf.so holds the implementation (built against the system
// nlohmann json and libstb): included without TINYGLTF_IMPLEMENTATION and with
// none of the TINYGLTF_NO_* switches that would change its classes' layout.
#include <tiny_gltf.h>

#include "core/error.h"
#include "scene/scene.h"

namespace vb::gltf {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr uint64_t kMaxVertices = std::numeric_limits<uint32_t>::max();

// One line: newlines and tabs become spaces (every error and warning is one line).
std::string oneLine(const std::string& s);
// A component type's size in bytes (0: not a glTF 2.0 type), an accessor type's name.
int componentBytes(int type);
const char* typeName(int type);
// One component as a double, with the glTF normalization rules (signed
// values clamp at -1 so both -128 and -127 map to -1).
double readComponent(const uint8_t* p, int type, bool normalized);
inline bool finite3(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

struct Decoded {
    std::vector<double> values;  // count * comps, tightly packed
    int comps = 0;
    uint64_t count = 0;
    double at(uint64_t i, int c) const { return values[i * uint64_t(comps) + uint64_t(c)]; }
};

class GltfLoader {
public:
    explicit GltfLoader(std::string path) : path_(std::move(path)) {}

    Scene load();

private:
    std::string path_;
    fs::path dir_;  // absolute, lexically normal
    tinygltf::Model model_;
    Scene scene_;
    std::set<std::string> warnedOnce_;
    std::map<std::pair<int, int>, int32_t> meshCache_;  // (mesh, primitive) -> scene mesh, -1 = skipped
    std::vector<Bounds> meshBounds_;
    // (glTF material, the primitive has TANGENT) -> scene material: a
    // normal-mapped material gets one variant that reads the mesh's tangents.
    // COLOR_0 likewise: a variant that multiplies the base color by it.
    std::map<std::tuple<int, bool, bool>, int32_t> materialCache_;
    std::vector<bool> meshTangents_;  // per scene mesh: its extras hold the file's TANGENT
    int32_t defaultMaterial_[2] = {-1, -1};  // without, with vertex colors
    std::map<std::tuple<int, int, bool>, int32_t> textureCache_;  // (glTF image, sampler, sRGB) -> scene texture (-1: unusable)
    uint64_t skippedPrimitives_ = 0;
    int cameraNode_ = -1;
    glm::mat4 cameraWorld_{1.0f};
    struct PendingLight {
        int light;
        glm::vec3 position;
        glm::vec3 direction;  // the node's -Z in world space
    };
    std::vector<PendingLight> pendingLights_;

    // gltf_loader.cpp
    static std::string toLower(std::string s);
    [[noreturn]] void fail(const std::string& message) const { throw Error(oneLine(path_ + ": " + message)); }
    void warn(const std::string& message) { scene_.loadWarnings.push_back(oneLine(path_ + ": " + message)); }
    void warnOnce(const std::string& key, const std::string& message);

    // gltf_document.cpp
    std::vector<uint8_t> readFile();
    void parseGlbContainer(const std::vector<uint8_t>& bytes, uint32_t& length, std::string& jsonText, bool& hasBin,
                           uint64_t& binBytes);

    // A property gltfTypeProblem has checked to be a non-negative integer.
    static std::optional<uint64_t> getUint(const json& o, const char* key);
    void checkUri(const json& o, const std::string& who) const;
    void precheckJson(const std::string& text, bool glb, bool hasBin, uint64_t binBytes);
    // What tinygltf would refuse or lose, rewritten before it parses the file
    // (in a GLB, by rewriting its JSON chunk): a Draco-compressed primitive's
    // indices accessor has no buffer view (its indices are in the compressed
    // data), which tinygltf built without Draco refuses, so such primitives
    // lose "indices"; tinygltf decodes data URIs of PNG, JPEG, BMP and GIF
    // only, so a WebP image's data URI becomes an octet-stream one, whose bytes
    // reach loadImage (which recognises WebP by its header).
    static void rewriteForTinygltf(std::vector<uint8_t>& bytes, bool glb, uint32_t& glbLength, std::string& jsonText);

    static bool fileExists(const std::string& absFilename, void* user);
    static std::string expandFilePath(const std::string& path, void*) { return path; }

    void parseWithTinyGltf(const std::vector<uint8_t>& bytes, bool glb, uint32_t glbLength, const std::string& jsonText);
    // Its image callback (gltf_images.cpp).
    static bool loadImage(tinygltf::Image* image, const int index, std::string*, std::string*, int, int,
                          const unsigned char* bytes, int size, void* user);

    // gltf_accessors.cpp
    // Start of `bytes` bytes at `offset` in buffer view `view`, checked.
    const uint8_t* viewRange(int view, uint64_t offset, uint64_t bytes, const std::string& who) const;
    const tinygltf::Accessor& accessor(int index, const std::string& role) const;
    // Every element of an accessor (sparse substitution applied) as doubles.
    Decoded readAccessor(int index) const;
    Decoded readAttribute(const tinygltf::Primitive& prim, const char* name, int type, const std::string& who,
                          uint64_t expectCount, bool& present) const;

    // A Draco-compressed primitive decoded: its attributes by glTF name (the
    // extension's unique ids) as dequantized floats, and its triangle indices.
    struct DracoPrimitive {
        std::map<std::string, Decoded> attributes;
        std::vector<uint32_t> indices;
    };

    std::optional<DracoPrimitive> decodeDraco(const tinygltf::Primitive& prim, const std::string& who) const;

    // gltf_meshes.cpp
    int32_t meshFor(int meshIndex, int primIndex);
    // COLOR_0 (glTF 2.0, "Meshes"): VEC3 or VEC4 of FLOAT, or of normalized
    // UNSIGNED_BYTE or UNSIGNED_SHORT (readComponent divides by 255 or 65535).
    Decoded vertexColors(const tinygltf::Primitive& prim, const DracoPrimitive* draco, const std::string& who,
                         uint64_t expectCount, bool& present) const;
    // Every attribute name the loader does not read draws one warning per kind.
    void warnUnreadAttributes(const tinygltf::Primitive& prim);
    int32_t convertPrimitive(int meshIndex, int primIndex);
    // A mesh keeps its extra stream (TANGENT, TEXCOORD_1) only where one of
    // its instances' materials reads it; a material reading TEXCOORD_1 on a
    // mesh without it reads TEXCOORD_0's values.
    void keepUsedExtras();

    // gltf_images.cpp
    // `srgb`: color data (base color, emissive); false for the linear maps.
    int32_t textureFor(int textureIndex, const std::string& who, bool srgb);
    // glTF sampler enums (OpenGL values) onto the texture's sampler state.
    static void applySampler(const tinygltf::Sampler& s, Texture& tex);
    static float finiteOr(float v, float fallback) { return std::isfinite(v) ? v : fallback; }

    // gltf_materials.cpp
    // KHR_texture_transform of a texture reference: uv' = T * R * S * uv, and
    // the texCoord it may override.
    static UvTransform uvTransform(const tinygltf::ExtensionMap& extensions, int& texCoord);
    // A texture reference's coordinates: TEXCOORD_0 or TEXCOORD_1.
    uint32_t texCoordSet(int texCoord);
    // A map's texture (textureFor) and its coordinates: the transform, the set it reads.
    template <class Info>  // tinygltf's TextureInfo, NormalTextureInfo, OcclusionTextureInfo
    int32_t textureRef(const Info& info, const std::string& who, bool srgb, UvTransform& uv);
    static glm::vec4 vec4Or(const std::vector<double>& v, glm::vec4 fallback);
    // `tangents`: the primitive has TANGENT, which a normal-mapped material then uses.
    // `colors`: the primitive has COLOR_0, which multiplies the base color.
    int32_t materialFor(int index, bool tangents, bool colors);


    // gltf_nodes.cpp
    glm::mat4 localMatrix(int index) const;
    // Children exist, no node is its own ancestor, and each node has at most one parent.
    std::vector<int> checkNodeGraph() const;
    void visit(int index, const glm::mat4& parentWorld, int depth);

    Bounds worldBounds() const;
    void setCamera(const Bounds& b);
    void setLights(const Bounds& b);

    // gltf_loader.cpp: everything together, in order
    Scene convert();
};

}  // namespace vb::gltf
