// glTF 2.0 export (scene/gltf_export.h). The JSON is written with nlohmann,
// the images as PNG by stb_image_write, into one buffer: a .bin beside a
// .gltf, or the BIN chunk of a .glb. Each material is written as what the
// loader (scene/gltf_loader.cpp) turns back into the same Material: the
// metallic-roughness factors and maps as they are for SurfaceShader::Pbr,
// and the loader's Blinn-Phong mapping inverted for the others.
#include "scene/gltf_export.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include <fmt/format.h>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>
#include <stb/stb_image_write.h>

#include "core/error.h"
#include "shared/pbr.h"

namespace vb {

namespace {

using json = nlohmann::json;

constexpr int kFloat = 5126, kUInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

class Writer {
public:
    explicit Writer(const Scene& scene) : scene_(scene) {}

    std::vector<uint8_t> bin;
    json doc = {{"asset", {{"version", "2.0"}, {"generator", "visbuf export"}}}};
    std::set<std::string> losses;

    void write() {
        for (size_t t = 0; t < scene_.textures.size(); ++t) addTexture(scene_.textures[t]);
        for (const Material& m : scene_.materials) doc["materials"].push_back(material(m));
        json nodes = json::array();
        for (const Instance& inst : scene_.instances) {
            json node = {{"mesh", meshFor(inst.mesh, inst.material)}, {"matrix", matrix(inst.transform)}};
            nodes.push_back(addNode(node));
        }
        for (const Light& l : scene_.lights) nodes.push_back(addNode(light(l)));
        nodes.push_back(addNode(camera(scene_.camera)));
        // The background as the project's own extra (glTF has none; the loader reads it back, others ignore it).
        const glm::vec3 bg = scene_.clearColor;
        doc["scenes"] = json::array({{{"name", scene_.name}, {"nodes", nodes}, {"extras", {{"background", {bg.r, bg.g, bg.b}}}}}});
        doc["scene"] = 0;
        if (!used_.empty()) doc["extensionsUsed"] = json(std::vector<std::string>(used_.begin(), used_.end()));
    }

private:
    const Scene& scene_;
    std::map<std::pair<uint32_t, uint32_t>, int> meshes_;  // (mesh, material) -> glTF mesh
    std::set<std::string> used_;                           // extensions

    int addNode(const json& node) {
        doc["nodes"].push_back(node);
        return int(doc["nodes"].size() - 1);
    }

    // Bytes into the buffer at 4-byte alignment, as a buffer view.
    int addView(const void* data, size_t bytes, size_t stride = 0, int target = 0) {
        while (bin.size() % 4) bin.push_back(0);
        const size_t offset = bin.size();
        bin.resize(offset + bytes);
        std::memcpy(bin.data() + offset, data, bytes);
        json v = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}};
        if (stride) v["byteStride"] = stride;
        if (target) v["target"] = target;
        doc["bufferViews"].push_back(v);
        return int(doc["bufferViews"].size() - 1);
    }
    int addAccessor(int view, size_t offset, size_t count, int componentType, const char* type) {
        doc["accessors"].push_back(
            {{"bufferView", view}, {"byteOffset", offset}, {"count", count}, {"componentType", componentType}, {"type", type}});
        return int(doc["accessors"].size() - 1);
    }

    static json matrix(const glm::mat4& m) {
        json out = json::array();
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) out.push_back(m[c][r]);
        return out;
    }

    void addTexture(const Texture& t) {
        std::vector<uint8_t> png;
        auto append = [](void* ctx, void* data, int size) {
            auto* out = static_cast<std::vector<uint8_t>*>(ctx);
            out->insert(out->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + size);
        };
        if (t.mips.empty() || !stbi_write_png_to_func(append, &png, int(t.width), int(t.height), 4, t.mips[0].data(),
                                                      int(t.width * 4)))
            throw Error(fmt::format("export: texture '{}' cannot be written as PNG", t.name));
        const int view = addView(png.data(), png.size());
        doc["images"].push_back({{"name", t.name}, {"bufferView", view}, {"mimeType", "image/png"}});
        auto wrap = [](Texture::Wrap w) {
            return w == Texture::Wrap::ClampToEdge ? 33071 : w == Texture::Wrap::MirroredRepeat ? 33648 : 10497;
        };
        // glTF's filters: NEAREST 9728, LINEAR 9729, {NEAREST,LINEAR}_MIPMAP_{NEAREST,LINEAR} 9984-9987.
        const int min = !t.useMips ? (t.minNearest ? 9728 : 9729)
                                   : 9984 + (t.minNearest ? 0 : 1) + (t.mipNearest ? 0 : 2);
        doc["samplers"].push_back(
            {{"magFilter", t.magNearest ? 9728 : 9729}, {"minFilter", min}, {"wrapS", wrap(t.wrapU)}, {"wrapT", wrap(t.wrapV)}});
        const int index = int(doc["images"].size() - 1);
        doc["textures"].push_back({{"source", index}, {"sampler", index}});
    }

    // A texture reference with its coordinates and KHR_texture_transform,
    // which the loader reads back as rows (cos s.x, sin s.y, offset.x) and
    // (-sin s.x, cos s.y, offset.y).
    json textureInfo(int32_t texture, glm::vec3 row0, glm::vec3 row1, uint32_t texCoord, const std::string& who) {
        json info = {{"index", texture}};
        if (texCoord) info["texCoord"] = texCoord;
        if (row0 == glm::vec3(1, 0, 0) && row1 == glm::vec3(0, 1, 0)) return info;
        const float rotation = std::atan2(-row1.x, row0.x);
        const float c = std::cos(rotation), s = std::sin(rotation);
        const glm::vec2 scale(c * row0.x - s * row1.x, s * row0.y + c * row1.y), offset(row0.z, row1.z);
        const glm::vec3 back0(c * scale.x, s * scale.y, offset.x), back1(-s * scale.x, c * scale.y, offset.y);
        if (glm::length(back0 - row0) + glm::length(back1 - row1) > 1e-4f * (1.0f + glm::length(row0) + glm::length(row1)))
            losses.insert(who + ": a sheared texture transform (KHR_texture_transform has none), written without its shear");
        info["extensions"]["KHR_texture_transform"] = {
            {"offset", {offset.x, offset.y}}, {"scale", {scale.x, scale.y}}, {"rotation", rotation}};
        used_.insert("KHR_texture_transform");
        return info;
    }
    json textureInfo(int32_t texture, const UvTransform& t, const std::string& who) {
        return textureInfo(texture, t.row0, t.row1, t.texCoord, who);
    }

    // The loader maps (base color b, metallic m, roughness r) onto Blinn-Phong
    // as diffuse b (1 - m), specular mix(0.04, b, m), exponent from r; this
    // finds (b, m, r) back: m by bisection on the brightest specular channel.
    void metalRough(const Material& m, glm::vec3& base, float& metallic, float& roughness, const std::string& who) {
        roughness = std::clamp(std::pow(2.0f / (m.exponent + 2.0f), 0.25f), 0.0f, 1.0f);
        const float f0 = vbgl::kDielectricF0;
        int c = m.specular.g >= m.specular.r ? 1 : 0;
        if (m.specular.b > m.specular[c]) c = 2;
        const float d = m.diffuse[c], s = m.specular[c];
        auto specularAt = [&](float x) { return x >= 1.0f ? s : f0 * (1 - x) + d * x / (1 - x); };
        float lo = 0.0f, hi = 1.0f;
        if (s <= f0) hi = 0.0f;
        for (int i = 0; i < 60 && hi > 0.0f; ++i) {
            const float mid = 0.5f * (lo + hi);
            (specularAt(mid) < s ? lo : hi) = mid;
        }
        metallic = hi;
        base = metallic >= 1.0f - 1e-6f ? m.specular : m.diffuse / (1.0f - metallic);
        base = glm::clamp(base, 0.0f, 1.0f);
        const glm::vec3 diffuse = base * (1.0f - metallic), specular = glm::mix(glm::vec3(f0), base, metallic);
        if (glm::length(diffuse - m.diffuse) + glm::length(specular - m.specular) > 2e-3f ||
            std::abs(vbgl::exponentFromRoughness(roughness) - m.exponent) > 1e-2f * m.exponent)
            losses.insert(who + ": a Blinn-Phong diffuse and specular with no metallic-roughness equal, written as the nearest");
    }

    json material(const Material& m) {
        const std::string who = fmt::format("material '{}'", m.name);
        json out = {{"name", m.name}};
        glm::vec3 base = m.diffuse;
        float metallic = m.metallic, roughness = m.roughness;
        const bool pbr = m.surface == SurfaceShader::Pbr;
        if (!pbr) metalRough(m, base, metallic, roughness, who);
        if (m.surface != SurfaceShader::Pbr && m.surface != SurfaceShader::Textured && m.surface != SurfaceShader::Constant)
            losses.insert("procedural surface shaders (the paper scenes' checker, brick, ...: glTF has none), "
                          "written as their base color");
        json& p = out["pbrMetallicRoughness"];
        p["baseColorFactor"] = {base.r, base.g, base.b, m.opacity};
        p["metallicFactor"] = metallic;
        p["roughnessFactor"] = roughness;
        if (m.texture >= 0 && (pbr || m.surface == SurfaceShader::Textured))
            p["baseColorTexture"] = textureInfo(m.texture, m.uvRow0 * m.params.x, m.uvRow1 * m.params.y, m.baseTexCoord, who);
        if (pbr && m.metalRoughTexture >= 0) p["metallicRoughnessTexture"] = textureInfo(m.metalRoughTexture, m.metalRoughUv, who);
        if (m.normalTexture >= 0) {
            out["normalTexture"] = textureInfo(m.normalTexture, m.normalUv, who);
            out["normalTexture"]["scale"] = m.normalScale;
        }
        if (m.occlusionTexture >= 0) {
            out["occlusionTexture"] = textureInfo(m.occlusionTexture, m.occlusionUv, who);
            out["occlusionTexture"]["strength"] = m.occlusionStrength;
        }
        const float strength = std::max({m.emissive.r, m.emissive.g, m.emissive.b});
        if (strength > 0.0f) {
            const glm::vec3 factor = strength > 1.0f ? m.emissive / strength : m.emissive;
            out["emissiveFactor"] = {factor.r, factor.g, factor.b};
            if (strength > 1.0f) {
                out["extensions"]["KHR_materials_emissive_strength"] = {{"emissiveStrength", strength}};
                used_.insert("KHR_materials_emissive_strength");
            }
            if (m.emissiveTexture >= 0) out["emissiveTexture"] = textureInfo(m.emissiveTexture, m.emissiveUv, who);
        }
        if (m.blend) out["alphaMode"] = "BLEND";
        else if (m.alphaMasked()) out["alphaMode"] = "MASK", out["alphaCutoff"] = m.alphaCutoff;
        out["doubleSided"] = m.doubleSided;
        if (m.vertex == VertexShader::Foliage) losses.insert("foliage sway (a vertex shader glTF cannot say), written at rest");
        if (m.patches) losses.insert("patches (paper §5.1), written as their control triangles");
        return out;
    }

    int meshFor(uint32_t meshIndex, uint32_t materialIndex) {
        auto key = std::make_pair(meshIndex, materialIndex);
        if (auto it = meshes_.find(key); it != meshes_.end()) return it->second;
        const Mesh& mesh = scene_.meshes[meshIndex];
        const Material& mat = scene_.materials[materialIndex];
        const size_t n = mesh.vertices.size();
        // The 32-byte vertices interleaved as they are: position, normal, uv.
        const int view = addView(mesh.vertices.data(), n * sizeof(Vertex), sizeof(Vertex), kArrayBuffer);
        glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
        for (const Vertex& v : mesh.vertices) lo = glm::min(lo, v.position), hi = glm::max(hi, v.position);
        json attributes;
        attributes["POSITION"] = addAccessor(view, 0, n, kFloat, "VEC3");
        doc["accessors"].back()["min"] = {lo.x, lo.y, lo.z};
        doc["accessors"].back()["max"] = {hi.x, hi.y, hi.z};
        attributes["NORMAL"] = addAccessor(view, offsetof(Vertex, normal), n, kFloat, "VEC3");
        attributes["TEXCOORD_0"] = addAccessor(view, offsetof(Vertex, uv), n, kFloat, "VEC2");
        // The second stream only where the material reads it (the loader keeps it so).
        if (!mesh.extras.empty() && mat.usesVertexExtras()) {
            const int extra = addView(mesh.extras.data(), n * sizeof(VertexExtra), sizeof(VertexExtra), kArrayBuffer);
            if (mat.vertexTangents && mat.normalTexture >= 0)
                attributes["TANGENT"] = addAccessor(extra, offsetof(VertexExtra, tangent), n, kFloat, "VEC4");
            if (mat.readsTexCoord1()) attributes["TEXCOORD_1"] = addAccessor(extra, offsetof(VertexExtra, uv1), n, kFloat, "VEC2");
        }
        if (mat.vertexColors && !mesh.colors.empty())
            attributes["COLOR_0"] =
                addAccessor(addView(mesh.colors.data(), n * sizeof(glm::vec4), 0, kArrayBuffer), 0, n, kFloat, "VEC4");
        const int indices = addAccessor(addView(mesh.indices.data(), mesh.indices.size() * 4, 0, kElementArrayBuffer), 0,
                                        mesh.indices.size(), kUInt, "SCALAR");
        doc["meshes"].push_back(
            {{"name", mesh.name}, {"primitives", json::array({{{"attributes", attributes}, {"indices", indices},
                                                              {"material", materialIndex}, {"mode", 4}}})}});
        return meshes_[key] = int(doc["meshes"].size() - 1);
    }

    // A node whose -Z is `direction` (glTF lights and cameras look down -Z).
    static glm::quat facing(glm::vec3 direction, glm::vec3 up = {0, 1, 0}) {
        direction = glm::normalize(direction);
        if (std::abs(glm::dot(direction, glm::normalize(up))) > 0.999f) up = {1, 0, 0};
        const glm::vec3 z = -direction, x = glm::normalize(glm::cross(up, z)), y = glm::cross(z, x);
        return glm::quat_cast(glm::mat3(x, y, z));
    }
    static json rotation(const glm::quat& q) { return {q.x, q.y, q.z, q.w}; }

    json light(const Light& l) {
        // The loader's light colour is the file's colour times its intensity.
        const float intensity = std::max({l.color.r, l.color.g, l.color.b, 1e-30f});
        json gl = {{"color", {l.color.r / intensity, l.color.g / intensity, l.color.b / intensity}}, {"intensity", intensity}};
        if (l.type == LightType::Directional) gl["type"] = "directional";
        else gl["range"] = l.radius;
        if (l.type == LightType::Point) gl["type"] = "point";
        if (l.type == LightType::Spot)
            gl["type"] = "spot", gl["spot"] = {{"innerConeAngle", l.innerCone}, {"outerConeAngle", l.outerCone}};
        json& lights = doc["extensions"]["KHR_lights_punctual"]["lights"];
        lights.push_back(gl);
        used_.insert("KHR_lights_punctual");
        json node = {{"extensions", {{"KHR_lights_punctual", {{"light", lights.size() - 1}}}}}};
        if (l.type != LightType::Directional) node["translation"] = {l.position.x, l.position.y, l.position.z};
        if (l.type != LightType::Point) node["rotation"] = rotation(facing(l.direction));
        return node;
    }

    json camera(const Camera& c) {
        doc["cameras"].push_back({{"type", "perspective"},
                                  {"perspective", {{"yfov", glm::radians(c.fovYDegrees)}, {"znear", c.nearPlane},
                                                   {"zfar", c.farPlane}}}});
        return {{"camera", doc["cameras"].size() - 1},
                {"translation", {c.position.x, c.position.y, c.position.z}},
                {"rotation", rotation(facing(c.target - c.position, c.up))}};
    }
};

}  // namespace

std::vector<std::string> exportGltf(const Scene& scene, const std::string& path) {
    const std::filesystem::path p(path);
    const std::string ext = p.extension().string();
    if (ext != ".gltf" && ext != ".glb") throw Error(fmt::format("{}: export writes .gltf or .glb files", path));
    Writer w(scene);
    w.write();
    while (w.bin.size() % 4) w.bin.push_back(0);
    w.doc["buffers"] = json::array({{{"byteLength", w.bin.size()}}});
    auto open = [](const std::filesystem::path& f) {
        std::ofstream out(f, std::ios::binary);
        if (!out) throw Error(fmt::format("{}: cannot open for writing", f.string()));
        return out;
    };
    if (ext == ".gltf") {
        const std::filesystem::path binPath = std::filesystem::path(p).replace_extension(".bin");
        w.doc["buffers"][0]["uri"] = binPath.filename().string();
        std::ofstream bin = open(binPath);
        bin.write(reinterpret_cast<const char*>(w.bin.data()), std::streamsize(w.bin.size()));
        std::ofstream gltf = open(p);
        gltf << w.doc.dump(1) << "\n";
        if (!bin || !gltf) throw Error(fmt::format("{}: write failed", path));
    } else {
        // GLB (glTF 2.0 §4.4): a 12-byte header, the JSON chunk padded with
        // spaces, the BIN chunk padded with zeros.
        std::string text = w.doc.dump();
        while (text.size() % 4) text.push_back(' ');
        const uint32_t total = uint32_t(12 + 8 + text.size() + 8 + w.bin.size());
        const uint32_t header[3] = {0x46546C67u, 2u, total};
        const uint32_t jsonChunk[2] = {uint32_t(text.size()), 0x4E4F534Au};
        const uint32_t binChunk[2] = {uint32_t(w.bin.size()), 0x004E4942u};
        std::ofstream glb = open(p);
        glb.write(reinterpret_cast<const char*>(header), sizeof header);
        glb.write(reinterpret_cast<const char*>(jsonChunk), sizeof jsonChunk);
        glb.write(text.data(), std::streamsize(text.size()));
        glb.write(reinterpret_cast<const char*>(binChunk), sizeof binChunk);
        glb.write(reinterpret_cast<const char*>(w.bin.data()), std::streamsize(w.bin.size()));
        if (!glb) throw Error(fmt::format("{}: write failed", path));
    }
    return {w.losses.begin(), w.losses.end()};
}

}  // namespace vb
