// glTF 2.0 loader: tinygltf parses, this file checks and converts.
//
// Debian's libtinygltf.so already holds the implementation (built against the
// system nlohmann json and libstb), so tiny_gltf.h is included here without
// TINYGLTF_IMPLEMENTATION and with none of the TINYGLTF_NO_* switches that
// would change the layout of its classes. Images are decoded by our own
// callback (stb_image from libstb, always to RGBA8) so an undecodable image
// costs its texture, not the file.
//
// Order of work: read the bytes ourselves (missing / directory / empty), check
// the GLB container, parse the JSON once with nlohmann to refuse glTF 1.0,
// unsupported required extensions, URIs leaving the folder and buffer views
// outside their buffers (tinygltf itself reads image buffer views without a
// bounds check), then let tinygltf build its Model, then check every accessor
// we read before reading it.
#include "scene/gltf_loader.h"
#include "scene/gltf_schema.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <tuple>

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>
#include <stb_image.h>
#include <tiny_gltf.h>
#include <draco/compression/decode.h>
#include <webp/decode.h>

#include "core/error.h"
#include "shared/pbr.h"

namespace vb {

namespace fs = std::filesystem;

bool isGltfPath(const std::string& path) {
    std::string lower = path;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    auto endsWith = [&](const std::string& suffix) {
        return lower.size() >= suffix.size() && lower.compare(lower.size() - suffix.size(), suffix.size(), suffix) == 0;
    };
    return endsWith(".gltf") || endsWith(".glb");
}

namespace {

using json = nlohmann::json;

constexpr uint64_t kMaxFileBytes = 0x7fffffffull;  // tinygltf takes an unsigned int length
constexpr int kMaxNodeDepth = 512;
constexpr size_t kMaxInstances = size_t(1) << 22;
constexpr uint64_t kMaxVertices = std::numeric_limits<uint32_t>::max();
constexpr uint64_t kMaxDatalessElements = uint64_t(1) << 24;  // all-zero / sparse-only accessors

// Extensions visbuf honours well enough that a file may require them.
const std::set<std::string> kSupportedRequired = {"KHR_lights_punctual", "KHR_mesh_quantization",
                                                  "KHR_materials_pbrSpecularGlossiness", "KHR_texture_transform",
                                                  "EXT_texture_webp", "KHR_draco_mesh_compression", "KHR_materials_emissive_strength"};
// Extensions that change what we read (the rest of extensionsUsed draw a warning).
const std::set<std::string> kUnderstood = {"KHR_lights_punctual", "KHR_mesh_quantization",
                                           "KHR_materials_pbrSpecularGlossiness", "KHR_texture_transform",
                                           "EXT_texture_webp", "KHR_draco_mesh_compression", "KHR_materials_emissive_strength"};
// Decoded images larger than this are refused (a hostile header must not
// allocate gigabytes): 16384^2 texels, as Vulkan's largest common 2D image.
constexpr uint64_t kMaxImageTexels = uint64_t(16384) * 16384;

std::string oneLine(const std::string& s) {
    std::string out;
    out.reserve(s.size());
    for (char c : s) {
        if (c == '\n' || c == '\r' || c == '\t') {
            if (!out.empty() && out.back() != ' ') out += ' ';
        } else {
            out += c;
        }
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out;
}

uint32_t read32(const uint8_t* p) { return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24; }

std::string urlDecode(const std::string& s) {
    std::string out;
    for (size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size() && std::isxdigit((unsigned char)s[i + 1]) &&
            std::isxdigit((unsigned char)s[i + 2])) {
            out += char(std::stoi(s.substr(i + 1, 2), nullptr, 16));
            i += 2;
        } else {
            out += s[i];
        }
    }
    return out;
}

int componentBytes(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_INT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;  // double (not glTF 2.0) and garbage
    }
}

const char* typeName(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return "SCALAR";
        case TINYGLTF_TYPE_VEC2: return "VEC2";
        case TINYGLTF_TYPE_VEC3: return "VEC3";
        case TINYGLTF_TYPE_VEC4: return "VEC4";
        case TINYGLTF_TYPE_MAT2: return "MAT2";
        case TINYGLTF_TYPE_MAT3: return "MAT3";
        case TINYGLTF_TYPE_MAT4: return "MAT4";
        default: return "unknown";
    }
}

// One component as a double, with the glTF normalization rules (signed
// values clamp at -1 so both -128 and -127 map to -1).
double readComponent(const uint8_t* p, int type, bool normalized) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            int8_t v;
            std::memcpy(&v, p, 1);
            return normalized ? std::max(v / 127.0, -1.0) : double(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0 : double(p[0]);
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? std::max(v / 32767.0, -1.0) : double(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? v / 65535.0 : double(v);
        }
        case TINYGLTF_COMPONENT_TYPE_INT: {
            int32_t v;
            std::memcpy(&v, p, 4);
            return normalized ? std::max(v / 2147483647.0, -1.0) : double(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            uint32_t v;
            std::memcpy(&v, p, 4);
            return normalized ? v / 4294967295.0 : double(v);
        }
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float v;
            std::memcpy(&v, p, 4);
            return double(v);
        }
        default: return 0.0;
    }
}

bool finite3(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

struct Decoded {
    std::vector<double> values;  // count * comps, tightly packed
    int comps = 0;
    uint64_t count = 0;
    double at(uint64_t i, int c) const { return values[i * uint64_t(comps) + uint64_t(c)]; }
};

class GltfLoader {
public:
    explicit GltfLoader(std::string path) : path_(std::move(path)) {}

    Scene load() {
        std::vector<uint8_t> bytes = readFile();
        bool glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
        if (!glb && toLower(fs::path(path_).extension().string()) == ".glb")
            fail("truncated or not a binary glTF file (no 'glTF' magic at the start)");
        uint32_t glbLength = 0;
        std::string jsonText;
        uint64_t binChunkBytes = 0;
        bool hasBinChunk = false;
        if (glb) {
            parseGlbContainer(bytes, glbLength, jsonText, hasBinChunk, binChunkBytes);
        } else {
            jsonText.assign(bytes.begin(), bytes.end());
        }
        precheckJson(jsonText, glb, hasBinChunk, binChunkBytes);
        rewriteForTinygltf(bytes, glb, glbLength, jsonText);
        parseWithTinyGltf(bytes, glb, glbLength, jsonText);
        return convert();
    }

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

    static std::string toLower(std::string s) {
        for (char& c : s) c = char(std::tolower((unsigned char)c));
        return s;
    }

    [[noreturn]] void fail(const std::string& message) const { throw Error(oneLine(path_ + ": " + message)); }
    void warn(const std::string& message) { scene_.loadWarnings.push_back(oneLine(path_ + ": " + message)); }
    void warnOnce(const std::string& key, const std::string& message) {
        if (warnedOnce_.insert(key).second) warn(message);
    }

    // ---- bytes and container -------------------------------------------------

    std::vector<uint8_t> readFile() {
        std::error_code ec;
        fs::file_status st = fs::status(path_, ec);
        if (ec || !fs::exists(st)) fail("file not found");
        if (fs::is_directory(st)) fail("is a directory, not a glTF file");
        if (!fs::is_regular_file(st)) fail("is not a regular file");
        uint64_t size = fs::file_size(path_, ec);
        if (ec) fail("cannot read its size: " + ec.message());
        if (size == 0) fail("is empty (0 bytes)");
        if (size > kMaxFileBytes) fail(fmt::format("is {} bytes; visbuf reads glTF files up to 2 GiB", size));
        std::ifstream in(path_, std::ios::binary);
        std::vector<uint8_t> bytes(size);
        if (!in || !in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size)))
            fail("cannot be read");
        dir_ = fs::absolute(fs::path(path_), ec).parent_path().lexically_normal();
        if (ec) fail("cannot resolve its folder: " + ec.message());
        return bytes;
    }

    void parseGlbContainer(const std::vector<uint8_t>& bytes, uint32_t& length, std::string& jsonText, bool& hasBin,
                           uint64_t& binBytes) {
        uint64_t size = bytes.size();
        if (size < 12) fail(fmt::format("truncated GLB: {} bytes is shorter than the 12-byte header", size));
        uint32_t version = read32(&bytes[4]);
        if (version == 1) fail("glTF 1.0 is not supported (binary glTF version 1)");
        if (version != 2) fail(fmt::format("GLB container version {} is not supported (expected 2)", version));
        length = read32(&bytes[8]);
        if (length > size) fail(fmt::format("truncated GLB: the header says {} bytes but the file has {}", length, size));
        if (length < 12) fail(fmt::format("GLB header length {} is shorter than the header itself", length));
        if (length < size) warn(fmt::format("ignores {} bytes after the GLB's declared length", size - length));
        uint64_t offset = 12;
        int chunk = 0;
        while (offset < length) {
            if (length - offset < 8)
                fail(fmt::format("truncated GLB: chunk {} header at byte {} is cut off", chunk, offset));
            uint64_t chunkLength = read32(&bytes[offset]);
            uint32_t type = read32(&bytes[offset + 4]);
            if (chunkLength > length - offset - 8)
                fail(fmt::format("GLB chunk {} length {} runs past the end of the file ({} bytes left)", chunk,
                                 chunkLength, length - offset - 8));
            const char* data = reinterpret_cast<const char*>(&bytes[offset + 8]);
            if (chunk == 0) {
                if (type != 0x4E4F534Au) fail("GLB's first chunk is not JSON");
                if (chunkLength == 0) fail("GLB's JSON chunk is empty");
                jsonText.assign(data, chunkLength);
            } else if (chunk == 1 && type == 0x004E4942u) {
                if (chunkLength % 4 != 0)
                    fail(fmt::format("GLB BIN chunk length {} is not a multiple of 4", chunkLength));
                hasBin = true;
                binBytes = chunkLength;
            } else if (type == 0x004E4942u) {
                fail("GLB has a BIN chunk that is not the second chunk");
            }  // other chunk types are ignored, as the spec asks
            offset += 8 + chunkLength;
            ++chunk;
        }
        if (chunk == 0) fail("GLB has no JSON chunk");
    }

    // ---- JSON pre-checks -------------------------------------------------------

    // A property gltfTypeProblem has checked to be a non-negative integer.
    static std::optional<uint64_t> getUint(const json& o, const char* key) {
        auto it = o.find(key);
        if (it == o.end()) return std::nullopt;
        return it->get<uint64_t>();
    }

    void checkUri(const json& o, const std::string& who) const {
        auto it = o.find("uri");
        if (it == o.end()) return;
        std::string uri = it->get<std::string>();
        if (uri.rfind("data:", 0) == 0) return;
        std::string decoded = urlDecode(uri);
        auto escapes = [&](const char* why) {
            fail(fmt::format("{} uri '{}' escapes the file's folder ({}); only relative paths inside it and data: URIs "
                             "are allowed",
                             who, uri, why));
        };
        if (decoded.empty()) fail(who + " has an empty uri");
        if (decoded.find('\0') != std::string::npos) escapes("contains a NUL byte");
        if (decoded[0] == '/' || decoded[0] == '\\') escapes("absolute path");
        size_t colon = decoded.find(':'), slash = decoded.find_first_of("/\\");
        if (colon != std::string::npos && (slash == std::string::npos || colon < slash))
            escapes("absolute path or URL scheme");
        size_t start = 0;
        while (start <= decoded.size()) {
            size_t end = decoded.find_first_of("/\\", start);
            if (end == std::string::npos) end = decoded.size();
            if (decoded.compare(start, end - start, "..") == 0) escapes("'..'");
            start = end + 1;
        }
    }

    void precheckJson(const std::string& text, bool glb, bool hasBin, uint64_t binBytes) {
        json root;
        try {
            root = json::parse(text);
        } catch (const json::exception& e) {
            fail(std::string("invalid JSON: ") + e.what());
        }
        if (!root.is_object()) fail("top level of the JSON is not an object");
        // glTF 1.0 kept its top-level collections in objects and said 1.0 in asset.version.
        auto asset = root.find("asset");
        std::string version;
        if (asset != root.end() && asset->is_object()) {
            auto v = asset->find("version");
            if (v != asset->end() && v->is_string()) version = v->get<std::string>();
            if (v != asset->end() && v->is_number()) version = fmt::format("{}", v->get<double>());
        }
        for (const char* key : {"meshes", "nodes", "accessors", "buffers"}) {
            auto it = root.find(key);
            if (it != root.end() && it->is_object()) fail(fmt::format("glTF 1.0 is not supported ({} is an object)", key));
        }
        if (version.empty()) fail("has no asset.version; not a glTF 2.0 file");
        if (version == "1" || version.rfind("1.", 0) == 0)
            fail(fmt::format("glTF 1.0 is not supported (asset.version {})", version));
        if (version.rfind("2.", 0) != 0 && version != "2")
            fail(fmt::format("glTF version {} is not supported (visbuf reads 2.x)", version));
        if (auto mv = asset->find("minVersion"); mv != asset->end() && mv->is_string()) {
            std::string minVersion = mv->get<std::string>();
            if (minVersion.rfind("2.0", 0) != 0)
                fail(fmt::format("needs glTF {} (asset.minVersion); visbuf reads 2.0", minVersion));
        }
        // From here on every property visbuf reads has its schema type.
        if (auto problem = gltfTypeProblem(root)) fail(*problem);
        if (auto req = root.find("extensionsRequired"); req != root.end()) {
            for (const json& e : *req)
                if (!kSupportedRequired.count(e.get<std::string>()))
                    fail(fmt::format("requires extension {}, which visbuf does not support", e.get<std::string>()));
        }
        if (auto used = root.find("extensionsUsed"); used != root.end()) {
            std::string ignored;
            for (const json& e : *used)
                if (!kUnderstood.count(e.get<std::string>())) ignored += (ignored.empty() ? "" : ", ") + e.get<std::string>();
            if (!ignored.empty()) warn("ignores extensions " + ignored);
        }

        auto array = [&](const char* key) -> const json* {
            auto it = root.find(key);
            return it == root.end() ? nullptr : &*it;
        };
        std::vector<uint64_t> bufferBytes;
        if (const json* buffers = array("buffers")) {
            for (size_t i = 0; i < buffers->size(); ++i) {
                const json& b = (*buffers)[i];
                std::string who = fmt::format("buffer {}", i);
                auto len = getUint(b, "byteLength");
                if (!len) fail(who + " has no byteLength");
                if (*len == 0) fail(who + " has byteLength 0");
                checkUri(b, who);
                if (!b.contains("uri")) {
                    if (!glb) fail(who + " has no uri");
                    if (!hasBin) fail(who + " refers to the GLB's BIN chunk, but the file has none");
                    if (*len > binBytes)
                        fail(fmt::format("{} declares {} bytes but the GLB BIN chunk holds {}", who, *len, binBytes));
                }
                bufferBytes.push_back(*len);
            }
        }
        if (const json* images = array("images")) {
            for (size_t i = 0; i < images->size(); ++i)
                checkUri((*images)[i], fmt::format("image {}", i));
        }
        if (const json* views = array("bufferViews")) {
            for (size_t i = 0; i < views->size(); ++i) {
                const json& v = (*views)[i];
                std::string who = fmt::format("buffer view {}", i);
                auto buffer = getUint(v, "buffer");
                if (!buffer) fail(who + " has no buffer");
                if (*buffer >= bufferBytes.size())
                    fail(fmt::format("{} refers to buffer {}, which does not exist (the file has {})", who, *buffer,
                                     bufferBytes.size()));
                uint64_t offset = getUint(v, "byteOffset").value_or(0);
                auto length = getUint(v, "byteLength");
                if (!length) fail(who + " has no byteLength");
                if (*length == 0) fail(who + " has byteLength 0");
                uint64_t have = bufferBytes[*buffer];
                if (offset > have || *length > have - offset)
                    fail(fmt::format("{} reads past its buffer {} (bytes {}..{}, the buffer has {})", who, *buffer,
                                     offset, offset + *length, have));
                if (auto stride = getUint(v, "byteStride"); stride && (*stride < 4 || *stride > 252 || *stride % 4))
                    fail(fmt::format("{} byteStride {} is not a multiple of 4 in 4..252", who, *stride));
            }
        }
    }

    // What tinygltf would refuse or lose, rewritten before it parses the file
    // (in a GLB, by rewriting its JSON chunk): a Draco-compressed primitive's
    // indices accessor has no buffer view (its indices are in the compressed
    // data), which tinygltf built without Draco refuses, so such primitives
    // lose "indices"; tinygltf decodes data URIs of PNG, JPEG, BMP and GIF
    // only, so a WebP image's data URI becomes an octet-stream one, whose bytes
    // reach loadImage (which recognises WebP by its header).
    static void rewriteForTinygltf(std::vector<uint8_t>& bytes, bool glb, uint32_t& glbLength, std::string& jsonText) {
        json root = json::parse(jsonText, nullptr, false);
        bool changed = false;
        static const std::string kWebpUri = "data:image/webp;base64,", kOctetUri = "data:application/octet-stream;base64,";
        if (root.is_object() && root.contains("images") && root["images"].is_array())
            for (json& image : root["images"])
                if (image.is_object() && image.contains("uri") && image["uri"].is_string()) {
                    std::string uri = image["uri"].get<std::string>();
                    if (uri.rfind(kWebpUri, 0) == 0) image["uri"] = kOctetUri + uri.substr(kWebpUri.size()), changed = true;
                }
        if (root.is_object() && root.contains("meshes") && root["meshes"].is_array())
            for (json& mesh : root["meshes"])
                if (mesh.is_object() && mesh.contains("primitives") && mesh["primitives"].is_array())
                    for (json& prim : mesh["primitives"])
                        if (prim.is_object() && prim.contains("extensions") && prim["extensions"].is_object() &&
                            prim["extensions"].contains("KHR_draco_mesh_compression") && prim.contains("indices"))
                            prim.erase("indices"), changed = true;
        if (!changed) return;
        std::string text = root.dump();
        if (!glb) {
            jsonText = text;
            return;
        }
        while (text.size() % 4) text += ' ';
        uint32_t oldChunk = 0;
        std::memcpy(&oldChunk, bytes.data() + 12, 4);
        size_t restBegin = 20 + size_t(oldChunk);  // parseGlbContainer checked the chunk lies inside the file
        std::vector<uint8_t> out(bytes.begin(), bytes.begin() + 12);
        auto put32 = [&](uint32_t v) { for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i))); };
        put32(uint32_t(text.size()));
        put32(0x4E4F534Au);  // "JSON"
        out.insert(out.end(), text.begin(), text.end());
        out.insert(out.end(), bytes.begin() + std::ptrdiff_t(std::min<size_t>(restBegin, glbLength)), bytes.begin() + glbLength);
        glbLength = uint32_t(out.size());
        std::memcpy(out.data() + 8, &glbLength, 4);
        bytes = std::move(out);
        jsonText = text;
    }

    // ---- tinygltf ---------------------------------------------------------------

    static bool fileExists(const std::string& absFilename, void* user) {
        // tinygltf also looks in the current directory; only the file's folder counts.
        const auto* self = static_cast<const GltfLoader*>(user);
        std::error_code ec;
        fs::path p = fs::absolute(fs::path(absFilename), ec).lexically_normal();
        if (ec) return false;
        fs::path rel = p.lexically_relative(self->dir_);
        if (rel.empty() || *rel.begin() == "..") return false;
        return fs::is_regular_file(p, ec);
    }
    static std::string expandFilePath(const std::string& path, void*) { return path; }

    static bool loadImage(tinygltf::Image* image, const int index, std::string*, std::string*, int, int,
                          const unsigned char* bytes, int size, void* user) {
        auto* self = static_cast<GltfLoader*>(user);
        // EXT_texture_webp: libwebp; PNG and JPEG: stb_image.
        bool webp = bytes && size >= 12 && std::memcmp(bytes, "RIFF", 4) == 0 && std::memcmp(bytes + 8, "WEBP", 4) == 0;
        if (webp) {
            int w = 0, h = 0;
            uint8_t* data = nullptr;
            if (WebPGetInfo(bytes, size_t(size), &w, &h) && w > 0 && h > 0 && uint64_t(w) * uint64_t(h) <= kMaxImageTexels)
                data = WebPDecodeRGBA(bytes, size_t(size), &w, &h);
            if (!data) {
                self->warn(fmt::format("image {} '{}' could not be decoded (invalid or oversized WebP); its textures are dropped",
                                       index, image->name));
                return true;
            }
            image->width = w, image->height = h, image->component = 4, image->bits = 8;
            image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
            image->image.assign(data, data + size_t(w) * size_t(h) * 4);
            WebPFree(data);
            return true;
        }
        int w = 0, h = 0, comp = 0;
        unsigned char* data = (bytes && size > 0) ? stbi_load_from_memory(bytes, size, &w, &h, &comp, 4) : nullptr;
        if (!data || w < 1 || h < 1) {
            const char* why = stbi_failure_reason();
            if (data) stbi_image_free(data);
            self->warn(fmt::format("image {} '{}' could not be decoded ({}); its textures are dropped", index,
                                   image->name, why ? why : "no data"));
            return true;  // the file still loads, without this image
        }
        image->width = w;
        image->height = h;
        image->component = 4;
        image->bits = 8;
        image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
        image->image.assign(data, data + size_t(w) * size_t(h) * 4);
        stbi_image_free(data);
        return true;
    }

    void parseWithTinyGltf(const std::vector<uint8_t>& bytes, bool glb, uint32_t glbLength, const std::string& jsonText) {
        tinygltf::TinyGLTF ctx;
        ctx.SetImageLoader(&GltfLoader::loadImage, this);
        tinygltf::FsCallbacks callbacks{&GltfLoader::fileExists, &GltfLoader::expandFilePath, &tinygltf::ReadWholeFile,
                                        &tinygltf::WriteWholeFile, this};
        ctx.SetFsCallbacks(callbacks);
        std::string err, warnText;
        bool ok = false;
        try {
            if (glb)
                ok = ctx.LoadBinaryFromMemory(&model_, &err, &warnText, bytes.data(), glbLength, dir_.string());
            else
                ok = ctx.LoadASCIIFromString(&model_, &err, &warnText, jsonText.data(), unsigned(jsonText.size()),
                                             dir_.string());
        } catch (const std::exception& e) {
            fail(std::string("tinygltf failed: ") + e.what());
        }
        if (!ok) fail(err.empty() ? std::string("tinygltf could not parse the file") : "tinygltf: " + err);
        if (!err.empty()) warn("tinygltf: " + err);
        if (!warnText.empty()) warn("tinygltf: " + warnText);
    }

    // ---- accessors --------------------------------------------------------------

    // Start of `bytes` bytes at `offset` in buffer view `view`, checked.
    const uint8_t* viewRange(int view, uint64_t offset, uint64_t bytes, const std::string& who) const {
        if (view < 0 || size_t(view) >= model_.bufferViews.size())
            fail(fmt::format("{} refers to buffer view {}, which does not exist", who, view));
        const tinygltf::BufferView& bv = model_.bufferViews[size_t(view)];
        if (bv.buffer < 0 || size_t(bv.buffer) >= model_.buffers.size())
            fail(fmt::format("buffer view {} refers to buffer {}, which does not exist", view, bv.buffer));
        const tinygltf::Buffer& buf = model_.buffers[size_t(bv.buffer)];
        uint64_t have = buf.data.size();
        if (bv.byteOffset > have || bv.byteLength > have - bv.byteOffset)
            fail(fmt::format("buffer view {} reads past its buffer {} (bytes {}..{}, the buffer has {})", view,
                             bv.buffer, bv.byteOffset, uint64_t(bv.byteOffset) + bv.byteLength, have));
        if (offset > bv.byteLength || bytes > bv.byteLength - offset)
            fail(fmt::format("{} reads past its buffer view {} (needs {} bytes from offset {}, the view has {})", who,
                             view, bytes, offset, bv.byteLength));
        return buf.data.data() + bv.byteOffset + offset;
    }

    const tinygltf::Accessor& accessor(int index, const std::string& role) const {
        if (index < 0 || size_t(index) >= model_.accessors.size())
            fail(fmt::format("{} refers to accessor {}, which does not exist (the file has {})", role, index,
                             model_.accessors.size()));
        return model_.accessors[size_t(index)];
    }

    // Every element of an accessor (sparse substitution applied) as doubles.
    Decoded readAccessor(int index) const {
        const tinygltf::Accessor& a = model_.accessors[size_t(index)];
        std::string who = fmt::format("accessor {}", index);
        int cbytes = componentBytes(a.componentType);
        if (cbytes == 0) fail(fmt::format("{} has unsupported component type {}", who, a.componentType));
        int comps = tinygltf::GetNumComponentsInType(uint32_t(a.type));
        if (comps <= 0 || comps > 4) fail(fmt::format("{} has type {}; expected SCALAR or VEC2..VEC4", who, typeName(a.type)));
        if (uint64_t(a.count) > kMaxVertices)
            fail(fmt::format("{} count {} exceeds the 32-bit limit of {} elements", who, uint64_t(a.count), kMaxVertices));
        uint64_t count = a.count, elem = uint64_t(cbytes) * uint64_t(comps);
        // Check the whole range before allocating anything for it.
        const uint8_t* base = nullptr;
        uint64_t stride = elem;
        if (a.bufferView >= 0 && count > 0) {
            if (size_t(a.bufferView) >= model_.bufferViews.size())
                fail(fmt::format("{} refers to buffer view {}, which does not exist", who, a.bufferView));
            const tinygltf::BufferView& bv = model_.bufferViews[size_t(a.bufferView)];
            stride = bv.byteStride ? uint64_t(bv.byteStride) : elem;
            if (stride < elem)
                fail(fmt::format("{}: byte stride {} of buffer view {} is smaller than its {}-byte element", who, stride,
                                 a.bufferView, elem));
            // 64-bit: count <= 2^32 and stride <= 252, so this cannot wrap.
            uint64_t span = (count - 1) * stride + elem;
            base = viewRange(a.bufferView, a.byteOffset, span, who);
        } else if (count > kMaxDatalessElements) {
            fail(fmt::format("{} count {} is too large for an accessor without a buffer view", who, count));
        }
        Decoded d;
        d.comps = comps;
        d.count = count;
        d.values.assign(count * uint64_t(comps), 0.0);
        if (base) {
            for (uint64_t i = 0; i < count; ++i)
                for (int c = 0; c < comps; ++c)
                    d.values[i * comps + c] = readComponent(base + i * stride + uint64_t(c) * cbytes, a.componentType,
                                                            a.normalized);
        }
        if (a.sparse.isSparse) {
            int64_t n = a.sparse.count;
            if (n < 1 || uint64_t(n) > count)
                fail(fmt::format("{}: sparse count {} is outside 1..{}", who, n, count));
            int icType = a.sparse.indices.componentType;
            int ibytes = componentBytes(icType);
            if (icType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && icType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                icType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
                fail(fmt::format("{}: sparse indices have component type {}; expected an unsigned integer type", who,
                                 icType));
            if (a.sparse.indices.byteOffset < 0 || a.sparse.values.byteOffset < 0)
                fail(fmt::format("{}: sparse byteOffset is negative", who));
            const uint8_t* idx = viewRange(a.sparse.indices.bufferView, uint64_t(a.sparse.indices.byteOffset),
                                           uint64_t(n) * ibytes, who + " sparse indices");
            const uint8_t* val = viewRange(a.sparse.values.bufferView, uint64_t(a.sparse.values.byteOffset),
                                           uint64_t(n) * elem, who + " sparse values");
            for (int64_t s = 0; s < n; ++s) {
                uint64_t target = uint64_t(readComponent(idx + s * ibytes, icType, false));
                if (target >= count)
                    fail(fmt::format("{}: sparse index {} is >= the accessor count {}", who, target, count));
                for (int c = 0; c < comps; ++c)
                    d.values[target * comps + c] = readComponent(val + s * elem + uint64_t(c) * cbytes, a.componentType,
                                                                 a.normalized);
            }
        }
        return d;
    }

    Decoded readAttribute(const tinygltf::Primitive& prim, const char* name, int type, const std::string& who,
                          uint64_t expectCount, bool& present) const {
        present = false;
        auto it = prim.attributes.find(name);
        if (it == prim.attributes.end()) return {};
        std::string role = fmt::format("{} attribute {}", who, name);
        const tinygltf::Accessor& a = accessor(it->second, role);
        if (a.type != type)
            fail(fmt::format("{} (accessor {}) has type {}; expected {}", role, it->second, typeName(a.type),
                             typeName(type)));
        Decoded d = readAccessor(it->second);
        if (expectCount != UINT64_MAX && d.count != expectCount)
            fail(fmt::format("{} has {} elements but POSITION has {}", role, d.count, expectCount));
        present = true;
        return d;
    }

    // ---- KHR_draco_mesh_compression (Debian libdraco) ---------------------------------

    // A Draco-compressed primitive decoded: its attributes by glTF name (the
    // extension's unique ids) as dequantized floats, and its triangle indices.
    struct DracoPrimitive {
        std::map<std::string, Decoded> attributes;
        std::vector<uint32_t> indices;
    };

    std::optional<DracoPrimitive> decodeDraco(const tinygltf::Primitive& prim, const std::string& who) const {
        auto ext = prim.extensions.find("KHR_draco_mesh_compression");
        if (ext == prim.extensions.end()) return std::nullopt;
        const tinygltf::Value& e = ext->second;
        std::string role = who + " KHR_draco_mesh_compression";
        if (!e.IsObject() || !e.Has("bufferView") || !e.Get("bufferView").IsInt() || !e.Has("attributes") ||
            !e.Get("attributes").IsObject())
            fail(role + " needs a bufferView and an attributes object");
        int view = e.Get("bufferView").GetNumberAsInt();
        if (view < 0 || size_t(view) >= model_.bufferViews.size())
            fail(fmt::format("{} refers to buffer view {}, which does not exist", role, view));
        uint64_t length = model_.bufferViews[size_t(view)].byteLength;
        const uint8_t* bytes = viewRange(view, 0, length, role);
        draco::DecoderBuffer buffer;
        buffer.Init(reinterpret_cast<const char*>(bytes), size_t(length));
        draco::Decoder decoder;
        auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
        if (!decoded.ok()) fail(fmt::format("{}: Draco could not decode it ({})", role, decoded.status().error_msg_string()));
        std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
        if (!mesh) fail(role + ": Draco decoded no mesh");
        DracoPrimitive out;
        const uint32_t points = mesh->num_points();
        const tinygltf::Value& attrs = e.Get("attributes");
        for (const std::string& name : attrs.Keys()) {
            if (!attrs.Get(name).IsInt()) fail(fmt::format("{}: attribute {} needs an integer id", role, name));
            int id = attrs.Get(name).GetNumberAsInt();
            const draco::PointAttribute* att = id >= 0 ? mesh->GetAttributeByUniqueId(uint32_t(id)) : nullptr;
            if (!att) fail(fmt::format("{}: attribute {} (id {}) is not in the compressed data", role, name, id));
            Decoded d;
            d.comps = att->num_components();
            if (d.comps < 1 || d.comps > 4) fail(fmt::format("{}: attribute {} has {} components", role, name, d.comps));
            d.count = points;
            d.values.resize(size_t(points) * size_t(d.comps));
            float value[4];
            for (uint32_t i = 0; i < points; ++i) {
                if (!att->ConvertValue<float>(att->mapped_index(draco::PointIndex(i)), int8_t(d.comps), value))
                    fail(fmt::format("{}: attribute {} could not be read as numbers", role, name));
                for (int c = 0; c < d.comps; ++c) d.values[size_t(i) * size_t(d.comps) + size_t(c)] = value[c];
            }
            out.attributes[name] = std::move(d);
        }
        out.indices.reserve(size_t(mesh->num_faces()) * 3);
        for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f)
            for (int k = 0; k < 3; ++k) {
                uint32_t index = mesh->face(f)[k].value();
                if (index >= points) fail(fmt::format("{}: face {} has index {} past its {} points", role, f.value(), index, points));
                out.indices.push_back(index);
            }
        return out;
    }

    // ---- meshes -------------------------------------------------------------------

    int32_t meshFor(int meshIndex, int primIndex) {
        auto key = std::make_pair(meshIndex, primIndex);
        auto it = meshCache_.find(key);
        if (it != meshCache_.end()) return it->second;
        int32_t result = convertPrimitive(meshIndex, primIndex);
        meshCache_[key] = result;
        return result;
    }

    // COLOR_0 (glTF 2.0, "Meshes"): VEC3 or VEC4 of FLOAT, or of normalized
    // UNSIGNED_BYTE or UNSIGNED_SHORT (readComponent divides by 255 or 65535).
    Decoded vertexColors(const tinygltf::Primitive& prim, const DracoPrimitive* draco, const std::string& who,
                         uint64_t expectCount, bool& present) const {
        present = false;
        auto it = prim.attributes.find("COLOR_0");
        if (it == prim.attributes.end()) return {};
        std::string role = who + " attribute COLOR_0";
        if (draco) {  // Draco's decoder normalizes integer colors itself
            auto d = draco->attributes.find("COLOR_0");
            if (d == draco->attributes.end()) return {};
            if (d->second.comps != 3 && d->second.comps != 4)
                fail(fmt::format("{}: compressed COLOR_0 has {} components; expected 3 or 4", who, d->second.comps));
            present = true;
            return d->second;
        }
        const tinygltf::Accessor& a = accessor(it->second, role);
        if (a.type != TINYGLTF_TYPE_VEC3 && a.type != TINYGLTF_TYPE_VEC4)
            fail(fmt::format("{} (accessor {}) has type {}; expected VEC3 or VEC4", role, it->second, typeName(a.type)));
        bool normalizedInt = a.normalized && (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                                              a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
        if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !normalizedInt)
            fail(fmt::format("{} (accessor {}) has component type {}{}; expected FLOAT or normalized UNSIGNED_BYTE or "
                             "UNSIGNED_SHORT", role, it->second, a.componentType, a.normalized ? " (normalized)" : ""));
        Decoded d = readAccessor(it->second);
        if (d.count != expectCount)
            fail(fmt::format("{} has {} elements but POSITION has {}", role, d.count, expectCount));
        present = true;
        return d;
    }

    // Every attribute name the loader does not read draws one warning per kind.
    void warnUnreadAttributes(const tinygltf::Primitive& prim) {
        static const std::set<std::string> read = {"POSITION", "NORMAL", "TANGENT", "TEXCOORD_0", "TEXCOORD_1", "COLOR_0"};
        for (const auto& [name, accessorIndex] : prim.attributes) {
            (void)accessorIndex;
            if (read.count(name)) continue;
            if (name.rfind("TEXCOORD_", 0) == 0)
                warnOnce("attr-texcoord", "ignores TEXCOORD_2 and higher (visbuf reads TEXCOORD_0 and TEXCOORD_1)");
            else if (name.rfind("COLOR_", 0) == 0)
                warnOnce("attr-color", "ignores COLOR_1 and higher (COLOR_0 alone multiplies the base color)");
            else if (name.rfind("JOINTS_", 0) == 0 || name.rfind("WEIGHTS_", 0) == 0)
                warnOnce("skin", "ignores skins (JOINTS_n and WEIGHTS_n; skinned meshes are shown in their bind pose)");
            else
                warnOnce("attr:" + name, fmt::format("ignores vertex attribute {}", name));
        }
    }

    int32_t convertPrimitive(int meshIndex, int primIndex) {
        const tinygltf::Mesh& gm = model_.meshes[size_t(meshIndex)];
        const tinygltf::Primitive& prim = gm.primitives[size_t(primIndex)];
        std::string who = fmt::format("mesh {} '{}' primitive {}", meshIndex, gm.name, primIndex);
        int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        if (mode >= TINYGLTF_MODE_POINTS && mode <= TINYGLTF_MODE_LINE_STRIP) {
            ++skippedPrimitives_;
            return -1;
        }
        if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN)
            fail(fmt::format("{} has unknown mode {}", who, mode));
        if (!prim.targets.empty()) warnOnce("morph", "ignores morph targets (meshes are shown without them)");

        bool hasPos = false, hasNormal = false, hasUv = false;
        std::optional<DracoPrimitive> draco = decodeDraco(prim, who);
        // A compressed primitive's attributes and indices come from its Draco data, not its accessors.
        auto attribute = [&](const char* name, int comps, uint64_t expectCount, bool& present) -> Decoded {
            int type = comps == 4 ? TINYGLTF_TYPE_VEC4 : comps == 3 ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC2;
            if (!draco) return readAttribute(prim, name, type, who, expectCount, present);
            auto it = draco->attributes.find(name);
            present = it != draco->attributes.end();
            if (!present) return {};
            if (it->second.comps != comps)
                fail(fmt::format("{}: compressed {} has {} components; expected {}", who, name, it->second.comps, comps));
            return it->second;
        };
        Decoded pos = attribute("POSITION", 3, UINT64_MAX, hasPos);
        if (!hasPos) fail(who + " has no POSITION attribute");
        uint64_t n = pos.count;
        Decoded nrm = attribute("NORMAL", 3, n, hasNormal);
        Decoded uv = attribute("TEXCOORD_0", 2, n, hasUv);
        bool hasTangent = false, hasUv1 = false;
        Decoded tangent = attribute("TANGENT", 4, n, hasTangent);
        Decoded uv1 = attribute("TEXCOORD_1", 2, n, hasUv1);
        bool hasColor = false;
        Decoded color = vertexColors(prim, draco ? &*draco : nullptr, who, n, hasColor);
        warnUnreadAttributes(prim);

        Mesh mesh;
        mesh.name = (gm.name.empty() ? fmt::format("mesh{}", meshIndex) : gm.name) +
                    (gm.primitives.size() > 1 ? fmt::format("/{}", primIndex) : "");
        mesh.vertices.resize(n);
        bool normalsOk = hasNormal;
        for (uint64_t i = 0; i < n; ++i) {
            Vertex& v = mesh.vertices[i];
            v.position = glm::vec3(float(pos.at(i, 0)), float(pos.at(i, 1)), float(pos.at(i, 2)));
            if (!finite3(v.position))
                fail(fmt::format("{}: vertex {} has a non-finite position ({}, {}, {})", who, i, v.position.x,
                                 v.position.y, v.position.z));
            if (hasNormal) {
                glm::vec3 nn(float(nrm.at(i, 0)), float(nrm.at(i, 1)), float(nrm.at(i, 2)));
                float len = glm::length(nn);
                if (!finite3(nn) || !(len > 1e-20f)) normalsOk = false;
                v.normal = normalsOk ? nn / len : glm::vec3(0, 0, 1);
            } else {
                v.normal = glm::vec3(0, 0, 1);
            }
            if (hasUv) {
                v.uv = glm::vec2(float(uv.at(i, 0)), float(uv.at(i, 1)));
                if (!std::isfinite(v.uv.x) || !std::isfinite(v.uv.y))
                    fail(fmt::format("{}: vertex {} has a non-finite TEXCOORD_0", who, i));
            } else {
                v.uv = glm::vec2(0.0f);
            }
        }
        if (hasNormal && !normalsOk)
            warn(fmt::format("{} has zero-length or non-finite normals; flat normals are computed instead", who));
        // TANGENT (xyz, w = bitangent sign) and TEXCOORD_1: the extra stream,
        // kept after loading only where a material reads it (keepUsedExtras).
        if (hasTangent || hasUv1) {
            mesh.extras.resize(n);
            for (uint64_t i = 0; i < n; ++i) {
                VertexExtra& e = mesh.extras[i];
                if (hasTangent) {
                    e.tangent = glm::vec4(float(tangent.at(i, 0)), float(tangent.at(i, 1)), float(tangent.at(i, 2)),
                                          float(tangent.at(i, 3)) < 0.0f ? -1.0f : 1.0f);
                    if (!finite3(glm::vec3(e.tangent))) fail(fmt::format("{}: vertex {} has a non-finite TANGENT", who, i));
                }
                if (hasUv1) {
                    e.uv1 = glm::vec2(float(uv1.at(i, 0)), float(uv1.at(i, 1)));
                    if (!std::isfinite(e.uv1.x) || !std::isfinite(e.uv1.y))
                        fail(fmt::format("{}: vertex {} has a non-finite TEXCOORD_1", who, i));
                }
            }
        }

        // COLOR_0: linear RGBA, alpha 1 where the file gives RGB.
        if (hasColor) {
            mesh.colors.resize(n);
            for (uint64_t i = 0; i < n; ++i) {
                glm::vec4 c(float(color.at(i, 0)), float(color.at(i, 1)), float(color.at(i, 2)),
                            color.comps == 4 ? float(color.at(i, 3)) : 1.0f);
                if (!finite3(glm::vec3(c)) || !std::isfinite(c.a)) fail(fmt::format("{}: vertex {} has a non-finite COLOR_0", who, i));
                mesh.colors[i] = c;
            }
        }

        // Index stream (0..n-1 when not indexed), checked against the vertex count.
        std::vector<uint32_t> stream;
        if (draco) {
            stream = draco->indices;
        } else if (prim.indices >= 0) {
            std::string role = who + " indices";
            const tinygltf::Accessor& a = accessor(prim.indices, role);
            if (a.type != TINYGLTF_TYPE_SCALAR)
                fail(fmt::format("{} (accessor {}) have type {}; expected SCALAR", role, prim.indices, typeName(a.type)));
            if (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
                fail(fmt::format("{} (accessor {}) have component type {}; indices must be unsigned byte, short or int",
                                 role, prim.indices, a.componentType));
            if (a.normalized) fail(fmt::format("{} (accessor {}) are normalized", role, prim.indices));
            Decoded idx = readAccessor(prim.indices);
            stream.resize(idx.count);
            for (uint64_t i = 0; i < idx.count; ++i) {
                double value = idx.values[i];
                if (value >= double(n))
                    fail(fmt::format("{}: index {} (at position {}) is >= the vertex count {}", who, uint64_t(value), i,
                                     n));
                stream[i] = uint32_t(value);
            }
        } else {
            stream.resize(n);
            for (uint64_t i = 0; i < n; ++i) stream[i] = uint32_t(i);
        }

        // Triangle list (glTF 2.0 spec, "Primitive topologies").
        std::vector<uint32_t> tris;
        if (mode == TINYGLTF_MODE_TRIANGLES) {
            if (stream.size() % 3 != 0)
                warn(fmt::format("{}: {} indices is not a multiple of 3; the last {} are dropped", who, stream.size(),
                                 stream.size() % 3));
            tris.assign(stream.begin(), stream.begin() + (stream.size() / 3) * 3);
        } else {
            for (size_t i = 0; i + 2 < stream.size(); ++i) {
                uint32_t a, b, c;
                if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {  // p_i = {v_i, v_{i+(1+i%2)}, v_{i+(2-i%2)}}
                    a = stream[i];
                    b = stream[i + 1 + i % 2];
                    c = stream[i + 2 - i % 2];
                } else {  // fan: p_i = {v_{i+1}, v_{i+2}, v_0}
                    a = stream[i + 1];
                    b = stream[i + 2];
                    c = stream[0];
                }
                if (a == b || b == c || a == c) continue;  // strip-stitching degenerates
                tris.insert(tris.end(), {a, b, c});
            }
        }
        if (tris.empty()) {
            warn(who + " has no triangles; skipped");
            return -1;
        }

        if (!normalsOk) {
            // glTF: missing normals mean flat shading, so every corner gets its own vertex.
            if (tris.size() > kMaxVertices) fail(fmt::format("{}: flat shading needs more than 2^32 vertices", who));
            std::vector<Vertex> flat;
            std::vector<VertexExtra> flatExtras;
            std::vector<glm::vec4> flatColors;
            flat.reserve(tris.size());
            for (size_t t = 0; t < tris.size(); t += 3) {
                if (!mesh.extras.empty())
                    for (int k = 0; k < 3; ++k) flatExtras.push_back(mesh.extras[tris[t + size_t(k)]]);
                if (!mesh.colors.empty())
                    for (int k = 0; k < 3; ++k) flatColors.push_back(mesh.colors[tris[t + size_t(k)]]);
                Vertex v0 = mesh.vertices[tris[t]], v1 = mesh.vertices[tris[t + 1]], v2 = mesh.vertices[tris[t + 2]];
                glm::vec3 fn = glm::cross(v1.position - v0.position, v2.position - v0.position);
                float len = glm::length(fn);
                fn = (std::isfinite(len) && len > 0) ? fn / len : glm::vec3(0, 0, 1);
                v0.normal = v1.normal = v2.normal = fn;
                flat.push_back(v0);
                flat.push_back(v1);
                flat.push_back(v2);
            }
            mesh.vertices = std::move(flat);
            mesh.extras = std::move(flatExtras);
            mesh.colors = std::move(flatColors);
            for (size_t i = 0; i < tris.size(); ++i) tris[i] = uint32_t(i);
        }
        mesh.indices = std::move(tris);

        meshBounds_.push_back(meshBounds(mesh));
        meshTangents_.push_back(hasTangent);
        scene_.meshes.push_back(std::move(mesh));
        return int32_t(scene_.meshes.size() - 1);
    }

    // ---- materials and textures -----------------------------------------------

    // `srgb`: color data (base color, emissive); false for the linear maps.
    int32_t textureFor(int textureIndex, const std::string& who, bool srgb) {
        if (textureIndex < 0 || size_t(textureIndex) >= model_.textures.size())
            fail(fmt::format("{} refers to texture {}, which does not exist", who, textureIndex));
        tinygltf::Texture t = model_.textures[size_t(textureIndex)];
        // EXT_texture_webp names its WebP image in the extension (source may be a fallback or absent).
        if (auto e = t.extensions.find("EXT_texture_webp"); e != t.extensions.end() && e->second.Has("source") &&
                                                             e->second.Get("source").IsInt())
            t.source = e->second.Get("source").GetNumberAsInt();
        if (t.sampler >= int(model_.samplers.size()))
            fail(fmt::format("texture {} refers to sampler {}, which does not exist", textureIndex, t.sampler));
        if (t.source < 0) {
            warn(fmt::format("texture {} has no PNG, JPEG or WebP source (KHR_texture_basisu and other image "
                             "extensions are not supported); dropped",
                             textureIndex));
            return -1;
        }
        if (size_t(t.source) >= model_.images.size())
            fail(fmt::format("texture {} refers to image {}, which does not exist", textureIndex, t.source));
        auto cached = textureCache_.find({t.source, t.sampler, srgb});
        if (cached != textureCache_.end()) return cached->second;
        const tinygltf::Image& img = model_.images[size_t(t.source)];
        int32_t result = -1;
        if (img.image.empty() || img.width < 1 || img.height < 1 ||
            img.image.size() != size_t(img.width) * size_t(img.height) * 4) {
            warn(fmt::format("image {} '{}' has no decoded pixels (missing or undecodable file {}); materials using it "
                             "keep their base color",
                             t.source, img.name, img.uri.empty() ? "data" : "'" + img.uri + "'"));
        } else {
            Texture tex;
            tex.name = img.name.empty() ? (img.uri.empty() ? fmt::format("image{}", t.source) : img.uri) : img.name;
            tex.width = uint32_t(img.width);
            tex.height = uint32_t(img.height);
            tex.mips.push_back(img.image);
            tex.srgb = srgb;
            generateMips(tex);
            if (t.sampler >= 0) applySampler(model_.samplers[size_t(t.sampler)], tex);
            scene_.textures.push_back(std::move(tex));
            result = int32_t(scene_.textures.size() - 1);
        }
        textureCache_[{t.source, t.sampler, srgb}] = result;
        return result;
    }

    // glTF sampler enums (OpenGL values) onto the texture's sampler state.
    static void applySampler(const tinygltf::Sampler& s, Texture& tex) {
        auto wrap = [](int mode) {
            if (mode == 33071) return Texture::Wrap::ClampToEdge;
            if (mode == 33648) return Texture::Wrap::MirroredRepeat;
            return Texture::Wrap::Repeat;  // 10497 and unset
        };
        tex.wrapU = wrap(s.wrapS);
        tex.wrapV = wrap(s.wrapT);
        tex.magNearest = s.magFilter == 9728;
        switch (s.minFilter) {
            case 9728: tex.minNearest = true, tex.useMips = false; break;          // NEAREST
            case 9729: tex.useMips = false; break;                                 // LINEAR
            case 9984: tex.minNearest = true, tex.mipNearest = true; break;        // NEAREST_MIPMAP_NEAREST
            case 9985: tex.mipNearest = true; break;                               // LINEAR_MIPMAP_NEAREST
            case 9986: tex.minNearest = true; break;                               // NEAREST_MIPMAP_LINEAR
            default: break;                                                        // LINEAR_MIPMAP_LINEAR, unset
        }
    }

    static float finiteOr(float v, float fallback) { return std::isfinite(v) ? v : fallback; }

    // KHR_texture_transform of a texture reference: uv' = T * R * S * uv, and
    // the texCoord it may override.
    static UvTransform uvTransform(const tinygltf::ExtensionMap& extensions, int& texCoord) {
        UvTransform out;
        auto tt = extensions.find("KHR_texture_transform");
        if (tt == extensions.end() || !tt->second.IsObject()) return out;
        const tinygltf::Value& e = tt->second;
        auto number = [&](const tinygltf::Value& v, float fallback) {
            return v.IsNumber() ? finiteOr(float(v.GetNumberAsDouble()), fallback) : fallback;
        };
        glm::vec2 offset(0.0f), scale(1.0f);
        float rotation = e.Has("rotation") ? number(e.Get("rotation"), 0.0f) : 0.0f;
        if (e.Has("offset") && e.Get("offset").IsArray() && e.Get("offset").ArrayLen() == 2)
            offset = {number(e.Get("offset").Get(0), 0.0f), number(e.Get("offset").Get(1), 0.0f)};
        if (e.Has("scale") && e.Get("scale").IsArray() && e.Get("scale").ArrayLen() == 2)
            scale = {number(e.Get("scale").Get(0), 1.0f), number(e.Get("scale").Get(1), 1.0f)};
        if (e.Has("texCoord") && e.Get("texCoord").IsInt()) texCoord = e.Get("texCoord").GetNumberAsInt();
        // Rows (cos, sin) and (-sin, cos): the orientation the Khronos sample
        // TextureTransformTest checks (its arrows hit the green marks).
        float c = std::cos(rotation), s = std::sin(rotation);
        out.row0 = {c * scale.x, s * scale.y, offset.x};
        out.row1 = {-s * scale.x, c * scale.y, offset.y};
        return out;
    }

    // A texture reference's coordinates: TEXCOORD_0 or TEXCOORD_1.
    uint32_t texCoordSet(int texCoord) {
        if (texCoord == 0 || texCoord == 1) return uint32_t(texCoord);
        warnOnce("texcoord", "uses TEXCOORD_2 or higher for a texture; visbuf reads TEXCOORD_0 and TEXCOORD_1 (those "
                             "textures read TEXCOORD_0)");
        return 0;
    }

    static glm::vec4 vec4Or(const std::vector<double>& v, glm::vec4 fallback) {
        if (v.size() != 4) return fallback;
        return glm::vec4(float(v[0]), float(v[1]), float(v[2]), float(v[3]));
    }

    // `tangents`: the primitive has TANGENT, which a normal-mapped material then uses.
    // `colors`: the primitive has COLOR_0, which multiplies the base color.
    int32_t materialFor(int index, bool tangents, bool colors) {
        if (index < 0) {
            int32_t& defaultMaterial = defaultMaterial_[colors ? 1 : 0];
            if (defaultMaterial < 0) {
                Material m;
                m.name = colors ? "glTF default (vertex colors)" : "glTF default";
                m.vertexColors = colors;
                m.diffuse = glm::vec3(0.8f);
                m.specular = glm::vec3(0.04f);
                m.exponent = vbgl::exponentFromRoughness(0.5f);
                m.doubleSided = false;  // the glTF default material is single-sided
                scene_.materials.push_back(m);
                defaultMaterial = int32_t(scene_.materials.size() - 1);
            }
            return defaultMaterial;
        }
        if (size_t(index) >= model_.materials.size())
            fail(fmt::format("a primitive refers to material {}, which does not exist (the file has {})", index,
                             model_.materials.size()));
        tangents = tangents && model_.materials[size_t(index)].normalTexture.index >= 0;
        if (auto it = materialCache_.find({index, tangents, colors}); it != materialCache_.end()) return it->second;

        // Mapping onto the paper's Blinn-Phong material (scene.h):
        //   diffuse  = baseColor.rgb * (1 - metallic)
        //   specular = mix(0.04, baseColor.rgb, metallic)   (F0 of dielectrics / metals)
        //   exponent = clamp(2 / roughness^4 - 2, 1, 1024)  (shared/pbr.h)
        // A material with a base color or metallic-roughness map becomes
        // SurfaceShader::Pbr, which evaluates the same per texel (base color
        // sRGB, metallic B and roughness G linear, times the factors); the
        // occlusion map (R, times strength) darkens the ambient term; the normal
        // map perturbs the normal in every surface shader. Each map has its own
        // KHR_texture_transform. emissiveFactor (times KHR_materials_emissive_strength)
        // times the emissive texture is added to every pipeline's ambient term
        // (the G-buffer then grows by an emissive texel target). alphaMode MASK is
        // alpha-tested in every pipeline (opacity = base color alpha,
        // alphaCutoff); BLEND is composited over the opaque frame with that
        // opacity as its coverage. doubleSided false is back-face
        // culled in every raster pass.
        // KHR_materials_pbrSpecularGlossiness: diffuseFactor/diffuseTexture,
        // specularFactor and roughness = 1 - glossiness.
        const tinygltf::Material& gm = model_.materials[size_t(index)];
        std::string who = fmt::format("material {} '{}'", index, gm.name);
        const auto& pbr = gm.pbrMetallicRoughness;
        Material m;
        m.name = gm.name.empty() ? fmt::format("material{}", index) : gm.name;
        glm::vec4 base = glm::clamp(vec4Or(pbr.baseColorFactor, glm::vec4(1.0f)), 0.0f, 1.0f);
        float metallic = std::clamp(float(pbr.metallicFactor), 0.0f, 1.0f);
        float roughness = std::clamp(float(pbr.roughnessFactor), 0.0f, 1.0f);
        if (!std::isfinite(metallic)) metallic = 1.0f;
        if (!std::isfinite(roughness)) roughness = 1.0f;
        int baseTexture = pbr.baseColorTexture.index, baseTexCoord = pbr.baseColorTexture.texCoord;
        m.diffuse = glm::vec3(base) * (1.0f - metallic);
        m.specular = glm::mix(glm::vec3(0.04f), glm::vec3(base), metallic);
        m.exponent = vbgl::exponentFromRoughness(roughness);
        m.opacity = base.a;

        auto sg = gm.extensions.find("KHR_materials_pbrSpecularGlossiness");
        if (sg != gm.extensions.end() && sg->second.IsObject()) {
            const tinygltf::Value& e = sg->second;
            glm::vec4 diffuse(1.0f);
            if (e.Has("diffuseFactor") && e.Get("diffuseFactor").IsArray() && e.Get("diffuseFactor").ArrayLen() == 4)
                for (int c = 0; c < 4; ++c) diffuse[c] = float(e.Get("diffuseFactor").Get(c).GetNumberAsDouble());
            glm::vec3 specular(1.0f);
            if (e.Has("specularFactor") && e.Get("specularFactor").IsArray() && e.Get("specularFactor").ArrayLen() == 3)
                for (int c = 0; c < 3; ++c) specular[c] = float(e.Get("specularFactor").Get(c).GetNumberAsDouble());
            float gloss = e.Has("glossinessFactor") ? float(e.Get("glossinessFactor").GetNumberAsDouble()) : 1.0f;
            m.diffuse = glm::clamp(glm::vec3(diffuse), 0.0f, 1.0f);
            m.opacity = std::clamp(diffuse.a, 0.0f, 1.0f);
            m.specular = glm::clamp(specular, 0.0f, 1.0f);
            m.exponent = vbgl::exponentFromRoughness(std::clamp(1.0f - gloss, 0.0f, 1.0f));
            if (e.Has("diffuseTexture") && e.Get("diffuseTexture").Has("index")) {
                baseTexture = e.Get("diffuseTexture").Get("index").GetNumberAsInt();
                baseTexCoord = e.Get("diffuseTexture").Has("texCoord")
                                   ? e.Get("diffuseTexture").Get("texCoord").GetNumberAsInt()
                                   : 0;
            }
        }
        // KHR_texture_transform on the base color texture: uv' = T * R * S * uv.
        if (baseTexture >= 0) {
            UvTransform t = uvTransform(pbr.baseColorTexture.extensions, baseTexCoord);
            m.uvRow0 = t.row0;
            m.uvRow1 = t.row1;
            m.baseTexCoord = texCoordSet(baseTexCoord);
        }
        bool hasMetalRough = pbr.metallicRoughnessTexture.index >= 0 && sg == gm.extensions.end();
        if (hasMetalRough) {
            int texCoord = pbr.metallicRoughnessTexture.texCoord;
            m.metalRoughUv = uvTransform(pbr.metallicRoughnessTexture.extensions, texCoord);
            m.metalRoughUv.texCoord = texCoordSet(texCoord);
            m.metalRoughTexture = textureFor(pbr.metallicRoughnessTexture.index, who, false);
        }
        if (baseTexture >= 0) {
            int32_t tex = textureFor(baseTexture, who, true);
            if (tex >= 0) {
                m.surface = SurfaceShader::Textured;
                m.texture = tex;
                m.params = glm::vec4(1.0f);  // uv scale 1
            }
        }
        // Metallic-roughness materials with a map: base color, metallic and
        // roughness per texel (SurfaceShader::Pbr), the factors kept apart.
        if (sg == gm.extensions.end() && (m.texture >= 0 || m.metalRoughTexture >= 0)) {
            m.surface = SurfaceShader::Pbr;
            m.diffuse = glm::vec3(base);
            m.specular = glm::vec3(vbgl::kDielectricF0);  // unused by Pbr
            m.metallic = metallic;
            m.roughness = roughness;
            m.params = glm::vec4(1.0f);
        }
        if (gm.occlusionTexture.index >= 0) {
            int texCoord = gm.occlusionTexture.texCoord;
            m.occlusionUv = uvTransform(gm.occlusionTexture.extensions, texCoord);
            m.occlusionUv.texCoord = texCoordSet(texCoord);
            m.occlusionTexture = textureFor(gm.occlusionTexture.index, who, false);
            m.occlusionStrength = finiteOr(float(gm.occlusionTexture.strength), 1.0f);
            m.occlusionStrength = std::clamp(m.occlusionStrength, 0.0f, 1.0f);
        }
        if (gm.normalTexture.index >= 0) {
            int texCoord = gm.normalTexture.texCoord;
            m.normalUv = uvTransform(gm.normalTexture.extensions, texCoord);
            m.normalUv.texCoord = texCoordSet(texCoord);
            m.normalTexture = textureFor(gm.normalTexture.index, who, false);
            m.normalScale = finiteOr(float(gm.normalTexture.scale), 1.0f);
        }
        if (gm.emissiveFactor.size() == 3) {
            float strength = 1.0f;
            auto es = gm.extensions.find("KHR_materials_emissive_strength");
            if (es != gm.extensions.end() && es->second.Has("emissiveStrength") &&
                es->second.Get("emissiveStrength").IsNumber())
                strength = float(es->second.Get("emissiveStrength").GetNumberAsDouble());
            for (int c = 0; c < 3; ++c) m.emissive[c] = float(gm.emissiveFactor[size_t(c)]) * strength;
            if (!std::isfinite(strength) || strength < 0.0f || !std::isfinite(m.emissive.x + m.emissive.y + m.emissive.z) ||
                glm::any(glm::lessThan(m.emissive, glm::vec3(0.0f))))
                fail(who + ": emissiveFactor x emissiveStrength must be finite and non-negative");
        }
        // emissive = emissiveFactor x emissiveTexture (sRGB); a zero factor emits nothing.
        if (gm.emissiveTexture.index >= 0 && m.emissive != glm::vec3(0.0f)) {
            int texCoord = gm.emissiveTexture.texCoord;
            m.emissiveUv = uvTransform(gm.emissiveTexture.extensions, texCoord);
            m.emissiveUv.texCoord = texCoordSet(texCoord);
            m.emissiveTexture = textureFor(gm.emissiveTexture.index, who, true);
        }
        if (gm.alphaMode == "MASK") {
            m.alphaCutoff = std::isfinite(gm.alphaCutoff) ? std::clamp(float(gm.alphaCutoff), 0.0f, 1.0f) : 0.5f;
        } else if (gm.alphaMode == "BLEND") {
            m.blend = true;
        }
        m.doubleSided = gm.doubleSided;
        m.vertexTangents = tangents && m.normalTexture >= 0;
        m.vertexColors = colors;
        if (colors) m.name += " (vertex colors)";
        scene_.materials.push_back(m);
        return materialCache_[{index, tangents, colors}] = int32_t(scene_.materials.size() - 1);
    }

    // A mesh keeps its extra stream (TANGENT, TEXCOORD_1) only where one of
    // its instances' materials reads it; a material reading TEXCOORD_1 on a
    // mesh without it reads TEXCOORD_0's values.
    void keepUsedExtras() {
        std::vector<bool> needed(scene_.meshes.size());
        for (const Instance& inst : scene_.instances)
            if (scene_.materials[inst.material].usesVertexExtras()) needed[inst.mesh] = true;
        for (size_t i = 0; i < scene_.meshes.size(); ++i) {
            Mesh& mesh = scene_.meshes[i];
            if (!needed[i]) {
                mesh.extras.clear();
                mesh.extras.shrink_to_fit();
            } else if (mesh.extras.empty()) {
                warn(fmt::format("mesh '{}' has no TEXCOORD_1 for a material's texture; it reads TEXCOORD_0", mesh.name));
                mesh.extras.resize(mesh.vertices.size());
                for (size_t v = 0; v < mesh.vertices.size(); ++v) mesh.extras[v].uv1 = mesh.vertices[v].uv;
            }
        }
    }

    // ---- nodes ------------------------------------------------------------------

    glm::mat4 localMatrix(int index) const {
        const tinygltf::Node& n = model_.nodes[size_t(index)];
        glm::mat4 m(1.0f);
        if (!n.matrix.empty()) {
            if (n.matrix.size() != 16)
                fail(fmt::format("node {} matrix has {} numbers; expected 16", index, n.matrix.size()));
            for (int i = 0; i < 16; ++i) m[i / 4][i % 4] = float(n.matrix[size_t(i)]);  // column-major
        } else {
            if (!n.translation.empty() && n.translation.size() != 3)
                fail(fmt::format("node {} translation has {} numbers; expected 3", index, n.translation.size()));
            if (!n.rotation.empty() && n.rotation.size() != 4)
                fail(fmt::format("node {} rotation has {} numbers; expected 4", index, n.rotation.size()));
            if (!n.scale.empty() && n.scale.size() != 3)
                fail(fmt::format("node {} scale has {} numbers; expected 3", index, n.scale.size()));
            if (!n.translation.empty())
                m = glm::translate(m, glm::vec3(float(n.translation[0]), float(n.translation[1]), float(n.translation[2])));
            if (!n.rotation.empty()) {
                // glTF stores (x, y, z, w); glm::quat's constructor takes w first.
                glm::quat q(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2]));
                float len = glm::length(q);
                if (std::isfinite(len) && len > 0) m = m * glm::mat4_cast(q / len);
                else fail(fmt::format("node {} rotation is not a valid quaternion", index));
            }
            if (!n.scale.empty()) m = glm::scale(m, glm::vec3(float(n.scale[0]), float(n.scale[1]), float(n.scale[2])));
        }
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r)
                if (!std::isfinite(m[c][r])) fail(fmt::format("node {} has a non-finite transform", index));
        return m;
    }

    // Children exist, no node is its own ancestor, and each node has at most one parent.
    std::vector<int> checkNodeGraph() const {
        size_t count = model_.nodes.size();
        for (size_t i = 0; i < count; ++i)
            for (int c : model_.nodes[i].children)
                if (c < 0 || size_t(c) >= count)
                    fail(fmt::format("node {} has child {}, which does not exist (the file has {} nodes)", i, c, count));
        // Iterative depth-first search over child edges: reaching a node that
        // is still on the stack closes a cycle.
        enum : char { Unseen, OnStack, Done };
        std::vector<char> state(count, Unseen);
        std::vector<std::pair<size_t, size_t>> stack;  // (node, next child)
        for (size_t start = 0; start < count; ++start) {
            if (state[start] != Unseen) continue;
            stack.push_back({start, 0});
            state[start] = OnStack;
            while (!stack.empty()) {
                auto& [node, next] = stack.back();
                const std::vector<int>& children = model_.nodes[node].children;
                if (next == children.size()) {
                    state[node] = Done;
                    stack.pop_back();
                    continue;
                }
                size_t c = size_t(children[next++]);
                if (state[c] == OnStack)
                    fail(fmt::format("node graph has a cycle: node {} is an ancestor of itself (via node {})", c, node));
                if (state[c] == Unseen) {
                    state[c] = OnStack;
                    stack.push_back({c, 0});
                }
            }
        }
        std::vector<int> parent(count, -1);
        for (size_t i = 0; i < count; ++i) {
            for (int c : model_.nodes[i].children) {
                if (parent[size_t(c)] >= 0)
                    fail(fmt::format("node {} is a child of both node {} and node {}; node hierarchies must be trees",
                                     c, parent[size_t(c)], i));
                parent[size_t(c)] = int(i);
            }
        }
        return parent;
    }

    void visit(int index, const glm::mat4& parentWorld, int depth) {
        if (depth > kMaxNodeDepth)
            fail(fmt::format("node hierarchy is deeper than {} levels (at node {})", kMaxNodeDepth, index));
        const tinygltf::Node& n = model_.nodes[size_t(index)];
        glm::mat4 world = parentWorld * localMatrix(index);
        if (n.skin >= 0) warnOnce("skin", "ignores skins (skinned meshes are shown in their bind pose)");
        if (n.mesh >= 0) {
            if (size_t(n.mesh) >= model_.meshes.size())
                fail(fmt::format("node {} refers to mesh {}, which does not exist", index, n.mesh));
            const tinygltf::Mesh& gm = model_.meshes[size_t(n.mesh)];
            for (size_t p = 0; p < gm.primitives.size(); ++p) {
                int32_t mesh = meshFor(n.mesh, int(p));
                if (mesh < 0) continue;
                if (scene_.instances.size() >= kMaxInstances)
                    fail(fmt::format("instantiates more than {} primitives", kMaxInstances));
                Instance inst;
                inst.transform = world;
                inst.mesh = uint32_t(mesh);
                inst.material = uint32_t(materialFor(gm.primitives[p].material, meshTangents_[size_t(mesh)],
                                                     !scene_.meshes[size_t(mesh)].colors.empty()));
                scene_.instances.push_back(inst);
            }
        }
        if (n.camera >= 0) {
            if (size_t(n.camera) >= model_.cameras.size())
                fail(fmt::format("node {} refers to camera {}, which does not exist", index, n.camera));
            if (cameraNode_ < 0) {
                cameraNode_ = index;
                cameraWorld_ = world;
            }
        }
        auto light = n.extensions.find("KHR_lights_punctual");
        if (light != n.extensions.end() && light->second.Has("light")) {
            int l = light->second.Get("light").GetNumberAsInt();
            if (l < 0 || size_t(l) >= model_.lights.size())
                fail(fmt::format("node {} refers to light {}, which does not exist", index, l));
            pendingLights_.push_back({l, glm::vec3(world[3]), glm::vec3(world * glm::vec4(0, 0, -1, 0))});
        }
        for (int c : n.children) visit(c, world, depth + 1);
    }

    // ---- camera and lights ------------------------------------------------------

    Bounds worldBounds() const {
        Bounds b;
        for (const Instance& inst : scene_.instances) {
            Bounds w = meshBounds_[inst.mesh].transformed(inst.transform);
            b.add(w.lo), b.add(w.hi);
        }
        if (b.empty()) b.add(glm::vec3(0.0f));
        return b;
    }

    void setCamera(const Bounds& b) {
        glm::vec3 centre = (b.lo + b.hi) * 0.5f;
        float radius = std::max(glm::length(b.hi - b.lo) * 0.5f, 1e-3f);
        if (cameraNode_ >= 0) {
            int ci = model_.nodes[size_t(cameraNode_)].camera;
            const tinygltf::Camera& gc = model_.cameras[size_t(ci)];
            if (gc.type == "perspective") {
                Camera c;
                glm::mat3 basis(cameraWorld_);
                c.position = glm::vec3(cameraWorld_[3]);
                glm::vec3 forward = basis * glm::vec3(0, 0, -1), up = basis * glm::vec3(0, 1, 0);
                if (glm::length(forward) > 0) forward = glm::normalize(forward);
                if (glm::length(up) > 0) up = glm::normalize(up);
                c.target = c.position + forward;
                c.up = up;
                c.fovYDegrees = float(glm::degrees(gc.perspective.yfov));
                c.nearPlane = float(gc.perspective.znear);
                // zfar 0 means an infinite projection: reach past the far side of the bounds.
                float reach = glm::length(c.position - centre) + radius;
                c.farPlane = gc.perspective.zfar > 0 ? float(gc.perspective.zfar)
                                                     : std::max(2.0f * reach, c.nearPlane * 1000.0f);
                try {
                    validateCamera(c);
                } catch (const Error& e) {
                    fail(fmt::format("camera {} (node {}): {}", ci, cameraNode_, e.what()));
                }
                scene_.camera = c;
                return;
            }
            warn(fmt::format("camera {} is {}; only perspective cameras are used, the view is framed instead", ci,
                             gc.type));
        }
        // Framed: look at the centre down -Z from slightly above, far enough that
        // the bounding sphere fits in the vertical field of view.
        Camera c;
        c.fovYDegrees = 45.0f;
        float distance = radius / std::sin(glm::radians(c.fovYDegrees) * 0.5f) * 1.05f;
        c.position = centre + glm::normalize(glm::vec3(0.0f, 0.35f, 1.0f)) * distance;
        c.target = centre;
        c.up = glm::vec3(0, 1, 0);
        c.nearPlane = std::max((distance - radius) * 0.5f, radius * 1e-3f);
        c.farPlane = distance + 2.0f * radius;
        scene_.camera = c;
    }

    void setLights(const Bounds& b) {
        glm::vec3 centre = (b.lo + b.hi) * 0.5f;
        float diagonal = std::max(glm::length(b.hi - b.lo), 1e-3f);
        for (const PendingLight& p : pendingLights_) {
            const tinygltf::Light& gl = model_.lights[size_t(p.light)];
            glm::vec3 color(1.0f);
            if (gl.color.size() == 3) color = glm::vec3(float(gl.color[0]), float(gl.color[1]), float(gl.color[2]));
            // Intensity: candela for point and spot lights, lux for directional
            // ones, times the color. Point and spot lights fall off as
            // 1 / (1 + d^2) within their range (fragments/light.glsl), which is the
            // spec's inverse square beyond a metre and stays finite at the light.
            Light l;
            l.position = p.position;
            l.color = color * float(gl.intensity);
            if (gl.type == "directional" || gl.type == "spot") {
                float len = glm::length(p.direction);
                if (!(std::isfinite(len) && len > 0.0f))
                    fail(fmt::format("light {}: its node's transform gives it no direction", p.light));
                l.direction = p.direction / len;
            }
            if (gl.type == "directional") {
                l.type = LightType::Directional;
                l.radius = 1.0f;  // unused: a directional light reaches everything
                if (!finite3(l.color)) fail(fmt::format("light {} has a non-finite color or intensity", p.light));
                scene_.lights.push_back(l);
                continue;
            }
            if (gl.type == "spot") {
                l.type = LightType::Spot;
                float inner = float(gl.spot.innerConeAngle), outer = float(gl.spot.outerConeAngle);
                if (!(std::isfinite(inner) && std::isfinite(outer) && inner >= 0.0f && inner < outer && outer <= 1.5707964f))
                    fail(fmt::format("light {}: spot cone angles need 0 <= innerConeAngle < outerConeAngle <= pi/2", p.light));
                l.innerCone = inner;
                l.outerCone = outer;
            } else if (gl.type != "point") {
                fail(fmt::format("light {} has type '{}'; KHR_lights_punctual knows point, spot and directional", p.light, gl.type));
            }
            // No range means infinite: reach every point of the bounds.
            float reach = glm::length(p.position - centre) + diagonal * 0.5f;
            l.radius = gl.range > 0 ? float(gl.range) : std::max(reach * 1.1f, diagonal);
            if (!finite3(l.color) || !std::isfinite(l.radius))
                fail(fmt::format("light {} has a non-finite color, intensity or range", p.light));
            scene_.lights.push_back(l);
        }
        // Point, spot, then directional lights (scene.h), each type in file order.
        std::stable_sort(scene_.lights.begin(), scene_.lights.end(),
                         [](const Light& a, const Light& b) { return uint32_t(a.type) < uint32_t(b.type); });
        if (!scene_.lights.empty()) return;
        // None in the file: 8 lights on a sphere around the bounds, bright
        // enough through the 1/(1+d^2) falloff (fragments/light.glsl) that a
        // surface receives roughly unit irradiance.
        float radius = diagonal * 0.5f;
        float distance = radius * 1.5f;
        for (int i = 0; i < 8; ++i) {
            glm::vec3 dir((i & 1) ? 1.0f : -1.0f, (i & 2) ? 1.0f : -0.4f, (i & 4) ? 1.0f : -1.0f);
            Light l;
            l.position = centre + glm::normalize(dir) * distance;
            l.radius = distance + radius * 2.5f;
            l.color = glm::vec3(1.0f, 0.97f, 0.92f) * (0.3f * (1.0f + distance * distance));
            scene_.lights.push_back(l);
        }
    }

    // ---- all together -----------------------------------------------------------

    Scene convert() {
        scene_.name = fs::path(path_).stem().string();
        std::vector<int> parent = checkNodeGraph();
        std::vector<int> roots;
        if (!model_.scenes.empty()) {
            int s = model_.defaultScene >= 0 ? model_.defaultScene : 0;
            if (size_t(s) >= model_.scenes.size())
                fail(fmt::format("default scene {} does not exist (the file has {})", s, model_.scenes.size()));
            roots = model_.scenes[size_t(s)].nodes;
            for (int r : roots) {
                if (r < 0 || size_t(r) >= model_.nodes.size())
                    fail(fmt::format("scene {} lists node {}, which does not exist", s, r));
                if (parent[size_t(r)] >= 0)
                    fail(fmt::format("scene {} lists node {} as a root, but it is a child of node {}", s, r,
                                     parent[size_t(r)]));
            }
            std::set<int> unique(roots.begin(), roots.end());
            if (unique.size() != roots.size()) fail(fmt::format("scene {} lists a node twice", s));
            // The background `visbuf export` records (glTF has none): scene.extras.background, linear RGB.
            const tinygltf::Value& extras = model_.scenes[size_t(s)].extras;
            if (extras.IsObject() && extras.Has("background") && extras.Get("background").IsArray() &&
                extras.Get("background").ArrayLen() == 3) {
                glm::vec3 bg;
                for (int c = 0; c < 3; ++c) bg[c] = float(extras.Get("background").Get(c).GetNumberAsDouble());
                if (finite3(bg) && glm::all(glm::greaterThanEqual(bg, glm::vec3(0.0f)))) scene_.clearColor = bg;
            }
        } else {
            for (size_t i = 0; i < model_.nodes.size(); ++i)
                if (parent[i] < 0) roots.push_back(int(i));
        }
        for (int r : roots) visit(r, glm::mat4(1.0f), 0);
        if (!model_.animations.empty()) warnOnce("anim", "ignores animations (the scene is shown at rest)");
        if (skippedPrimitives_)
            warn(fmt::format("skipped {} point or line primitives (visbuf draws triangles)", skippedPrimitives_));
        if (scene_.instances.empty())
            fail(skippedPrimitives_ ? fmt::format("has no triangle meshes in its scene (only {} point or line "
                                                  "primitives, which visbuf does not draw)",
                                                  skippedPrimitives_)
                                    : std::string("has no triangle meshes in its scene"));
        keepUsedExtras();
        Bounds b = worldBounds();
        setCamera(b);
        setLights(b);
        try {
            validateScene(scene_);
        } catch (const Error& e) {
            fail(e.what());
        }
        return std::move(scene_);
    }
};

}  // namespace

Scene loadGltf(const std::string& path) {
    try {
        return GltfLoader(path).load();
    } catch (const std::bad_alloc&) {
        throw Error(oneLine(path + ": out of memory while loading"));
    }
}

}  // namespace vb
