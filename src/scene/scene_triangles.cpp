// The triangle-size sweep (`visbuf bench --triangle-sweep`): a grid of equal
// right triangles facing the camera, each of a given area in pixels at the
// frame's height, to time the visibility pass's rasterizers against
// triangle size (the compute rasterizer's case: Karis, "Nanite", 2021).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "scene/clusters.h"
#include "scene/procgen.h"

namespace vb::procgen {

std::string triangleGridName(float pixelArea) { return fmt::format("triangles-{:g}px", pixelArea); }

Scene makeTriangleGrid(float pixelArea, uint32_t frameHeight) {
    Scene scene;
    scene.name = triangleGridName(pixelArea);
    scene.camera.position = {0.0f, 0.0f, 10.0f};
    scene.camera.target = {0.0f, 0.0f, 0.0f};
    scene.camera.fovYDegrees = 60.0f;
    scene.camera.farPlane = 100.0f;
    // A pixel at the grid's distance, in world units; a quad of side s
    // pixels holds two triangles of s^2 / 2 pixels each.
    const float pixel = 2.0f * 10.0f * std::tan(glm::radians(30.0f)) / float(frameHeight);
    const float side = std::sqrt(2.0f * pixelArea);
    // As many quads as fit the frame's height, at most 1024 a side (2M triangles).
    const uint32_t n = std::clamp(uint32_t(float(frameHeight) / side), 1u, 1024u);
    const float q = side * pixel, half = 0.5f * q * float(n);
    Mesh mesh;
    mesh.name = "grid";
    mesh.vertices.reserve(size_t(n + 1) * (n + 1));
    for (uint32_t y = 0; y <= n; ++y)
        for (uint32_t x = 0; x <= n; ++x) {
            Vertex v{};
            v.position = {float(x) * q - half, float(y) * q - half, 0.0f};
            v.normal = {0.0f, 0.0f, 1.0f};
            v.uv = {float(x) / float(n), float(y) / float(n)};
            mesh.vertices.push_back(v);
        }
    mesh.indices.reserve(size_t(n) * n * 6);
    for (uint32_t y = 0; y < n; ++y)
        for (uint32_t x = 0; x < n; ++x) {
            const uint32_t a = y * (n + 1) + x, b = a + 1, c = a + n + 1, d = c + 1;
            for (uint32_t i : {a, b, d, a, d, c}) mesh.indices.push_back(i);  // counter-clockwise seen from +z
        }
    scene.meshes.push_back(std::move(mesh));
    Material m;
    m.name = "grid";
    m.diffuse = {0.6f, 0.6f, 0.65f};
    addInstance(scene, 0, add(scene, m));
    Light sun;
    sun.type = LightType::Directional;
    sun.direction = glm::normalize(glm::vec3(0.3f, -0.4f, -1.0f));
    sun.color = glm::vec3(2.0f);
    scene.lights.push_back(sun);
    buildClusters(scene, ClusterOrder::Reorder);
    return scene;
}

}  // namespace vb::procgen
