#include "scene/layer_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>

namespace vb {

double LayerStats::meanLayersPerCoveredPixel() const {
    uint64_t layers = 0;
    for (size_t k = 0; k < histogram.size(); ++k) layers += k * histogram[k];
    return coveredPixels ? double(layers) / double(coveredPixels) : 0.0;
}

namespace {

// Calls frag(x, y, depth) for every pixel centre the clip-space triangle
// covers, either winding; clipped against the near plane (z >= 0, depth zero
// to one).
template <class F>
void rasterize(const glm::vec4 (&tri)[3], uint32_t w, uint32_t h, F&& frag) {
    std::vector<glm::vec4> poly;
    for (int i = 0; i < 3; ++i) {  // Sutherland-Hodgman against z = 0
        const glm::vec4 &p = tri[i], &q = tri[(i + 1) % 3];
        if (p.z >= 0.0f) poly.push_back(p);
        if ((p.z >= 0.0f) != (q.z >= 0.0f)) poly.push_back(glm::mix(p, q, p.z / (p.z - q.z)));
    }
    if (poly.size() < 3) return;
    std::vector<glm::vec3> s;  // pixels, depth
    for (const glm::vec4& p : poly) {
        if (p.w <= 0.0f) return;  // behind the eye after clipping: degenerate
        s.push_back({(p.x / p.w * 0.5f + 0.5f) * float(w), (p.y / p.w * 0.5f + 0.5f) * float(h), p.z / p.w});
    }
    // A centre on an edge belongs to one side only (the top-left rule, here:
    // edges going +y, or -x when horizontal), so triangles sharing an edge
    // count it once.
    auto owns = [](glm::vec3 from, glm::vec3 to) { return to.y > from.y || (to.y == from.y && to.x < from.x); };
    for (size_t i = 1; i + 1 < s.size(); ++i) {
        glm::vec3 a = s[0], b = s[i], c = s[i + 1];
        float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        if (area == 0.0f) continue;
        if (area < 0.0f) std::swap(b, c), area = -area;
        const bool ownA = owns(b, c), ownB = owns(c, a), ownC = owns(a, b);  // the edge opposite each corner
        const int x0 = std::max(0, int(std::floor(std::min({a.x, b.x, c.x})))),
                  x1 = std::min(int(w) - 1, int(std::ceil(std::max({a.x, b.x, c.x})))),
                  y0 = std::max(0, int(std::floor(std::min({a.y, b.y, c.y})))),
                  y1 = std::min(int(h) - 1, int(std::ceil(std::max({a.y, b.y, c.y}))));
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const glm::vec3 p(float(x) + 0.5f, float(y) + 0.5f, 0.0f);
                // Edge functions, exactly negated for the same edge walked the other way.
                auto edge = [&](glm::vec3 u, glm::vec3 v) { return (u.x - p.x) * (v.y - p.y) - (u.y - p.y) * (v.x - p.x); };
                const float w0 = edge(b, c), w1 = edge(c, a), w2 = edge(a, b);
                if (w0 < 0.0f || w1 < 0.0f || w2 < 0.0f || (w0 == 0.0f && !ownA) || (w1 == 0.0f && !ownB) ||
                    (w2 == 0.0f && !ownC))
                    continue;
                const float z = (w0 * a.z + w1 * b.z + w2 * c.z) / (w0 + w1 + w2);
                if (z <= 1.0f) frag(uint32_t(x), uint32_t(y), z);
            }
    }
}

}  // namespace

LayerStats transparentLayerStats(const Scene& scene, uint32_t w, uint32_t h) {
    const Camera& cam = scene.camera;
    const glm::mat4 viewProj = glm::perspective(glm::radians(cam.fovYDegrees), float(w) / float(h), cam.nearPlane,
                                                cam.farPlane) *
                               glm::lookAt(cam.position, cam.target, cam.up);
    const float none = std::numeric_limits<float>::infinity();
    std::vector<float> opaque(size_t(w) * h, none);
    std::vector<uint32_t> layers(size_t(w) * h, 0);
    // Opaque depths first, then the transparent fragments in front of them.
    for (bool transparent : {false, true})
        for (const Instance& inst : scene.instances) {
            if (scene.materials[inst.material].blend != transparent) continue;
            const Mesh& mesh = scene.meshes[inst.mesh];
            for (uint32_t t = 0; t < mesh.triangleCount(); ++t) {
                glm::vec4 tri[3];
                for (int k = 0; k < 3; ++k)
                    tri[k] = viewProj * glm::vec4(worldPosition(scene, inst, mesh.vertices[mesh.indices[3 * t + k]], 0.0f), 1.0f);
                rasterize(tri, w, h, [&](uint32_t x, uint32_t y, float z) {
                    const size_t p = size_t(y) * w + x;
                    if (!transparent) opaque[p] = std::min(opaque[p], z);
                    else if (z <= opaque[p]) layers[p]++;
                });
            }
        }
    LayerStats s;
    s.width = w, s.height = h;
    for (size_t p = 0; p < layers.size(); ++p) {
        if (opaque[p] == none && layers[p] == 0) continue;
        s.coveredPixels++;
        if (layers[p] >= s.histogram.size()) s.histogram.resize(layers[p] + 1, 0);
        s.histogram[layers[p]]++;
    }
    return s;
}

}  // namespace vb
