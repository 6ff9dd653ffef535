// "Spheres" (Burns & Hunt 2013, Table 1): one 439-vertex, 760-triangle sphere
// instanced 122 times (92,720 rasterized triangles), minimal unique geometry
// under non-trivial lighting: every covered pixel is lit by all 32 lights.
#include <cmath>
#include <map>

#include <fmt/format.h>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "scene/procgen.h"

namespace vb::procgen {

namespace {

constexpr int kSpheresLightCount = 32;        // Table 1: 32 lights per pixel
constexpr float kSpheresLightRadius = 42.0f;  // > cloud box diagonal (40.05): reaches all of it
// Scales the windowed inverse-square falloff (fragments/light.glsl) so a
// typical covered pixel receives an irradiance of about 1.
constexpr float kSpheresLightIntensity = 72.0f;
constexpr int kSphereCount = 122;  // 122 * 760 = 92,720 rasterized triangles
constexpr glm::vec3 kCloudHalf{16.0f, 9.0f, 8.0f};
constexpr float kMinRadius = 0.9f, kMaxRadius = 2.2f;

// 20 segments x 20 rings: one pole vertex per segment at each pole (20 + 20)
// and 19 interior rings of 21 vertices, the seam duplicated for UVs: 439.
// Triangles: 20 per cap + 18 bands * 20 * 2 = 760.
Mesh sphereMesh() {
    constexpr int S = 20, R = 20;
    Mesh mesh;
    mesh.name = "sphere";
    mesh.vertices.reserve(2 * S + (R - 1) * (S + 1));
    mesh.indices.reserve(3 * (2 * S + (R - 2) * S * 2));
    // phi grows from +z toward +x: seen from outside, left to right.
    auto point = [](int ring, float phi) {
        float theta = glm::pi<float>() * float(ring) / R;
        return glm::vec3(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
    };
    for (int s = 0; s < S; ++s) mesh.vertices.push_back({{0, 1, 0}, {0, 1, 0}, {(float(s) + 0.5f) / S, 0.0f}});
    for (int r = 1; r < R; ++r)
        for (int j = 0; j <= S; ++j) {
            glm::vec3 p = point(r, glm::two_pi<float>() * float(j) / S);
            mesh.vertices.push_back({p, p, {float(j) / S, float(r) / R}});
        }
    for (int s = 0; s < S; ++s) mesh.vertices.push_back({{0, -1, 0}, {0, -1, 0}, {(float(s) + 0.5f) / S, 1.0f}});
    auto ring = [](int r, int j) { return uint32_t(S + (r - 1) * (S + 1) + j); };
    const uint32_t south = uint32_t(S + (R - 1) * (S + 1));
    for (int s = 0; s < S; ++s) mesh.indices.insert(mesh.indices.end(), {uint32_t(s), ring(1, s), ring(1, s + 1)});
    for (int r = 1; r < R - 1; ++r)
        for (int j = 0; j < S; ++j) {
            uint32_t ul = ring(r, j), ur = ring(r, j + 1), ll = ring(r + 1, j), lr = ring(r + 1, j + 1);
            mesh.indices.insert(mesh.indices.end(), {ll, lr, ur, ll, ur, ul});
        }
    for (int s = 0; s < S; ++s)
        mesh.indices.insert(mesh.indices.end(), {south + uint32_t(s), ring(R - 1, s + 1), ring(R - 1, s)});
    return mesh;
}

// The sphere's triangles cut into `parts` contiguous ranges, each a mesh with
// the sphere's vertices: together they rasterize exactly as the whole sphere.
std::vector<Mesh> splitMesh(const Mesh& mesh, uint32_t parts) {
    std::vector<Mesh> out;
    const uint32_t n = mesh.triangleCount();
    for (uint32_t p = 0; p < parts; ++p) {
        Mesh m;
        m.name = fmt::format("{} part {} of {}", mesh.name, p + 1, parts);
        m.vertices = mesh.vertices;
        m.indices.assign(mesh.indices.begin() + 3 * (n * p / parts), mesh.indices.begin() + 3 * (n * (p + 1) / parts));
        out.push_back(std::move(m));
    }
    return out;
}

}  // namespace

Scene makeSpheres(uint32_t materialCount) {
    Scene scene;
    scene.name = materialCount == 4 ? "spheres" : fmt::format("spheres-{}m", materialCount);
    scene.clearColor = {0.015f, 0.015f, 0.025f};
    const Mesh sphere = sphereMesh();
    uint32_t mesh = add(scene, sphere);

    Material plastic{.name = "red_plastic",
                     .surface = SurfaceShader::Constant,
                     .diffuse = {0.75f, 0.12f, 0.10f},
                     .specular = glm::vec3(0.5f),
                     .exponent = 64.0f};
    Material checker{.name = "checker",
                     .surface = SurfaceShader::Checker,
                     .diffuse = {0.85f, 0.85f, 0.80f},
                     .params = {10.0f, 10.0f, 0.0f, 0.0f}};
    Material stripes{.name = "stripes",
                     .surface = SurfaceShader::Stripes,
                     .diffuse = {0.15f, 0.45f, 0.80f},
                     .params = {12.0f, 0.0f, 0.0f, 0.0f}};
    Material metal{.name = "brushed_metal",
                   .surface = SurfaceShader::NormalTint,
                   .diffuse = glm::vec3(0.6f),
                   .specular = glm::vec3(0.8f),
                   .exponent = 128.0f};
    const Material bases[4] = {plastic, checker, stripes, metal};
    // Sphere i wears bases[i % 4]. With more materials, each base becomes
    // materialCount / 4 copies of identical parameters, spread over its
    // spheres, and over parts of them where a base has more copies than
    // spheres: the same picture, only the material count changes.
    const uint32_t copies = materialCount == 1 ? 1 : materialCount / 4;
    std::vector<uint32_t> materials[4];
    for (uint32_t b = 0; b < (materialCount == 1 ? 1u : 4u); ++b)
        for (uint32_t c = 0; c < copies; ++c) {
            Material m = bases[b];
            if (copies > 1) m.name += fmt::format("#{}", c);
            materials[b].push_back(add(scene, m));
        }
    std::map<uint32_t, std::vector<uint32_t>> partMeshes;  // parts per sphere -> their meshes
    auto parts = [&](uint32_t n) -> const std::vector<uint32_t>& {
        auto it = partMeshes.find(n);
        if (it != partMeshes.end()) return it->second;
        std::vector<uint32_t> ids;
        if (n == 1) ids = {mesh};
        else for (Mesh& m : splitMesh(sphere, n)) ids.push_back(add(scene, std::move(m)));
        return partMeshes.emplace(n, ids).first->second;
    };
    uint32_t perBase[4] = {};  // spheres wearing each base
    for (int i = 0; i < kSphereCount; ++i) perBase[i % 4]++;
    uint32_t seen[4] = {};

    // Random sequential placement without overlaps: a cloud, not a lattice.
    Rng rng(0x5EED0003);
    std::vector<glm::vec4> spheres;  // center, radius
    for (int i = 0; i < kSphereCount; ++i) {
        glm::vec4 s;
        for (int attempt = 0; attempt < 10000; ++attempt) {
            float r = rng.range(kMinRadius, kMaxRadius);
            glm::vec3 extent = kCloudHalf - glm::vec3(r);
            s = {rng.range(-extent.x, extent.x), rng.range(-extent.y, extent.y), rng.range(-extent.z, extent.z), r};
            bool free = true;
            for (const glm::vec4& o : spheres)
                free = free && glm::distance(glm::vec3(s), glm::vec3(o)) > s.w + o.w + 0.15f;
            if (free) break;
        }
        spheres.push_back(s);
        glm::mat4 m = glm::scale(glm::translate(glm::mat4(1.0f), glm::vec3(s)), glm::vec3(s.w));
        if (materialCount == 1) {  // one material: one look for every sphere
            addInstance(scene, mesh, materials[0][0], m);
            continue;
        }
        const uint32_t b = uint32_t(i % 4), j = seen[b]++;
        const std::vector<uint32_t>& pieces = parts((copies + perBase[b] - 1) / perBase[b]);
        for (uint32_t p = 0; p < pieces.size(); ++p)
            addInstance(scene, pieces[p], materials[b][(j * pieces.size() + p) % copies], m);
    }

    for (int i = 0; i < kSpheresLightCount; ++i) {
        glm::vec3 p(rng.range(-kCloudHalf.x, kCloudHalf.x), rng.range(-kCloudHalf.y, kCloudHalf.y),
                    rng.range(-kCloudHalf.z, kCloudHalf.z));
        // Saturated hues: 32 overlapping white lights would wash out.
        float hue = float(i) / kSpheresLightCount * glm::two_pi<float>();
        glm::vec3 tint = 0.5f + 0.5f * glm::vec3(std::cos(hue), std::cos(hue - 2.094f), std::cos(hue + 2.094f));
        scene.lights.push_back({p, kSpheresLightRadius, tint * kSpheresLightIntensity});
    }

    scene.camera = {.position = {0.0f, 1.0f, 17.0f},
                    .target = {0.0f, 0.0f, 0.0f},
                    .up = {0, 1, 0},
                    .fovYDegrees = 60.0f,
                    .nearPlane = 0.1f,
                    .farPlane = 200.0f};
    return scene;
}

}  // namespace vb::procgen
