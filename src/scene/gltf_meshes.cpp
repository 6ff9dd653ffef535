// The glTF loader's meshes: one vb::Mesh per used (mesh, primitive) pair,
// its attributes checked and converted, and the extra streams its materials read.
#include "scene/gltf_loader_impl.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>
#include <glm/gtc/type_ptr.hpp>

namespace vb::gltf {

int32_t GltfLoader::meshFor(int meshIndex, int primIndex) {
    auto key = std::make_pair(meshIndex, primIndex);
    auto it = meshCache_.find(key);
    if (it != meshCache_.end()) return it->second;
    int32_t result = convertPrimitive(meshIndex, primIndex);
    meshCache_[key] = result;
    return result;
}

// COLOR_0 (glTF 2.0, "Meshes"): VEC3 or VEC4 of FLOAT, or of normalized
// UNSIGNED_BYTE or UNSIGNED_SHORT (readComponent divides by 255 or 65535).
Decoded GltfLoader::vertexColors(const tinygltf::Primitive& prim, const DracoPrimitive* draco, const std::string& who,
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
void GltfLoader::warnUnreadAttributes(const tinygltf::Primitive& prim) {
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

int32_t GltfLoader::convertPrimitive(int meshIndex, int primIndex) {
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

// A mesh keeps its extra stream (TANGENT, TEXCOORD_1) only where one of
// its instances' materials reads it; a material reading TEXCOORD_1 on a
// mesh without it reads TEXCOORD_0's values.
void GltfLoader::keepUsedExtras() {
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

}  // namespace vb::gltf
