#include "raycast.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include <embree3/rtcore.h>
#include <glm/gtc/matrix_transform.hpp>

#include "foliage_sway.h"

namespace vb::test {

namespace {

const char* errorName(RTCError code) {
    switch (code) {
    case RTC_ERROR_NONE: return "RTC_ERROR_NONE";
    case RTC_ERROR_UNKNOWN: return "RTC_ERROR_UNKNOWN";
    case RTC_ERROR_INVALID_ARGUMENT: return "RTC_ERROR_INVALID_ARGUMENT";
    case RTC_ERROR_INVALID_OPERATION: return "RTC_ERROR_INVALID_OPERATION";
    case RTC_ERROR_OUT_OF_MEMORY: return "RTC_ERROR_OUT_OF_MEMORY";
    case RTC_ERROR_UNSUPPORTED_CPU: return "RTC_ERROR_UNSUPPORTED_CPU";
    case RTC_ERROR_CANCELLED: return "RTC_ERROR_CANCELLED";
    }
    return "RTC_ERROR_?";
}

}  // namespace

// Embree swallows exceptions thrown from its callbacks, so the error callback
// only records the message; check() turns it into std::runtime_error.
struct RayCaster::ErrorSink {
    std::mutex mutex;
    std::string message;
};

void RayCaster::check(const char* what) const {
    RTCError code = rtcGetDeviceError(device_);
    std::string message;
    {
        std::lock_guard lock(errors_->mutex);
        message.swap(errors_->message);
    }
    if (code == RTC_ERROR_NONE && message.empty()) return;
    std::string text = std::string("Embree error in ") + what + ": " + errorName(code);
    if (!message.empty()) text += ": " + message;
    throw std::runtime_error(text);
}

RayCaster::RayCaster(const Scene& scene, float time) : errors_(std::make_unique<ErrorSink>()) {
    device_ = rtcNewDevice(nullptr);
    if (!device_) {
        throw std::runtime_error(std::string("Embree error in rtcNewDevice: ") + errorName(rtcGetDeviceError(nullptr)));
    }
    rtcSetDeviceErrorFunction(
        device_,
        [](void* user, RTCError code, const char* str) {
            auto* sink = static_cast<ErrorSink*>(user);
            std::lock_guard lock(sink->mutex);
            if (!sink->message.empty()) sink->message += "; ";
            sink->message += std::string(errorName(code)) + " (" + (str ? str : "") + ")";
        },
        errors_.get());

    try {
        scene_ = rtcNewScene(device_);
        check("rtcNewScene");
        rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
        rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
        check("scene setup");

        positions_.resize(scene.instances.size());
        indices_.resize(scene.instances.size());
        for (size_t i = 0; i < scene.instances.size(); ++i) {
            const Instance& inst = scene.instances[i];
            if (inst.mesh >= scene.meshes.size()) {
                throw std::runtime_error("RayCaster: instance " + std::to_string(i) + " references mesh " +
                                         std::to_string(inst.mesh) + " of " + std::to_string(scene.meshes.size()));
            }
            const Mesh& mesh = scene.meshes[inst.mesh];
            const uint32_t triCount = mesh.triangleCount();
            std::vector<glm::vec3>& pos = positions_[i];
            pos.reserve(mesh.vertices.size());
            // The instance transform, then the foliage sway from the tests' own
            // definition (foliage_sway.h), not the GPU's header.
            const Material* mat = inst.material < scene.materials.size() ? &scene.materials[inst.material] : nullptr;
            const bool foliage = mat && mat->vertex == VertexShader::Foliage;
            for (const Vertex& v : mesh.vertices) {
                glm::vec3 p(inst.transform * glm::vec4(v.position, 1.0f));
                if (foliage)
                    p += glm::vec3(foliageSway(glm::dvec3(p), v.position.y, time, mat->vertexParams.x, mat->vertexParams.y));
                pos.push_back(p);
            }
            indices_[i].assign(mesh.indices.begin(), mesh.indices.begin() + size_t(triCount) * 3);
            for (uint32_t idx : indices_[i]) {
                if (idx >= pos.size()) {
                    throw std::runtime_error("RayCaster: mesh '" + mesh.name + "' index " + std::to_string(idx) +
                                             " out of range (" + std::to_string(pos.size()) + " vertices)");
                }
            }
            if (triCount == 0 || pos.empty()) continue;  // nothing to hit

            RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
            check("rtcNewGeometry");
            // rtcSetNewGeometryBuffer pads the buffer for Embree's 16-byte loads.
            auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                   3 * sizeof(float), pos.size()));
            auto* ib = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                      3 * sizeof(uint32_t), triCount));
            if (!vb || !ib) {
                rtcReleaseGeometry(geom);
                check("rtcSetNewGeometryBuffer");
                throw std::runtime_error("Embree error in rtcSetNewGeometryBuffer: no buffer");
            }
            for (size_t k = 0; k < pos.size(); ++k) {
                vb[3 * k + 0] = pos[k].x;
                vb[3 * k + 1] = pos[k].y;
                vb[3 * k + 2] = pos[k].z;
            }
            std::copy(indices_[i].begin(), indices_[i].end(), ib);
            rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
            rtcCommitGeometry(geom);
            rtcAttachGeometryByID(scene_, geom, unsigned(i));
            rtcReleaseGeometry(geom);  // the scene holds it now
            check("geometry setup");
        }
        rtcCommitScene(scene_);
        check("rtcCommitScene");
    } catch (...) {
        if (scene_) rtcReleaseScene(scene_);
        rtcReleaseDevice(device_);
        throw;
    }
}

RayCaster::~RayCaster() {
    if (scene_) rtcReleaseScene(scene_);
    if (device_) rtcReleaseDevice(device_);
}

RayHit RayCaster::cast(glm::vec3 origin, glm::vec3 dir, float tnear, float tfar) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh{};
    rh.ray.org_x = origin.x;
    rh.ray.org_y = origin.y;
    rh.ray.org_z = origin.z;
    rh.ray.dir_x = dir.x;
    rh.ray.dir_y = dir.y;
    rh.ray.dir_z = dir.z;
    rh.ray.tnear = tnear;
    rh.ray.tfar = tfar;
    rh.ray.time = 0.0f;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &context, &rh);

    RayHit hit;
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
    hit.instance = rh.hit.geomID;
    hit.triangle = rh.hit.primID;
    hit.u = rh.hit.u;
    hit.v = rh.hit.v;
    hit.t = rh.ray.tfar;
    return hit;
}

RayCaster::Ray RayCaster::primaryRay(const Camera& camera, uint32_t width, uint32_t height, uint32_t x, uint32_t y) {
    // View space of glm::lookAt (right-handed, looking down -z) and the
    // frustum of glm::perspective: a view-space point (vx*d, vy*d, -d) lands
    // on NDC (ndc.x, ndc.y) for vx = ndc.x*aspect*tan(fov/2), vy = ndc.y*tan(fov/2).
    // Computed in double precision without inverting the projection.
    const glm::dmat4 view = glm::lookAt(glm::dvec3(camera.position), glm::dvec3(camera.target), glm::dvec3(camera.up));
    const glm::dmat3 viewToWorld = glm::transpose(glm::dmat3(view));  // rotation part is orthonormal
    const double aspect = double(width) / double(height);
    const double tanHalf = std::tan(glm::radians(double(camera.fovYDegrees)) * 0.5);
    const double ndcX = 2.0 * (double(x) + 0.5) / double(width) - 1.0;
    const double ndcY = 1.0 - 2.0 * (double(y) + 0.5) / double(height);
    const glm::dvec3 dView(ndcX * aspect * tanHalf, ndcY * tanHalf, -1.0);  // view z = -1
    const double len = glm::length(dView);
    const glm::dvec3 dWorld = viewToWorld * (dView / len);
    Ray ray;
    ray.origin = camera.position;
    ray.dir = glm::vec3(glm::normalize(dWorld));
    ray.tnear = float(double(camera.nearPlane) * len);
    ray.tfar = float(double(camera.farPlane) * len);
    return ray;
}

std::vector<RayHit> RayCaster::castPrimary(const Camera& camera, uint32_t width, uint32_t height) const {
    std::vector<RayHit> hits(size_t(width) * height);
    if (hits.empty()) return hits;
    std::atomic<uint32_t> nextRow{0};
    auto worker = [&] {
        for (uint32_t y = nextRow++; y < height; y = nextRow++) {
            for (uint32_t x = 0; x < width; ++x) {
                const Ray r = primaryRay(camera, width, height, x, y);
                hits[size_t(y) * width + x] = cast(r.origin, r.dir, r.tnear, r.tfar);
            }
        }
    };
    const uint32_t threads = std::clamp(std::thread::hardware_concurrency(), 1u, std::min(height, 16u));
    std::vector<std::thread> pool;
    for (uint32_t i = 1; i < threads; ++i) pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool) t.join();
    check("rtcIntersect1");
    return hits;
}

std::array<glm::vec3, 3> RayCaster::worldTriangle(uint32_t instance, uint32_t triangle) const {
    if (instance >= positions_.size() || size_t(triangle) * 3 + 2 >= indices_[instance].size()) {
        throw std::out_of_range("RayCaster::worldTriangle: no triangle " + std::to_string(triangle) + " in instance " +
                                std::to_string(instance));
    }
    const std::vector<glm::vec3>& p = positions_[instance];
    const uint32_t* idx = &indices_[instance][size_t(triangle) * 3];
    return {p[idx[0]], p[idx[1]], p[idx[2]]};
}

glm::vec3 rayBarycentrics(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, glm::vec3 origin, glm::vec3 dir) {
    const glm::dvec3 a(p0), b(p1), c(p2), o(origin), d(dir);
    const glm::dvec3 e1 = b - a, e2 = c - a;
    const glm::dvec3 pv = glm::cross(d, e2);
    const double det = glm::dot(e1, pv);
    const double scale = glm::length(e1) * glm::length(e2) * glm::length(d);
    if (!(std::abs(det) > 1e-300) || !(std::abs(det) > 1e-14 * scale)) {
        const float nan = std::numeric_limits<float>::quiet_NaN();
        return glm::vec3(nan);
    }
    const double inv = 1.0 / det;
    const glm::dvec3 tv = o - a;
    const double u = glm::dot(tv, pv) * inv;
    const glm::dvec3 qv = glm::cross(tv, e1);
    const double v = glm::dot(d, qv) * inv;
    return glm::vec3(float(1.0 - u - v), float(u), float(v));
}

}  // namespace vb::test
