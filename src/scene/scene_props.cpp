// "Props": a few glTF-like PBR objects of tens of thousands of triangles each
// on an empty background, like a product shot or the sample viewer's
// helmet: base color, normal and metal-rough maps on every object, occlusion
// and emissive maps on some. Most of the frame is background, so the costs a
// pipeline pays per screen rather than per shaded pixel show (DESIGN.md).
#include <cmath>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "scene/procgen.h"

namespace vb::procgen {

namespace {

constexpr uint32_t kMapSize = 512;
constexpr float kPi = glm::pi<float>();

float tiled(float u, float v, int period, int octaves, uint32_t seed) {
    return fbm(u * float(period), v * float(period), period, octaves, seed);
}

// A sealed steel orb of riveted panels (uv: 8 x 4 panels over the sphere).
PbrTexel orbTexel(float u, float v) {
    float x = u * 8.0f, y = v * 4.0f;
    float fx = x - std::floor(x), fy = y - std::floor(y);
    float seam = std::min(std::min(fx, 1.0f - fx) * 2.0f, std::min(fy, 1.0f - fy));  // panel cells are 2:1 in uv
    glm::vec2 r(std::fmod(fx * 6.0f, 1.0f) - 0.5f, std::min(fy, 1.0f - fy) * 12.0f - 0.5f);
    float rivet = std::exp(-glm::dot(r, r) * 30.0f) * (std::min(fy, 1.0f - fy) < 0.09f ? 1.0f : 0.0f);
    float wear = tiled(u, v, 8, 4, 501);
    float panel = valueNoise(std::floor(x) + 0.5f, std::floor(y) + 0.5f, 64, 502);
    // Painted panels worn through to bare steel where `wear` is high: without
    // an environment bare metal renders near black, paint does not.
    float bare = glm::smoothstep(0.62f, 0.68f, wear);
    PbrTexel t;
    glm::vec3 paint = glm::mix(glm::vec3(0.55f, 0.16f, 0.10f), glm::vec3(0.62f, 0.52f, 0.30f), panel);
    t.color = glm::mix(paint * (0.9f + 0.15f * wear), glm::vec3(0.62f, 0.63f, 0.66f), bare);
    t.metallic = bare;
    t.roughness = glm::mix(0.45f, 0.3f, bare);
    t.height = 0.6f + 0.4f * rivet - 0.05f * bare;
    t.occlusion = 1.0f;
    if (seam < 0.02f) {
        t.color = glm::vec3(0.08f), t.metallic = 0.0f, t.roughness = 0.9f, t.height = 0.1f;
        t.occlusion = 0.3f;
    } else if (seam < 0.05f) {
        t.occlusion = 0.3f + 0.7f * (seam - 0.02f) / 0.03f;
    }
    return t;
}

// A glazed vase: celadon, a cobalt band of painted scrolls, crackle in the glaze.
PbrTexel vaseTexel(float u, float v) {
    float crackle = std::abs(tiled(u, v, 16, 3, 511) - 0.5f);
    float band = std::abs(v - 0.55f);
    PbrTexel t;
    t.color = glm::vec3(0.52f, 0.68f, 0.58f) * (0.92f + 0.1f * tiled(u, v, 4, 3, 512));
    if (band < 0.12f) {
        float scroll = std::sin(2.0f * kPi * (u * 12.0f + 0.3f * std::sin(2.0f * kPi * v * 10.0f)));
        if (band > 0.1f || scroll > 0.6f) t.color = glm::vec3(0.08f, 0.15f, 0.50f);
    }
    t.roughness = 0.12f + 0.1f * tiled(u, v, 8, 2, 513);
    t.height = crackle < 0.02f ? 0.35f : 0.5f;
    if (crackle < 0.02f) t.color *= 0.85f;
    // The foot and the inside of the lip see less of the room.
    t.occlusion = 0.55f + 0.45f * glm::smoothstep(0.0f, 0.15f, v) * (1.0f - 0.6f * glm::smoothstep(0.93f, 1.0f, v));
    return t;
}

// A knot of dark stone carved with glowing runes along the tube.
PbrTexel knotTexel(float u, float v) {
    float stone = tiled(u, v, 16, 4, 521);
    float cellU = u * 24.0f, cellV = v * 4.0f;
    int cu = int(std::floor(cellU)), cv = int(std::floor(cellV));
    float fu = cellU - float(cu), fv = cellV - float(cv);
    // A rune: a few strokes chosen per cell, in the band around the tube's side.
    uint32_t bits = uint32_t(valueNoise(float(cu) + 0.5f, 0.5f, 1 << 16, 522) * 255.0f);
    bool rune = false;
    if ((cv == 1 || cv == 3) && fu > 0.2f && fu < 0.8f && fv > 0.15f && fv < 0.85f) {
        rune = ((bits & 1) && std::abs(fu - 0.5f) < 0.09f) || ((bits & 2) && std::abs(fv - 0.3f) < 0.08f) ||
               ((bits & 4) && std::abs(fv - 0.7f) < 0.08f) || ((bits & 8) && std::abs(fu - fv) < 0.09f) ||
               ((bits & 16) && std::abs(fu + fv - 1.0f) < 0.09f);
    }
    PbrTexel t;
    t.color = glm::vec3(0.10f, 0.09f, 0.11f) * (0.7f + 0.6f * stone);
    t.roughness = 0.35f + 0.4f * stone;
    t.height = 0.5f + 0.2f * stone;
    t.occlusion = 0.8f + 0.2f * stone;
    if (rune) t.color = glm::vec3(0.9f, 0.45f, 0.1f), t.height = 0.2f, t.emissive = glm::vec3(1.0f, 0.5f, 0.12f);
    return t;
}

// A rounded chest: oak boards with two brass bands and a latch plate.
PbrTexel chestTexel(float u, float v) {
    float board = v * 6.0f;
    float fb = board - std::floor(board);
    float warp = tiled(u, v, 4, 3, 531);
    float rings = 0.5f + 0.5f * std::sin(2.0f * kPi * (fb * 3.0f + 3.0f * warp + std::floor(board) * 0.41f));
    PbrTexel t;
    t.color = glm::mix(glm::vec3(0.28f, 0.16f, 0.08f), glm::vec3(0.55f, 0.36f, 0.19f), 0.3f + 0.6f * rings);
    t.roughness = 0.55f + 0.2f * (1.0f - rings);
    t.height = 0.5f + 0.1f * rings;
    t.occlusion = 1.0f;
    if (fb < 0.04f || fb > 0.96f) t.color *= 0.4f, t.height = 0.15f, t.occlusion = 0.5f;
    for (float c : {0.2f, 0.8f}) {
        float d = std::abs(std::fmod(u * 2.0f, 1.0f) - c) * 2.0f;  // two bands, repeated on both halves
        if (d < 0.06f) {
            float dent = tiled(u, v, 32, 2, 532);
            t.color = glm::vec3(0.92f, 0.70f, 0.38f) * (0.85f + 0.2f * dent);
            t.metallic = 1.0f;
            t.roughness = 0.3f + 0.2f * dent;
            t.height = 0.8f;
            t.occlusion = 1.0f;
        } else if (d < 0.09f) {
            t.occlusion = std::min(t.occlusion, 0.45f + 0.55f * (d - 0.06f) / 0.03f);
        }
    }
    return t;
}

// Signed power: the superellipsoid's rounded-box shape.
float spow(float x, float e) { return std::copysign(std::pow(std::abs(x), e), x); }

}  // namespace

Scene makeProps() {
    Scene scene;
    scene.name = "props";
    scene.clearColor = {0.05f, 0.05f, 0.06f};

    PbrMaps orbMaps = addPbrMaps(scene, "orb", kMapSize, 0.004f, PbrMaps::kOcclusion, orbTexel);
    PbrMaps vaseMaps = addPbrMaps(scene, "vase", kMapSize, 0.002f, PbrMaps::kOcclusion, vaseTexel);
    PbrMaps knotMaps = addPbrMaps(scene, "knot", kMapSize, 0.004f, PbrMaps::kOcclusion | PbrMaps::kEmissive, knotTexel);
    PbrMaps chestMaps = addPbrMaps(scene, "chest", kMapSize, 0.004f, PbrMaps::kOcclusion, chestTexel);
    uint32_t orbMat = add(scene, pbrMaterial("riveted_steel", orbMaps));
    uint32_t vaseMat = add(scene, pbrMaterial("celadon_glaze", vaseMaps));
    uint32_t knotMat = add(scene, pbrMaterial("rune_stone", knotMaps, -1.0f, glm::vec3(3.0f)));
    uint32_t chestMat = add(scene, pbrMaterial("oak_and_brass", chestMaps));

    constexpr float kSpacing = 1.75f;
    const float xs[4] = {-1.5f * kSpacing, -0.5f * kSpacing, 0.5f * kSpacing, 1.5f * kSpacing};

    MeshBuilder orb("orb");
    orb.lathe(frame({xs[0], 0.75f, 0.0f}), 192, 96,
              [](float t) { return glm::vec2(0.72f * std::sin(kPi * t), -0.72f * std::cos(kPi * t)); }, {1.0f, 1.0f});
    addInstance(scene, add(scene, orb.take()), orbMat);

    MeshBuilder vase("vase");
    vase.lathe(frame({xs[1], 0.0f, 0.0f}), 160, 96,
               [](float t) {
                   // Foot, belly, neck and a lip folded inwards (the last 8%).
                   if (t < 0.92f) {
                       float k = t / 0.92f;
                       float r = 0.22f + 0.36f * std::sin(kPi * std::min(k * 1.25f, 1.0f)) * (1.0f - 0.3f * k) +
                                 0.1f * glm::smoothstep(0.8f, 1.0f, k);
                       return glm::vec2(r, 1.6f * k);
                   }
                   float k = (t - 0.92f) / 0.08f;
                   return glm::vec2(0.32f - 0.05f * k, 1.6f - 0.12f * k);
               },
               {2.0f, 1.0f});
    addInstance(scene, add(scene, vase.take()), vaseMat);

    // A (2, 3) torus knot swept by a circle, standing in the xy plane.
    MeshBuilder knot("knot");
    const glm::vec3 knotCentre(xs[2], 0.8f, 0.0f);
    auto curve = [](float a) {
        float r = 2.0f + std::cos(3.0f * a);
        return 0.22f * glm::vec3(r * std::cos(2.0f * a), r * std::sin(2.0f * a), -std::sin(3.0f * a));
    };
    knot.surface(
        480, 40,
        [&](float s, float t) {
            float a = 2.0f * kPi * s, h = 1e-3f;
            glm::vec3 p = curve(a), tangent = glm::normalize(curve(a + h) - curve(a - h));
            glm::vec3 n = glm::normalize(glm::cross(tangent, glm::vec3(0, 0, 1)));
            glm::vec3 b = glm::cross(tangent, n);
            float phi = 2.0f * kPi * t;
            return knotCentre + p + 0.12f * (std::cos(phi) * n + std::sin(phi) * b);
        },
        {1.0f, 1.0f});
    addInstance(scene, add(scene, knot.take()), knotMat);

    // A chest: a superellipsoid, boxy with rounded edges.
    MeshBuilder chest("chest");
    const glm::vec3 chestCentre(xs[3], 0.5f, 0.0f), half(0.7f, 0.5f, 0.45f);
    chest.surface(
        160, 96,
        [&](float s, float t) {
            float a = 2.0f * kPi * s, b = kPi * (t - 0.5f);
            const float e = 0.25f;
            return chestCentre + half * glm::vec3(spow(std::cos(b), e) * spow(std::cos(a), e), spow(std::sin(b), e),
                                                  -spow(std::cos(b), e) * spow(std::sin(a), e));
        },
        {2.0f, 1.0f}, true);
    addInstance(scene, add(scene, chest.take()), chestMat);

    // A key light, a fill, a rim light behind, and the sun (ordered by type).
    scene.lights.push_back({{-3.0f, 3.5f, 4.0f}, 14.0f, glm::vec3(1.0f, 0.92f, 0.8f) * 28.0f});
    scene.lights.push_back({{4.0f, 2.0f, 3.5f}, 12.0f, glm::vec3(0.7f, 0.8f, 1.0f) * 14.0f});
    scene.lights.push_back({{0.5f, 3.0f, -3.0f}, 10.0f, glm::vec3(1.0f) * 20.0f});
    scene.lights.push_back({.color = glm::vec3(1.0f, 0.97f, 0.9f) * 0.6f,
                            .type = LightType::Directional,
                            .direction = glm::normalize(glm::vec3(0.3f, -0.7f, -0.6f))});

    scene.camera = {.position = {0.0f, 1.45f, 5.3f}, .target = {0.0f, 0.7f, 0.0f}, .up = {0, 1, 0},
                    .fovYDegrees = 40.0f, .nearPlane = 0.1f, .farPlane = 50.0f};
    return scene;
}

}  // namespace vb::procgen
