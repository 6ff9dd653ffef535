#include "scene/gltf_schema.h"

#include <cmath>
#include <vector>

#include <fmt/format.h>

namespace vb {

namespace {

using json = nlohmann::json;

enum class Kind { Any, Uint, Number, Bool, String, Object, Array };

struct Schema;
struct Field {
    const char* key;
    Kind kind;
    const Schema* object = nullptr;  // Object: its schema; Array: its items' schema (items are objects)
    Kind items = Kind::Any;          // Array: the items' kind
    size_t length = 0;               // Array: exact length, 0 = any
};
struct Schema {
    std::vector<Field> fields;
};

const char* kindName(Kind k) {
    switch (k) {
        case Kind::Uint: return "a non-negative integer";
        case Kind::Number: return "a number";
        case Kind::Bool: return "a boolean";
        case Kind::String: return "a string";
        case Kind::Object: return "an object";
        case Kind::Array: return "an array";
        default: return "anything";
    }
}

std::string typeName(const json& v) {
    if (v.is_number_integer() && v.get<int64_t>() < 0) return "a negative integer";
    if (v.is_number_float() && std::floor(v.get<double>()) != v.get<double>()) return "a fraction";
    if (v.is_null()) return "null";
    std::string t = v.type_name();
    return (t == "object" || t == "array" ? "an " : "a ") + t;
}

bool matches(const json& v, Kind k) {
    switch (k) {
        case Kind::Any: return true;
        case Kind::Uint:
            if (v.is_number_unsigned()) return true;
            return v.is_number_integer() && v.get<int64_t>() >= 0;  // 1.0 too is refused, as tinygltf does
        case Kind::Number: return v.is_number();
        case Kind::Bool: return v.is_boolean();
        case Kind::String: return v.is_string();
        case Kind::Object: return v.is_object();
        case Kind::Array: return v.is_array();
    }
    return false;
}

// The core schema, as far as visbuf reads it.
const Schema kTextureInfo{{{"index", Kind::Uint}, {"texCoord", Kind::Uint}, {"scale", Kind::Number}, {"strength", Kind::Number}}};
const Schema kPbr{{{"baseColorFactor", Kind::Array, nullptr, Kind::Number, 4},
                   {"baseColorTexture", Kind::Object, &kTextureInfo},
                   {"metallicFactor", Kind::Number},
                   {"roughnessFactor", Kind::Number},
                   {"metallicRoughnessTexture", Kind::Object, &kTextureInfo}}};
const Schema kMaterial{{{"pbrMetallicRoughness", Kind::Object, &kPbr},
                        {"normalTexture", Kind::Object, &kTextureInfo},
                        {"occlusionTexture", Kind::Object, &kTextureInfo},
                        {"emissiveTexture", Kind::Object, &kTextureInfo},
                        {"emissiveFactor", Kind::Array, nullptr, Kind::Number, 3},
                        {"alphaMode", Kind::String},
                        {"alphaCutoff", Kind::Number},
                        {"doubleSided", Kind::Bool}}};
const Schema kPrimitive{{{"attributes", Kind::Object},
                         {"indices", Kind::Uint},
                         {"material", Kind::Uint},
                         {"mode", Kind::Uint},
                         {"targets", Kind::Array, nullptr, Kind::Object}}};
const Schema kMesh{{{"primitives", Kind::Array, &kPrimitive, Kind::Object}, {"weights", Kind::Array, nullptr, Kind::Number}}};
const Schema kNode{{{"children", Kind::Array, nullptr, Kind::Uint},
                    {"mesh", Kind::Uint},
                    {"camera", Kind::Uint},
                    {"skin", Kind::Uint},
                    {"matrix", Kind::Array, nullptr, Kind::Number, 16},
                    {"translation", Kind::Array, nullptr, Kind::Number, 3},
                    {"rotation", Kind::Array, nullptr, Kind::Number, 4},
                    {"scale", Kind::Array, nullptr, Kind::Number, 3},
                    {"weights", Kind::Array, nullptr, Kind::Number}}};
const Schema kSparseIndices{{{"bufferView", Kind::Uint}, {"byteOffset", Kind::Uint}, {"componentType", Kind::Uint}}};
const Schema kSparseValues{{{"bufferView", Kind::Uint}, {"byteOffset", Kind::Uint}}};
const Schema kSparse{{{"count", Kind::Uint}, {"indices", Kind::Object, &kSparseIndices}, {"values", Kind::Object, &kSparseValues}}};
const Schema kAccessor{{{"bufferView", Kind::Uint},
                        {"byteOffset", Kind::Uint},
                        {"componentType", Kind::Uint},
                        {"normalized", Kind::Bool},
                        {"count", Kind::Uint},
                        {"type", Kind::String},
                        {"max", Kind::Array, nullptr, Kind::Number},
                        {"min", Kind::Array, nullptr, Kind::Number},
                        {"sparse", Kind::Object, &kSparse}}};
const Schema kBufferView{{{"buffer", Kind::Uint},
                          {"byteOffset", Kind::Uint},
                          {"byteLength", Kind::Uint},
                          {"byteStride", Kind::Uint},
                          {"target", Kind::Uint}}};
const Schema kBuffer{{{"uri", Kind::String}, {"byteLength", Kind::Uint}}};
const Schema kImage{{{"uri", Kind::String}, {"mimeType", Kind::String}, {"bufferView", Kind::Uint}}};
const Schema kTexture{{{"sampler", Kind::Uint}, {"source", Kind::Uint}}};
const Schema kSampler{{{"magFilter", Kind::Uint}, {"minFilter", Kind::Uint}, {"wrapS", Kind::Uint}, {"wrapT", Kind::Uint}}};
const Schema kPerspective{{{"aspectRatio", Kind::Number}, {"yfov", Kind::Number}, {"zfar", Kind::Number}, {"znear", Kind::Number}}};
const Schema kOrthographic{{{"xmag", Kind::Number}, {"ymag", Kind::Number}, {"zfar", Kind::Number}, {"znear", Kind::Number}}};
const Schema kCamera{{{"type", Kind::String}, {"perspective", Kind::Object, &kPerspective}, {"orthographic", Kind::Object, &kOrthographic}}};
const Schema kScene{{{"nodes", Kind::Array, nullptr, Kind::Uint}}};
const Schema kAsset{{{"version", Kind::String}, {"minVersion", Kind::String}, {"generator", Kind::String}, {"copyright", Kind::String}}};
const Schema kRoot{{{"asset", Kind::Object, &kAsset},
                    {"scene", Kind::Uint},
                    {"scenes", Kind::Array, &kScene, Kind::Object},
                    {"nodes", Kind::Array, &kNode, Kind::Object},
                    {"meshes", Kind::Array, &kMesh, Kind::Object},
                    {"accessors", Kind::Array, &kAccessor, Kind::Object},
                    {"bufferViews", Kind::Array, &kBufferView, Kind::Object},
                    {"buffers", Kind::Array, &kBuffer, Kind::Object},
                    {"materials", Kind::Array, &kMaterial, Kind::Object},
                    {"textures", Kind::Array, &kTexture, Kind::Object},
                    {"images", Kind::Array, &kImage, Kind::Object},
                    {"samplers", Kind::Array, &kSampler, Kind::Object},
                    {"cameras", Kind::Array, &kCamera, Kind::Object},
                    {"skins", Kind::Array, nullptr, Kind::Object},
                    {"animations", Kind::Array, nullptr, Kind::Object},
                    {"extensionsUsed", Kind::Array, nullptr, Kind::String},
                    {"extensionsRequired", Kind::Array, nullptr, Kind::String}}};

std::optional<std::string> check(const json& obj, const Schema& schema, const std::string& path) {
    auto at = [&](const std::string& key) { return path.empty() ? key : path + "." + key; };
    auto wrong = [](const std::string& where, const json& v, Kind k) {
        return fmt::format("{} must be {} (it is {})", where, kindName(k), typeName(v));
    };
    // Every glTF object: a string name, extensions an object of objects.
    if (auto n = obj.find("name"); n != obj.end() && !n->is_string()) return wrong(at("name"), *n, Kind::String);
    if (auto e = obj.find("extensions"); e != obj.end()) {
        if (!e->is_object()) return wrong(at("extensions"), *e, Kind::Object);
        for (auto it = e->begin(); it != e->end(); ++it)
            if (!it->is_object()) return wrong(at("extensions." + it.key()), *it, Kind::Object);
    }
    for (const Field& f : schema.fields) {
        auto it = obj.find(f.key);
        if (it == obj.end()) continue;
        const std::string where = at(f.key);
        if (!matches(*it, f.kind)) return wrong(where, *it, f.kind);
        if (f.kind == Kind::Object && f.object)
            if (auto p = check(*it, *f.object, where)) return p;
        if (f.kind != Kind::Array) continue;
        if (f.length && it->size() != f.length)
            return fmt::format("{} must hold {} values (it holds {})", where, f.length, it->size());
        for (size_t i = 0; i < it->size(); ++i) {
            const json& item = (*it)[i];
            std::string itemAt = fmt::format("{}[{}]", where, i);
            if (!matches(item, f.items)) return wrong(itemAt, item, f.items);
            if (f.object)
                if (auto p = check(item, *f.object, itemAt)) return p;
        }
    }
    return std::nullopt;
}

}  // namespace

std::optional<std::string> gltfTypeProblem(const json& root) {
    if (!root.is_object()) return std::string("the top level must be an object");
    return check(root, kRoot, "");
}

}  // namespace vb
