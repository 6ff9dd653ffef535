// "Tessellated": patches (paper §5.1) in every pipeline. Displacement-mapped
// terrain and rocks, and the spheres scene's cloud of 122 spheres as
// Phong-tessellated patch spheres (a coarse icosphere each, rounded by the
// domain stage), lit by 32 coloured lights as in the spheres scene. The
// terrain wears a checkerboard, so texture filtering on displaced patches
// shows.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "scene/procgen.h"

namespace vb::procgen {

namespace {

constexpr int kTerrainCells = 24;           // a side: 2 * 24 * 24 = 1152 patches
constexpr float kTerrainHalf = 32.0f;       // world units from centre to edge
constexpr float kTerrainDisplacement = 7.0f;
constexpr float kTerrainY = -11.0f;
constexpr int kSphereCount = 122;            // the spheres scene's cloud
constexpr glm::vec3 kCloudHalf{16.0f, 8.0f, 8.0f};
constexpr int kLightCount = 32;
constexpr float kLightRadius = 44.0f;
constexpr float kLightIntensity = 72.0f;

// A flat grid in xz, y up, uv over [0, 1]: vertices shared, so the
// displaced patches meet without cracks.
Mesh terrainMesh() {
    Mesh m;
    m.name = "terrain";
    const int n = kTerrainCells;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            float u = float(i) / n, v = float(j) / n;
            m.vertices.push_back({{(2 * u - 1) * kTerrainHalf, 0.0f, (2 * v - 1) * kTerrainHalf}, {0, 1, 0}, {u, v}});
        }
    auto at = [&](int i, int j) { return uint32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            m.indices.insert(m.indices.end(), {at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    return m;
}

// Icosahedron subdivided `levels` times onto the unit sphere, vertices
// shared (no uv seam: uv is the xz projection), so a displaced one stays closed.
Mesh icosphereMesh(const char* name, int levels) {
    const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
    std::vector<glm::vec3> p = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    std::vector<uint32_t> tri = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
                                 3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
    for (auto& v : p) v = glm::normalize(v);
    for (int l = 0; l < levels; ++l) {
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
        auto middle = [&](uint32_t a, uint32_t b) {
            std::pair<uint32_t, uint32_t> key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            p.push_back(glm::normalize(p[a] + p[b]));
            return mid[key] = uint32_t(p.size() - 1);
        };
        std::vector<uint32_t> next;
        for (size_t i = 0; i < tri.size(); i += 3) {
            uint32_t a = tri[i], b = tri[i + 1], c = tri[i + 2];
            uint32_t ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
            next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
        }
        tri = std::move(next);
    }
    Mesh m;
    m.name = name;
    for (const glm::vec3& v : p) m.vertices.push_back({v, v, {v.x * 0.5f + 0.5f, v.z * 0.5f + 0.5f}});
    m.indices = std::move(tri);
    return m;
}

// Makes `m` patches displaced by `height` (added to the scene, with the
// normal map of the displaced surface: `unitsPerUv` world units span one unit
// of texture coordinates); returns the height map's index.
uint32_t displace(Scene& scene, Material& m, Texture height, float displacement, float unitsPerUv) {
    Texture normal = heightNormalTexture(height, displacement / unitsPerUv);
    m.patches = true;
    m.heightTexture = int32_t(add(scene, std::move(height)));
    m.normalTexture = int32_t(add(scene, std::move(normal)));
    m.displacement = displacement;
    return uint32_t(m.heightTexture);
}

}  // namespace

Scene makeTessellated() {
    Scene scene;
    scene.name = "tessellated";
    scene.clearColor = {0.015f, 0.015f, 0.025f};

    Material ground{.name = "terrain",
                    .surface = SurfaceShader::Checker,
                    .diffuse = {0.55f, 0.50f, 0.42f},
                    .specular = glm::vec3(0.06f),
                    .exponent = 16.0f,
                    .params = {24.0f, 24.0f, 0.0f, 0.0f}};
    // One unit of texture coordinates spans the terrain, 2 * kTerrainHalf world units.
    const uint32_t terrainHeightTex =
        displace(scene, ground, heightTexture("terrain_height", 4, 3, 71), kTerrainDisplacement, 2.0f * kTerrainHalf);
    // The terrain's surface height at world (x, z): its map's nearest texel.
    auto groundY = [&](float x, float z) {
        const Texture& t = scene.textures[terrainHeightTex];
        auto texel = [&](float w) { return std::min(t.width - 1, uint32_t((w / (2 * kTerrainHalf) + 0.5f) * float(t.width))); };
        float h = float(t.mips[0][(size_t(texel(z)) * t.width + texel(x)) * 4]) / 255.0f;
        return kTerrainY + kTerrainDisplacement * h;
    };
    addInstance(scene, add(scene, terrainMesh()), add(scene, ground), glm::translate(glm::mat4(1.0f), {0, kTerrainY, 0}));

    // Rocks: rounded icospheres with bumps, resting on the terrain's low parts.
    Material rock{.name = "rock",
                  .surface = SurfaceShader::Noise,
                  .diffuse = {0.42f, 0.40f, 0.37f},
                  .specular = glm::vec3(0.1f),
                  .exponent = 24.0f,
                  .params = {6.0f, 0.0f, 0.0f, 0.0f}};
    displace(scene, rock, heightTexture("rock_height", 4, 3, 72), 0.35f, 2.0f);  // the xz projection: uv 1 = 2 units
    rock.phongShape = 0.75f;
    const uint32_t rockMesh = add(scene, icosphereMesh("rock", 1)), rockMaterial = add(scene, rock);
    Rng rng(0x5EED0014);
    for (int i = 0; i < 8; ++i) {
        glm::vec3 at(rng.range(-24.0f, 24.0f), 0.0f, rng.range(-10.0f, 14.0f));
        at.y = groundY(at.x, at.z) + 0.3f;
        glm::vec3 radii(rng.range(1.2f, 2.6f), rng.range(0.8f, 1.6f), rng.range(1.2f, 2.6f));
        addInstance(scene, rockMesh, rockMaterial, glm::scale(frame(at, rng.range(0.0f, 6.283f)), radii));
    }

    // The spheres scene's materials on patch spheres: 80 patches each, Phong-rounded.
    std::array<Material, 4> spheres = {
        Material{.name = "red_plastic", .surface = SurfaceShader::Constant, .diffuse = {0.75f, 0.12f, 0.10f},
                 .specular = glm::vec3(0.5f), .exponent = 64.0f},
        Material{.name = "checker", .surface = SurfaceShader::Checker, .diffuse = {0.85f, 0.85f, 0.80f},
                 .params = {10.0f, 10.0f, 0.0f, 0.0f}},
        Material{.name = "stripes", .surface = SurfaceShader::Stripes, .diffuse = {0.15f, 0.45f, 0.80f},
                 .params = {12.0f, 0.0f, 0.0f, 0.0f}},
        Material{.name = "brushed_metal", .surface = SurfaceShader::NormalTint, .diffuse = glm::vec3(0.6f),
                 .specular = glm::vec3(0.8f), .exponent = 128.0f}};
    std::array<uint32_t, 4> sphereMaterials{};
    for (int b = 0; b < 4; ++b) {
        spheres[b].patches = true;
        spheres[b].phongShape = 0.75f;
        sphereMaterials[b] = add(scene, spheres[b]);
    }
    const uint32_t sphereMesh = add(scene, icosphereMesh("patch_sphere", 1));
    std::vector<glm::vec4> placed;
    for (int i = 0; i < kSphereCount; ++i) {
        glm::vec4 s;
        for (int attempt = 0; attempt < 10000; ++attempt) {
            float r = rng.range(0.9f, 2.0f);
            glm::vec3 extent = kCloudHalf - glm::vec3(r);
            s = {rng.range(-extent.x, extent.x), rng.range(-extent.y, extent.y), rng.range(-extent.z, extent.z), r};
            bool free = true;
            for (const glm::vec4& o : placed) free = free && glm::distance(glm::vec3(s), glm::vec3(o)) > s.w + o.w + 0.15f;
            if (free) break;
        }
        placed.push_back(s);
        addInstance(scene, sphereMesh, sphereMaterials[size_t(i % 4)],
                    glm::scale(glm::translate(glm::mat4(1.0f), glm::vec3(s)), glm::vec3(s.w)));
    }

    for (int i = 0; i < kLightCount; ++i) {
        glm::vec3 p(rng.range(-kCloudHalf.x, kCloudHalf.x), rng.range(-kCloudHalf.y, kCloudHalf.y + 2.0f),
                    rng.range(-kCloudHalf.z, kCloudHalf.z));
        float hue = float(i) / kLightCount * glm::two_pi<float>();
        glm::vec3 tint = 0.5f + 0.5f * glm::vec3(std::cos(hue), std::cos(hue - 2.094f), std::cos(hue + 2.094f));
        scene.lights.push_back({p, kLightRadius, tint * kLightIntensity});
    }
    scene.camera = {.position = {0.0f, 6.0f, 26.0f},
                    .target = {0.0f, -3.0f, 0.0f},
                    .up = {0, 1, 0},
                    .fovYDegrees = 60.0f,
                    .nearPlane = 0.5f,
                    .farPlane = 200.0f};
    return scene;
}

}  // namespace vb::procgen
