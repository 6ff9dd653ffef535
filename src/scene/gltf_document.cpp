// The glTF loader, its input: the file's bytes, the GLB container, the JSON
// pre-checks (what tinygltf would read unchecked or refuse) and tinygltf's parse.
#include "scene/gltf_loader_impl.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include <fmt/format.h>

#include "scene/gltf_schema.h"

namespace vb::gltf {

namespace {

constexpr uint64_t kMaxFileBytes = 0x7fffffffull;  // tinygltf takes an unsigned int length

// Extensions visbuf honours well enough that a file may require them.
const std::set<std::string> kSupportedRequired = {"KHR_lights_punctual", "KHR_mesh_quantization",
                                                  "KHR_materials_pbrSpecularGlossiness", "KHR_texture_transform",
                                                  "EXT_texture_webp", "KHR_draco_mesh_compression", "KHR_materials_emissive_strength"};

// Extensions that change what we read (the rest of extensionsUsed draw a warning).
const std::set<std::string> kUnderstood = {"KHR_lights_punctual", "KHR_mesh_quantization",
                                           "KHR_materials_pbrSpecularGlossiness", "KHR_texture_transform",
                                           "EXT_texture_webp", "KHR_draco_mesh_compression", "KHR_materials_emissive_strength"};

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

}  // namespace

std::vector<uint8_t> GltfLoader::readFile() {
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

void GltfLoader::parseGlbContainer(const std::vector<uint8_t>& bytes, uint32_t& length, std::string& jsonText, bool& hasBin,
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

// A property gltfTypeProblem has checked to be a non-negative integer.
std::optional<uint64_t> GltfLoader::getUint(const json& o, const char* key) {
    auto it = o.find(key);
    if (it == o.end()) return std::nullopt;
    return it->get<uint64_t>();
}

void GltfLoader::checkUri(const json& o, const std::string& who) const {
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

void GltfLoader::precheckJson(const std::string& text, bool glb, bool hasBin, uint64_t binBytes) {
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
void GltfLoader::rewriteForTinygltf(std::vector<uint8_t>& bytes, bool glb, uint32_t& glbLength, std::string& jsonText) {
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

bool GltfLoader::fileExists(const std::string& absFilename, void* user) {
    // tinygltf also looks in the current directory; only the file's folder counts.
    const auto* self = static_cast<const GltfLoader*>(user);
    std::error_code ec;
    fs::path p = fs::absolute(fs::path(absFilename), ec).lexically_normal();
    if (ec) return false;
    fs::path rel = p.lexically_relative(self->dir_);
    if (rel.empty() || *rel.begin() == "..") return false;
    return fs::is_regular_file(p, ec);
}

void GltfLoader::parseWithTinyGltf(const std::vector<uint8_t>& bytes, bool glb, uint32_t glbLength, const std::string& jsonText) {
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

}  // namespace vb::gltf
