// "Ecosystem" (Burns & Hunt 2013, Table 1): 1,293,435 unique vertices,
// 431,145 unique and 1,744,380 rasterized triangles. Everything is flat
// triangle soup (exactly 3 vertices per triangle, as the table's ratio says);
// trees, bushes, grass and rocks are instanced over a terrain drawn once, and
// leaves sway under the foliage vertex shader (src/shaders/shared/foliage.h).
//
// Foliage meshes are modelled one unit tall: the vertex shader's sway is the
// object-space height, so the material amplitude is the displacement in
// metres at the top of a plant whatever its size.
#include <cmath>
#include <stdexcept>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "scene/procgen.h"

namespace vb::procgen {

namespace {

// Lights on a grid above the canopy; the radius is tuned so the GPU's per-tile light lists
// average 8 lights per covered pixel at 1920x1080 (Table 1: 8 lights per pixel).
constexpr int kEcosystemLightCount = 64;
constexpr float kEcosystemLightRadius = 30.5f;
// Scales the windowed inverse-square falloff (fragments/light.glsl) so a
// typical covered pixel receives an irradiance of about 1.
constexpr float kEcosystemLightIntensity = 385.0f;

constexpr uint64_t kTargetTriangles = 431'145, kTargetRasterized = 1'744'380;  // Table 1

constexpr float kTerrainHalf = 80.0f;
constexpr int kChunks = 4, kChunkQuads = 88;  // 352 x 352 quads in 4 x 4 meshes
constexpr int kSpecies = 3, kVariants = 6, kTreesPerVariant = 7;
constexpr int kLeavesPerTree[kSpecies] = {4600, 5200, 4000};  // broadleaf, conifer, birch
constexpr int kBushVariants = 4, kBushLeaves = 1000, kBushes = 60;
constexpr int kRockVariants = 4, kRocks = 120;
constexpr int kGrassVariants = 3, kGrassBlades = 40;
constexpr float kLightHeight = 14.0f;  // above the ground under each light

float terrainHeight(float x, float z) {
    float hills = 5.0f * (fbm(x / 35.0f + 100.0f, z / 35.0f + 100.0f, 1 << 16, 4, 71) - 0.5f) * 2.0f;
    // The far end rises, so the horizon is hillside rather than sky.
    return hills + 16.0f * glm::smoothstep(-10.0f, 80.0f, z) + 6.0f * glm::smoothstep(45.0f, 80.0f, std::abs(x));
}

struct Materials {
    uint32_t ground, bark, birchBark, rock, grass, bush, litter;
    uint32_t leaves[kSpecies];
};

Materials makeMaterials(Scene& scene) {
    uint32_t ground = add(scene, groundTexture());
    uint32_t bark = add(scene, barkTexture());
    uint32_t leaf = add(scene, leafTexture());
    auto foliage = [&](const char* name, glm::vec3 tint, float amplitude) {
        return add(scene, Material{.name = name,
                                   .vertex = VertexShader::Foliage,
                                   .surface = SurfaceShader::Leaf,
                                   .diffuse = tint,
                                   .specular = glm::vec3(0.08f),
                                   .exponent = 24.0f,
                                   .vertexParams = {amplitude, 1.7f},
                                   .texture = int32_t(leaf)});
    };
    Materials m;
    m.ground = add(scene, Material{.name = "forest_floor",
                                   .surface = SurfaceShader::Textured,
                                   .diffuse = glm::vec3(1.0f),
                                   .specular = glm::vec3(0.02f),
                                   .params = {0.25f, 0.25f, 0, 0},
                                   .texture = int32_t(ground)});
    m.bark = add(scene, Material{.name = "bark",
                                 .surface = SurfaceShader::Textured,
                                 .diffuse = glm::vec3(1.0f),
                                 .params = {1.0f, 1.0f, 0, 0},
                                 .texture = int32_t(bark)});
    m.birchBark = add(scene, Material{.name = "birch_bark",
                                      .surface = SurfaceShader::Noise,
                                      .diffuse = {0.85f, 0.83f, 0.78f},
                                      .params = {30.0f, 0, 0, 0}});
    m.rock = add(scene, Material{.name = "granite",
                                 .surface = SurfaceShader::Noise,
                                 .diffuse = {0.45f, 0.44f, 0.42f},
                                 .specular = glm::vec3(0.1f),
                                 .params = {4.0f, 0, 0, 0}});
    m.leaves[0] = foliage("oak_leaves", {1.0f, 1.0f, 0.9f}, 0.15f);
    m.leaves[1] = foliage("pine_needles", {0.55f, 0.75f, 0.6f}, 0.12f);
    m.leaves[2] = foliage("birch_leaves", {1.2f, 1.25f, 0.8f}, 0.18f);
    m.bush = foliage("bush_leaves", {0.8f, 0.95f, 0.7f}, 0.10f);
    m.grass = foliage("grass", {0.9f, 1.1f, 0.6f}, 0.08f);
    m.litter = add(scene, Material{.name = "leaf_litter",
                                   .surface = SurfaceShader::Leaf,
                                   .diffuse = {0.9f, 0.6f, 0.35f},
                                   .texture = int32_t(leaf)});
    return m;
}

// Leaf: a diamond of two triangles facing `n`, axis `d`, mapped base (0.5, 0)
// to tip (0.5, 1) in the leaf texture.
void leaf(MeshBuilder& m, const glm::vec3& c, const glm::vec3& n, const glm::vec3& d, float length, float width) {
    glm::vec3 right = glm::normalize(glm::cross(d, n)) * (0.5f * width);
    glm::vec3 base = c - 0.5f * length * d, tip = c + 0.5f * length * d;
    m.triangle(base, c + right, tip, {0.5f, 0.0f}, {1.0f, 0.5f}, {0.5f, 1.0f}, n);
    m.triangle(base, tip, c - right, {0.5f, 0.0f}, {0.5f, 1.0f}, {0.0f, 0.5f}, n);
}

// Random leaf orientation around an outward direction.
void leafAround(MeshBuilder& m, Rng& rng, const glm::vec3& pos, const glm::vec3& outward, float length, float aspect) {
    glm::vec3 n = glm::normalize(outward + 0.7f * rng.unitVector());
    glm::vec3 d = glm::cross(n, rng.unitVector());
    if (glm::dot(d, d) < 1e-6f) d = glm::cross(n, glm::vec3(0, 1, 0.3f));
    leaf(m, pos, n, glm::normalize(d), length, length * aspect);
}

struct Plant {
    Mesh trunk, canopy;
};

// Trunk from the origin, tapered and slightly bent, `segments` pieces.
void trunk(MeshBuilder& m, Rng& rng, float height, float r0, float r1, int segments, int sides) {
    glm::vec3 a(0.0f);
    float lean = rng.range(0.0f, 0.015f), dir = rng.range(0.0f, glm::two_pi<float>());
    for (int s = 0; s < segments; ++s) {
        float t0 = float(s) / segments, t1 = float(s + 1) / segments;
        glm::vec3 b(lean * t1 * t1 * std::cos(dir), height * t1, lean * t1 * t1 * std::sin(dir));
        m.tube(a, b, glm::mix(r0, r1, t0), glm::mix(r0, r1, t1), sides, false, s == segments - 1, 0.2f,
               0.3f * float(s));
        a = b;
    }
}

Plant broadleaf(Rng& rng, int leaves, int variant) {
    MeshBuilder bark("oak_trunk_" + std::to_string(variant), true),
        crown("oak_canopy_" + std::to_string(variant), true);
    crown.reserve(6 * size_t(leaves), 2 * size_t(leaves));
    trunk(bark, rng, 0.5f, 0.03f, 0.017f, 5, 7);
    struct Blob {
        glm::vec3 c, r;
    };
    std::vector<Blob> blobs{{{0, 0.74f, 0}, glm::vec3(0.2f, 0.16f, 0.2f)}};
    int branches = 5 + int(rng.below(3));
    for (int i = 0; i < branches; ++i) {
        float a = glm::two_pi<float>() * (float(i) + rng.range(-0.3f, 0.3f)) / float(branches);
        glm::vec3 start(0, rng.range(0.33f, 0.48f), 0);
        glm::vec3 end = start + glm::vec3(std::cos(a) * rng.range(0.14f, 0.22f), rng.range(0.12f, 0.24f),
                                          std::sin(a) * rng.range(0.14f, 0.22f));
        bark.tube(start, end, 0.011f, 0.004f, 5, false, true, 0.2f);
        float r = rng.range(0.12f, 0.18f);
        blobs.push_back({end + glm::vec3(0, 0.04f, 0), glm::vec3(r, 0.8f * r, r)});
    }
    float total = 0.0f;
    for (const Blob& b : blobs) total += b.r.x * b.r.x;
    for (int i = 0; i < leaves; ++i) {
        float pick = rng.uniform() * total;
        size_t k = 0;
        while (k + 1 < blobs.size() && (pick -= blobs[k].r.x * blobs[k].r.x) > 0.0f) ++k;
        glm::vec3 dir = rng.unitVector();
        glm::vec3 pos = blobs[k].c + dir * blobs[k].r * (0.6f + 0.4f * std::sqrt(rng.uniform()));
        leafAround(crown, rng, pos, dir, rng.range(0.022f, 0.032f), 0.5f);
    }
    return {bark.take(), crown.take()};
}

Plant conifer(Rng& rng, int leaves, int variant) {
    MeshBuilder bark("pine_trunk_" + std::to_string(variant), true),
        crown("pine_canopy_" + std::to_string(variant), true);
    crown.reserve(6 * size_t(leaves), 2 * size_t(leaves));
    trunk(bark, rng, 0.98f, 0.022f, 0.004f, 6, 7);
    // Layered cone: whorls of drooping sprays, widest at the bottom.
    float tiers = rng.range(8.0f, 11.0f);
    for (int i = 0; i < leaves; ++i) {
        float y = 0.12f + 0.88f * (1.0f - std::sqrt(rng.uniform()));
        float t = (y - 0.12f) / 0.88f;
        float tier = y * tiers - std::floor(y * tiers);
        float radius = (0.26f * std::pow(1.0f - t, 0.9f) + 0.01f) * (0.7f + 0.3f * tier);
        float a = rng.range(0.0f, glm::two_pi<float>()), rho = radius * (0.5f + 0.5f * std::sqrt(rng.uniform()));
        glm::vec3 out(std::cos(a), 0.0f, std::sin(a));
        glm::vec3 pos = out * rho + glm::vec3(0, y - 0.35f * rho, 0);
        leafAround(crown, rng, pos, glm::normalize(out + glm::vec3(0, 0.6f, 0)), rng.range(0.024f, 0.034f), 0.25f);
    }
    return {bark.take(), crown.take()};
}

Plant birch(Rng& rng, int leaves, int variant) {
    MeshBuilder bark("birch_trunk_" + std::to_string(variant), true),
        crown("birch_canopy_" + std::to_string(variant), true);
    crown.reserve(6 * size_t(leaves), 2 * size_t(leaves));
    trunk(bark, rng, 0.82f, 0.017f, 0.006f, 5, 6);
    glm::vec3 c(rng.range(-0.02f, 0.02f), 0.68f, rng.range(-0.02f, 0.02f)), r(0.15f, 0.3f, 0.15f);
    for (int i = 0; i < leaves; ++i) {
        glm::vec3 dir = rng.unitVector();
        glm::vec3 pos = c + dir * r * (0.55f + 0.45f * std::sqrt(rng.uniform()));
        leafAround(crown, rng, pos, dir, rng.range(0.016f, 0.022f), 0.6f);
    }
    return {bark.take(), crown.take()};
}

Mesh bush(Rng& rng, int variant) {
    MeshBuilder m("bush_" + std::to_string(variant), true);
    m.reserve(6 * kBushLeaves, 2 * kBushLeaves);
    for (int i = 0; i < kBushLeaves; ++i) {
        glm::vec3 dir = rng.unitVector();
        dir.y = std::abs(dir.y);
        glm::vec3 pos =
            glm::vec3(0, 0.4f, 0) + dir * glm::vec3(0.55f, 0.6f, 0.55f) * (0.5f + 0.5f * std::sqrt(rng.uniform()));
        leafAround(m, rng, pos, dir, rng.range(0.07f, 0.1f), 0.55f);
    }
    return m.take();
}

// Tuft of blades, each a tapered quad and a tip triangle, leaning outward.
Mesh grassTuft(Rng& rng, int variant) {
    MeshBuilder m("grass_" + std::to_string(variant), true);
    int blades = kGrassBlades + variant;  // different sizes: the instance count fills the budget finer
    for (int i = 0; i < blades; ++i) {
        glm::vec2 base = rng.inDisk(0.22f);
        glm::vec3 b(base.x, 0.0f, base.y);
        float a = rng.range(0.0f, glm::two_pi<float>());
        glm::vec3 lean = glm::vec3(std::cos(a), 0, std::sin(a)) * rng.range(0.1f, 0.35f);
        glm::vec3 side(-lean.z, 0, lean.x);
        side = glm::normalize(side) * rng.range(0.012f, 0.02f);
        float h = rng.range(0.6f, 1.0f);
        glm::vec3 mid = b + glm::vec3(0, 0.55f * h, 0) + 0.35f * lean, tip = b + glm::vec3(0, h, 0) + lean;
        glm::vec3 front = glm::cross(side, mid - b);
        glm::vec3 p[4] = {b - side, b + side, mid + 0.6f * side, mid - 0.6f * side};
        glm::vec2 uv[4] = {{0.4f, 0.0f}, {0.6f, 0.0f}, {0.56f, 0.55f}, {0.44f, 0.55f}};
        m.quad(p, uv, front);
        m.triangle(mid - 0.6f * side, mid + 0.6f * side, tip, {0.44f, 0.55f}, {0.56f, 0.55f}, {0.5f, 1.0f}, front);
    }
    return m.take();
}

Mesh rockMesh(Rng& rng, int variant) {
    MeshBuilder m("rock_" + std::to_string(variant), true);
    m.rock(glm::mat4(1.0f), glm::vec3(1.0f, rng.range(0.5f, 0.8f), rng.range(0.7f, 1.0f)), 2, 0.14f, rng, 0.5f);
    return m.take();
}

// Uniform scale, random yaw and a slight tilt, standing on the terrain.
glm::mat4 placement(Rng& rng, glm::vec2 p, float scale, float sink, float maxTilt) {
    glm::vec3 pos(p.x, terrainHeight(p.x, p.y) - sink * scale, p.y);
    glm::mat4 m = frame(pos, rng.range(0.0f, glm::two_pi<float>()), rng.range(-maxTilt, maxTilt));
    return glm::scale(m, glm::vec3(scale));
}

void terrain(Scene& scene, uint32_t material) {
    const int n = kChunks * kChunkQuads;
    const float step = 2.0f * kTerrainHalf / float(n);
    std::vector<float> height(size_t(n + 1) * (n + 1));
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            height[size_t(j) * (n + 1) + i] =
                terrainHeight(-kTerrainHalf + step * float(i), -kTerrainHalf + step * float(j));
    auto point = [&](int i, int j) {
        return glm::vec3(-kTerrainHalf + step * float(i), height[size_t(j) * (n + 1) + i],
                         -kTerrainHalf + step * float(j));
    };
    for (int cj = 0; cj < kChunks; ++cj)
        for (int ci = 0; ci < kChunks; ++ci) {
            MeshBuilder m("terrain_" + std::to_string(ci) + "_" + std::to_string(cj), true);
            m.reserve(6 * kChunkQuads * kChunkQuads, 2 * kChunkQuads * kChunkQuads);
            for (int j = cj * kChunkQuads; j < (cj + 1) * kChunkQuads; ++j)
                for (int i = ci * kChunkQuads; i < (ci + 1) * kChunkQuads; ++i) {
                    glm::vec3 p[4] = {point(i, j), point(i + 1, j), point(i + 1, j + 1), point(i, j + 1)};
                    glm::vec2 uv[4];
                    for (int k = 0; k < 4; ++k) uv[k] = glm::vec2(p[k].x, p[k].z);
                    m.quad(p, uv, {0, 1, 0});
                }
            addInstance(scene, add(scene, m.take()), material);
        }
}

}  // namespace

Scene makeEcosystem() {
    Scene scene;
    scene.name = "ecosystem";
    scene.clearColor = {0.45f, 0.6f, 0.8f};
    Materials mat = makeMaterials(scene);
    Rng rng(0x5EED0002);
    terrain(scene, mat.ground);

    // Unique plants; instanced below.
    struct Kind {
        uint32_t trunk, canopy, species;
    };
    std::vector<Kind> trees;
    for (int s = 0; s < kSpecies; ++s)
        for (int v = 0; v < kVariants; ++v) {
            Plant p = s == 0   ? broadleaf(rng, kLeavesPerTree[s], v)
                      : s == 1 ? conifer(rng, kLeavesPerTree[s], v)
                               : birch(rng, kLeavesPerTree[s], v);
            trees.push_back({add(scene, std::move(p.trunk)), add(scene, std::move(p.canopy)), uint32_t(s)});
        }
    std::vector<uint32_t> bushes, rocks, grass;
    for (int v = 0; v < kBushVariants; ++v) bushes.push_back(add(scene, bush(rng, v)));
    for (int v = 0; v < kRockVariants; ++v) rocks.push_back(add(scene, rockMesh(rng, v)));
    for (int v = 0; v < kGrassVariants; ++v) grass.push_back(add(scene, grassTuft(rng, v)));

    // Trees by dart throwing (at least 7 m apart), clear of the camera.
    const float scales[kSpecies][2] = {{10.0f, 15.0f}, {13.0f, 20.0f}, {11.0f, 16.0f}};
    std::vector<glm::vec2> spots;
    for (int i = 0; i < kSpecies * kVariants * kTreesPerVariant; ++i) {
        glm::vec2 p;
        for (int attempt = 0; attempt < 1000; ++attempt) {
            p = {rng.range(-76.0f, 76.0f), rng.range(-58.0f, 76.0f)};
            bool free = true;
            for (const glm::vec2& q : spots) free = free && glm::distance(p, q) > 7.0f;
            if (free) break;
        }
        spots.push_back(p);
        const Kind& k = trees[size_t(i) % trees.size()];
        glm::mat4 m = placement(rng, p, rng.range(scales[k.species][0], scales[k.species][1]), 0.01f, 0.04f);
        addInstance(scene, k.trunk, k.species == 2 ? mat.birchBark : mat.bark, m);
        addInstance(scene, k.canopy, mat.leaves[k.species], m);
    }
    auto anywhere = [&](float margin) {
        // Denser toward the camera end, where the detail is seen.
        float u = rng.uniform();
        return glm::vec2(rng.range(-kTerrainHalf + margin, kTerrainHalf - margin),
                         -kTerrainHalf + margin + (2.0f * (kTerrainHalf - margin)) * u * u);
    };
    for (int i = 0; i < kBushes; ++i)
        addInstance(scene, bushes[size_t(i) % bushes.size()], mat.bush,
                    placement(rng, anywhere(4.0f), rng.range(0.8f, 1.8f), 0.05f, 0.1f));
    for (int i = 0; i < kRocks; ++i)
        addInstance(scene, rocks[size_t(i) % rocks.size()], mat.rock,
                    placement(rng, anywhere(2.0f), rng.range(0.3f, 1.6f), 0.3f, 0.3f));

    // Leaf litter (drawn once) takes the unique budget left, grass tufts the
    // rasterized budget left: the totals land on Table 1.
    SceneStats stats = computeStats(scene);
    uint64_t grassUnique = 0;
    for (uint32_t g : grass) grassUnique += scene.meshes[g].triangleCount();
    if (stats.uniqueTriangles + grassUnique > kTargetTriangles)
        throw std::logic_error("ecosystem: fixed content exceeds the Table 1 budget");
    uint64_t litterCount = kTargetTriangles - stats.uniqueTriangles - grassUnique;
    MeshBuilder litter("leaf_litter", true);
    litter.reserve(3 * litterCount, litterCount);
    for (uint64_t i = 0; i < litterCount; ++i) {
        // Half under the trees, half spread toward the camera.
        glm::vec2 p = i % 2 ? spots[rng.below(uint32_t(spots.size()))] + rng.inDisk(5.0f) : anywhere(1.0f);
        p = glm::clamp(p, glm::vec2(-kTerrainHalf + 0.5f), glm::vec2(kTerrainHalf - 0.5f));
        glm::vec3 c(p.x, terrainHeight(p.x, p.y) + 0.03f, p.y);
        float size = rng.range(0.06f, 0.12f), yaw = rng.range(0.0f, glm::two_pi<float>());
        glm::vec3 d(std::cos(yaw), rng.range(-0.15f, 0.15f), std::sin(yaw)), r(-d.z, 0.0f, d.x);
        litter.triangle(c + size * d, c - 0.5f * size * d + 0.35f * size * r, c - 0.5f * size * d - 0.35f * size * r,
                        {0.5f, 1.0f}, {0.15f, 0.2f}, {0.85f, 0.2f}, {0, 1, 0});
    }
    addInstance(scene, add(scene, litter.take()), mat.litter);
    stats = computeStats(scene);

    // Variants have 120, 123 and 126 triangles. Start from an even mix, then
    // move tufts up one variant (+3 triangles) to use the remainder.
    int64_t budget = int64_t(kTargetRasterized) - int64_t(stats.rasterizedTriangles);
    int64_t mean = 0;
    for (uint32_t g : grass) mean += scene.meshes[g].triangleCount();
    int64_t tufts = budget * int64_t(grass.size()) / mean, used = 0;
    for (int64_t i = 0; i < tufts; ++i) used += scene.meshes[grass[size_t(i) % grass.size()]].triangleCount();
    int64_t upgrades = (budget - used) / 3;
    for (int64_t i = 0; i < tufts; ++i) {
        size_t v = size_t(i) % grass.size();
        if (upgrades > 0 && v + 1 < grass.size()) {
            ++v;
            --upgrades;
        }
        addInstance(scene, grass[v], mat.grass, placement(rng, anywhere(1.0f), rng.range(0.35f, 0.7f), 0.02f, 0.15f));
    }

    const int cols = int(std::lround(std::sqrt(float(kEcosystemLightCount))));
    const int rows = (kEcosystemLightCount + cols - 1) / cols;
    for (int i = 0; i < kEcosystemLightCount; ++i) {
        float x = -kTerrainHalf + 2.0f * kTerrainHalf * (float(i % cols) + 0.5f) / float(cols);
        float z = -kTerrainHalf + 2.0f * kTerrainHalf * (float(i / cols) + 0.5f) / float(rows);
        glm::vec3 color = glm::mix(glm::vec3(1.0f, 0.9f, 0.75f), glm::vec3(0.75f, 0.85f, 1.0f), rng.uniform()) *
                          kEcosystemLightIntensity;
        scene.lights.push_back({{x, terrainHeight(x, z) + kLightHeight, z}, kEcosystemLightRadius, color});
    }

    glm::vec3 eye(0.0f, terrainHeight(0.0f, -74.0f) + 5.0f, -74.0f);
    scene.camera = {.position = eye,
                    .target = {0.0f, terrainHeight(0.0f, 0.0f) - 2.0f, 0.0f},
                    .up = {0, 1, 0},
                    .fovYDegrees = 60.0f,
                    .nearPlane = 0.1f,
                    .farPlane = 400.0f};
    return scene;
}

}  // namespace vb::procgen
