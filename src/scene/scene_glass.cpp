// "Glass", the transparency benchmark (the paper leaves transparency open,
// §1): an opaque room holding rows of overlapping tinted panes and a cloud of
// soft, glowing particles of varied size between them and the camera, so
// covered pixels see from no transparent layer to more than a dozen
// (`visbuf scenes glass` prints the distribution).
#include <cmath>

#include <fmt/format.h>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "scene/procgen.h"

namespace vb::procgen {

namespace {

constexpr int kPaneRows = 8, kPanesPerRow = 6;
constexpr int kParticles = 320;
constexpr int kLights = 24;
constexpr glm::vec3 kRoomLo{-16.0f, 0.0f, -34.0f}, kRoomHi{16.0f, 11.0f, 12.0f};
constexpr glm::vec3 kEye{0.0f, 4.5f, 9.0f}, kTarget{0.0f, 4.0f, -20.0f};

// White, with alpha falling smoothly from 1 at the centre to 0 at the rim:
// a particle's soft edge (alpha (1 - r^2)^2).
Texture softDiscTexture() {
    constexpr uint32_t kSize = 64;
    Texture tex;
    tex.name = "soft disc";
    tex.width = tex.height = kSize;
    std::vector<uint8_t> level(size_t(kSize) * kSize * 4, 255);
    for (uint32_t y = 0; y < kSize; ++y)
        for (uint32_t x = 0; x < kSize; ++x) {
            float u = (float(x) + 0.5f) / kSize * 2.0f - 1.0f, v = (float(y) + 0.5f) / kSize * 2.0f - 1.0f;
            float f = std::max(1.0f - (u * u + v * v), 0.0f);
            level[(size_t(y) * kSize + x) * 4 + 3] = uint8_t(f * f * 255.0f + 0.5f);
        }
    tex.mips.push_back(std::move(level));
    generateMips(tex);
    return tex;
}

// The unit square in the z = 0 plane facing +z, uv over [0, 1]^2.
Mesh square(const char* name) {
    MeshBuilder b(name);
    const glm::vec3 p[4] = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    const glm::vec2 uv[4] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    b.quad(p, uv, {0, 0, 1});
    return b.take();
}

}  // namespace

Scene makeGlass() {
    Scene scene;
    scene.name = "glass";
    scene.clearColor = {0.01f, 0.01f, 0.015f};
    Rng rng(0x5EED0004);

    // The room: floor, ceiling and walls facing inwards, and a few columns.
    MeshBuilder room("room");
    const glm::vec3 lo = kRoomLo, hi = kRoomHi, c = 0.5f * (lo + hi);
    auto wall = [&](glm::vec3 a, glm::vec3 b, glm::vec3 cc, glm::vec3 d) {
        const glm::vec3 p[4] = {a, b, cc, d};
        const glm::vec2 uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        glm::vec3 centre = 0.25f * (a + b + cc + d);
        room.quad(p, uv, c - centre);  // the front looks into the room
    };
    wall({lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, lo.y, hi.z}, {lo.x, lo.y, hi.z});  // floor
    wall({lo.x, hi.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z});  // ceiling
    wall({lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z});  // back
    wall({lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z});  // front
    wall({lo.x, lo.y, lo.z}, {lo.x, lo.y, hi.z}, {lo.x, hi.y, hi.z}, {lo.x, hi.y, lo.z});  // left
    wall({hi.x, lo.y, lo.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {hi.x, hi.y, lo.z});  // right
    MeshBuilder columns("columns");
    for (float x : {-11.0f, 11.0f})
        for (float z : {-26.0f, -12.0f}) columns.box({x - 0.8f, lo.y, z - 0.8f}, {x + 0.8f, hi.y, z + 0.8f}, 0.5f);
    uint32_t roomMesh = add(scene, room.take()), columnMesh = add(scene, columns.take());
    uint32_t floorMat = add(scene, Material{.name = "floor",
                                            .surface = SurfaceShader::Checker,
                                            .diffuse = {0.7f, 0.7f, 0.68f},
                                            .params = {24.0f, 24.0f, 0.0f, 0.0f}});
    uint32_t columnMat = add(scene, Material{.name = "stone", .diffuse = {0.55f, 0.5f, 0.45f}});
    addInstance(scene, roomMesh, floorMat);
    addInstance(scene, columnMesh, columnMat);

    // Panes: rows across the room, staggered so neighbours overlap on screen.
    const glm::vec3 tints[6] = {{0.9f, 0.3f, 0.2f}, {0.2f, 0.8f, 0.3f}, {0.2f, 0.4f, 0.95f},
                                {0.9f, 0.8f, 0.2f}, {0.7f, 0.2f, 0.8f}, {0.2f, 0.85f, 0.85f}};
    uint32_t paneMats[6];
    for (int i = 0; i < 6; ++i)
        paneMats[i] = add(scene, Material{.name = fmt::format("glass {}", i),
                                          .diffuse = tints[i] * 0.5f,
                                          .specular = glm::vec3(0.6f),
                                          .exponent = 96.0f,
                                          .opacity = 0.22f + 0.05f * float(i),
                                          .blend = true});
    uint32_t pane = add(scene, square("pane"));
    for (int r = 0; r < kPaneRows; ++r) {
        float z = -3.0f - 2.6f * float(r);
        for (int k = 0; k < kPanesPerRow; ++k) {
            glm::vec3 at(-12.5f + 5.0f * float(k) + (r % 2 ? 2.5f : 0.0f) + rng.range(-0.6f, 0.6f), rng.range(2.5f, 6.5f),
                         z + rng.range(-0.4f, 0.4f));
            glm::mat4 m = glm::scale(frame(at, rng.range(-0.35f, 0.35f), rng.range(-0.1f, 0.1f)),
                                     glm::vec3(rng.range(2.2f, 3.4f), rng.range(1.6f, 2.6f), 1.0f));
            addInstance(scene, pane, paneMats[rng.below(6)], m);
        }
    }

    // Particles: soft discs facing the camera, 0.2 to 1.6 units across half,
    // glowing faintly in four colours.
    int32_t disc = int32_t(add(scene, softDiscTexture()));
    uint32_t particleMats[4];
    const glm::vec3 glows[4] = {{1.0f, 0.55f, 0.2f}, {0.3f, 0.6f, 1.0f}, {0.9f, 0.9f, 0.9f}, {1.0f, 0.3f, 0.5f}};
    for (int i = 0; i < 4; ++i)
        particleMats[i] = add(scene, Material{.name = fmt::format("particle {}", i),
                                              .diffuse = glows[i] * 0.3f,
                                              .specular = glm::vec3(0.0f),
                                              .texture = disc,
                                              .opacity = 0.75f,
                                              .blend = true,
                                              .emissive = glows[i] * 0.35f});
    uint32_t particle = add(scene, square("particle"));
    for (int i = 0; i < kParticles; ++i) {
        glm::vec3 p(rng.range(-10.0f, 10.0f), rng.range(0.8f, 8.5f), rng.range(-24.0f, 2.0f));
        glm::vec3 zAxis = glm::normalize(kEye - p);
        glm::vec3 xAxis = glm::normalize(glm::cross(glm::vec3(0, 1, 0), zAxis)), yAxis = glm::cross(zAxis, xAxis);
        glm::mat4 m(glm::vec4(xAxis, 0), glm::vec4(yAxis, 0), glm::vec4(zAxis, 0), glm::vec4(p, 1));
        float size = 0.2f + 1.4f * rng.uniform() * rng.uniform();  // many small, few large
        addInstance(scene, particle, particleMats[rng.below(4)], glm::scale(m, glm::vec3(size)));
    }

    // Lights along the room, between and behind the panes.
    for (int i = 0; i < kLights; ++i) {
        glm::vec3 p(rng.range(lo.x + 2, hi.x - 2), rng.range(1.5f, hi.y - 1.5f), rng.range(lo.z + 2, hi.z - 4));
        float hue = float(i) / kLights * glm::two_pi<float>();
        glm::vec3 tint = 0.6f + 0.4f * glm::vec3(std::cos(hue), std::cos(hue - 2.094f), std::cos(hue + 2.094f));
        scene.lights.push_back({p, 14.0f, tint * 30.0f});
    }

    scene.camera = {.position = kEye, .target = kTarget, .up = {0, 1, 0}, .fovYDegrees = 60.0f,
                    .nearPlane = 0.1f, .farPlane = 100.0f};
    return scene;
}

}  // namespace vb::procgen
