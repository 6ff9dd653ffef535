// The glTF loader's materials: metal-rough and KHR_materials_pbrSpecularGlossiness
// onto the scene model, KHR_texture_transform, the texture coordinate sets.
#include "scene/gltf_loader_impl.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "shared/pbr.h"

namespace vb::gltf {

// KHR_texture_transform of a texture reference: uv' = T * R * S * uv, and
// the texCoord it may override.
UvTransform GltfLoader::uvTransform(const tinygltf::ExtensionMap& extensions, int& texCoord) {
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
uint32_t GltfLoader::texCoordSet(int texCoord) {
    if (texCoord == 0 || texCoord == 1) return uint32_t(texCoord);
    warnOnce("texcoord", "uses TEXCOORD_2 or higher for a texture; visbuf reads TEXCOORD_0 and TEXCOORD_1 (those "
                         "textures read TEXCOORD_0)");
    return 0;
}

template <class Info>
int32_t GltfLoader::textureRef(const Info& info, const std::string& who, bool srgb, UvTransform& uv) {
    int texCoord = info.texCoord;
    uv = uvTransform(info.extensions, texCoord);
    uv.texCoord = texCoordSet(texCoord);
    return textureFor(info.index, who, srgb);
}

glm::vec4 GltfLoader::vec4Or(const std::vector<double>& v, glm::vec4 fallback) {
    if (v.size() != 4) return fallback;
    return glm::vec4(float(v[0]), float(v[1]), float(v[2]), float(v[3]));
}

// `tangents`: the primitive has TANGENT, which a normal-mapped material then uses.
// `colors`: the primitive has COLOR_0, which multiplies the base color.
int32_t GltfLoader::materialFor(int index, bool tangents, bool colors) {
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
        m.metalRoughTexture = textureRef(pbr.metallicRoughnessTexture, who, false, m.metalRoughUv);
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
        m.occlusionTexture = textureRef(gm.occlusionTexture, who, false, m.occlusionUv);
        m.occlusionStrength = finiteOr(float(gm.occlusionTexture.strength), 1.0f);
        m.occlusionStrength = std::clamp(m.occlusionStrength, 0.0f, 1.0f);
    }
    if (gm.normalTexture.index >= 0) {
        m.normalTexture = textureRef(gm.normalTexture, who, false, m.normalUv);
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
        m.emissiveTexture = textureRef(gm.emissiveTexture, who, true, m.emissiveUv);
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

}  // namespace vb::gltf
