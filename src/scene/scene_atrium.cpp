// "Atrium": real content the project owns, shaped like an architectural glTF
// interior (a basilica-like hall). About 250k triangles in 25 glTF
// metallic-roughness materials, each with base color, normal and
// metal-rough maps made at load (stone, brick, plaster, fabric, wood,
// metal), alpha-masked plants, columns, arches and hanging cloth, lit by a
// few point and spot lights and the sun. Real content puts 4-8 lights on a
// pixel, not the paper's 24-32, so the light loop no longer hides the rest
// of the frame's cost (DESIGN.md).
#include <cmath>
#include <stdexcept>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "scene/procgen.h"

namespace vb::procgen {

namespace {

constexpr uint32_t kMapSize = 256;
constexpr float kPi = glm::pi<float>();

// The hall: nave |x| < kNave (arcade walls kNave +- kWall/2), aisles out to
// kOuter, columns every kBay along z from kFirstColumn.
constexpr float kOuter = 10.0f, kNave = 5.0f, kWall = 0.6f;
constexpr float kBack = -26.0f, kFront = 16.0f;
constexpr float kBay = 4.0f, kFirstColumn = 14.0f;
constexpr int kColumns = 10;                 // per side
constexpr float kSpring = 6.25f;             // top of the abacus, where the arches spring
constexpr float kAbacusHalf = 0.65f;
constexpr float kIntrados = 0.5f * kBay - kAbacusHalf;  // arch inner radius
constexpr float kSpandrelTop = 8.6f, kCourseTop = 8.9f, kVaultBase = 11.5f;
constexpr float kVaultRadius = kNave - 0.5f * kWall;

float tiled(float u, float v, int period, int octaves, uint32_t seed) {
    return fbm(u * float(period), v * float(period), period, octaves, seed);
}

// A course of blocks: `cols` x `rows` per texture, odd rows shifted half a
// block when `bond`. edge: distance to the nearest joint in texture units.
struct Cell {
    int x, y;
    float edge;
};
Cell cellAt(float u, float v, int cols, int rows, bool bond) {
    float y = v * float(rows);
    int iy = int(std::floor(y));
    float x = u * float(cols) + (bond && (iy & 1) ? 0.5f : 0.0f);
    int ix = int(std::floor(x));
    float fx = x - float(ix), fy = y - float(iy);
    ix = ((ix % cols) + cols) % cols;
    float ex = std::min(fx, 1.0f - fx) / float(cols), ey = std::min(fy, 1.0f - fy) / float(rows);
    return {ix, iy, std::min(ex, ey)};
}
float cellHash(const Cell& c, uint32_t seed) { return valueNoise(float(c.x) + 0.5f, float(c.y) + 0.5f, 1 << 16, seed); }

// Masonry: blocks of `tone` varied per block, recessed joints of `joint` width.
PbrTexel masonry(float u, float v, int cols, int rows, bool bond, glm::vec3 tone, glm::vec3 mortar, float joint,
                 float roughness, uint32_t seed) {
    Cell c = cellAt(u, v, cols, rows, bond);
    float grain = tiled(u, v, 32, 3, seed);
    PbrTexel t;
    float j = glm::smoothstep(0.5f * joint, joint, c.edge);
    t.color = glm::mix(mortar * (0.9f + 0.2f * grain), tone * (0.8f + 0.4f * cellHash(c, seed + 1)) * (0.9f + 0.2f * grain), j);
    t.height = 0.6f * j + 0.15f * grain;
    t.roughness = glm::mix(0.95f, roughness, j);
    return t;
}

// Veined stone: warped sine veins over a base tone.
PbrTexel marble(float u, float v, glm::vec3 base, glm::vec3 vein, float roughness, uint32_t seed) {
    float w = tiled(u, v, 4, 5, seed);
    float s = std::abs(std::sin(kPi * (2.0f * (u + v) + 6.0f * w)));
    float veins = std::pow(1.0f - s, 8.0f);
    PbrTexel t;
    t.color = glm::mix(base * (0.92f + 0.16f * tiled(u, v, 16, 2, seed + 7)), vein, veins);
    t.height = 0.5f - 0.1f * veins;
    t.roughness = roughness + 0.1f * veins;
    return t;
}

// Woven cloth: over-under threads `threads` per texture.
float weave(float u, float v, int threads) {
    float a = std::sin(2.0f * kPi * u * float(threads)), b = std::sin(2.0f * kPi * v * float(threads));
    bool over = (int(std::floor(u * threads)) + int(std::floor(v * threads))) & 1;
    return 0.5f + 0.5f * (over ? std::abs(a) : std::abs(b));
}

// Wood grain along u, `planks` boards across v (0: one piece).
PbrTexel wood(float u, float v, int planks, glm::vec3 light, glm::vec3 dark, float roughness, uint32_t seed) {
    int plank = planks > 0 ? int(v * float(planks)) : 0;
    float t0 = planks > 0 ? v * float(planks) - float(plank) : v;
    float warp = tiled(u, v, 4, 3, seed);
    float rings = 0.5f + 0.5f * std::sin(2.0f * kPi * (t0 * 4.0f + 2.5f * warp + float(plank) * 0.37f));
    PbrTexel t;
    t.color = glm::mix(dark, light, 0.3f + 0.55f * rings * tiled(u, v, 32, 2, seed + 3));
    t.height = 0.5f + 0.1f * rings;
    t.roughness = roughness + 0.15f * (1.0f - rings);
    if (planks > 0 && (t0 < 0.03f || t0 > 0.97f)) t.color *= 0.4f, t.height = 0.1f, t.roughness = 0.9f;
    return t;
}

// Metal with hammered relief; `rust` of the surface (noise above 1 - rust) turns dielectric.
PbrTexel metal(float u, float v, glm::vec3 color, float roughness, float rust, glm::vec3 rustColor, uint32_t seed) {
    float dents = tiled(u, v, 16, 3, seed);
    float spots = tiled(u, v, 4, 4, seed + 5);
    float r = glm::smoothstep(1.0f - rust, 1.0f - rust + 0.08f, spots);
    float scratch = std::pow(std::abs(std::sin(kPi * (u * 40.0f + 3.0f * tiled(u, v, 8, 2, seed + 9)))), 40.0f);
    PbrTexel t;
    t.color = glm::mix(color * (0.9f + 0.2f * dents), rustColor * (0.8f + 0.4f * dents), r);
    t.metallic = 1.0f - r;
    t.roughness = glm::mix(roughness + 0.15f * scratch, 0.85f, r);
    t.height = 0.5f + 0.2f * dents + 0.1f * r;
    return t;
}

// Hanging cloth: a weave, a border and an emblem (a disc or a diamond), the
// texture spanning the whole banner.
PbrTexel banner(float u, float v, glm::vec3 field, glm::vec3 trim, bool diamond) {
    float th = weave(u, v, 64);
    float border = std::min(std::min(u, 1.0f - u), std::min(v, 1.0f - v));
    glm::vec2 d(u - 0.5f, (v - 0.45f) * 0.5f);
    float emblem = diamond ? std::abs(d.x) + std::abs(d.y) : glm::length(d) * 1.3f;
    PbrTexel t;
    t.color = field;
    if (border < 0.06f || (emblem < 0.28f && emblem > 0.2f) || emblem < 0.08f) t.color = trim;
    t.color *= 0.8f + 0.25f * th;
    t.height = 0.5f + 0.3f * th;
    t.roughness = 0.9f;
    return t;
}

struct MaterialDef {
    const char* name;
    float rise;  // normal-map strength
    std::function<PbrTexel(float, float)> texel;
    float alphaCutoff = -1.0f;
};

// The 25 materials, in the order of Atrium's fields below.
std::vector<MaterialDef> materialDefs() {
    return {
        {"nave_floor_marble", 0.02f,
         [](float u, float v) {
             Cell c = cellAt(u, v, 4, 4, false);
             bool dark = (c.x + c.y) & 1;
             PbrTexel t = marble(u, v, dark ? glm::vec3(0.30f, 0.30f, 0.32f) : glm::vec3(0.86f, 0.84f, 0.80f),
                                 dark ? glm::vec3(0.7f) : glm::vec3(0.45f, 0.44f, 0.42f), 0.18f, 101);
             if (c.edge < 0.004f) t.color = glm::vec3(0.25f), t.height = 0.0f, t.roughness = 0.9f;
             return t;
         }},
        {"aisle_floor_terracotta", 0.03f,
         [](float u, float v) {
             return masonry(u, v, 8, 8, false, {0.62f, 0.32f, 0.20f}, glm::vec3(0.55f, 0.52f, 0.47f), 0.006f, 0.7f, 111);
         }},
        {"column_marble", 0.01f,
         [](float u, float v) { return marble(u, v, {0.90f, 0.86f, 0.78f}, {0.55f, 0.50f, 0.45f}, 0.25f, 121); }},
        {"granite", 0.01f,
         [](float u, float v) {
             float speck = valueNoise(u * 128, v * 128, 128, 131), f = tiled(u, v, 16, 3, 132);
             PbrTexel t;
             t.color = glm::vec3(0.42f, 0.40f, 0.40f) * (0.8f + 0.4f * f);
             if (speck > 0.8f) t.color = glm::vec3(0.12f);
             if (speck < 0.15f) t.color = glm::vec3(0.75f, 0.68f, 0.62f);
             t.height = 0.5f + 0.1f * f;
             t.roughness = 0.45f;
             return t;
         }},
        {"capital_gilt", 0.04f,
         [](float u, float v) {
             // Leaves around the capital: lobes along u, rising along v.
             float lobe = std::abs(std::sin(kPi * u * 16.0f)) * (0.6f + 0.4f * std::sin(kPi * v * 4.0f));
             PbrTexel t = metal(u, v, {1.0f, 0.78f, 0.36f}, 0.3f, 0.12f, {0.35f, 0.28f, 0.18f}, 141);
             t.height = 0.3f + 0.6f * lobe;
             return t;
         }},
        {"arch_sandstone", 0.03f,
         [](float u, float v) {
             return masonry(u, v, 3, 4, true, {0.78f, 0.64f, 0.45f}, glm::vec3(0.70f, 0.66f, 0.58f), 0.008f, 0.85f, 151);
         }},
        {"clerestory_plaster", 0.01f,
         [](float u, float v) {
             float f = tiled(u, v, 8, 4, 161), trowel = tiled(u * 0.5f + v, v, 4, 2, 162);
             PbrTexel t;
             t.color = glm::vec3(0.88f, 0.85f, 0.78f) * (0.92f + 0.1f * f);
             t.height = 0.4f + 0.2f * f + 0.1f * trowel;
             t.roughness = 0.85f + 0.1f * trowel;
             return t;
         }},
        {"vault_painted_plaster", 0.01f,
         [](float u, float v) {
             // Blue ground with gilt stars: the stars are metal.
             glm::vec2 cell = glm::fract(glm::vec2(u, v) * 8.0f) - 0.5f;
             float star = std::abs(cell.x) + std::abs(cell.y) + 0.6f * std::min(std::abs(cell.x), std::abs(cell.y));
             float f = tiled(u, v, 8, 3, 171);
             PbrTexel t;
             t.color = glm::vec3(0.12f, 0.20f, 0.45f) * (0.85f + 0.3f * f);
             t.roughness = 0.8f;
             t.height = 0.5f + 0.1f * f;
             if (star < 0.16f) t.color = {0.95f, 0.75f, 0.35f}, t.metallic = 1.0f, t.roughness = 0.35f, t.height = 0.7f;
             return t;
         }},
        {"rib_limestone", 0.03f,
         [](float u, float v) {
             return masonry(u, v, 1, 4, false, {0.72f, 0.70f, 0.64f}, glm::vec3(0.6f), 0.01f, 0.75f, 181);
         }},
        {"aisle_wall_brick", 0.04f,
         [](float u, float v) {
             return masonry(u, v, 4, 8, true, {0.60f, 0.27f, 0.18f}, glm::vec3(0.62f, 0.60f, 0.55f), 0.008f, 0.85f, 191);
         }},
        {"end_wall_brick", 0.04f,
         [](float u, float v) {
             return masonry(u, v, 6, 12, true, {0.38f, 0.24f, 0.18f}, glm::vec3(0.45f, 0.43f, 0.40f), 0.006f, 0.9f, 201);
         }},
        {"aisle_ceiling_planks", 0.02f,
         [](float u, float v) { return wood(u, v, 5, {0.72f, 0.55f, 0.36f}, {0.48f, 0.33f, 0.20f}, 0.6f, 211); }},
        {"oak_beam", 0.02f,
         [](float u, float v) { return wood(u, v, 0, {0.45f, 0.30f, 0.17f}, {0.25f, 0.16f, 0.09f}, 0.65f, 221); }},
        {"banner_red", 0.03f, [](float u, float v) { return banner(u, v, {0.55f, 0.06f, 0.06f}, {0.85f, 0.68f, 0.25f}, false); }},
        {"banner_blue", 0.03f, [](float u, float v) { return banner(u, v, {0.08f, 0.14f, 0.45f}, {0.85f, 0.82f, 0.70f}, true); }},
        {"tapestry_wool", 0.04f,
         [](float u, float v) {
             // Diamonds of four colours in a coarse weave.
             glm::vec2 g = glm::vec2(u, v) * 6.0f;
             glm::vec2 f = glm::fract(g) - 0.5f;
             float d = std::abs(f.x) + std::abs(f.y);
             int band = int(std::floor(d * 6.0f)) % 4;
             const glm::vec3 colors[4] = {{0.55f, 0.12f, 0.10f}, {0.80f, 0.62f, 0.30f}, {0.12f, 0.25f, 0.20f}, {0.20f, 0.15f, 0.35f}};
             float th = weave(u, v, 96);
             PbrTexel t;
             t.color = colors[band] * (0.75f + 0.3f * th);
             t.height = 0.5f + 0.35f * th;
             t.roughness = 0.95f;
             return t;
         }},
        {"pot_terracotta", 0.02f,
         [](float u, float v) {
             float f = tiled(u, v, 8, 3, 241), ring = std::abs(std::sin(kPi * v * 6.0f));
             PbrTexel t;
             t.color = glm::vec3(0.66f, 0.36f, 0.22f) * (0.85f + 0.25f * f);
             t.height = 0.4f + 0.2f * ring + 0.1f * f;
             t.roughness = 0.75f;
             return t;
         }},
        {"leaf", 0.01f,
         [](float u, float v) {
             // Base (0.5, 0) to tip (0.5, 1); outside the outline alpha is 0.
             float side = std::abs(u - 0.5f) * 2.0f;
             float outline = std::pow(std::sin(kPi * v), 0.7f) * (1.0f - 0.3f * v);
             float vein = std::fmod(v * 8.0f - side * 3.0f + 10.0f, 1.0f);
             PbrTexel t;
             t.color = glm::mix(glm::vec3(0.10f, 0.30f, 0.06f), glm::vec3(0.28f, 0.50f, 0.12f), tiled(u, v, 8, 3, 251));
             if (vein < 0.06f || side < 0.03f) t.color = glm::mix(t.color, glm::vec3(0.50f, 0.65f, 0.25f), 0.6f);
             t.height = (side < 0.03f ? 0.3f : 0.5f) - (vein < 0.06f ? 0.1f : 0.0f);
             t.roughness = 0.55f;
             t.alpha = side < outline ? 1.0f : 0.0f;
             return t;
         },
         0.5f},
        {"soil", 0.03f,
         [](float u, float v) {
             float f = tiled(u, v, 16, 4, 261), pebble = valueNoise(u * 48, v * 48, 48, 262);
             PbrTexel t;
             t.color = glm::vec3(0.18f, 0.12f, 0.08f) * (0.7f + 0.6f * f);
             t.height = 0.3f + 0.4f * f;
             t.roughness = 0.95f;
             if (pebble > 0.85f) t.color = glm::vec3(0.45f, 0.42f, 0.38f), t.height = 0.9f, t.roughness = 0.6f;
             return t;
         }},
        {"bench_walnut", 0.02f,
         [](float u, float v) { return wood(u, v, 3, {0.42f, 0.26f, 0.15f}, {0.22f, 0.12f, 0.06f}, 0.35f, 271); }},
        {"wrought_iron", 0.05f,
         [](float u, float v) { return metal(u, v, {0.28f, 0.28f, 0.30f}, 0.55f, 0.3f, {0.35f, 0.18f, 0.08f}, 281); }},
        {"velvet_cushion", 0.05f,
         [](float u, float v) {
             // Buttoned: dimples on a grid.
             glm::vec2 f = glm::fract(glm::vec2(u, v) * 4.0f) - 0.5f;
             float dimple = std::exp(-glm::dot(f, f) * 40.0f);
             PbrTexel t;
             t.color = glm::vec3(0.10f, 0.32f, 0.18f) * (0.8f + 0.3f * tiled(u, v, 64, 2, 291)) * (1.0f - 0.5f * dimple);
             t.height = 0.7f - 0.6f * dimple;
             t.roughness = 0.95f;
             return t;
         }},
        {"brass", 0.02f,
         [](float u, float v) { return metal(u, v, {0.95f, 0.72f, 0.40f}, 0.25f, 0.08f, {0.30f, 0.35f, 0.20f}, 301); }},
        {"linen_shade", 0.03f,
         [](float u, float v) {
             float th = weave(u, v, 80);
             PbrTexel t;
             t.color = glm::vec3(0.90f, 0.84f, 0.70f) * (0.85f + 0.2f * th);
             t.height = 0.5f + 0.3f * th;
             t.roughness = 0.9f;
             return t;
         }},
        {"copper_patina", 0.03f,
         [](float u, float v) { return metal(u, v, {0.95f, 0.55f, 0.40f}, 0.3f, 0.45f, {0.30f, 0.62f, 0.52f}, 311); }},
    };
}

// Material indices: materialDefs() in order, the scene's first materials.
struct Atrium {
    enum : uint32_t {
        naveFloor, aisleFloor, columnMarble, granite, gilt, sandstone, plaster, vault, rib, brick, endBrick, planks,
        oak, bannerRed, bannerBlue, tapestry, pot, leaf, soil, walnut, iron, velvet, brass, linen, copper, count
    };
};

void makeMaterials(Scene& scene) {
    for (const MaterialDef& d : materialDefs()) {
        PbrMaps maps = addPbrMaps(scene, d.name, kMapSize, d.rise, PbrMaps::kNone, d.texel);
        add(scene, pbrMaterial(d.name, maps, d.alphaCutoff));
    }
    if (scene.materials.size() != Atrium::count) throw std::logic_error("atrium: material list and indices disagree");
}

// A flat rectangle p0 + s*du + t*dv, subdivided (lights fall off across it).
void panel(MeshBuilder& b, glm::vec3 p0, glm::vec3 du, glm::vec3 dv, int nu, int nv, float uvPerMetre) {
    b.surface(nu, nv, [&](float s, float t) { return p0 + s * du + t * dv; },
              glm::vec2(glm::length(du), glm::length(dv)) * uvPerMetre);
}

// One column at (x, z): plinth, moulded base, fluted shaft, leafy capital, abacus.
void column(MeshBuilder& granite, MeshBuilder& marble, MeshBuilder& gilt, float x, float z) {
    const glm::mat4 at = frame({x, 0.0f, z});
    granite.box({x - 0.55f, 0.0f, z - 0.55f}, {x + 0.55f, 0.3f, z + 0.55f}, 0.5f);
    granite.lathe(at, 48, 8,
                  [](float t) {
                      // Torus over a scotia, 0.3 to 0.6 m.
                      float r = 0.42f + 0.1f * std::sin(kPi * glm::clamp(t * 1.6f, 0.0f, 1.0f)) -
                                0.04f * std::sin(kPi * glm::clamp(t * 2.5f - 1.5f, 0.0f, 1.0f));
                      return glm::vec2(r, 0.3f + 0.3f * t);
                  },
                  {2.0f, 0.5f});
    constexpr float kShaft0 = 0.6f, kShaft1 = 5.4f;
    marble.surface(
        48, 24,
        [&](float s, float t) {
            float a = 2.0f * kPi * s;
            float flute = 1.0f - 0.045f * std::pow(std::abs(std::sin(12.0f * a)), 0.5f);
            float r = (0.42f - 0.05f * t) * flute;  // entasis: the shaft narrows upwards
            return glm::vec3(x + r * std::cos(a), kShaft0 + (kShaft1 - kShaft0) * t, z - r * std::sin(a));
        },
        {2.6f, (kShaft1 - kShaft0) * 0.5f}, true);
    gilt.lathe(at, 64, 12,
               [](float t) {
                   // Flares from the shaft to the abacus, leaves curling out.
                   float r = 0.37f + 0.28f * t * t + 0.05f * std::sin(kPi * t * 3.0f);
                   return glm::vec2(r, 5.4f + 0.6f * t);
               },
               {1.0f, 1.0f});
    granite.box({x - kAbacusHalf, 6.0f, z - kAbacusHalf}, {x + kAbacusHalf, kSpring, z + kAbacusHalf}, 0.5f);
}

// The arcade bay centred at z between two columns on the side at x:
// spandrel faces on both sides of the wall, the arch's underside.
void arcadeBay(MeshBuilder& stone, float x, float z) {
    auto archY = [](float dz) {
        float a = std::abs(dz);
        return a < kIntrados ? kSpring + std::sqrt(kIntrados * kIntrados - dz * dz) : kSpring;
    };
    for (float side : {-1.0f, 1.0f}) {
        float fx = x + side * 0.5f * kWall;
        stone.surface(
            64, 6,
            [&](float s, float t) {
                float dz = (s - 0.5f) * kBay;
                return glm::vec3(fx, glm::mix(archY(dz), kSpandrelTop, t), z + dz);
            },
            {kBay * 0.4f, 0.9f});
    }
    stone.surface(
        48, 2,
        [&](float s, float t) {
            float a = kPi * s;
            return glm::vec3(x - 0.5f * kWall + kWall * t, kSpring + kIntrados * std::sin(a), z + kIntrados * std::cos(a));
        },
        {kPi * kIntrados * 0.4f, 0.25f});
}

// Transverse rib across the vault at z: a rectangular section swept round the vault.
void rib(MeshBuilder& b, float z) {
    constexpr float kDepth = 0.35f, kHalf = 0.25f;
    auto at = [&](float a, float r, float dz) {
        return glm::vec3(r * std::cos(a), kVaultBase + r * std::sin(a), z + dz);
    };
    const float r0 = kVaultRadius - kDepth, r1 = kVaultRadius;
    b.surface(64, 1, [&](float s, float t) { return at(kPi * s, r0, glm::mix(-kHalf, kHalf, t)); }, {3.0f, 0.25f});
    for (float dz : {-kHalf, kHalf})
        b.surface(64, 1, [&](float s, float t) { return at(kPi * s, glm::mix(r0, r1, t), dz); }, {3.0f, 0.25f});
}

// A banner hanging from a rod: gentle folds that deepen downwards.
void hangingCloth(MeshBuilder& b, glm::vec3 top, float width, float length, float phase, int nu, int nv, float zDir) {
    b.surface(
        nu, nv,
        [&](float s, float t) {
            float fold = std::sin(2.0f * kPi * (s * 3.0f + phase)) * (0.03f + 0.09f * t) +
                         0.03f * std::sin(2.0f * kPi * (s * 7.0f + t * 1.5f + phase));
            float drape = 0.04f * std::sin(kPi * s) * t;  // the middle sags back
            float hem = 1.0f - 0.06f * std::pow(std::sin(kPi * s), 2.0f) * t;
            return top + glm::vec3((s - 0.5f) * width * (1.0f - 0.03f * t), -length * t * hem, zDir * (fold + drape));
        },
        {1.0f, 1.0f});
}

// A potted plant: a terracotta pot, soil, and leaf cards arched outwards.
void plant(MeshBuilder& pot, MeshBuilder& soil, MeshBuilder& leaves, glm::vec3 base, Rng& rng) {
    const glm::mat4 at = frame(base);
    pot.lathe(at, 40, 14,
              [](float t) {
                  // Outside up from the foot, over the rim, inside down to the soil.
                  if (t < 0.7f) {
                      float k = t / 0.7f;
                      return glm::vec2(0.28f + 0.14f * k + 0.03f * std::sin(kPi * k), 0.8f * k);
                  }
                  float k = (t - 0.7f) / 0.3f;
                  return glm::vec2(0.45f - 0.05f * k, 0.8f - 0.12f * k);
              },
              {2.0f, 1.0f});
    soil.lathe(at, 40, 2, [](float t) { return glm::vec2(0.4f * (1.0f - t), 0.68f + 0.04f * t); }, {0.8f, 0.8f});
    constexpr int kLeaves = 90;
    for (int i = 0; i < kLeaves; ++i) {
        float yaw = rng.range(0.0f, 2.0f * kPi), lift = rng.range(0.25f, 1.3f);
        float len = rng.range(0.45f, 0.85f), width = len * rng.range(0.22f, 0.32f);
        glm::vec3 origin = base + glm::vec3(0.0f, 0.7f, 0.0f) + glm::vec3(std::cos(yaw), 0, std::sin(yaw)) * 0.05f;
        glm::vec3 out(std::cos(yaw), 0.0f, std::sin(yaw)), side(-std::sin(yaw), 0.0f, std::cos(yaw));
        float twist = rng.range(-0.4f, 0.4f);
        leaves.surface(
            2, 6,
            [&](float s, float t) {
                // Rises at `lift`, droops towards the tip, cupped across.
                float a = lift - 1.6f * t * t;
                glm::vec3 along = std::cos(a) * out + std::sin(a) * glm::vec3(0, 1, 0);
                glm::vec3 across = std::cos(twist) * side + std::sin(twist) * glm::vec3(0, 1, 0);
                float x = (s - 0.5f) * width;
                return origin + along * (len * t) + across * x + glm::vec3(0, 0.15f * x * x / width, 0);
            },
            {1.0f, 1.0f});
    }
}

// A bench: walnut seat and back, a velvet cushion, wrought-iron legs.
void bench(MeshBuilder& walnut, MeshBuilder& velvet, MeshBuilder& iron, glm::vec3 c, float facing) {
    constexpr float kLength = 2.4f, kDepth = 0.5f;
    walnut.box({c.x - 0.5f * kDepth, 0.42f, c.z - 0.5f * kLength}, {c.x + 0.5f * kDepth, 0.48f, c.z + 0.5f * kLength}, 1.0f);
    float backX = c.x - facing * 0.5f * kDepth;
    walnut.box({backX - 0.03f, 0.55f, c.z - 0.5f * kLength}, {backX + 0.03f, 0.95f, c.z + 0.5f * kLength}, 1.0f);
    velvet.surface(
        32, 12,
        [&](float s, float t) {
            float puff = 0.07f * std::pow(std::max(std::sin(kPi * s) * std::sin(kPi * t), 0.0f), 0.4f);  // sin(pi) < 0 in float
            return glm::vec3(c.x + (t - 0.5f) * (kDepth - 0.06f), 0.48f + puff, c.z + (s - 0.5f) * (kLength - 0.08f));
        },
        {2.0f, 0.5f});
    for (float dz : {-0.45f * kLength, 0.0f, 0.45f * kLength})
        for (float dx : {-0.4f * kDepth, 0.4f * kDepth}) {
            iron.tube({c.x + dx, 0.0f, c.z + dz}, {c.x + dx * 0.8f, 0.42f, c.z + dz}, 0.03f, 0.025f, 10, false, true, 4.0f);
            if (dx * facing < 0.0f)
                iron.tube({c.x + dx, 0.42f, c.z + dz}, {backX, 0.95f, c.z + dz}, 0.02f, 0.02f, 10, false, true, 4.0f);
        }
}

// A pendant lamp over the nave: copper chain, brass crown, linen shade.
void lamp(MeshBuilder& copper, MeshBuilder& brass, MeshBuilder& linen, glm::vec3 p) {
    copper.tube(p + glm::vec3(0, 0.9f, 0), {p.x, kVaultBase + kVaultRadius - 0.1f, p.z}, 0.025f, 0.025f, 8, false, false, 4.0f);
    brass.lathe(frame(p + glm::vec3(0, 0.6f, 0)), 48, 8,
                [](float t) { return glm::vec2(0.05f + 0.2f * std::sin(kPi * t), 0.3f * t); }, {1.0f, 0.5f});
    linen.lathe(frame(p), 64, 10,
                [](float t) { return glm::vec2(0.55f - 0.3f * t + 0.03f * std::sin(kPi * t), 0.6f * t); }, {2.0f, 1.0f});
}

}  // namespace

Scene makeAtrium() {
    Scene scene;
    scene.name = "atrium";
    scene.clearColor = {0.02f, 0.02f, 0.03f};
    Rng rng(0x5EED0A7);
    makeMaterials(scene);
    using m = Atrium;

    MeshBuilder naveFloor("nave_floor"), aisleFloor("aisle_floor"), granite("column_granite"), marble("column_shafts"),
        gilt("capitals"), sandstone("arcade"), plaster("clerestory"), vault("vault"), ribs("ribs"), brick("aisle_walls"),
        endBrick("end_wall"), planks("aisle_ceilings"), oak("beams"), red("banners_red"), blue("banners_blue"),
        tapestry("tapestry"), pots("pots"), soil("soil"), leaves("leaves"), walnut("benches"), velvet("cushions"),
        iron("bench_frames"), brass("lamp_crowns"), linen("lamp_shades"), copper("chains_rods");

    const float length = kFront - kBack, inner = kNave - 0.5f * kWall, outerWall = kNave + 0.5f * kWall;
    // Floors in metre cells, two texture repeats (1 m tiles of 25 cm each) per 2 m.
    panel(naveFloor, {-inner, 0, kFront}, {2 * inner, 0, 0}, {0, 0, -length}, 18, 84, 0.5f);
    for (float sx : {-1.0f, 1.0f})
        panel(aisleFloor, {sx * outerWall, 0, kFront}, {sx * (kOuter - outerWall), 0, 0}, {0, 0, -length}, 10, 84, 0.5f);

    for (float sx : {-1.0f, 1.0f}) {
        const float x = sx * kNave;
        for (int k = 0; k < kColumns; ++k) column(granite, marble, gilt, x, kFirstColumn - kBay * float(k));
        for (int k = 0; k + 1 < kColumns; ++k) arcadeBay(sandstone, x, kFirstColumn - kBay * (float(k) + 0.5f));
        // The wall's last stretches to the end wall and the front, a string course, the clerestory.
        sandstone.box({x - 0.5f * kWall, 0, kBack}, {x + 0.5f * kWall, kSpandrelTop, kFirstColumn - kBay * (kColumns - 1) - kAbacusHalf}, 0.4f);
        sandstone.box({x - 0.5f * kWall, 0, kFirstColumn + kAbacusHalf}, {x + 0.5f * kWall, kSpandrelTop, kFront}, 0.4f);
        ribs.box({x - 0.5f * kWall - 0.1f, kSpandrelTop, kBack}, {x + 0.5f * kWall + 0.1f, kCourseTop, kFront}, 0.5f);
        for (float face : {-1.0f, 1.0f})
            panel(plaster, {x + face * 0.5f * kWall, kCourseTop, kFront}, {0, kVaultBase - kCourseTop, 0}, {0, 0, -length}, 4, 42, 0.25f);
        // Aisle outer wall with pilasters opposite the columns; the aisle ceiling and its beams.
        panel(brick, {sx * kOuter, 0, kFront}, {0, kSpandrelTop, 0}, {0, 0, -length}, 8, 42, 1.0f);
        for (int k = 0; k < kColumns; ++k) {
            float z = kFirstColumn - kBay * float(k);
            brick.box({sx * kOuter - sx * 0.35f - 0.35f, 0, z - 0.4f}, {sx * kOuter - sx * 0.35f + 0.35f, kSpandrelTop, z + 0.4f}, 1.0f);
            oak.bar({sx * outerWall, kSpandrelTop - 0.2f, z}, {sx * (kOuter - 0.7f), kSpandrelTop - 0.2f, z}, 0.3f, 0.4f, {0, 0, 1}, 1.0f);
        }
        panel(planks, {sx * outerWall, kSpandrelTop, kFront}, {sx * (kOuter - outerWall), 0, 0}, {0, 0, -length}, 5, 42, 0.5f);
    }
    // Plaster above the arcade on the clerestory's ends; the barrel vault and its ribs.
    vault.surface(
        64, 84,
        [&](float s, float t) {
            float a = kPi * s;
            return glm::vec3(kVaultRadius * std::cos(a), kVaultBase + kVaultRadius * std::sin(a), kFront - length * t);
        },
        {kPi * kVaultRadius * 0.25f, length * 0.25f});
    for (int k = 0; k < kColumns; ++k) rib(ribs, kFirstColumn - kBay * float(k));

    // End walls: brick at the back (the camera looks at it), plaster at the front.
    const float top = kVaultBase + kVaultRadius;
    panel(endBrick, {-kOuter, 0, kBack}, {2 * kOuter, 0, 0}, {0, top, 0}, 20, 16, 0.5f);
    panel(plaster, {-kOuter, 0, kFront}, {2 * kOuter, 0, 0}, {0, top, 0}, 10, 8, 0.25f);

    // A tapestry on the end wall on a copper rod; banners from rods across the nave.
    hangingCloth(tapestry, {0, 8.2f, kBack + 0.25f}, 7.0f, 5.2f, 0.1f, 96, 72, 1.0f);
    copper.tube({-3.8f, 8.25f, kBack + 0.25f}, {3.8f, 8.25f, kBack + 0.25f}, 0.05f, 0.05f, 16, true, true, 2.0f);
    for (int k = 0; k < 4; ++k) {
        float z = kFirstColumn - kBay * (2.0f * float(k) + 1.5f);
        copper.tube({-inner, 11.0f, z}, {inner, 11.0f, z}, 0.04f, 0.04f, 16, true, true, 2.0f);
        for (float sx : {-1.0f, 1.0f})
            hangingCloth(k % 2 ? blue : red, {sx * 2.6f, 10.95f, z}, 1.4f, 4.2f, 0.3f * float(k) + (sx > 0 ? 0.5f : 0.0f),
                         28, 64, 1.0f);
    }

    // Plants by every other column, benches between them, pendant lamps down the nave.
    for (float sx : {-1.0f, 1.0f})
        for (int k = 0; k < kColumns; k += 2)
            plant(pots, soil, leaves, {sx * (kNave - 1.3f), 0.0f, kFirstColumn - kBay * float(k) - 0.3f}, rng);
    for (float sx : {-1.0f, 1.0f})
        for (int k = 0; k < 4; ++k)
            bench(walnut, velvet, iron, {sx * (kNave - 1.2f), 0.0f, kFirstColumn - kBay * (2.0f * float(k) + 1.0f)}, -sx);
    const float lampZ[] = {10.0f, 2.0f, -6.0f, -14.0f, -21.0f};
    for (float z : lampZ) lamp(copper, brass, linen, {0.0f, 6.2f, z});

    auto emit = [&](MeshBuilder& b, uint32_t material) { addInstance(scene, add(scene, b.take()), material); };
    emit(naveFloor, m::naveFloor), emit(aisleFloor, m::aisleFloor), emit(granite, m::granite), emit(marble, m::columnMarble);
    emit(gilt, m::gilt), emit(sandstone, m::sandstone), emit(plaster, m::plaster), emit(vault, m::vault), emit(ribs, m::rib);
    emit(brick, m::brick), emit(endBrick, m::endBrick), emit(planks, m::planks), emit(oak, m::oak), emit(red, m::bannerRed);
    emit(blue, m::bannerBlue), emit(tapestry, m::tapestry), emit(pots, m::pot), emit(soil, m::soil), emit(leaves, m::leaf);
    emit(walnut, m::walnut), emit(velvet, m::velvet), emit(iron, m::iron), emit(brass, m::brass), emit(linen, m::linen);
    emit(copper, m::copper);

    // Lights, ordered point, spot, directional (validateScene): a warm bulb
    // under each pendant, spots from the aisle ceilings onto the aisles and
    // one onto the tapestry, and the sun through the clerestory.
    for (float z : lampZ) scene.lights.push_back({{0.0f, 6.0f, z}, 15.0f, glm::vec3(1.0f, 0.82f, 0.62f) * 32.0f});
    for (float sx : {-1.0f, 1.0f})
        for (float z : {8.0f, -6.0f})
            scene.lights.push_back({.position = {sx * 7.5f, kSpandrelTop - 0.3f, z},
                                    .radius = 15.0f,
                                    .color = glm::vec3(0.85f, 0.9f, 1.0f) * 45.0f,
                                    .type = LightType::Spot,
                                    .direction = glm::normalize(glm::vec3(-sx * 0.3f, -1.0f, 0.0f)),
                                    .innerCone = 0.5f,
                                    .outerCone = 0.9f});
    scene.lights.push_back({.position = {0.0f, 9.0f, kBack + 9.0f},
                            .radius = 14.0f,
                            .color = glm::vec3(1.0f, 0.9f, 0.75f) * 90.0f,
                            .type = LightType::Spot,
                            .direction = glm::normalize(glm::vec3(0.0f, -0.3f, -1.0f)),
                            .innerCone = 0.3f,
                            .outerCone = 0.55f});
    scene.lights.push_back({.color = glm::vec3(1.0f, 0.95f, 0.85f) * 0.35f,
                            .type = LightType::Directional,
                            .direction = glm::normalize(glm::vec3(0.45f, -0.8f, -0.35f))});

    scene.camera = {.position = {0.0f, 1.7f, 13.2f}, .target = {0.0f, 4.2f, kBack}, .up = {0, 1, 0},
                    .fovYDegrees = 60.0f, .nearPlane = 0.1f, .farPlane = 100.0f};
    return scene;
}

}  // namespace vb::procgen
