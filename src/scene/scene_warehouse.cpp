// "Warehouse" (Burns & Hunt 2013, Table 1): 1,422,012 unique vertices and
// 559,604 triangles, all unique (each mesh drawn by exactly one instance), a
// wide range of triangle sizes and many materials. The vertex/triangle ratio
// of 2.54 comes from mixing flat-shaded boxes (24 vertices, 12 triangles) with
// faceted triangle soup (3 vertices per triangle): sacks, rubble, shards.
#include <cmath>
#include <stdexcept>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "scene/procgen.h"

namespace vb::procgen {

namespace {

// Lights on a grid under the roof; the radius is tuned so the GPU's per-tile light lists
// average 24 lights per covered pixel at 1920x1080 (Table 1: 24 lights per pixel).
constexpr int kWarehouseLightCount = 160;
constexpr float kWarehouseLightRadius = 17.1f;
// Scales the windowed inverse-square falloff (fragments/light.glsl) so a
// typical covered pixel receives an irradiance of about 1.
constexpr float kWarehouseLightIntensity = 55.0f;

constexpr uint64_t kTargetVertices = 1'422'012, kTargetTriangles = 559'604;  // Table 1

constexpr float kHalfWidth = 30.0f, kHalfLength = 50.0f, kHeight = 12.0f;
constexpr float kAisleHalf = 4.0f;  // main aisle |x| < 4, the camera looks down it
constexpr float kSideAisle = 3.2f;
constexpr float kBay = 2.7f, kRackDepth = 1.1f;
constexpr int kRackPairs = 2;  // back-to-back pairs per side, after the aisle rack
constexpr int kBays = 26;      // racks span z in [-35.1, 35.1]
constexpr float kRackHalfLength = 0.5f * kBay * kBays;
constexpr float kLevels[] = {0.0f, 1.8f, 3.6f, 5.4f};  // storage levels; beams at 1..3
constexpr float kRackTop = 7.2f;
constexpr float kStagingNear = 37.0f;  // open floor beyond the racks, |z| in [37, 48]
constexpr int kDebrisPiles = 16;
constexpr int kRocksPerPile = 60;
constexpr float kLightY = 9.0f;  // pendants well below the roof, which they would burn out

struct Materials {
    uint32_t floor, wall, steel, upright, beam, deck, pallet, cardboard, crate, metalCase, bin, sack, wrap, cask,
        blueDrum, paint, rubble, brick, lamp, door;
};

Materials makeMaterials(Scene& scene) {
    uint32_t concrete = add(scene, concreteTexture());
    uint32_t planks = add(scene, woodPlankTexture());
    uint32_t cardboard = add(scene, cardboardTexture());
    auto constant = [&](const char* name, glm::vec3 diffuse, float specular = 0.04f, float exponent = 32.0f) {
        return add(scene, Material{.name = name,
                                   .surface = SurfaceShader::Constant,
                                   .diffuse = diffuse,
                                   .specular = glm::vec3(specular),
                                   .exponent = exponent});
    };
    auto shader = [&](const char* name, SurfaceShader s, glm::vec3 diffuse, glm::vec4 params, float specular = 0.04f,
                      float exponent = 32.0f) {
        return add(scene, Material{.name = name,
                                   .surface = s,
                                   .diffuse = diffuse,
                                   .specular = glm::vec3(specular),
                                   .exponent = exponent,
                                   .params = params});
    };
    auto textured = [&](const char* name, uint32_t tex, float uvScale, glm::vec3 diffuse) {
        return add(scene, Material{.name = name,
                                   .surface = SurfaceShader::Textured,
                                   .diffuse = diffuse,
                                   .params = {uvScale, uvScale, 0, 0},
                                   .texture = int32_t(tex)});
    };
    Materials m;
    // UVs are metres: Textured params scale them so one texture spans 1/scale m.
    m.floor = textured("concrete_floor", concrete, 0.25f, glm::vec3(1.0f));
    m.wall = shader("brick_wall", SurfaceShader::Brick, {0.62f, 0.30f, 0.21f}, {4.0f, 13.0f, 0, 0});
    m.steel = shader("galvanized_steel", SurfaceShader::NormalTint, glm::vec3(0.4f), glm::vec4(1), 0.6f, 64.0f);
    m.upright = constant("rack_upright_blue", {0.10f, 0.24f, 0.60f}, 0.3f, 48.0f);
    m.beam = constant("rack_beam_orange", {0.90f, 0.40f, 0.05f}, 0.3f, 48.0f);
    m.deck = shader("wire_deck", SurfaceShader::Checker, glm::vec3(0.6f), {12.0f, 12.0f, 0, 0}, 0.4f);
    m.pallet = textured("pallet_wood", planks, 1.0f, glm::vec3(1.0f));
    m.cardboard = textured("cardboard", cardboard, 1.6f, glm::vec3(1.0f));
    m.crate = textured("crate_wood", planks, 2.0f, {0.85f, 0.78f, 0.70f});
    m.metalCase = shader("metal_case", SurfaceShader::NormalTint, {0.50f, 0.55f, 0.60f}, glm::vec4(1), 0.7f, 96.0f);
    m.bin = constant("plastic_bin", {0.10f, 0.50f, 0.25f}, 0.2f, 24.0f);
    m.sack = shader("burlap_sack", SurfaceShader::Noise, {0.65f, 0.55f, 0.38f}, {20.0f, 0, 0, 0});
    m.wrap = constant("stretch_wrap", {0.75f, 0.80f, 0.85f}, 0.5f, 96.0f);
    m.cask = shader("oak_cask", SurfaceShader::Rings, {0.55f, 0.36f, 0.20f}, {40.0f, 0, 0, 0}, 0.1f);
    m.blueDrum = constant("blue_drum", {0.08f, 0.18f, 0.55f}, 0.3f, 64.0f);
    m.paint = shader("hazard_paint", SurfaceShader::Stripes, {0.95f, 0.75f, 0.05f}, {5.0f, 0, 0, 0});
    m.rubble = shader("concrete_rubble", SurfaceShader::Noise, glm::vec3(0.5f), {6.0f, 0, 0, 0});
    m.brick = constant("loose_brick", {0.60f, 0.25f, 0.16f});
    m.lamp = constant("lamp_housing", {1.0f, 0.95f, 0.85f}, 0.5f, 16.0f);
    m.door = shader("roller_door", SurfaceShader::NormalTint, {0.40f, 0.45f, 0.50f}, glm::vec4(1), 0.5f);
    return m;
}

struct Builder {
    Scene& scene;
    const Materials& mat;
    Rng rng;
    int barrels = 0;

    // Meshes are world-space except barrels, whose object space is centred on
    // their axis (the Rings shader works around the object-space y axis).
    void emit(MeshBuilder& b, uint32_t material) {
        if (b.empty()) return;
        addInstance(scene, add(scene, b.take()), material);
    }
};

// Everything a storage location can hold, one mesh per material.
struct Stock {
    MeshBuilder pallets, cartons, crates, cases, bins, sacks, wrap;
    explicit Stock(const std::string& where)
        : pallets(where + "_pallets"),
          cartons(where + "_cartons"),
          crates(where + "_crates"),
          cases(where + "_cases"),
          bins(where + "_bins"),
          sacks(where + "_sacks", true),
          wrap(where + "_wrap") {}
    void emit(Builder& b) {
        b.emit(pallets, b.mat.pallet);
        b.emit(cartons, b.mat.cardboard);
        b.emit(crates, b.mat.crate);
        b.emit(cases, b.mat.metalCase);
        b.emit(bins, b.mat.bin);
        b.emit(sacks, b.mat.sack);
        b.emit(wrap, b.mat.wrap);
    }
};

// A drum or cask standing at `base`: its own mesh and instance.
void barrel(Builder& b, const glm::vec3& base) {
    MeshBuilder m("barrel_" + std::to_string(b.barrels++));
    uint32_t material;
    float uv = 1.0f;
    switch (b.rng.below(3)) {
        case 0:  // oak cask: bulged staves, two hoops
            material = b.mat.cask;
            m.tube({0, 0, 0}, {0, 0.3f, 0}, 0.27f, 0.32f, 14, true, false, uv);
            m.tube({0, 0.3f, 0}, {0, 0.6f, 0}, 0.32f, 0.32f, 14, false, false, uv);
            m.tube({0, 0.6f, 0}, {0, 0.9f, 0}, 0.32f, 0.27f, 14, false, true, uv);
            m.tube({0, 0.08f, 0}, {0, 0.13f, 0}, 0.295f, 0.30f, 14, false, false, uv);
            m.tube({0, 0.77f, 0}, {0, 0.82f, 0}, 0.30f, 0.295f, 14, false, false, uv);
            break;
        default:  // steel or plastic drum with rolling hoops
            material = b.rng.chance(0.5f) ? b.mat.metalCase : b.mat.blueDrum;
            m.tube({0, 0, 0}, {0, 0.88f, 0}, 0.29f, 0.29f, 12, true, true, uv);
            m.tube({0, 0.28f, 0}, {0, 0.31f, 0}, 0.30f, 0.30f, 12, false, false, uv);
            m.tube({0, 0.57f, 0}, {0, 0.60f, 0}, 0.30f, 0.30f, 12, false, false, uv);
            break;
    }
    addInstance(b.scene, add(b.scene, m.take()), material, frame(base, b.rng.range(0.0f, glm::two_pi<float>())));
}

// Euro pallet (1.2 x 0.8 m, 0.122 m high) centred at `base`, long side along
// x or z: three stringers under three deck boards. Returns the deck height.
float pallet(MeshBuilder& m, const glm::vec3& base, bool longX) {
    glm::vec3 along = longX ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1),
              across = longX ? glm::vec3(0, 0, 1) : glm::vec3(1, 0, 0);
    for (float s : {-0.35f, 0.0f, 0.35f}) {
        glm::vec3 c = base + across * s + glm::vec3(0, 0.05f, 0);
        m.box(c - along * 0.6f - across * 0.05f - glm::vec3(0, 0.05f, 0),
              c + along * 0.6f + across * 0.05f + glm::vec3(0, 0.05f, 0));
    }
    for (int i = 0; i < 3; ++i) {
        glm::vec3 c = base + along * (-0.5f + 0.5f * float(i)) + glm::vec3(0, 0.111f, 0);
        glm::vec3 h = along * 0.1f + across * 0.4f + glm::vec3(0, 0.011f, 0);
        m.box(glm::min(c - h, c + h), glm::max(c - h, c + h));
    }
    return base.y + 0.122f;
}

// A unit load filling the footprint [lo, hi] (x, z) from height y, at most
// maxH tall.
void load(Builder& b, Stock& s, glm::vec2 lo, glm::vec2 hi, float y, float maxH) {
    Rng& rng = b.rng;
    glm::vec2 size = hi - lo;
    float roll = rng.uniform();
    if (roll < 0.45f) {  // carton grid, a partial top layer
        int nx = 1 + int(rng.below(3)), nz = 1 + int(rng.below(2));
        float h = rng.range(0.2f, 0.45f);
        int layers = std::min(int(maxH / h), 1 + int(rng.below(4)));
        glm::vec2 cell = size / glm::vec2(nx, nz);
        for (int l = 0; l < layers; ++l)
            for (int i = 0; i < nx; ++i)
                for (int k = 0; k < nz; ++k) {
                    if (l == layers - 1 && l > 0 && rng.chance(0.3f)) continue;
                    glm::vec2 c =
                        lo + cell * glm::vec2(float(i) + 0.5f, float(k) + 0.5f) + glm::vec2(rng.range(-0.01f, 0.01f));
                    glm::vec3 half(0.5f * cell.x - 0.008f, 0.5f * h - 0.003f, 0.5f * cell.y - 0.008f);
                    s.cartons.box(frame({c.x, y + h * (float(l) + 0.5f), c.y}, rng.range(-0.02f, 0.02f)), half);
                }
    } else if (roll < 0.58f) {  // sacks, alternating courses
        int courses = std::min(int(maxH / 0.15f), 2 + int(rng.below(3)));
        for (int l = 0; l < courses; ++l)
            for (int i = 0; i < 2; ++i)
                for (int k = 0; k < 2; ++k) {
                    glm::vec2 c = lo + size * glm::vec2(0.25f + 0.5f * float(i), 0.25f + 0.5f * float(k));
                    glm::vec3 radii = (l % 2 == 0) ? glm::vec3(0.5f * size.x * 0.48f, 0.075f, 0.5f * size.y * 0.46f)
                                                   : glm::vec3(0.5f * size.x * 0.46f, 0.075f, 0.5f * size.y * 0.48f);
                    glm::vec3 p(c.x, y + 0.075f + 0.14f * float(l), c.y);
                    s.sacks.rock(frame(p, rng.range(-0.15f, 0.15f)), radii, 1, 0.06f, rng, 2.0f);
                }
    } else if (roll < 0.75f) {  // wooden crate with a lid
        float h = std::min(maxH - 0.03f, rng.range(0.4f, 1.1f));
        s.crates.box({lo.x + 0.02f, y, lo.y + 0.02f}, {hi.x - 0.02f, y + h, hi.y - 0.02f});
        s.crates.box({lo.x, y + h, lo.y}, {hi.x, y + h + 0.03f, hi.y});
    } else if (roll < 0.94f) {  // stretch-wrapped block
        s.wrap.box({lo.x, y, lo.y}, {hi.x, y + std::min(maxH, rng.range(0.6f, 1.4f)), hi.y});
    } else if (maxH > 0.9f) {  // drums
        for (int i = 0; i < 2; ++i)
            for (int k = 0; k < 2; ++k)
                barrel(b, {lo.x + size.x * (0.25f + 0.5f * float(i)), y, lo.y + size.y * (0.25f + 0.5f * float(k))});
    }
}

// Loose cartons of many sizes packed along z, sometimes stacked.
void looseCartons(Builder& b, MeshBuilder& m, glm::vec2 lo, glm::vec2 hi, float y, float maxH) {
    Rng& rng = b.rng;
    for (float z = lo.y; z < hi.y - 0.2f;) {
        float w = std::min(rng.range(0.2f, 0.7f), hi.y - z), d = rng.range(0.3f, hi.x - lo.x);
        float x0 = lo.x + rng.range(0.0f, hi.x - lo.x - d);
        for (float base = y; base < y + maxH - 0.15f;) {
            float h = std::min(rng.range(0.15f, 0.6f), y + maxH - base);
            m.box({x0, base, z}, {x0 + d, base + h, z + w});
            base += h;
            if (rng.chance(0.5f)) break;
        }
        z += w + rng.range(0.01f, 0.15f);
    }
}

// A row of totes or cases (0.6 x 0.4 m) along the front, stacked up to two high.
void containers(Builder& b, MeshBuilder& m, glm::vec2 lo, glm::vec2 hi, float y, float maxH) {
    Rng& rng = b.rng;
    float h = rng.range(0.22f, 0.4f);
    for (float z = lo.y; z + 0.4f <= hi.y; z += 0.45f) {
        int stack = std::min(int(maxH / h), 1 + int(rng.below(2)));
        for (int l = 0; l < stack; ++l)
            m.box({lo.x, y + h * float(l), z}, {lo.x + 0.6f, y + h * float(l + 1) - 0.005f, z + 0.4f});
    }
}

// One single-depth pallet rack along z, x in [xa, xa + kRackDepth].
void rack(Builder& b, int index, float xa) {
    std::string name = "rack_" + std::to_string(index);
    MeshBuilder frames(name + "_frames"), beams(name + "_beams"), decks(name + "_decks"), guards(name + "_guards");
    Stock stock(name);
    const float xb = xa + kRackDepth, z0 = -kRackHalfLength;
    const glm::vec3 side(0, 0, 1);
    for (int k = 0; k <= kBays; ++k) {
        float z = z0 + kBay * float(k);
        for (float x : {xa + 0.045f, xb - 0.045f})
            frames.box({x - 0.045f, 0, z - 0.035f}, {x + 0.045f, kRackTop, z + 0.035f});
        // Bracing zigzag between the two uprights of the frame.
        for (int i = 0; i < 4; ++i) {
            float y0 = 0.15f + 1.7f * float(i), y1 = y0 + 1.7f;
            bool flip = i % 2 == 1;
            frames.bar({flip ? xb - 0.09f : xa + 0.09f, y0, z}, {flip ? xa + 0.09f : xb - 0.09f, y1, z}, 0.03f, 0.04f,
                       side);
        }
    }
    for (float z : {z0 - 0.2f, -z0 + 0.2f}) guards.box({xa - 0.05f, 0, z - 0.12f}, {xb + 0.05f, 0.45f, z + 0.12f});
    for (int bay = 0; bay < kBays; ++bay) {
        float za = z0 + kBay * float(bay) + 0.04f, zb = za + kBay - 0.08f;
        for (int level = 0; level < 4; ++level) {
            float y = kLevels[level];
            if (level > 0) {
                for (float x : {xa + 0.02f, xb - 0.07f}) beams.box({x, y - 0.11f, za}, {x + 0.05f, y, zb});
                decks.box({xa + 0.05f, y, za}, {xb - 0.05f, y + 0.03f, zb});
                y += 0.03f;
            }
            float maxH = (level < 3 ? kLevels[level + 1] - 0.14f : kRackTop + 0.4f) - y;
            glm::vec2 lo(xa, za), hi(xb, zb);
            float roll = b.rng.uniform();
            if (roll < 0.22f) {  // three pallets, overhanging the beams front and back
                for (int p = 0; p < 3; ++p) {
                    float zc = za + 0.45f + 0.85f * float(p);
                    float deck = pallet(stock.pallets, {0.5f * (xa + xb), y, zc}, true);
                    if (b.rng.chance(0.85f))
                        load(b, stock, {xa - 0.04f, zc - 0.4f}, {xb + 0.04f, zc + 0.4f}, deck, maxH - 0.13f);
                }
            } else if (roll < 0.65f) {
                looseCartons(b, stock.cartons, lo, hi, y, maxH);
            } else if (roll < 0.73f) {
                containers(b, stock.bins, lo, hi, y, maxH);
            } else if (roll < 0.8f) {
                containers(b, stock.cases, lo, hi, y, maxH);
            } else if (roll < 0.88f) {
                load(b, stock, lo, hi, y, maxH);
            }  // else empty
        }
    }
    b.emit(frames, b.mat.upright);
    b.emit(beams, b.mat.beam);
    b.emit(decks, b.mat.deck);
    b.emit(guards, b.mat.paint);
    stock.emit(b);
}

// Open floor: pallet stacks, loaded pallets, drum clusters.
void staging(Builder& b, const std::string& name, float zLo, float zHi) {
    Stock stock(name);
    Rng& rng = b.rng;
    for (float z = zLo; z + 1.4f <= zHi; z += 2.4f)
        for (float x = -kHalfWidth + 2.0f; x + 1.4f <= kHalfWidth - 1.5f; x += 2.2f) {
            if (std::abs(x + 0.7f) < 3.5f) continue;  // keep the central path clear
            float roll = rng.uniform();
            glm::vec3 c(x + 0.7f, 0, z + 0.7f);
            if (roll < 0.15f) {
                int n = 2 + int(rng.below(5));
                for (int i = 0; i < n; ++i)
                    c.y = pallet(stock.pallets, c + glm::vec3(rng.range(-0.03f, 0.03f), 0, 0), rng.chance(0.5f));
            } else if (roll < 0.5f) {
                float deck = pallet(stock.pallets, c, false);
                load(b, stock, {c.x - 0.4f, c.z - 0.6f}, {c.x + 0.4f, c.z + 0.6f}, deck, 1.5f);
            } else if (roll < 0.6f) {
                int n = 2 + int(rng.below(4));
                for (int i = 0; i < n; ++i) barrel(b, c + glm::vec3(0.65f * float(i % 2), 0, 0.65f * float(i / 2)));
            }
        }
    stock.emit(b);
}

// Loaded pallets and drums left along the edges of the main aisle, in view.
void aisleClutter(Builder& b) {
    Stock stock("main_aisle");
    Rng& rng = b.rng;
    for (float z = 6.0f; z < kRackHalfLength; z += rng.range(3.0f, 6.0f)) {
        float x = (rng.chance(0.5f) ? 1.0f : -1.0f) * rng.range(2.7f, 3.1f);
        if (rng.chance(0.6f)) {
            float deck = pallet(stock.pallets, {x, 0, z}, false);
            load(b, stock, {x - 0.4f, z - 0.6f}, {x + 0.4f, z + 0.6f}, deck, 1.6f);
        } else {
            barrel(b, {x, 0, z});
            barrel(b, {x, 0, z + 0.65f});
        }
    }
    stock.emit(b);
}

void building(Builder& b) {
    const float W = kHalfWidth, L = kHalfLength, H = kHeight;
    MeshBuilder floor("floor"), walls("walls"), plinth("plinth"), roof("roof"), doors("dock_doors"),
        marks("floor_markings"), lamps("lamps");
    for (float x = -W; x < W; x += 10.0f)
        for (float z = -L; z < L; z += 10.0f) floor.box({x, -0.2f, z}, {x + 10.0f, 0.0f, z + 10.0f});
    walls.box({-W - 0.4f, -0.2f, -L - 0.4f}, {-W, H, L + 0.4f});
    walls.box({W, -0.2f, -L - 0.4f}, {W + 0.4f, H, L + 0.4f});
    walls.box({-W, -0.2f, -L - 0.4f}, {W, H, -L});
    walls.box({-W, -0.2f, L}, {W, H, L + 0.4f});
    for (float z = -L + 5.0f; z < L; z += 5.0f)
        for (float s : {-1.0f, 1.0f}) walls.box({s * W - 0.3f, 0, z - 0.25f}, {s * W + 0.3f, H, z + 0.25f});
    for (float x = -W + 5.0f; x < W; x += 5.0f) walls.box({x - 0.25f, 0, L - 0.3f}, {x + 0.25f, H, L});
    plinth.box({-W, 0, -L}, {-W + 0.05f, 1.2f, L});
    plinth.box({W - 0.05f, 0, -L}, {W, 1.2f, L});
    plinth.box({-W, 0, L - 0.05f}, {W, 1.2f, L});
    // Far wall: dock doors with striped posts.
    for (int i = 0; i < 6; ++i) {
        float x = -W + 5.0f + 10.0f * float(i);
        doors.box({x - 1.6f, 0, -L}, {x + 1.6f, 4.0f, -L + 0.1f});
        for (float s : {-1.0f, 1.0f}) marks.box({x + s * 1.75f - 0.1f, 0, -L}, {x + s * 1.75f + 0.1f, 4.2f, -L + 0.2f});
    }
    // Roof: deck, trusses across x every 6 m, purlins along z.
    roof.box({-W, H, -L}, {W, H + 0.3f, L});
    const glm::vec3 side(0, 0, 1);
    for (float z = -48.0f; z <= 48.0f; z += 6.0f) {
        roof.box({-W, 10.6f, z - 0.1f}, {W, 10.8f, z + 0.1f});
        roof.box({-W, 11.7f, z - 0.1f}, {W, 11.9f, z + 0.1f});
        for (float x = -W; x < W; x += 3.0f) {
            roof.bar({x, 10.8f, z}, {x, 11.7f, z}, 0.12f, 0.12f, side);
            bool flip = int((x + W) / 3.0f) % 2 == 1;
            roof.bar({x, flip ? 11.7f : 10.8f, z}, {x + 3.0f, flip ? 10.8f : 11.7f, z}, 0.1f, 0.1f, side);
        }
    }
    for (float x = -W + 3.0f; x < W; x += 6.0f) roof.box({x - 0.08f, 11.9f, -L}, {x + 0.08f, H, L});
    // Painted lines along the main aisle and a crossing at each end of the racks.
    for (float z = -kRackHalfLength; z < kRackHalfLength; z += 2.0f)
        for (float s : {-1.0f, 1.0f})
            marks.bar({s * (kAisleHalf - 0.15f), 0.003f, z}, {s * (kAisleHalf - 0.15f), 0.003f, z + 1.8f}, 0.1f, 0.006f,
                      {1, 0, 0});
    for (float s : {-1.0f, 1.0f})
        marks.bar({-kAisleHalf, 0.003f, s * (kRackHalfLength + 1.0f)},
                  {kAisleHalf, 0.003f, s * (kRackHalfLength + 1.0f)}, 0.6f, 0.006f, {0, 0, 1});
    for (const Light& l : b.scene.lights) {
        lamps.box(l.position + glm::vec3(-0.6f, 0.15f, -0.15f), l.position + glm::vec3(0.6f, 0.3f, 0.15f));
        lamps.box(l.position + glm::vec3(-0.01f, 0.3f, -0.01f),
                  glm::vec3(l.position.x + 0.01f, H, l.position.z + 0.01f));
    }
    b.emit(floor, b.mat.floor);
    b.emit(walls, b.mat.wall);
    b.emit(plinth, b.mat.floor);
    b.emit(roof, b.mat.steel);
    b.emit(doors, b.mat.door);
    b.emit(marks, b.mat.paint);
    b.emit(lamps, b.mat.lamp);
}

struct Pile {
    glm::vec2 center;
    float radius, height;
    MeshBuilder rubble, bricks;
    float surface(glm::vec2 p) const {
        float d = glm::length(p - center) / radius;
        return d < 1.0f ? height * (1.0f - d * d) : 0.0f;
    }
};

// Rubble heaps: rocks from fist- to boulder-size. Bricks and sub-pixel shards
// come later, sized so the totals land on Table 1.
std::vector<Pile> debrisPiles(Builder& b) {
    Rng& rng = b.rng;
    std::vector<Pile> piles;
    for (int i = 0; i < kDebrisPiles; ++i) {
        glm::vec2 c;
        if (i < 4) {  // along the main aisle, clear of its centre
            c = {(i % 2 ? 1.0f : -1.0f) * rng.range(2.0f, 3.0f), rng.range(4.0f, 32.0f)};
        } else {  // staging areas
            float zs = (i % 2 ? 1.0f : -1.0f);
            c = {(i % 4 < 2 ? 1.0f : -1.0f) * rng.range(5.0f, 27.0f), zs * rng.range(kStagingNear + 1.0f, 47.0f)};
        }
        float radius = i < 4 ? rng.range(0.6f, 1.0f) : rng.range(0.8f, 2.2f);
        std::string name = "debris_" + std::to_string(i);
        piles.push_back(
            {c, radius, 0.35f * radius, MeshBuilder(name + "_rubble", true), MeshBuilder(name + "_bricks")});
        Pile& pile = piles.back();
        for (int r = 0; r < kRocksPerPile; ++r) {
            glm::vec2 p = c + rng.inDisk(radius);
            float size = radius * 0.25f * (rng.uniform() * rng.uniform() * rng.uniform() + 0.1f);
            glm::vec3 pos(p.x, pile.surface(p) * rng.range(0.6f, 1.0f) + 0.3f * size, p.y);
            glm::vec3 radii = size * glm::vec3(rng.range(0.7f, 1.3f), rng.range(0.5f, 0.9f), rng.range(0.7f, 1.3f));
            pile.rubble.rock(frame(pos, rng.range(0.0f, 6.3f), rng.range(-0.4f, 0.4f)), radii, size > 0.15f ? 2 : 1,
                             0.25f, rng);
        }
    }
    return piles;
}

void fillPiles(Builder& b, std::vector<Pile>& piles) {
    uint64_t vertices = 0, triangles = 0;
    for (const Mesh& m : b.scene.meshes) {
        vertices += m.vertices.size();
        triangles += m.triangleCount();
    }
    for (const Pile& p : piles) {
        vertices += p.rubble.vertexCount();
        triangles += p.rubble.triangleCount();
    }
    // Boxes add 2 vertices per triangle, shards 3: solve 2 x + 3 y = dv,
    // x + y = dt, which needs 2 dt <= dv <= 3 dt.
    int64_t dv = int64_t(kTargetVertices) - int64_t(vertices), dt = int64_t(kTargetTriangles) - int64_t(triangles);
    if (dt < 0 || dv < 2 * dt || dv > 3 * dt)
        throw std::logic_error("warehouse: fixed content does not fit the Table 1 budget");
    int64_t boxes = (3 * dt - dv) / 12, shards = dt - 12 * boxes;
    Rng& rng = b.rng;
    for (size_t i = 0; i < piles.size(); ++i) {
        Pile& pile = piles[i];
        auto share = [&](int64_t total) {
            return total / int64_t(piles.size()) + (int64_t(i) < total % int64_t(piles.size()));
        };
        for (int64_t k = share(boxes); k > 0; --k) {
            glm::vec2 p = pile.center + rng.inDisk(pile.radius * 1.2f);
            glm::vec3 pos(p.x, pile.surface(p) * rng.range(0.5f, 1.0f) + 0.033f, p.y);
            pile.bricks.box(frame(pos, rng.range(0.0f, 6.3f), rng.range(-0.3f, 0.3f)), {0.1075f, 0.0325f, 0.05f});
        }
        for (int64_t k = share(shards); k > 0; --k) {
            glm::vec2 p = pile.center + rng.inDisk(pile.radius * 1.6f);
            glm::vec3 c(p.x, pile.surface(p) + 0.004f, p.y);
            float s = rng.range(0.005f, 0.03f);
            glm::vec3 up = glm::normalize(glm::vec3(0, 1, 0) + 0.4f * rng.unitVector());
            pile.rubble.triangle(c + s * rng.unitVector() * glm::vec3(1, 0.2f, 1),
                                 c + s * rng.unitVector() * glm::vec3(1, 0.2f, 1),
                                 c + s * rng.unitVector() * glm::vec3(1, 0.2f, 1), up, 4.0f);
        }
        b.emit(pile.rubble, b.mat.rubble);
        b.emit(pile.bricks, b.mat.brick);
    }
}

void lights(Scene& scene) {
    // Grid with the hall's aspect ratio.
    int cols = int(std::lround(std::sqrt(float(kWarehouseLightCount) * kHalfWidth / kHalfLength)));
    int rows = (kWarehouseLightCount + cols - 1) / cols;
    Rng rng(0x11647);
    for (int i = 0; i < kWarehouseLightCount; ++i) {
        float x = -kHalfWidth + 2.0f * kHalfWidth * (float(i % cols) + 0.5f) / float(cols);
        float z = -kHalfLength + 2.0f * kHalfLength * (float(i / cols) + 0.5f) / float(rows);
        glm::vec3 color = glm::vec3(1.0f, 0.92f, 0.80f) * kWarehouseLightIntensity * rng.range(0.85f, 1.15f);
        scene.lights.push_back({{x, kLightY, z}, kWarehouseLightRadius, color});
    }
}

}  // namespace

Scene makeWarehouse() {
    Scene scene;
    scene.name = "warehouse";
    scene.clearColor = {0.0f, 0.0f, 0.0f};
    Materials mat = makeMaterials(scene);
    Builder b{scene, mat, Rng(0x5EED0001)};
    lights(scene);
    building(b);
    // Rack rows: one single rack beside the main aisle, then back-to-back pairs.
    int index = 0;
    for (float s : {-1.0f, 1.0f}) {
        float x = kAisleHalf;
        rack(b, index++, s > 0 ? x : -x - kRackDepth);
        x += kRackDepth + kSideAisle;
        for (int pair = 0; pair < kRackPairs; ++pair, x += 2.0f * kRackDepth + kSideAisle) {
            rack(b, index++, s > 0 ? x : -x - kRackDepth);
            rack(b, index++, s > 0 ? x + kRackDepth : -x - 2.0f * kRackDepth);
        }
    }
    aisleClutter(b);
    staging(b, "staging_near", kStagingNear, 48.0f);
    staging(b, "staging_far", -48.0f, -kStagingNear);
    std::vector<Pile> piles = debrisPiles(b);
    fillPiles(b, piles);
    scene.camera = {.position = {1.0f, 1.9f, 39.0f},
                    .target = {-0.6f, 2.6f, 0.0f},
                    .up = {0, 1, 0},
                    .fovYDegrees = 60.0f,
                    .nearPlane = 0.1f,
                    .farPlane = 250.0f};
    return scene;
}

}  // namespace vb::procgen
