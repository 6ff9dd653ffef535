// CPU ray-casting oracle (Embree), independent of the GPU: tests compare the
// GPU visibility buffer (instance, triangle, barycentrics) against it.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"

// Opaque Embree handles (embree3/rtcore.h stays out of test headers).
typedef struct RTCDeviceTy* RTCDevice;
typedef struct RTCSceneTy* RTCScene;

namespace vb::test {

inline constexpr uint32_t kNoHit = 0xFFFFFFFFu;

struct RayHit {
    uint32_t instance = kNoHit, triangle = kNoHit;  // kNoHit on a miss
    // Embree barycentrics: weights of vertex 1 and vertex 2 of the triangle,
    // p = (1-u-v)*p0 + u*p1 + v*p2.
    float u = 0, v = 0;
    float t = 0;  // ray parameter, in units of |dir| (castPrimary: world distance)
    bool hit() const { return instance != kNoHit; }
};

class RayCaster {
public:
    // World-space triangles of every instance at `time`: the instance transform
    // and, for foliage materials, the sway of foliage_sway.h (the tests' own
    // definition, not the GPU's). One Embree geometry per
    // instance with geomID == instance index, primID == mesh triangle index.
    // Instances of empty meshes get no geometry. Throws std::runtime_error on
    // Embree errors or out-of-range indices.
    RayCaster(const Scene& scene, float time);
    ~RayCaster();
    RayCaster(const RayCaster&) = delete;
    RayCaster& operator=(const RayCaster&) = delete;

    // Nearest hit in [tnear, tfar]; both sides of a triangle are hit.
    // Thread-safe.
    RayHit cast(glm::vec3 origin, glm::vec3 dir, float tnear, float tfar) const;

    // Primary rays through the pixel centres (x+0.5, y+0.5) of a width x height
    // image, matching the renderer: glm::lookAt(position, target, up),
    // glm::perspective(radians(fovYDegrees), width/height, near, far) (depth
    // zero to one), row 0 the top (ndc.x = 2(x+0.5)/w - 1, ndc.y = 1 - 2(y+0.5)/h).
    // Rays start at the camera position with a unit direction, tnear = distance
    // to the near plane and tfar = distance to the far plane along the ray.
    // Row-major (index y*width + x); multithreaded over rows.
    std::vector<RayHit> castPrimary(const Camera& camera, uint32_t width, uint32_t height) const;

    // The ray (unit direction, tnear, tfar) castPrimary uses for pixel (x, y).
    struct Ray {
        glm::vec3 origin, dir;
        float tnear, tfar;
    };
    static Ray primaryRay(const Camera& camera, uint32_t width, uint32_t height, uint32_t x, uint32_t y);

    // World-space vertices of a triangle as given to Embree.
    std::array<glm::vec3, 3> worldTriangle(uint32_t instance, uint32_t triangle) const;

private:
    void check(const char* what) const;

    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    std::vector<std::vector<glm::vec3>> positions_;  // per instance, world space
    std::vector<std::vector<uint32_t>> indices_;     // per instance (copy of the mesh's)
    struct ErrorSink;                     // defined in raycast.cpp
    std::unique_ptr<ErrorSink> errors_;  // written by the Embree error callback
};

// Double-precision Möller–Trumbore: barycentrics (b0, b1, b2) of the point
// where the ray's line crosses the triangle's plane (b1 = Embree u, b2 = v).
// Not clamped: a point outside the triangle gives a negative weight. NaNs if
// the ray is parallel to the plane or the triangle is degenerate.
glm::vec3 rayBarycentrics(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, glm::vec3 origin, glm::vec3 dir);

}  // namespace vb::test
