#include "scene/scene.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <stb_image_resize.h>

#include "core/error.h"
#include "shared/foliage.h"

namespace vb {

SceneStats computeStats(const Scene& scene) {
    SceneStats s;
    s.instances = scene.instances.size();
    s.materials = scene.materials.size();
    s.textures = scene.textures.size();
    s.lights = scene.lights.size();
    // Table 1 counts unique geometry once per mesh that is actually drawn.
    std::vector<bool> used(scene.meshes.size(), false);
    for (const Instance& inst : scene.instances) {
        if (inst.mesh >= scene.meshes.size()) continue;
        used[inst.mesh] = true;
        if (inst.material < scene.materials.size() && scene.materials[inst.material].blend) s.transparentInstances++;
        s.rasterizedTriangles += scene.meshes[inst.mesh].triangleCount();
        s.rasterizedClusters += scene.meshes[inst.mesh].clusters.size();
        if (inst.material < scene.materials.size() && scene.materials[inst.material].patches) {
            s.patches += scene.meshes[inst.mesh].triangleCount();
            s.controlPoints += 3ull * scene.meshes[inst.mesh].triangleCount();
        }
    }
    for (size_t m = 0; m < scene.meshes.size(); ++m) {
        if (!used[m]) continue;
        s.uniqueVertices += scene.meshes[m].vertices.size();
        s.uniqueTriangles += scene.meshes[m].triangleCount();
        s.clusters += scene.meshes[m].clusters.size();
        s.maxMeshTriangles = std::max(s.maxMeshTriangles, scene.meshes[m].triangleCount());
    }
    return s;
}

std::optional<PaperStats> paperStats(const std::string& sceneName) {
    // Burns & Hunt 2013, Table 1.
    if (sceneName == "warehouse") return PaperStats{1'422'012, 559'604, 559'604, 24, 1.2};
    if (sceneName == "ecosystem") return PaperStats{1'293'435, 431'145, 1'744'380, 8, 1.5};
    if (sceneName == "spheres") return PaperStats{439, 760, 92'720, 32, 1.5};
    return std::nullopt;
}

namespace {

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

bool finite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

std::string vec(const glm::vec3& v) { return fmt::format("({}, {}, {})", v.x, v.y, v.z); }

void validateMesh(const Mesh& mesh, size_t index) {
    std::string who = fmt::format("mesh {} '{}'", index, mesh.name);
    if (mesh.indices.size() % 3 != 0)
        throw Error(fmt::format("{}: index count {} is not a multiple of 3", who, mesh.indices.size()));
    for (size_t i = 0; i < mesh.vertices.size(); ++i) {
        const Vertex& v = mesh.vertices[i];
        if (!finite(v.position))
            throw Error(fmt::format("{}: vertex {} has a non-finite position {}", who, i, vec(v.position)));
        if (!finite(v.normal))
            throw Error(fmt::format("{}: vertex {} has a non-finite normal {}", who, i, vec(v.normal)));
        if (!std::isfinite(v.uv.x) || !std::isfinite(v.uv.y))
            throw Error(fmt::format("{}: vertex {} has a non-finite uv ({}, {})", who, i, v.uv.x, v.uv.y));
    }
    if (!mesh.extras.empty() && mesh.extras.size() != mesh.vertices.size())
        throw Error(fmt::format("{}: has {} vertex extras for {} vertices", who, mesh.extras.size(), mesh.vertices.size()));
    for (size_t i = 0; i < mesh.extras.size(); ++i) {
        const VertexExtra& e = mesh.extras[i];
        if (!finite(glm::vec3(e.tangent)) || !std::isfinite(e.tangent.w) || !std::isfinite(e.uv1.x) || !std::isfinite(e.uv1.y))
            throw Error(fmt::format("{}: vertex {} has a non-finite tangent or TEXCOORD_1", who, i));
    }
    if (!mesh.colors.empty() && mesh.colors.size() != mesh.vertices.size())
        throw Error(fmt::format("{}: has {} vertex colors for {} vertices", who, mesh.colors.size(), mesh.vertices.size()));
    for (size_t i = 0; i < mesh.colors.size(); ++i)
        if (!finite(glm::vec3(mesh.colors[i])) || !std::isfinite(mesh.colors[i].a))
            throw Error(fmt::format("{}: vertex {} has a non-finite color", who, i));
    for (size_t i = 0; i < mesh.indices.size(); ++i)
        if (mesh.indices[i] >= mesh.vertices.size())
            throw Error(fmt::format("{}: triangle {} uses vertex index {} but the mesh has {} vertices", who, i / 3,
                                    mesh.indices[i], mesh.vertices.size()));
}

void validateTexture(const Texture& tex, size_t index) {
    std::string who = fmt::format("texture {} '{}'", index, tex.name);
    if (tex.width == 0 || tex.height == 0)
        throw Error(fmt::format("{}: size {}x{} is empty", who, tex.width, tex.height));
    uint32_t levels = mipLevelCount(tex.width, tex.height);
    if (tex.mips.size() != levels)
        throw Error(fmt::format("{}: has {} mip levels, a {}x{} texture needs {}", who, tex.mips.size(), tex.width,
                                tex.height, levels));
    for (uint32_t l = 0; l < levels; ++l) {
        size_t w = std::max(1u, tex.width >> l), h = std::max(1u, tex.height >> l);
        if (tex.mips[l].size() != w * h * 4)
            throw Error(fmt::format("{}: mip level {} holds {} bytes, expected {} ({}x{} RGBA8)", who, l,
                                    tex.mips[l].size(), w * h * 4, w, h));
    }
}

// Patch IDs travel from the domain stage to the fragment stage as floats (patch.tese.glsl).
constexpr uint32_t kMaxPatchesPerMesh = 1u << 24;

void validateMaterial(const Material& mat, size_t index, size_t textureCount) {
    std::string who = fmt::format("material {} '{}'", index, mat.name);
    if (uint32_t(mat.vertex) > uint32_t(VertexShader::Foliage))
        throw Error(fmt::format("{}: unknown vertex shader {}", who, uint32_t(mat.vertex)));
    if (uint32_t(mat.surface) >= uint32_t(SurfaceShader::Count))
        throw Error(fmt::format("{}: unknown surface shader {}", who, uint32_t(mat.surface)));
    if (mat.brdf != Brdf::BlinnPhong) throw Error(fmt::format("{}: unknown BRDF {}", who, uint32_t(mat.brdf)));
    if (mat.texture < -1 || (mat.texture >= 0 && size_t(mat.texture) >= textureCount))
        throw Error(
            fmt::format("{}: texture index {} out of range (scene has {} textures)", who, mat.texture, textureCount));
    for (auto [what, t] : {std::pair{"emissive", mat.emissiveTexture}, std::pair{"metallic-roughness", mat.metalRoughTexture},
                           std::pair{"occlusion", mat.occlusionTexture}, std::pair{"normal", mat.normalTexture},
                           std::pair{"height", mat.heightTexture}})
        if (t < -1 || (t >= 0 && size_t(t) >= textureCount))
            throw Error(fmt::format("{}: {} texture index {} out of range (scene has {} textures)", who, what, t, textureCount));
    // These shaders sample the texture unconditionally.
    bool needsTexture = mat.surface == SurfaceShader::Textured || mat.surface == SurfaceShader::Leaf;
    if (needsTexture && mat.texture < 0)
        throw Error(fmt::format("{}: surface shader samples a texture but has none", who));
    if (!finite(mat.diffuse) || !finite(mat.specular) || !std::isfinite(mat.exponent) || !std::isfinite(mat.params.x) ||
        !std::isfinite(mat.params.y) || !std::isfinite(mat.params.z) || !std::isfinite(mat.params.w) ||
        !std::isfinite(mat.vertexParams.x) || !std::isfinite(mat.vertexParams.y) || !finite(mat.emissive) || !std::isfinite(mat.metallic) ||
        !std::isfinite(mat.roughness) || !std::isfinite(mat.occlusionStrength) || !std::isfinite(mat.normalScale))
        throw Error(fmt::format("{}: has a non-finite parameter", who));
    for (uint32_t set : {mat.baseTexCoord, mat.emissiveUv.texCoord, mat.metalRoughUv.texCoord, mat.occlusionUv.texCoord,
                         mat.normalUv.texCoord})
        if (set > 1) throw Error(fmt::format("{}: texture coordinates {} (TEXCOORD_0 and TEXCOORD_1 only)", who, set));
    if (!std::isfinite(mat.displacement) || !std::isfinite(mat.phongShape))
        throw Error(fmt::format("{}: has a non-finite parameter", who));
    if (!mat.patches && mat.heightTexture >= 0) throw Error(fmt::format("{}: has a height map but no patches", who));
    // Patches are tessellated from the static mesh and shaded opaque: the
    // hull and domain stages run no vertex shader, alpha test or extra stream.
    if (mat.patches && (mat.vertex != VertexShader::Static || mat.blend || mat.alphaMasked() || mat.usesVertexExtras() ||
                        mat.vertexColors))
        throw Error(fmt::format("{}: patches must be opaque, static and without TEXCOORD_1, tangents or vertex colors", who));
}

}  // namespace

void validateCamera(const Camera& c) {
    if (!finite(c.position) || !finite(c.target) || !finite(c.up) || !std::isfinite(c.fovYDegrees) ||
        !std::isfinite(c.nearPlane) || !std::isfinite(c.farPlane))
        throw Error("camera has a non-finite value");
    if (!(c.fovYDegrees > 0.0f && c.fovYDegrees < 180.0f))
        throw Error(fmt::format("camera fov_y_degrees {} is outside (0, 180)", c.fovYDegrees));
    if (!(c.nearPlane > 0.0f)) throw Error(fmt::format("camera near {} must be > 0", c.nearPlane));
    if (!(c.farPlane > c.nearPlane))
        throw Error(fmt::format("camera far {} must be greater than near {}", c.farPlane, c.nearPlane));
    glm::vec3 dir = c.target - c.position;
    if (glm::length(dir) == 0.0f) throw Error("camera position equals target");
    if (glm::length(c.up) == 0.0f) throw Error("camera up is the zero vector");
    // Relative test: a near-parallel up gives a degenerate view basis.
    glm::vec3 side = glm::cross(glm::normalize(dir), glm::normalize(c.up));
    if (glm::length(side) < 1e-4f) throw Error("camera up is parallel to the view direction");
}

void validateScene(const Scene& scene) {
    std::string prefix = fmt::format("scene '{}': ", scene.name);
    try {
        if (scene.instances.empty() || scene.meshes.empty()) throw Error("is empty (no meshes or no instances)");
        for (size_t m = 0; m < scene.meshes.size(); ++m) validateMesh(scene.meshes[m], m);
        for (size_t t = 0; t < scene.textures.size(); ++t) validateTexture(scene.textures[t], t);
        for (size_t m = 0; m < scene.materials.size(); ++m)
            validateMaterial(scene.materials[m], m, scene.textures.size());
        for (size_t i = 0; i < scene.instances.size(); ++i) {
            const Instance& inst = scene.instances[i];
            if (inst.mesh >= scene.meshes.size())
                throw Error(fmt::format("instance {}: mesh index {} out of range (scene has {} meshes)", i, inst.mesh,
                                        scene.meshes.size()));
            if (inst.material >= scene.materials.size())
                throw Error(fmt::format("instance {}: material index {} out of range (scene has {} materials)", i,
                                        inst.material, scene.materials.size()));
            if (!finite(inst.transform)) throw Error(fmt::format("instance {}: transform is not finite", i));
            // The shaders read the extra stream of such a material's meshes unchecked.
            if (scene.materials[inst.material].patches && scene.meshes[inst.mesh].triangleCount() > kMaxPatchesPerMesh)
                throw Error(fmt::format("instance {}: mesh {} has {} patches; a patch mesh may have at most {}", i,
                                        inst.mesh, scene.meshes[inst.mesh].triangleCount(), kMaxPatchesPerMesh));
            if (scene.materials[inst.material].usesVertexExtras() && scene.meshes[inst.mesh].extras.empty())
                throw Error(fmt::format("instance {}: material {} reads tangents or TEXCOORD_1, which mesh {} lacks", i,
                                        inst.material, inst.mesh));
            if (scene.materials[inst.material].vertexColors && scene.meshes[inst.mesh].colors.empty())
                throw Error(fmt::format("instance {}: material {} reads vertex colors, which mesh {} lacks", i,
                                        inst.material, inst.mesh));
        }
        for (size_t l = 0; l < scene.lights.size(); ++l) {
            const Light& light = scene.lights[l];
            if (!finite(light.position) || !finite(light.color) || !std::isfinite(light.radius) || light.radius <= 0)
                throw Error(fmt::format("light {}: needs a finite position and color and a radius > 0", l));
            if (uint32_t(light.type) > uint32_t(LightType::Directional))
                throw Error(fmt::format("light {}: unknown type {}", l, uint32_t(light.type)));
            if (l > 0 && uint32_t(light.type) < uint32_t(scene.lights[l - 1].type))
                throw Error(fmt::format("light {}: lights must be ordered point, spot, directional (tile light lists "
                                        "group them by type)", l));
            if (light.type != LightType::Point && !(finite(light.direction) && glm::length(light.direction) > 0.0f))
                throw Error(fmt::format("light {}: needs a finite, non-zero direction", l));
            if (light.type == LightType::Spot &&
                !(light.innerCone >= 0.0f && light.innerCone < light.outerCone && light.outerCone <= 1.5707964f))
                throw Error(fmt::format("light {}: spot cone angles need 0 <= inner < outer <= pi/2", l));
        }
        // Transparent surfaces are composited over an opaque frame.
        if (std::all_of(scene.instances.begin(), scene.instances.end(),
                        [&](const Instance& i) { return scene.materials[i.material].blend; }))
            throw Error("has only transparent (alphaMode BLEND) instances; an opaque one is needed under them");
        validateCamera(scene.camera);
    } catch (const Error& e) {
        throw Error(prefix + e.what(), e.exitCode);
    }
}

Bounds Bounds::transformed(const glm::mat4& m) const {
    Bounds b;
    for (int corner = 0; corner < 8; ++corner) {
        glm::vec3 p((corner & 1) ? hi.x : lo.x, (corner & 2) ? hi.y : lo.y, (corner & 4) ? hi.z : lo.z);
        b.add(glm::vec3(m * glm::vec4(p, 1.0f)));
    }
    return b;
}

Bounds meshBounds(const Mesh& mesh) {
    Bounds b;
    for (const Vertex& v : mesh.vertices) b.add(v.position);
    return b;
}

glm::vec3 worldPosition(const Scene& scene, const Instance& inst, const Vertex& v, float time) {
    glm::vec3 world = glm::vec3(inst.transform * glm::vec4(v.position, 1.0f));
    const Material& mat = scene.materials[inst.material];
    if (mat.vertex == VertexShader::Foliage)
        world += vbgl::foliageOffset(world, v.position.y, time, mat.vertexParams.x, mat.vertexParams.y);
    return world;
}

uint32_t mipLevelCount(uint32_t width, uint32_t height) {
    uint32_t levels = 1;
    for (uint32_t size = std::max(width, height); size > 1; size >>= 1) ++levels;
    return levels;
}

uint64_t patchTriangleCount(float outer0, float outer1, float outer2, float inner, uint32_t maxLevel) {
    auto level = [&](float l) { return uint64_t(std::ceil(std::clamp(l, 1.0f, float(maxLevel)))); };
    const uint64_t e0 = level(outer0), e1 = level(outer1), e2 = level(outer2);
    uint64_t n = level(inner);
    if (n == 1 && e0 == 1 && e1 == 1 && e2 == 1) return 1;
    if (n == 1) n = 2;
    // The outer ring's vertices and the strip to the first inner ring (a
    // point where n is 2), then the uniform rings inside.
    uint64_t k = n - 2, count = e0 + e1 + e2;
    if (k == 0) return count;
    count += 3 * k;
    for (; k >= 3; k -= 2) count += 3 * k + 3 * (k - 2);
    return count + (k == 1 ? 1 : 6);  // the innermost triangle, or a ring of two segments around the centre
}

void generateMips(Texture& tex) {
    if (tex.mips.empty() || tex.width == 0 || tex.height == 0 ||
        tex.mips[0].size() != size_t(tex.width) * tex.height * 4)
        throw Error(
            fmt::format("texture '{}': level 0 does not hold {}x{} RGBA8 pixels", tex.name, tex.width, tex.height));
    tex.mips.resize(1);
    uint32_t sw = tex.width, sh = tex.height;
    while (sw > 1 || sh > 1) {
        uint32_t dw = std::max(1u, sw / 2), dh = std::max(1u, sh / 2);
        const std::vector<uint8_t>& src = tex.mips.back();
        std::vector<uint8_t> dst(size_t(dw) * dh * 4);
        // stb_image_resize (Debian libstb): a box filter (exactly 2x2 texels
        // for even sizes; every source texel contributes at odd ones). Color
        // data is averaged in linear light: the 8-bit texels are sRGB-encoded,
        // and averaging the encoded values would darken every mip of a
        // high-contrast texture (black/white gives 128, not sRGB(0.5) = 188).
        // Alpha (channel 3) stays linear; PREMULTIPLIED: alpha does not
        // weight the colors, every channel is filtered on its own.
        int ok = stbir_resize_uint8_generic(src.data(), int(sw), int(sh), 0, dst.data(), int(dw), int(dh), 0, 4, 3,
                                            STBIR_FLAG_ALPHA_PREMULTIPLIED, STBIR_EDGE_CLAMP, STBIR_FILTER_BOX,
                                            tex.srgb ? STBIR_COLORSPACE_SRGB : STBIR_COLORSPACE_LINEAR, nullptr);
        if (!ok) throw Error(fmt::format("texture '{}': could not filter mip level {}", tex.name, tex.mips.size()));
        tex.mips.push_back(std::move(dst));
        sw = dw;
        sh = dh;
    }
}

}  // namespace vb
