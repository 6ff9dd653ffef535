// The glTF loader's node graph (checked acyclic, one parent each), the
// instances it places, and the camera and KHR_lights_punctual lights.
#include "scene/gltf_loader_impl.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace vb::gltf {

constexpr int kMaxNodeDepth = 512;
constexpr size_t kMaxInstances = size_t(1) << 22;

glm::mat4 GltfLoader::localMatrix(int index) const {
    const tinygltf::Node& n = model_.nodes[size_t(index)];
    glm::mat4 m(1.0f);
    if (!n.matrix.empty()) {
        if (n.matrix.size() != 16)
            fail(fmt::format("node {} matrix has {} numbers; expected 16", index, n.matrix.size()));
        for (int i = 0; i < 16; ++i) m[i / 4][i % 4] = float(n.matrix[size_t(i)]);  // column-major
    } else {
        if (!n.translation.empty() && n.translation.size() != 3)
            fail(fmt::format("node {} translation has {} numbers; expected 3", index, n.translation.size()));
        if (!n.rotation.empty() && n.rotation.size() != 4)
            fail(fmt::format("node {} rotation has {} numbers; expected 4", index, n.rotation.size()));
        if (!n.scale.empty() && n.scale.size() != 3)
            fail(fmt::format("node {} scale has {} numbers; expected 3", index, n.scale.size()));
        if (!n.translation.empty())
            m = glm::translate(m, glm::vec3(float(n.translation[0]), float(n.translation[1]), float(n.translation[2])));
        if (!n.rotation.empty()) {
            // glTF stores (x, y, z, w); glm::quat's constructor takes w first.
            glm::quat q(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2]));
            float len = glm::length(q);
            if (std::isfinite(len) && len > 0) m = m * glm::mat4_cast(q / len);
            else fail(fmt::format("node {} rotation is not a valid quaternion", index));
        }
        if (!n.scale.empty()) m = glm::scale(m, glm::vec3(float(n.scale[0]), float(n.scale[1]), float(n.scale[2])));
    }
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) fail(fmt::format("node {} has a non-finite transform", index));
    return m;
}

// Children exist, no node is its own ancestor, and each node has at most one parent.
std::vector<int> GltfLoader::checkNodeGraph() const {
    size_t count = model_.nodes.size();
    for (size_t i = 0; i < count; ++i)
        for (int c : model_.nodes[i].children)
            if (c < 0 || size_t(c) >= count)
                fail(fmt::format("node {} has child {}, which does not exist (the file has {} nodes)", i, c, count));
    // Iterative depth-first search over child edges: reaching a node that
    // is still on the stack closes a cycle.
    enum : char { Unseen, OnStack, Done };
    std::vector<char> state(count, Unseen);
    std::vector<std::pair<size_t, size_t>> stack;  // (node, next child)
    for (size_t start = 0; start < count; ++start) {
        if (state[start] != Unseen) continue;
        stack.push_back({start, 0});
        state[start] = OnStack;
        while (!stack.empty()) {
            auto& [node, next] = stack.back();
            const std::vector<int>& children = model_.nodes[node].children;
            if (next == children.size()) {
                state[node] = Done;
                stack.pop_back();
                continue;
            }
            size_t c = size_t(children[next++]);
            if (state[c] == OnStack)
                fail(fmt::format("node graph has a cycle: node {} is an ancestor of itself (via node {})", c, node));
            if (state[c] == Unseen) {
                state[c] = OnStack;
                stack.push_back({c, 0});
            }
        }
    }
    std::vector<int> parent(count, -1);
    for (size_t i = 0; i < count; ++i) {
        for (int c : model_.nodes[i].children) {
            if (parent[size_t(c)] >= 0)
                fail(fmt::format("node {} is a child of both node {} and node {}; node hierarchies must be trees",
                                 c, parent[size_t(c)], i));
            parent[size_t(c)] = int(i);
        }
    }
    return parent;
}

void GltfLoader::visit(int index, const glm::mat4& parentWorld, int depth) {
    if (depth > kMaxNodeDepth)
        fail(fmt::format("node hierarchy is deeper than {} levels (at node {})", kMaxNodeDepth, index));
    const tinygltf::Node& n = model_.nodes[size_t(index)];
    glm::mat4 world = parentWorld * localMatrix(index);
    if (n.skin >= 0) warnOnce("skin", "ignores skins (skinned meshes are shown in their bind pose)");
    if (n.mesh >= 0) {
        if (size_t(n.mesh) >= model_.meshes.size())
            fail(fmt::format("node {} refers to mesh {}, which does not exist", index, n.mesh));
        const tinygltf::Mesh& gm = model_.meshes[size_t(n.mesh)];
        for (size_t p = 0; p < gm.primitives.size(); ++p) {
            int32_t mesh = meshFor(n.mesh, int(p));
            if (mesh < 0) continue;
            if (scene_.instances.size() >= kMaxInstances)
                fail(fmt::format("instantiates more than {} primitives", kMaxInstances));
            Instance inst;
            inst.transform = world;
            inst.mesh = uint32_t(mesh);
            inst.material = uint32_t(materialFor(gm.primitives[p].material, meshTangents_[size_t(mesh)],
                                                 !scene_.meshes[size_t(mesh)].colors.empty()));
            scene_.instances.push_back(inst);
        }
    }
    if (n.camera >= 0) {
        if (size_t(n.camera) >= model_.cameras.size())
            fail(fmt::format("node {} refers to camera {}, which does not exist", index, n.camera));
        if (cameraNode_ < 0) {
            cameraNode_ = index;
            cameraWorld_ = world;
        }
    }
    auto light = n.extensions.find("KHR_lights_punctual");
    if (light != n.extensions.end() && light->second.Has("light")) {
        int l = light->second.Get("light").GetNumberAsInt();
        if (l < 0 || size_t(l) >= model_.lights.size())
            fail(fmt::format("node {} refers to light {}, which does not exist", index, l));
        pendingLights_.push_back({l, glm::vec3(world[3]), glm::vec3(world * glm::vec4(0, 0, -1, 0))});
    }
    for (int c : n.children) visit(c, world, depth + 1);
}

Bounds GltfLoader::worldBounds() const {
    Bounds b;
    for (const Instance& inst : scene_.instances) {
        Bounds w = meshBounds_[inst.mesh].transformed(inst.transform);
        b.add(w.lo), b.add(w.hi);
    }
    if (b.empty()) b.add(glm::vec3(0.0f));
    return b;
}

void GltfLoader::setCamera(const Bounds& b) {
    glm::vec3 centre = (b.lo + b.hi) * 0.5f;
    float radius = std::max(glm::length(b.hi - b.lo) * 0.5f, 1e-3f);
    if (cameraNode_ >= 0) {
        int ci = model_.nodes[size_t(cameraNode_)].camera;
        const tinygltf::Camera& gc = model_.cameras[size_t(ci)];
        if (gc.type == "perspective") {
            Camera c;
            glm::mat3 basis(cameraWorld_);
            c.position = glm::vec3(cameraWorld_[3]);
            glm::vec3 forward = basis * glm::vec3(0, 0, -1), up = basis * glm::vec3(0, 1, 0);
            if (glm::length(forward) > 0) forward = glm::normalize(forward);
            if (glm::length(up) > 0) up = glm::normalize(up);
            c.target = c.position + forward;
            c.up = up;
            c.fovYDegrees = float(glm::degrees(gc.perspective.yfov));
            c.nearPlane = float(gc.perspective.znear);
            // zfar 0 means an infinite projection: reach past the far side of the bounds.
            float reach = glm::length(c.position - centre) + radius;
            c.farPlane = gc.perspective.zfar > 0 ? float(gc.perspective.zfar)
                                                 : std::max(2.0f * reach, c.nearPlane * 1000.0f);
            try {
                validateCamera(c);
            } catch (const Error& e) {
                fail(fmt::format("camera {} (node {}): {}", ci, cameraNode_, e.what()));
            }
            scene_.camera = c;
            return;
        }
        warn(fmt::format("camera {} is {}; only perspective cameras are used, the view is framed instead", ci,
                         gc.type));
    }
    // Framed: look at the centre down -Z from slightly above, far enough that
    // the bounding sphere fits in the vertical field of view.
    Camera c;
    c.fovYDegrees = 45.0f;
    float distance = radius / std::sin(glm::radians(c.fovYDegrees) * 0.5f) * 1.05f;
    c.position = centre + glm::normalize(glm::vec3(0.0f, 0.35f, 1.0f)) * distance;
    c.target = centre;
    c.up = glm::vec3(0, 1, 0);
    c.nearPlane = std::max((distance - radius) * 0.5f, radius * 1e-3f);
    c.farPlane = distance + 2.0f * radius;
    scene_.camera = c;
}

void GltfLoader::setLights(const Bounds& b) {
    glm::vec3 centre = (b.lo + b.hi) * 0.5f;
    float diagonal = std::max(glm::length(b.hi - b.lo), 1e-3f);
    for (const PendingLight& p : pendingLights_) {
        const tinygltf::Light& gl = model_.lights[size_t(p.light)];
        glm::vec3 color(1.0f);
        if (gl.color.size() == 3) color = glm::vec3(float(gl.color[0]), float(gl.color[1]), float(gl.color[2]));
        // Intensity: candela for point and spot lights, lux for directional
        // ones, times the color. Point and spot lights fall off as
        // 1 / (1 + d^2) within their range (fragments/light.glsl), which is the
        // spec's inverse square beyond a metre and stays finite at the light.
        Light l;
        l.position = p.position;
        l.color = color * float(gl.intensity);
        if (gl.type == "directional" || gl.type == "spot") {
            float len = glm::length(p.direction);
            if (!(std::isfinite(len) && len > 0.0f))
                fail(fmt::format("light {}: its node's transform gives it no direction", p.light));
            l.direction = p.direction / len;
        }
        if (gl.type == "directional") {
            l.type = LightType::Directional;
            l.radius = 1.0f;  // unused: a directional light reaches everything
            if (!finite3(l.color)) fail(fmt::format("light {} has a non-finite color or intensity", p.light));
            scene_.lights.push_back(l);
            continue;
        }
        if (gl.type == "spot") {
            l.type = LightType::Spot;
            float inner = float(gl.spot.innerConeAngle), outer = float(gl.spot.outerConeAngle);
            if (!(std::isfinite(inner) && std::isfinite(outer) && inner >= 0.0f && inner < outer && outer <= 1.5707964f))
                fail(fmt::format("light {}: spot cone angles need 0 <= innerConeAngle < outerConeAngle <= pi/2", p.light));
            l.innerCone = inner;
            l.outerCone = outer;
        } else if (gl.type != "point") {
            fail(fmt::format("light {} has type '{}'; KHR_lights_punctual knows point, spot and directional", p.light, gl.type));
        }
        // No range means infinite: reach every point of the bounds.
        float reach = glm::length(p.position - centre) + diagonal * 0.5f;
        l.radius = gl.range > 0 ? float(gl.range) : std::max(reach * 1.1f, diagonal);
        if (!finite3(l.color) || !std::isfinite(l.radius))
            fail(fmt::format("light {} has a non-finite color, intensity or range", p.light));
        scene_.lights.push_back(l);
    }
    // Point, spot, then directional lights (scene.h), each type in file order.
    std::stable_sort(scene_.lights.begin(), scene_.lights.end(),
                     [](const Light& a, const Light& b) { return uint32_t(a.type) < uint32_t(b.type); });
    if (!scene_.lights.empty()) return;
    // None in the file: 8 lights on a sphere around the bounds, bright
    // enough through the 1/(1+d^2) falloff (fragments/light.glsl) that a
    // surface receives roughly unit irradiance.
    float radius = diagonal * 0.5f;
    float distance = radius * 1.5f;
    for (int i = 0; i < 8; ++i) {
        glm::vec3 dir((i & 1) ? 1.0f : -1.0f, (i & 2) ? 1.0f : -0.4f, (i & 4) ? 1.0f : -1.0f);
        Light l;
        l.position = centre + glm::normalize(dir) * distance;
        l.radius = distance + radius * 2.5f;
        l.color = glm::vec3(1.0f, 0.97f, 0.92f) * (0.3f * (1.0f + distance * distance));
        scene_.lights.push_back(l);
    }
}

}  // namespace vb::gltf
