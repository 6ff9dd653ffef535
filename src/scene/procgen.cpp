#include "scene/procgen.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "shared/pbr.h"

namespace vb::procgen {

glm::vec3 Rng::unitVector() {
    float z = range(-1.0f, 1.0f), a = range(0.0f, glm::two_pi<float>());
    float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    return {r * std::cos(a), r * std::sin(a), z};
}

glm::vec2 Rng::inDisk(float radius) {
    float r = radius * std::sqrt(uniform()), a = range(0.0f, glm::two_pi<float>());
    return {r * std::cos(a), r * std::sin(a)};
}

// ---------------------------------------------------------------- noise

namespace {

float lattice(int x, int y, int period, uint32_t seed) {
    x = ((x % period) + period) % period;
    y = ((y % period) + period) % period;
    uint32_t h = uint32_t(x) * 0x8DA6B343u ^ uint32_t(y) * 0xD8163841u ^ seed * 0xCB1AB31Fu;
    h ^= h >> 15;
    h *= 0x2C1B3C6Du;
    h ^= h >> 12;
    h *= 0x297A2D39u;
    h ^= h >> 15;
    return float(h >> 8) * (1.0f / 16777215.0f);
}

float smooth(float t) { return t * t * (3.0f - 2.0f * t); }

}  // namespace

float valueNoise(float x, float y, int period, uint32_t seed) {
    float fx = std::floor(x), fy = std::floor(y);
    int ix = int(fx), iy = int(fy);
    float tx = smooth(x - fx), ty = smooth(y - fy);
    float a = lattice(ix, iy, period, seed), b = lattice(ix + 1, iy, period, seed);
    float c = lattice(ix, iy + 1, period, seed), d = lattice(ix + 1, iy + 1, period, seed);
    return glm::mix(glm::mix(a, b, tx), glm::mix(c, d, tx), ty);
}

float fbm(float x, float y, int period, int octaves, uint32_t seed) {
    float sum = 0.0f, amp = 0.5f, norm = 0.0f;
    for (int o = 0; o < octaves; ++o) {
        sum += amp * valueNoise(x, y, period, seed + uint32_t(o) * 101u);
        norm += amp;
        x *= 2.0f;
        y *= 2.0f;
        period *= 2;
        amp *= 0.5f;
    }
    return sum / norm;
}

// ---------------------------------------------------------------- meshes

MeshBuilder::MeshBuilder(std::string name, bool soup) : soup_(soup) { mesh_.name = std::move(name); }

void MeshBuilder::reserve(size_t vertices, size_t triangles) {
    mesh_.vertices.reserve(mesh_.vertices.size() + vertices);
    mesh_.indices.reserve(mesh_.indices.size() + 3 * triangles);
}

uint32_t MeshBuilder::vertex(const glm::vec3& p, const glm::vec3& n, const glm::vec2& uv) {
    mesh_.vertices.push_back({p, n, uv});
    return uint32_t(mesh_.vertices.size() - 1);
}

void MeshBuilder::triangle(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec2 ua, glm::vec2 ub, glm::vec2 uc,
                           const glm::vec3& front) {
    glm::vec3 n = glm::cross(b - a, c - a);
    if (glm::dot(n, front) < 0.0f) {
        std::swap(b, c);
        std::swap(ub, uc);
        n = -n;
    }
    float len = glm::length(n);
    // Sub-millimetre debris can underflow the cross product.
    n = len > 1e-20f ? n / len : glm::normalize(front);
    uint32_t i = vertex(a, n, ua);
    vertex(b, n, ub);
    vertex(c, n, uc);
    mesh_.indices.insert(mesh_.indices.end(), {i, i + 1, i + 2});
}

namespace {

glm::vec2 planarUv(const glm::vec3& p, const glm::vec3& n, float scale) {
    glm::vec3 a = glm::abs(n);
    if (a.x >= a.y && a.x >= a.z) return glm::vec2(p.z, p.y) * scale;
    if (a.y >= a.z) return glm::vec2(p.x, p.z) * scale;
    return glm::vec2(p.x, p.y) * scale;
}

}  // namespace

void MeshBuilder::triangle(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& front,
                           float uvScale) {
    glm::vec3 n = glm::cross(b - a, c - a);
    if (glm::dot(n, n) < 1e-30f) n = front;
    triangle(a, b, c, planarUv(a, n, uvScale), planarUv(b, n, uvScale), planarUv(c, n, uvScale), front);
}

void MeshBuilder::quad(const glm::vec3 p[4], const glm::vec2 uv[4], const glm::vec3& front) {
    if (soup_) {
        triangle(p[0], p[1], p[2], uv[0], uv[1], uv[2], front);
        triangle(p[0], p[2], p[3], uv[0], uv[2], uv[3], front);
        return;
    }
    std::array<int, 4> order{0, 1, 2, 3};
    glm::vec3 n = glm::cross(p[2] - p[0], p[3] - p[1]);
    if (glm::dot(n, front) < 0.0f) {
        order = {0, 3, 2, 1};
        n = -n;
    }
    float len = glm::length(n);
    n = len > 1e-20f ? n / len : glm::normalize(front);
    uint32_t i = vertex(p[order[0]], n, uv[order[0]]);
    for (int k = 1; k < 4; ++k) vertex(p[order[k]], n, uv[order[k]]);
    mesh_.indices.insert(mesh_.indices.end(), {i, i + 1, i + 2, i, i + 2, i + 3});
}

void MeshBuilder::box(const glm::mat4& frame, const glm::vec3& half, float uvScale) {
    const glm::mat3 rot(frame);
    for (int axis = 0; axis < 3; ++axis) {
        for (float sign : {1.0f, -1.0f}) {
            glm::vec3 n(0.0f);
            n[axis] = sign;
            // u x v = n, and v runs up the side faces (bricks, planks stay level).
            glm::vec3 u, v;
            if (axis == 1) {
                u = {1, 0, 0};
                v = {0, 0, -sign};
            } else {
                u = glm::cross(glm::vec3(0, 1, 0), n);
                v = {0, 1, 0};
            }
            float hu = glm::dot(glm::abs(u), half), hv = glm::dot(glm::abs(v), half);
            glm::vec3 uw = rot * u, vw = rot * v;
            glm::vec3 p[4];
            glm::vec2 uv[4];
            const float su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
            for (int k = 0; k < 4; ++k) {
                glm::vec3 local = n * half[axis] + u * (su[k] * hu) + v * (sv[k] * hv);
                p[k] = glm::vec3(frame * glm::vec4(local, 1.0f));
                uv[k] = glm::vec2(glm::dot(p[k], uw), glm::dot(p[k], vw)) * uvScale;
            }
            quad(p, uv, rot * n);
        }
    }
}

void MeshBuilder::box(const glm::vec3& lo, const glm::vec3& hi, float uvScale) {
    box(glm::translate(glm::mat4(1.0f), 0.5f * (lo + hi)), 0.5f * (hi - lo), uvScale);
}

void MeshBuilder::bar(const glm::vec3& p0, const glm::vec3& p1, float width, float height, const glm::vec3& side,
                      float uvScale) {
    glm::vec3 x = p1 - p0;
    float length = glm::length(x);
    x /= length;
    glm::vec3 z = glm::normalize(side - glm::dot(side, x) * x), y = glm::cross(z, x);
    glm::mat4 m(glm::vec4(x, 0), glm::vec4(y, 0), glm::vec4(z, 0), glm::vec4(0.5f * (p0 + p1), 1));
    box(m, glm::vec3(0.5f * length, 0.5f * height, 0.5f * width), uvScale);
}

void MeshBuilder::tube(const glm::vec3& a, const glm::vec3& b, float ra, float rb, int sides, bool capA, bool capB,
                       float uvScale, float twist) {
    glm::vec3 w = b - a;
    float length = glm::length(w);
    w /= length;
    glm::vec3 ref = std::abs(w.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    glm::vec3 u = glm::normalize(glm::cross(ref, w)), v = glm::cross(w, u);
    auto dir = [&](float angle) { return std::cos(angle) * u + std::sin(angle) * v; };
    float step = glm::two_pi<float>() / float(sides);
    float arc = step * 0.5f * (ra + rb) * uvScale;
    for (int k = 0; k < sides; ++k) {
        float a0 = twist + step * float(k), a1 = a0 + step;
        glm::vec3 p[4] = {a + ra * dir(a0), a + ra * dir(a1), b + rb * dir(a1), b + rb * dir(a0)};
        glm::vec2 uv[4] = {{arc * float(k), 0.0f},
                           {arc * float(k + 1), 0.0f},
                           {arc * float(k + 1), length * uvScale},
                           {arc * float(k), length * uvScale}};
        quad(p, uv, dir(a0 + 0.5f * step));
        auto capUv = [&](const glm::vec3& q, const glm::vec3& c) {
            return glm::vec2(glm::dot(q - c, u), glm::dot(q - c, v)) * uvScale;
        };
        if (capA) triangle(a, p[1], p[0], capUv(a, a), capUv(p[1], a), capUv(p[0], a), -w);
        if (capB) triangle(b, p[3], p[2], capUv(b, b), capUv(p[3], b), capUv(p[2], b), w);
    }
}

namespace {

struct Icosphere {
    std::vector<glm::vec3> vertices;
    std::vector<std::array<uint32_t, 3>> faces;
};

Icosphere makeIcosphere(int subdivisions) {
    const float t = (1.0f + std::sqrt(5.0f)) * 0.5f;
    Icosphere s;
    for (glm::vec3 p : {glm::vec3(-1, t, 0), glm::vec3(1, t, 0), glm::vec3(-1, -t, 0), glm::vec3(1, -t, 0),
                        glm::vec3(0, -1, t), glm::vec3(0, 1, t), glm::vec3(0, -1, -t), glm::vec3(0, 1, -t),
                        glm::vec3(t, 0, -1), glm::vec3(t, 0, 1), glm::vec3(-t, 0, -1), glm::vec3(-t, 0, 1)})
        s.vertices.push_back(glm::normalize(p));
    s.faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
               {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
               {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    for (int level = 0; level < subdivisions; ++level) {
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> midpoints;
        auto mid = [&](uint32_t i, uint32_t j) {
            auto key = std::minmax(i, j);
            auto [it, inserted] = midpoints.emplace(key, uint32_t(s.vertices.size()));
            if (inserted) s.vertices.push_back(glm::normalize(s.vertices[i] + s.vertices[j]));
            return it->second;
        };
        std::vector<std::array<uint32_t, 3>> faces;
        for (auto [a, b, c] : s.faces) {
            uint32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
            faces.insert(faces.end(), {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
        }
        s.faces = std::move(faces);
    }
    return s;
}

const Icosphere& icosphere(int subdivisions) {
    static const std::array<Icosphere, 3> cache{makeIcosphere(0), makeIcosphere(1), makeIcosphere(2)};
    return cache[size_t(glm::clamp(subdivisions, 0, 2))];
}

}  // namespace

void MeshBuilder::rock(const glm::mat4& frame, const glm::vec3& radii, int subdivisions, float jitter, Rng& rng,
                       float uvScale) {
    const Icosphere& ico = icosphere(subdivisions);
    std::vector<glm::vec3> p(ico.vertices.size());
    for (size_t i = 0; i < p.size(); ++i) {
        glm::vec3 local = ico.vertices[i] * radii * (1.0f + jitter * rng.range(-1.0f, 1.0f));
        p[i] = glm::vec3(frame * glm::vec4(local, 1.0f));
    }
    glm::vec3 center(frame[3]);
    for (auto [a, b, c] : ico.faces) triangle(p[a], p[b], p[c], (p[a] + p[b] + p[c]) / 3.0f - center, uvScale);
}

void MeshBuilder::surface(int nu, int nv, const std::function<glm::vec3(float, float)>& position, glm::vec2 uvSize,
                          bool wrapS) {
    const uint32_t base = uint32_t(mesh_.vertices.size());
    const int row = nu + 1;
    mesh_.vertices.reserve(mesh_.vertices.size() + size_t(row) * (nv + 1));
    for (int j = 0; j <= nv; ++j)
        for (int i = 0; i <= nu; ++i) {
            float s = float(i) / float(nu), t = float(j) / float(nv);
            mesh_.vertices.push_back({position(s, t), glm::vec3(0.0f), glm::vec2(s, t) * uvSize});
        }
    auto at = [&](int i, int j) { return base + uint32_t(j * row + i); };
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            const uint32_t q[4] = {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
            for (auto [a, b, c] : {std::array<uint32_t, 3>{q[0], q[1], q[2]}, std::array<uint32_t, 3>{q[0], q[2], q[3]}}) {
                glm::vec3 n = glm::cross(mesh_.vertices[b].position - mesh_.vertices[a].position,
                                         mesh_.vertices[c].position - mesh_.vertices[a].position);
                if (glm::dot(n, n) < 1e-16f) continue;  // a pole's collapsed edge
                for (uint32_t v : {a, b, c}) mesh_.vertices[v].normal += n;
                mesh_.indices.insert(mesh_.indices.end(), {a, b, c});
            }
        }
    if (wrapS)
        for (int j = 0; j <= nv; ++j) {
            glm::vec3 n = mesh_.vertices[at(0, j)].normal + mesh_.vertices[at(nu, j)].normal;
            mesh_.vertices[at(0, j)].normal = mesh_.vertices[at(nu, j)].normal = n;
        }
    // A pole's vertices (one point) share the normal of all their faces.
    for (int j : {0, nv}) {
        glm::vec3 p0 = mesh_.vertices[at(0, j)].position, sum(0.0f);
        bool pole = true;
        for (int i = 0; i <= nu && pole; ++i) pole = glm::length(mesh_.vertices[at(i, j)].position - p0) < 1e-6f;
        if (!pole) continue;
        for (int i = 0; i <= nu; ++i) sum += mesh_.vertices[at(i, j)].normal;
        for (int i = 0; i <= nu; ++i) mesh_.vertices[at(i, j)].normal = sum;
    }
    for (size_t v = base; v < mesh_.vertices.size(); ++v) {
        glm::vec3& n = mesh_.vertices[v].normal;
        float len = glm::length(n);
        n = len > 1e-20f ? n / len : glm::vec3(0, 1, 0);  // a vertex of left-out triangles only
    }
}

void MeshBuilder::lathe(const glm::mat4& frame, int sides, int rows, const std::function<glm::vec2(float)>& profile,
                        glm::vec2 uvSize) {
    surface(
        sides, rows,
        [&](float s, float t) {
            glm::vec2 p = profile(t);
            float a = glm::two_pi<float>() * s;
            return glm::vec3(frame * glm::vec4(p.x * std::cos(a), p.y, -p.x * std::sin(a), 1.0f));
        },
        uvSize, true);
}

glm::mat4 frame(const glm::vec3& position, float yaw, float tilt) {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), position);
    if (yaw != 0.0f) m = glm::rotate(m, yaw, glm::vec3(0, 1, 0));
    if (tilt != 0.0f) m = glm::rotate(m, tilt, glm::vec3(1, 0, 0));
    return m;
}

// ---------------------------------------------------------------- textures

namespace {

constexpr uint32_t kTextureSize = 256;

// Fills level 0 from `color(u, v)` with u, v in [0, 1) and builds the mips.
template <class F>
Texture makeTexture(const char* name, F color) {
    Texture tex;
    tex.name = name;
    tex.width = tex.height = kTextureSize;
    std::vector<uint8_t> level(size_t(kTextureSize) * kTextureSize * 4);
    for (uint32_t y = 0; y < kTextureSize; ++y) {
        for (uint32_t x = 0; x < kTextureSize; ++x) {
            glm::vec3 c = color((float(x) + 0.5f) / kTextureSize, (float(y) + 0.5f) / kTextureSize);
            uint8_t* px = &level[(size_t(y) * kTextureSize + x) * 4];
            for (int i = 0; i < 3; ++i) px[i] = uint8_t(glm::clamp(c[i], 0.0f, 1.0f) * 255.0f + 0.5f);
            px[3] = 255;
        }
    }
    tex.mips.push_back(std::move(level));
    generateMips(tex);
    return tex;
}

float hash1(int i, uint32_t seed) { return lattice(i, 0, 1 << 20, seed); }

}  // namespace

Texture concreteTexture() {
    return makeTexture("concrete", [](float u, float v) {
        float stains = fbm(u * 2, v * 2, 2, 4, 11);
        float grain = fbm(u * 16, v * 16, 16, 3, 12);
        float speck = valueNoise(u * 96, v * 96, 96, 13);
        float g = 0.50f + 0.18f * (stains - 0.5f) + 0.10f * (grain - 0.5f) - (speck > 0.85f ? 0.08f : 0.0f);
        return glm::vec3(g, g * 0.98f, g * 0.95f);
    });
}

Texture woodPlankTexture() {
    // Five planks across v (the texture spans 1 m: 20 cm planks), grain along u.
    return makeTexture("wood_planks", [](float u, float v) {
        int plank = int(v * 5.0f);
        float t = v * 5.0f - float(plank);
        float joint = hash1(plank, 21);
        float grainWarp = fbm(u * 4, v * 5, 4, 3, 22);
        float rings = 0.5f + 0.5f * std::sin(glm::two_pi<float>() * (t * 3.0f + 2.0f * grainWarp + joint * 7.0f));
        glm::vec3 light(0.72f, 0.55f, 0.34f), dark(0.50f, 0.34f, 0.19f);
        glm::vec3 c = glm::mix(dark, light, 0.35f + 0.5f * rings * fbm(u * 32, v * 8, 32, 2, 23));
        c *= 0.85f + 0.3f * hash1(plank, 24);
        float du = std::abs(u - joint);
        if (t < 0.035f || t > 0.965f || std::min(du, 1.0f - du) < 0.004f) c *= 0.35f;  // gaps and butt joints
        return c;
    });
}

Texture cardboardTexture() {
    return makeTexture("cardboard", [](float u, float v) {
        glm::vec3 c(0.62f, 0.47f, 0.30f);
        c *= 0.92f + 0.08f * std::sin(glm::two_pi<float>() * 48.0f * u);  // corrugation
        c *= 0.9f + 0.2f * fbm(u * 32, v * 32, 32, 3, 31);
        if (std::abs(v - 0.5f) < 0.06f)
            c = glm::vec3(0.78f, 0.66f, 0.46f) * (0.95f + 0.05f * fbm(u * 64, v * 8, 64, 2, 32));
        bool label = u > 0.12f && u < 0.38f && v > 0.68f && v < 0.86f;  // shipping label
        bool bar = std::fmod(v * 40.0f, 1.0f) < 0.3f && u < 0.33f;      // barcode lines
        if (label) c = glm::vec3(bar ? 0.3f : 0.92f);
        return c;
    });
}

Texture leafTexture() {
    // Leaf quads map base (0.5, 0) to tip (0.5, 1): midrib along v, lateral
    // veins swept toward the tip, darker rim.
    return makeTexture("leaf", [](float u, float v) {
        float side = std::abs(u - 0.5f);
        float rim = side * 2.0f + std::abs(v - 0.5f) * 2.0f;
        glm::vec3 c =
            glm::mix(glm::vec3(0.20f, 0.42f, 0.10f), glm::vec3(0.34f, 0.55f, 0.16f), fbm(u * 8, v * 8, 8, 3, 41));
        float vein = std::fmod(v * 7.0f - side * 9.0f + 10.0f, 1.0f);
        if (vein < 0.07f) c = glm::mix(c, glm::vec3(0.45f, 0.62f, 0.25f), 0.6f);
        if (side < 0.014f) c = glm::vec3(0.55f, 0.68f, 0.30f);
        if (rim > 0.9f) c *= 0.7f;
        return c;
    });
}

Texture barkTexture() {
    return makeTexture("bark", [](float u, float v) {
        float warp = fbm(u * 4, v * 2, 4, 3, 51);
        float ridge = std::abs(std::sin(glm::two_pi<float>() * (u * 8.0f + 0.8f * warp)));
        glm::vec3 c = glm::mix(glm::vec3(0.12f, 0.09f, 0.06f), glm::vec3(0.36f, 0.27f, 0.19f), std::pow(ridge, 0.6f));
        float moss = fbm(u * 3, v * 3, 3, 3, 52);
        if (moss > 0.6f) c = glm::mix(c, glm::vec3(0.22f, 0.32f, 0.12f), (moss - 0.6f) * 2.0f);
        return c * (0.9f + 0.2f * valueNoise(u * 64, v * 64, 64, 53));
    });
}

Texture groundTexture() {
    return makeTexture("ground", [](float u, float v) {
        float m = fbm(u * 4, v * 4, 4, 4, 61);
        glm::vec3 dirt(0.36f, 0.28f, 0.19f), grass(0.20f, 0.36f, 0.11f);
        glm::vec3 c = glm::mix(dirt, grass, glm::smoothstep(0.42f, 0.58f, m));
        c *= 0.85f + 0.3f * valueNoise(u * 128, v * 128, 128, 62);
        if (valueNoise(u * 48, v * 48, 48, 63) > 0.88f) c = glm::vec3(0.5f, 0.48f, 0.44f);  // pebbles
        return c;
    });
}

Texture heightTexture(const char* name, int period, int octaves, uint32_t seed) {
    Texture tex = makeTexture(name, [&](float u, float v) { return glm::vec3(fbm(u * period, v * period, period, octaves, seed)); });
    tex.srgb = false;
    generateMips(tex);  // linear data: filtered as stored
    return tex;
}

Texture heightNormalTexture(const Texture& height, float rise) {
    Texture tex;
    tex.name = height.name + "_normal";
    tex.width = height.width;
    tex.height = height.height;
    tex.srgb = false;
    const uint32_t w = height.width, h = height.height;
    auto at = [&](int x, int y) {
        return float(height.mips[0][(size_t((y + h) % h) * w + (x + w) % w) * 4]) / 255.0f;
    };
    std::vector<uint8_t> level(size_t(w) * h * 4);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            // Central differences, per unit of texture coordinates.
            float du = (at(int(x) + 1, int(y)) - at(int(x) - 1, int(y))) * 0.5f * float(w) * rise;
            float dv = (at(int(x), int(y) + 1) - at(int(x), int(y) - 1)) * 0.5f * float(h) * rise;
            glm::vec3 n = glm::normalize(glm::vec3(-du, -dv, 1.0f));
            uint8_t* px = &level[(size_t(y) * w + x) * 4];
            for (int i = 0; i < 3; ++i) px[i] = uint8_t(glm::clamp(n[i] * 0.5f + 0.5f, 0.0f, 1.0f) * 255.0f + 0.5f);
            px[3] = 255;
        }
    tex.mips.push_back(std::move(level));
    generateMips(tex);
    return tex;
}

// ---------------------------------------------------------------- PBR maps

PbrMaps addPbrMaps(Scene& scene, const std::string& name, uint32_t size, float rise, uint32_t extra,
                   const std::function<PbrTexel(float, float)>& texel) {
    const size_t n = size_t(size) * size;
    std::vector<PbrTexel> t(n);
    for (uint32_t y = 0; y < size; ++y)
        for (uint32_t x = 0; x < size; ++x) t[size_t(y) * size + x] = texel((float(x) + 0.5f) / float(size), (float(y) + 0.5f) / float(size));
    auto byte = [](float f) { return uint8_t(glm::clamp(f, 0.0f, 1.0f) * 255.0f + 0.5f); };
    auto make = [&](const char* suffix, bool srgb, auto&& rgba) {
        Texture tex;
        tex.name = name + suffix;
        tex.width = tex.height = size;
        tex.srgb = srgb;
        std::vector<uint8_t> level(n * 4);
        for (size_t i = 0; i < n; ++i) {
            glm::vec4 c = rgba(i);
            for (int k = 0; k < 4; ++k) level[4 * i + size_t(k)] = byte(c[k]);
        }
        tex.mips.push_back(std::move(level));
        generateMips(tex);
        return int32_t(add(scene, std::move(tex)));
    };
    PbrMaps maps;
    maps.baseColor = make("_basecolor", true, [&](size_t i) { return glm::vec4(t[i].color, t[i].alpha); });
    maps.normal = make("_normal", false, [&](size_t i) {
        // Central differences of the tiling height, per unit of texture coordinates.
        const int x = int(i % size), y = int(i / size), s = int(size);
        auto h = [&](int xx, int yy) { return t[size_t((yy + s) % s) * size + size_t((xx + s) % s)].height; };
        float du = (h(x + 1, y) - h(x - 1, y)) * 0.5f * float(size) * rise;
        float dv = (h(x, y + 1) - h(x, y - 1)) * 0.5f * float(size) * rise;
        return glm::vec4(glm::normalize(glm::vec3(-du, -dv, 1.0f)) * 0.5f + 0.5f, 1.0f);
    });
    // glTF packs occlusion in R, roughness in G, metallic in B.
    maps.metalRough = make("_metalrough", false, [&](size_t i) { return glm::vec4(1.0f, t[i].roughness, t[i].metallic, 1.0f); });
    if (extra & PbrMaps::kOcclusion)
        maps.occlusion = make("_occlusion", false, [&](size_t i) { return glm::vec4(glm::vec3(t[i].occlusion), 1.0f); });
    if (extra & PbrMaps::kEmissive)
        maps.emissive = make("_emissive", true, [&](size_t i) { return glm::vec4(t[i].emissive, 1.0f); });
    return maps;
}

Material pbrMaterial(const std::string& name, const PbrMaps& maps, float alphaCutoff, glm::vec3 emissive) {
    Material m;
    m.name = name;
    m.surface = SurfaceShader::Pbr;
    m.diffuse = glm::vec3(1.0f);
    m.specular = glm::vec3(vbgl::kDielectricF0);  // unused by Pbr, as the loader leaves it
    m.metallic = 1.0f;
    m.roughness = 1.0f;
    m.exponent = vbgl::exponentFromRoughness(1.0f);
    m.params = glm::vec4(1.0f);
    m.texture = maps.baseColor;
    m.metalRoughTexture = maps.metalRough;
    m.normalTexture = maps.normal;
    m.occlusionTexture = maps.occlusion;
    if (maps.emissive >= 0) {
        m.emissiveTexture = maps.emissive;
        m.emissive = emissive;
    }
    m.alphaCutoff = alphaCutoff;
    return m;
}

// ---------------------------------------------------------------- scene

uint32_t add(Scene& scene, Material material) {
    scene.materials.push_back(std::move(material));
    return uint32_t(scene.materials.size() - 1);
}

uint32_t add(Scene& scene, Mesh mesh) {
    scene.meshes.push_back(std::move(mesh));
    return uint32_t(scene.meshes.size() - 1);
}

uint32_t add(Scene& scene, Texture texture) {
    scene.textures.push_back(std::move(texture));
    return uint32_t(scene.textures.size() - 1);
}

void addInstance(Scene& scene, uint32_t mesh, uint32_t material, const glm::mat4& transform) {
    scene.instances.push_back({transform, mesh, material});
}

}  // namespace vb::procgen
