// The transparency tests' CPU oracle: Embree finds every surface along a
// sample's ray, nearest first, up to the first opaque one, and the layers are
// composited back to front over it. Materials are unlit (emission only), so
// the expected color is exact; alpha is opacity times a 1x1 texture's alpha.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu_test.h"
#include "raycast.h"
#include "reference_renderer.h"

namespace vb::test {

// Unlit: only emission reaches the image (ShadeAmbient adds diffuse * 0.03).
inline Material unlit(const std::string& name, glm::vec3 emissive, float opacity, bool blend) {
    Material m;
    m.name = name;
    m.diffuse = glm::vec3(0.0f);
    m.specular = glm::vec3(0.0f);
    m.emissive = emissive;
    m.opacity = opacity;
    m.blend = blend;
    return m;
}

// The transparency tests' camera: on +z at `distance`, looking at the origin.
inline Camera cameraOnZ(float distance, float farPlane) {
    Camera c;
    c.position = {0, 0, distance};
    c.target = {0, 0, 0};
    c.nearPlane = 0.5f;
    c.farPlane = farPlane;
    return c;
}

inline void addInstance(Scene& s, uint32_t mesh, uint32_t material, glm::vec3 at, glm::mat4 rotation = glm::mat4(1.0f)) {
    Instance in;
    in.transform = glm::translate(glm::mat4(1.0f), at) * rotation;
    in.mesh = mesh;
    in.material = material;
    s.instances.push_back(in);
}

// A material's alpha as the GPU sees it: opacity times the texture's alpha (a 1x1 texture here).
inline double alphaOf(const Scene& s, const Material& m) {
    double a = m.opacity;
    if (m.texture >= 0) a *= s.textures[size_t(m.texture)].mips[0][3] / 255.0;
    return a;
}

struct RayLayers {
    std::vector<RayHit> layers;  // the transparent surfaces, nearest first
    glm::dvec3 behind;           // the opaque surface's emission, or the clear color
};

inline RayLayers layersAlong(const Scene& s, const RayCaster& rc, glm::vec3 origin, glm::vec3 dir, float tnear,
                             float tfar) {
    RayLayers out{{}, s.clearColor};
    for (float t0 = tnear;;) {
        RayHit h = rc.cast(origin, dir, t0, tfar);
        if (!h.hit()) break;
        const Material& m = s.materials[s.instances[h.instance].material];
        if (!m.blend) {
            out.behind = m.emissive;
            break;
        }
        out.layers.push_back(h);
        t0 = h.t + 1e-3f;
    }
    return out;
}

// The nearest `maxLayers` layers composited back to front over what is behind them.
inline glm::dvec3 composite(const Scene& s, const RayLayers& r, uint32_t maxLayers = UINT32_MAX) {
    glm::dvec3 c = r.behind;
    const size_t n = std::min<size_t>(r.layers.size(), maxLayers);
    for (size_t i = n; i-- > 0;) {
        const Material& m = s.materials[s.instances[r.layers[i].instance].material];
        double a = alphaOf(s, m);
        c = a * glm::dvec3(m.emissive) + (1.0 - a) * c;
    }
    return c;
}

// The oracle's image: per sample at the standard locations, averaged. Also
// the most layers along any sample's ray.
inline Rgba8Image oracleImage(const Scene& s, const FrameSettings& f, uint32_t* maxLayers,
                              uint32_t keepLayers = UINT32_MAX) {
    RayCaster rc(s, 0.0f);
    std::vector<glm::dvec2> locations = ref::standardSampleLocations(f.samples);
    glm::mat4 view = glm::lookAt(f.camera.position, f.camera.target, f.camera.up);
    glm::mat4 inv = glm::inverse(glm::perspective(glm::radians(f.camera.fovYDegrees), float(f.width) / float(f.height),
                                                  f.camera.nearPlane, f.camera.farPlane) * view);
    Rgba8Image img{f.width, f.height, std::vector<uint8_t>(size_t(f.width) * f.height * 4, 255)};
    *maxLayers = 0;
    for (uint32_t y = 0; y < f.height; ++y)
        for (uint32_t x = 0; x < f.width; ++x) {
            glm::dvec3 sum(0.0);
            for (glm::dvec2 l : locations) {
                glm::vec2 ndc(float(2.0 * (x + l.x) / f.width - 1.0), float(1.0 - 2.0 * (y + l.y) / f.height));
                glm::vec4 nearP = inv * glm::vec4(ndc, 0.0f, 1.0f), farP = inv * glm::vec4(ndc, 1.0f, 1.0f);
                glm::vec3 a = glm::vec3(nearP) / nearP.w, b = glm::vec3(farP) / farP.w;
                RayLayers r = layersAlong(s, rc, f.camera.position, glm::normalize(b - a),
                                          glm::length(a - f.camera.position), glm::length(b - f.camera.position));
                *maxLayers = std::max(*maxLayers, uint32_t(r.layers.size()));
                sum += composite(s, r, keepLayers);
            }
            sum /= double(locations.size());
            uint8_t* p = &img.pixels[(size_t(y) * f.width + x) * 4];
            for (int c = 0; c < 3; ++c) p[c] = linearToSrgb8(float(sum[c]));
        }
    return img;
}

// `got` against `want`: PSNR >= 40 dB, at most `fraction` of pixels over 4/255.
inline void expectMatches(const Rgba8Image& want, const Rgba8Image& got, const std::string& label,
                          double fraction = 0.005) {
    ImageDifference d = compareImages(want, got, 4);
    std::printf("[transparency] %s: PSNR %.2f dB, %.4f%% over 4/255 (max %d)\n", label.c_str(), d.psnr,
                100.0 * d.fractionOver, d.maxChannelDiff);
    EXPECT_GE(d.psnr, 40.0) << label;
    EXPECT_LE(d.fractionOver, fraction) << label;
}

}  // namespace vb::test
