// CPU reference renderer (reference_renderer.h). Sources of each definition:
//  - Burns & Hunt 2013, §3.3: one shading record per unique triangle among a
//    pixel's samples, weighted by its sample count, shaded at the pixel centre
//    on the triangle's plane (Figure 3, computeInterpolants).
//  - Vulkan 1.3 spec, "Multisampling" (standard sample locations);
//    "Texel Filtering", "Scale Factor Operation, Level-of-Detail Operation and
//    Image Level(s) Selection", "Wrapping Operation" and "Linear Filtering"
//    (textureGrad with explicit gradients); "sRGB" conversion before filtering.
//  - The project's shading fragments as specified (vertex, surface, light,
//    BRDF; ambient 3% of diffuse plus emission), restated here in double
//    precision; only the hash and value noise run in float, because their
//    definition is float rounding (fract of large products).
//  - Harada 2012 "2.5D culling" as the light-cull pass states it.
#include "reference_renderer.h"

#include "foliage_sway.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>

#include <embree3/rtcore.h>

namespace vb::test::ref {

namespace {

constexpr double kPi = 3.14159265358979323846;

// GLSL built-ins as the GLSL spec defines them.
double fract(double x) { return x - std::floor(x); }
float fractf(float x) { return x - std::floor(x); }
double step(double edge, double x) { return x < edge ? 0.0 : 1.0; }
double smoothstep(double e0, double e1, double x) {
    double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}
double mod(double x, double y) { return x - y * std::floor(x / y); }

// Dave Hoskins' hash without sine, in float as specified.
float hash12(float px, float py) {
    float x = fractf(px * 0.1031f), y = fractf(py * 0.1031f), z = fractf(px * 0.1031f);
    float d = x * (y + 33.33f) + y * (z + 33.33f) + z * (x + 33.33f);
    x += d, y += d, z += d;
    return fractf((x + y) * z);
}

double valueNoise(glm::dvec2 p) {
    float px = float(p.x), py = float(p.y);
    float ix = std::floor(px), iy = std::floor(py);
    double fx = px - ix, fy = py - iy;
    double ux = fx * fx * (3.0 - 2.0 * fx), uy = fy * fy * (3.0 - 2.0 * fy);
    double a = hash12(ix, iy), b = hash12(ix + 1, iy), c = hash12(ix, iy + 1), d = hash12(ix + 1, iy + 1);
    return glm::mix(glm::mix(a, b, ux), glm::mix(c, d, ux), uy);
}

// A box-filtered checker of two squares per unit: its analytic integral over
// the pixel footprint w (max of the uv gradients per axis).
double filteredChecker(glm::dvec2 p, glm::dvec2 dx, glm::dvec2 dy) {
    glm::dvec2 w = glm::max(glm::abs(dx), glm::abs(dy)) + 1e-5;
    auto tri = [](double x) { return std::abs(fract(x * 0.5) - 0.5); };
    double ix = 2.0 * (tri(p.x - 0.5 * w.x) - tri(p.x + 0.5 * w.x)) / w.x;
    double iy = 2.0 * (tri(p.y - 0.5 * w.y) - tri(p.y + 0.5 * w.y)) / w.y;
    return 0.5 - 0.5 * ix * iy;
}

// Wrapping Operation: an integer texel coordinate into [0, size).
int wrap(int i, int size, Texture::Wrap mode) {
    switch (mode) {
        case Texture::Wrap::ClampToEdge: return std::clamp(i, 0, size - 1);
        case Texture::Wrap::MirroredRepeat: {
            int t = ((i % (2 * size)) + 2 * size) % (2 * size);
            return t < size ? t : 2 * size - 1 - t;
        }
        default: return ((i % size) + size) % size;
    }
}

glm::dvec4 texel(const Texture& tex, uint32_t level, int x, int y) {
    int w = int(std::max(1u, tex.width >> level)), h = int(std::max(1u, tex.height >> level));
    x = wrap(x, w, tex.wrapU);
    y = wrap(y, h, tex.wrapV);
    const uint8_t* p = &tex.mips[level][(size_t(y) * w + x) * 4];
    if (!tex.srgb) return glm::dvec4(p[0], p[1], p[2], p[3]) / 255.0;  // linear data, as _UNORM
    return {decodeSrgb8(p[0]), decodeSrgb8(p[1]), decodeSrgb8(p[2]), p[3] / 255.0};
}

// One level, NEAREST or LINEAR (the 2x2 texels around u - 0.5, v - 0.5).
glm::dvec4 filterLevel(const Texture& tex, uint32_t level, glm::dvec2 uv, bool nearest) {
    double w = std::max(1u, tex.width >> level), h = std::max(1u, tex.height >> level);
    double u = uv.x * w, v = uv.y * h;
    if (nearest) return texel(tex, level, int(std::floor(u)), int(std::floor(v)));
    double u0 = u - 0.5, v0 = v - 0.5;
    int i = int(std::floor(u0)), j = int(std::floor(v0));
    double a = fract(u0), b = fract(v0);
    return (1 - a) * (1 - b) * texel(tex, level, i, j) + a * (1 - b) * texel(tex, level, i + 1, j) +
           (1 - a) * b * texel(tex, level, i, j + 1) + a * b * texel(tex, level, i + 1, j + 1);
}

glm::dvec3 dvec(const glm::vec3& v) { return glm::dvec3(v); }

}  // namespace

std::vector<glm::dvec2> standardSampleLocations(uint32_t samples) {
    auto n16 = [](std::initializer_list<int> xy) {
        std::vector<glm::dvec2> out;
        for (auto it = xy.begin(); it != xy.end(); it += 2) out.push_back({*it / 16.0, *(it + 1) / 16.0});
        return out;
    };
    switch (samples) {
        case 1: return {{0.5, 0.5}};
        case 2: return n16({12, 12, 4, 4});
        case 4: return n16({6, 2, 14, 6, 2, 10, 10, 14});
        case 8: return n16({9, 5, 7, 11, 13, 9, 5, 3, 3, 13, 1, 7, 11, 15, 15, 1});
        case 16:
            return n16({9, 9, 7, 5, 5, 10, 12, 7, 3, 6, 10, 13, 13, 11, 11, 3,
                        6, 14, 8, 1, 4, 2, 2, 12, 0, 8, 15, 4, 14, 15, 1, 0});
    }
    throw std::invalid_argument("no standard sample locations for " + std::to_string(samples) + " samples");
}

double lodLambda(const Texture& tex, glm::dvec2 dx, glm::dvec2 dy) {
    double w = tex.width, h = tex.height;
    double rhoX = std::sqrt(dx.x * w * dx.x * w + dx.y * h * dx.y * h);
    double rhoY = std::sqrt(dy.x * w * dy.x * w + dy.y * h * dy.y * h);
    return std::log2(std::max(rhoX, rhoY));  // -inf for zero gradients: magnified
}

glm::dvec4 sampleTextureGrad(const Texture& tex, glm::dvec2 uv, glm::dvec2 dx, glm::dvec2 dy, double lodShift) {
    const uint32_t q = uint32_t(tex.mips.size()) - 1;  // levelCount - 1
    const double maxLod = tex.useMips ? double(q) : 0.0;
    double lambda = std::clamp(lodLambda(tex, dx, dy) + lodShift, 0.0, maxLod);  // minLod 0
    // lambda <= 0 magnifies (magFilter, level 0); otherwise minFilter and mipmapMode.
    if (lambda <= 0.0) return filterLevel(tex, 0, uv, tex.magNearest);
    if (tex.mipNearest) {
        uint32_t d = uint32_t(std::max(0.0, std::ceil(lambda + 0.5) - 1.0));
        return filterLevel(tex, std::min(d, q), uv, tex.minNearest);
    }
    uint32_t hi = uint32_t(std::floor(lambda)), lo = std::min(hi + 1, q);
    double delta = lambda - hi;
    return (1 - delta) * filterLevel(tex, hi, uv, tex.minNearest) + delta * filterLevel(tex, lo, uv, tex.minNearest);
}

uint8_t encodeSrgb8(double v) {
    v = std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0;
    double s = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
    return uint8_t(std::lround(s * 255.0));
}

double decodeSrgb8(uint8_t v) {
    double c = v / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

CameraRays::CameraRays(const Camera& c, uint32_t w, uint32_t h) : width(w), height(h) {
    origin = dvec(c.position);
    forward = glm::normalize(dvec(c.target) - origin);
    glm::dvec3 r = glm::normalize(glm::cross(forward, dvec(c.up)));
    glm::dvec3 up = glm::cross(r, forward);
    double tanHalf = std::tan(double(c.fovYDegrees) * kPi / 360.0);
    right = r * tanHalf * (double(w) / double(h));
    down = -up * tanHalf;
    nearPlane = c.nearPlane;
    farPlane = c.farPlane;
}

glm::dvec3 CameraRays::through(glm::dvec2 p) const {
    return forward + (2.0 * p.x / width - 1.0) * right + (2.0 * p.y / height - 1.0) * down;
}

Renderer::Renderer(const Scene& scene, float time) : scene_(scene), time_(time) {
    device_ = rtcNewDevice(nullptr);
    if (!device_) throw std::runtime_error("reference renderer: rtcNewDevice failed");
    rtc_ = rtcNewScene(device_);
    rtcSetSceneFlags(rtc_, RTC_SCENE_FLAG_ROBUST);
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        const Instance& inst = scene.instances[i];
        const Mesh& mesh = scene.meshes.at(inst.mesh);
        const Material& mat = scene.materials.at(inst.material);
        glm::dmat4 t(inst.transform);
        normalToWorld_.push_back(glm::transpose(glm::inverse(glm::dmat3(t))));
        mirrored_.push_back(glm::determinant(glm::dmat3(t)) < 0.0);
        // The vertex shaders: static, or foliage swaying in the wind (foliage_sway.h).
        std::vector<glm::dvec3>& pos = positions_.emplace_back();
        for (const Vertex& v : mesh.vertices) {
            glm::dvec3 p = glm::dvec3(t * glm::dvec4(dvec(v.position), 1.0));
            if (mat.vertex == VertexShader::Foliage)
                p += foliageSway(p, v.position.y, time_, mat.vertexParams.x, mat.vertexParams.y);
            pos.push_back(p);
        }
        const uint32_t tris = mesh.triangleCount();
        if (tris == 0 || pos.empty()) continue;
        RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vb = static_cast<float*>(
            rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), pos.size()));
        auto* ib = static_cast<uint32_t*>(
            rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), tris));
        if (!vb || !ib) throw std::runtime_error("reference renderer: Embree buffer allocation failed");
        for (size_t k = 0; k < pos.size(); ++k)
            vb[3 * k] = float(pos[k].x), vb[3 * k + 1] = float(pos[k].y), vb[3 * k + 2] = float(pos[k].z);
        for (size_t k = 0; k < size_t(tris) * 3; ++k) {
            if (mesh.indices[k] >= pos.size()) throw std::invalid_argument("reference renderer: index out of range");
            ib[k] = mesh.indices[k];
        }
        rtcCommitGeometry(g);
        rtcAttachGeometryByID(rtc_, g, unsigned(i));
        rtcReleaseGeometry(g);
    }
    rtcCommitScene(rtc_);
    if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) throw std::runtime_error("reference renderer: Embree error");

    // The transparent instances' drawing order: farthest first from the
    // camera, by the centre of the world box around the object box's corners.
    std::vector<std::pair<double, uint32_t>> keyed;
    const glm::dvec3 eye = dvec(scene.camera.position);
    for (uint32_t i = 0; i < scene.instances.size(); ++i) {
        const Instance& inst = scene.instances[i];
        if (!scene.materials[inst.material].blend) continue;
        const Mesh& mesh = scene.meshes[inst.mesh];
        glm::dvec3 lo(0.0), hi(0.0);
        if (!mesh.vertices.empty()) lo = hi = dvec(mesh.vertices[0].position);
        for (const Vertex& v : mesh.vertices) lo = glm::min(lo, dvec(v.position)), hi = glm::max(hi, dvec(v.position));
        glm::dvec3 wlo(INFINITY), whi(-INFINITY);
        for (int c = 0; c < 8; ++c) {
            glm::dvec3 corner((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
            glm::dvec3 w = glm::dvec3(glm::dmat4(inst.transform) * glm::dvec4(corner, 1.0));
            wlo = glm::min(wlo, w), whi = glm::max(whi, w);
        }
        glm::dvec3 d = 0.5 * (wlo + whi) - eye;
        keyed.push_back({-glm::dot(d, d), i});
    }
    std::sort(keyed.begin(), keyed.end());
    drawRank_.assign(scene.instances.size(), 0);
    for (uint32_t r = 0; r < keyed.size(); ++r) drawRank_[keyed[r].second] = r;
    transparency_ = !keyed.empty();
}

Renderer::~Renderer() {
    if (rtc_) rtcReleaseScene(rtc_);
    if (device_) rtcReleaseDevice(device_);
}

std::array<glm::dvec3, 3> Renderer::triangle(uint32_t instance, uint32_t tri) const {
    const Mesh& mesh = scene_.meshes[scene_.instances[instance].mesh];
    const auto& p = positions_[instance];
    return {p[mesh.indices[3 * tri]], p[mesh.indices[3 * tri + 1]], p[mesh.indices[3 * tri + 2]]};
}

namespace {
// Barycentrics of the ray's crossing of the triangle's plane (not clipped).
glm::dvec3 planeBarycentrics(const std::array<glm::dvec3, 3>& t, glm::dvec3 o, glm::dvec3 d) {
    glm::dvec3 e1 = t[1] - t[0], e2 = t[2] - t[0];
    glm::dvec3 pv = glm::cross(d, e2);
    double det = glm::dot(e1, pv);
    double inv = det != 0.0 ? 1.0 / det : 0.0;
    glm::dvec3 tv = o - t[0];
    double u = glm::dot(tv, pv) * inv, v = glm::dot(d, glm::cross(tv, e1)) * inv;
    return {1.0 - u - v, u, v};
}
}  // namespace

glm::dvec3 Renderer::planePoint(const CameraRays& rays, glm::dvec2 pixel, uint32_t instance, uint32_t tri) const {
    auto t = triangle(instance, tri);
    glm::dvec3 b = planeBarycentrics(t, rays.origin, rays.through(pixel));
    return b.x * t[0] + b.y * t[1] + b.z * t[2];
}

double Renderer::viewDepth(const CameraRays& rays, glm::dvec2 pixel, uint32_t instance, uint32_t tri) const {
    return glm::dot(planePoint(rays, pixel, instance, tri) - rays.origin, rays.forward);
}

// The nearest surface along the ray through `sample`, skipping what the
// raster passes would not keep there: back faces of single-sided materials
// (front = counter-clockwise in object space, so a mirroring transform flips
// it) and alpha-masked fragments whose alpha at the pixel centre, with the
// 2x2 quad's uv differences, is under the cutoff.
glm::uvec2 Renderer::cast(const CameraRays& rays, glm::dvec2 sample, std::vector<glm::uvec2>* layers) const {
    glm::dvec3 d = rays.through(sample);
    double len = glm::length(d);
    glm::dvec3 u = d / len;
    const glm::uvec2 pixel(uint32_t(std::floor(sample.x)), uint32_t(std::floor(sample.y)));
    float tnear = float(rays.nearPlane * len);  // the near and far planes are view depths
    for (int layer = 0; layer < 256; ++layer) {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh{};
        rh.ray.org_x = float(rays.origin.x), rh.ray.org_y = float(rays.origin.y), rh.ray.org_z = float(rays.origin.z);
        rh.ray.dir_x = float(u.x), rh.ray.dir_y = float(u.y), rh.ray.dir_z = float(u.z);
        rh.ray.tnear = tnear;
        rh.ray.tfar = float(rays.farPlane * len);
        rh.ray.mask = 0xFFFFFFFFu;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(rtc_, &ctx, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return glm::uvec2(kNone);
        const uint32_t instance = rh.hit.geomID, tri = rh.hit.primID;
        const Material& m = scene_.materials[scene_.instances[instance].material];
        bool kept = true;
        if (!m.doubleSided) {
            auto t = triangle(instance, tri);
            bool facesAway = glm::dot(glm::cross(t[1] - t[0], t[2] - t[0]), d) > 0.0;
            kept = facesAway == mirrored_[instance];
        }
        if (kept && m.blend) {  // not in the opaque passes; a layer in front of what they keep
            if (layers) layers->push_back({instance, tri});
            kept = false;
        }
        if (kept && m.alphaMasked()) {
            Settings quad;
            quad.derivatives = Settings::Derivatives::QuadFine;
            TexCoords tc = texCoords(quad, rays, pixel, instance, tri);
            double a = m.opacity;
            if (m.texture >= 0) a *= sampleTextureGrad(scene_.textures[size_t(m.texture)], tc.uv, tc.dx, tc.dy).a;
            kept = a * tc.color.a >= m.alphaCutoff;
        }
        if (kept) return {instance, tri};
        tnear = std::nextafter(rh.ray.tfar, std::numeric_limits<float>::infinity());
    }
    return glm::uvec2(kNone);
}

std::array<const Vertex*, 3> Renderer::corners(uint32_t instance, uint32_t tri) const {
    const Mesh& mesh = scene_.meshes[scene_.instances[instance].mesh];
    return {&mesh.vertices[mesh.indices[3 * tri]], &mesh.vertices[mesh.indices[3 * tri + 1]],
            &mesh.vertices[mesh.indices[3 * tri + 2]]};
}

Renderer::TexCoords Renderer::texCoords(const Settings& s, const CameraRays& rays, glm::uvec2 pixel, uint32_t instance,
                                        uint32_t tri) const {
    const Material& m = scene_.materials[scene_.instances[instance].material];
    auto t = triangle(instance, tri);
    const std::array<const Vertex*, 3> v = corners(instance, tri);
    auto bary = [&](glm::dvec2 p) { return planeBarycentrics(t, rays.origin, rays.through(p)); };
    auto uvAt = [&](glm::dvec3 b) { return b.x * glm::dvec2(v[0]->uv) + b.y * glm::dvec2(v[1]->uv) + b.z * glm::dvec2(v[2]->uv); };
    const Mesh& mesh = scene_.meshes[scene_.instances[instance].mesh];
    auto uv1At = [&](glm::dvec3 b) {
        if (mesh.extras.empty()) return glm::dvec2(0.0);
        const uint32_t* idx = &mesh.indices[3 * size_t(tri)];
        return b.x * glm::dvec2(mesh.extras[idx[0]].uv1) + b.y * glm::dvec2(mesh.extras[idx[1]].uv1) +
               b.z * glm::dvec2(mesh.extras[idx[2]].uv1);
    };
    auto posAt = [&](glm::dvec3 b) { return b.x * t[0] + b.y * t[1] + b.z * t[2]; };
    const glm::dvec2 centre = glm::dvec2(pixel) + 0.5;
    TexCoords tc;
    tc.uv0 = uvAt(bary(centre));
    tc.uv1 = uv1At(bary(centre));
    if (m.vertexColors) {  // glTF COLOR_0, linear, interpolated like the other attributes
        const uint32_t* idx = &mesh.indices[3 * size_t(tri)];
        glm::dvec3 b = bary(centre);
        tc.color = b.x * glm::dvec4(mesh.colors[idx[0]]) + b.y * glm::dvec4(mesh.colors[idx[1]]) +
                   b.z * glm::dvec4(mesh.colors[idx[2]]);
    }
    // uv differentials: the neighbouring pixel centres' rays on the same
    // plane, or the differences across the pixel's 2x2 quad (helper pixels
    // outside the triangle extrapolate its plane, as attribute interpolation does).
    if (s.derivatives == Settings::Derivatives::NeighbourRays) {
        glm::dvec3 b = bary(centre), bx = bary(centre + glm::dvec2(1, 0)), by = bary(centre + glm::dvec2(0, 1));
        tc.dx0 = uvAt(bx) - tc.uv0;
        tc.dy0 = uvAt(by) - tc.uv0;
        tc.dx1 = uv1At(bx) - tc.uv1;
        tc.dy1 = uv1At(by) - tc.uv1;
        tc.dpx = posAt(bx) - posAt(b);
        tc.dpy = posAt(by) - posAt(b);
    } else {
        const glm::dvec2 q = glm::dvec2(pixel.x & ~1u, pixel.y & ~1u) + 0.5;
        glm::dvec3 x0 = bary({q.x, centre.y}), x1 = bary({q.x + 1, centre.y});
        glm::dvec3 y0 = bary({centre.x, q.y}), y1 = bary({centre.x, q.y + 1});
        tc.dx0 = uvAt(x1) - uvAt(x0);
        tc.dy0 = uvAt(y1) - uvAt(y0);
        tc.dx1 = uv1At(x1) - uv1At(x0);
        tc.dy1 = uv1At(y1) - uv1At(y0);
        tc.dpx = posAt(x1) - posAt(x0);
        tc.dpy = posAt(y1) - posAt(y0);
    }
    // The material's affine uv transform, then params.xy.
    const glm::dvec2 scale(m.params.x, m.params.y);
    auto xform = [&](glm::dvec2 p, double w) {
        return glm::dvec2(m.uvRow0.x * p.x + m.uvRow0.y * p.y + m.uvRow0.z * w,
                          m.uvRow1.x * p.x + m.uvRow1.y * p.y + m.uvRow1.z * w) * scale;
    };
    const bool base1 = m.baseTexCoord == 1;
    tc.uv = xform(base1 ? tc.uv1 : tc.uv0, 1.0), tc.dx = xform(base1 ? tc.dx1 : tc.dx0, 0.0),
    tc.dy = xform(base1 ? tc.dy1 : tc.dy0, 0.0);
    return tc;
}

glm::dvec3 Renderer::shadeRecord(const Settings& s, const CameraRays& rays, glm::uvec2 pixel, uint32_t instance, uint32_t tri,
                                 bool& lit) const {
    const Material& m = scene_.materials[scene_.instances[instance].material];
    auto t = triangle(instance, tri);
    const std::array<const Vertex*, 3> v = corners(instance, tri);
    auto bary = [&](glm::dvec2 p) { return planeBarycentrics(t, rays.origin, rays.through(p)); };
    const glm::dvec2 centre = glm::dvec2(pixel) + 0.5;
    glm::dvec3 b = bary(centre);
    glm::dvec3 pos = b.x * t[0] + b.y * t[1] + b.z * t[2];
    const glm::dmat3& nw = normalToWorld_[instance];
    glm::dvec3 n = glm::normalize(b.x * (nw * dvec(v[0]->normal)) + b.y * (nw * dvec(v[1]->normal)) +
                                  b.z * (nw * dvec(v[2]->normal)));
    const TexCoords tc = texCoords(s, rays, pixel, instance, tri);
    glm::dvec3 viewDir = glm::normalize(rays.origin - pos);

    // A map through its own affine uv transform (KHR_texture_transform).
    auto mapSample = [&](int32_t texture, const UvTransform& x) {
        auto apply = [&](glm::dvec2 p, double w) {
            return glm::dvec2(x.row0.x * p.x + x.row0.y * p.y + x.row0.z * w, x.row1.x * p.x + x.row1.y * p.y + x.row1.z * w);
        };
        const bool set1 = x.texCoord == 1;
        return sampleTextureGrad(scene_.textures[size_t(texture)], apply(set1 ? tc.uv1 : tc.uv0, 1.0),
                                 apply(set1 ? tc.dx1 : tc.dx0, 0.0), apply(set1 ? tc.dy1 : tc.dy0, 0.0), s.lodShift);
    };
    // Normal map: the tangent-space normal in the frame (grad u, -grad v, n)
    // of the triangle's uv parametrisation on the plane normal to n: grad u
    // and grad v solve g . dp_x = du_x, g . dp_y = du_y, g . n = 0 (and the
    // same for v), scaled together so the longer is a unit vector.
    glm::dvec3 shading = n;
    if (m.normalTexture >= 0) {
        glm::dvec3 tn = glm::dvec3(mapSample(m.normalTexture, m.normalUv)) * 2.0 - 1.0;
        tn.x *= m.normalScale, tn.y *= m.normalScale;
        const UvTransform& x = m.normalUv;
        auto delta = [&](glm::dvec2 d) {
            return glm::dvec2(x.row0.x * d.x + x.row0.y * d.y, x.row1.x * d.x + x.row1.y * d.y);
        };
        const bool set1 = x.texCoord == 1;
        glm::dvec2 dux = delta(set1 ? tc.dx1 : tc.dx0), duy = delta(set1 ? tc.dy1 : tc.dy0);
        glm::dmat3 rows = glm::transpose(glm::dmat3(tc.dpx, tc.dpy, n));  // rows dp_x, dp_y, n
        if (m.vertexTangents) {
            // glTF TANGENT: interpolated, to world space with the instance's
            // linear part (its sign flipped by a mirroring one), made
            // orthogonal to n; bitangent cross(n, t) * w.
            const Mesh& mesh = scene_.meshes[scene_.instances[instance].mesh];
            const uint32_t* idx = &mesh.indices[3 * size_t(tri)];
            glm::dvec4 ot = b.x * glm::dvec4(mesh.extras[idx[0]].tangent) + b.y * glm::dvec4(mesh.extras[idx[1]].tangent) +
                            b.z * glm::dvec4(mesh.extras[idx[2]].tangent);
            glm::dmat3 linear(glm::mat3(scene_.instances[instance].transform));
            glm::dvec3 wt = linear * glm::dvec3(ot);
            double w = glm::determinant(linear) < 0.0 ? -ot.w : ot.w;
            glm::dvec3 tt = wt - n * glm::dot(n, wt);
            if (glm::length(tt) > 0.0) {
                tt = glm::normalize(tt);
                glm::dvec3 bt = glm::cross(n, tt) * (w < 0.0 ? -1.0 : 1.0);
                glm::dvec3 p = tt * tn.x + bt * tn.y + n * tn.z;
                if (glm::length(p) > 0.0) shading = glm::normalize(p);
            }
        } else if (std::abs(glm::determinant(rows)) > 0.0) {
            glm::dmat3 inv = glm::inverse(rows);
            glm::dvec3 gu = inv * glm::dvec3(dux.x, duy.x, 0.0), gv = inv * glm::dvec3(dux.y, duy.y, 0.0);
            double len = std::max(glm::length(gu), glm::length(gv));
            if (len > 0.0) {
                glm::dvec3 p = (gu * tn.x - gv * tn.y) / len + n * tn.z;
                if (glm::length(p) > 0.0) shading = glm::normalize(p);
            }
        }
    }

    // Surface: material constants, the affine uv transform then params.xy.
    glm::dvec3 normal = glm::dot(n, viewDir) < 0.0 ? -shading : shading;  // two-sided: a back face's normals reversed
    // The base color factor, times COLOR_0 where the material reads it.
    const glm::dvec3 baseFactor = dvec(m.diffuse) * glm::dvec3(tc.color);
    glm::dvec3 diffuse = baseFactor, specular = dvec(m.specular);
    double exponent = m.exponent;
    double occlusion = 1.0;
    if (m.occlusionTexture >= 0) occlusion = 1.0 + m.occlusionStrength * (mapSample(m.occlusionTexture, m.occlusionUv).r - 1.0);
    glm::dvec3 emissive = dvec(m.emissive);
    if (m.emissiveTexture >= 0) emissive *= glm::dvec3(mapSample(m.emissiveTexture, m.emissiveUv));
    const glm::dvec2 uv = tc.uv, dx = tc.dx, dy = tc.dy;
    auto tex = [&]() {
        if (m.texture < 0) return glm::dvec4(1.0);  // a white texture where the material has none
        return sampleTextureGrad(scene_.textures[size_t(m.texture)], uv, dx, dy, s.lodShift);
    };
    switch (m.surface) {
        case SurfaceShader::Pbr: {
            // glTF 2.0 metallic-roughness onto Blinn-Phong: diffuse = base (1 - metallic),
            // specular = 0.04 + (base - 0.04) metallic, exponent 2 / roughness^4 - 2 in [1, 1024]
            // (roughness at least 0.03).
            glm::dvec3 base = baseFactor * glm::dvec3(tex());
            double metallic = m.metallic, roughness = m.roughness;
            if (m.metalRoughTexture >= 0) {
                glm::dvec4 mr = mapSample(m.metalRoughTexture, m.metalRoughUv);
                metallic *= mr.b, roughness *= mr.g;
            }
            diffuse = base * (1.0 - metallic);
            specular = 0.04 + (base - 0.04) * metallic;
            double r = std::max(roughness, 0.03);
            exponent = std::clamp(2.0 / (r * r * r * r) - 2.0, 1.0, 1024.0);
            break;
        }
        case SurfaceShader::Textured: diffuse *= glm::dvec3(tex()); break;
        case SurfaceShader::Checker: diffuse *= glm::mix(0.25, 1.0, filteredChecker(uv, dx, dy)); break;
        case SurfaceShader::Brick: {
            glm::dvec2 p = uv;
            p.x += 0.5 * step(1.0, mod(std::floor(p.y), 2.0));  // odd rows offset by half a brick
            double mortar = step(0.06, fract(p.x)) * step(0.1, fract(p.y));
            double tone = 0.8 + 0.4 * hash12(float(std::floor(p.x)), float(std::floor(p.y)));
            diffuse = glm::mix(glm::dvec3(0.55), baseFactor * tone, mortar);
            break;
        }
        case SurfaceShader::Stripes: {
            double stripe = smoothstep(0.4, 0.5, std::abs(fract(uv.x) - 0.5));
            diffuse = glm::mix(baseFactor, glm::dvec3(0.9, 0.75, 0.1), stripe);
            break;
        }
        case SurfaceShader::Rings: {
            double r = glm::length(glm::dvec2(pos.x, pos.z) * double(m.params.z));
            double ring = 0.5 + 0.5 * std::sin(r * m.params.x * 2.0 * kPi + 3.0 * valueNoise(uv * 4.0));
            diffuse *= glm::mix(0.6, 1.0, ring);
            break;
        }
        case SurfaceShader::Noise: {
            double nz = 0.5 * valueNoise(uv) + 0.25 * valueNoise(uv * 2.03) + 0.125 * valueNoise(uv * 4.01);
            diffuse *= 0.5 + nz;
            break;
        }
        case SurfaceShader::NormalTint: diffuse *= 0.75 + 0.25 * glm::abs(n); break;
        case SurfaceShader::Leaf: {
            glm::dvec4 c = tex();
            diffuse *= glm::dvec3(c);
            specular *= c.a;
            break;
        }
        default: break;
    }

    // Ambient: emission plus 3% of the diffuse colour, times the occlusion.
    glm::dvec3 color = emissive + 0.03 * occlusion * diffuse;
    // Every light: a window (1 - d^2/r^2)^2 that closes at the radius over
    // (1 + d^2), into normalized Blinn-Phong: diffuse/pi + specular
    // (e+8)/(8 pi) (n.h)^e, times n.l.
    // A spot light's cone: glTF KHR_lights_punctual's smooth step between the
    // cosines of its outer and inner angle, squared; a directional light
    // arrives with its color from the opposite of its direction.
    for (const Light& l : scene_.lights) {
        glm::dvec3 L, intensity;
        if (l.type == LightType::Directional) {
            L = -glm::normalize(dvec(l.direction));
            intensity = dvec(l.color);
        } else {
            glm::dvec3 d = dvec(l.position) - pos;
            double dist2 = std::max(glm::dot(d, d), 1e-6);
            double r2 = double(l.radius) * l.radius;
            double window = std::clamp(1.0 - dist2 / r2, 0.0, 1.0);
            if (window <= 0.0) continue;
            L = d / std::sqrt(dist2);
            intensity = dvec(l.color) * (window * window / (1.0 + dist2));
            if (l.type == LightType::Spot) {
                double cosInner = std::cos(double(l.innerCone)), cosOuter = std::cos(double(l.outerCone));
                double c = glm::dot(glm::normalize(dvec(l.direction)), -L);
                double t = std::clamp((c - cosOuter) / std::max(0.001, cosInner - cosOuter), 0.0, 1.0);
                intensity *= t * t;
            }
        }
        lit = true;
        double ndl = std::max(glm::dot(normal, L), 0.0);
        glm::dvec3 h = glm::normalize(L + viewDir);
        double spec = std::pow(std::max(glm::dot(normal, h), 0.0), exponent) * (exponent + 8.0) / (8.0 * kPi);
        color += (diffuse / kPi + specular * spec) * intensity * ndl;
    }
    return color;
}

glm::dvec3 Renderer::compositeLayers(const Settings& s, const CameraRays& rays, glm::uvec2 pixel,
                                     const std::vector<std::vector<glm::uvec2>>& sampleLayers, glm::dvec3 opaque) const {
    // A raster pass: quad uv differences, one shading per triangle per pixel;
    // in depth order the visibility buffer's records shade them.
    Settings quad = s;
    quad.derivatives = Settings::Derivatives::QuadFine;
    const bool byDepth = s.layerOrder == Settings::LayerOrder::Depth;
    const Settings& colorSettings = byDepth ? s : quad;
    std::vector<std::pair<glm::uvec2, glm::dvec4>> shaded;  // (instance, triangle) -> color, alpha
    auto shade = [&](glm::uvec2 id) {
        for (auto& [k, v] : shaded)
            if (k == id) return v;
        const Material& m = scene_.materials[scene_.instances[id.x].material];
        bool lit = false;
        glm::dvec3 c = shadeRecord(colorSettings, rays, pixel, id.x, id.y, lit);
        TexCoords tc = texCoords(quad, rays, pixel, id.x, id.y);
        double a = m.opacity;
        if (m.texture >= 0) a *= sampleTextureGrad(scene_.textures[size_t(m.texture)], tc.uv, tc.dx, tc.dy, s.lodShift).a;
        a *= tc.color.a;
        shaded.push_back({id, glm::dvec4(c, std::clamp(a, 0.0, 1.0))});
        return shaded.back().second;
    };
    // Per sample, "over" in drawing order: what the layers add, and transmit.
    glm::dvec3 added(0.0);
    double transmitted = 0.0;
    for (std::vector<glm::uvec2> layers : sampleLayers) {
        if (byDepth) {  // nearest first along the ray: keep the nearest, then back to front
            if (layers.size() > s.maxLayers) layers.resize(s.maxLayers);
            std::reverse(layers.begin(), layers.end());
        } else {
            std::sort(layers.begin(), layers.end(), [&](glm::uvec2 a, glm::uvec2 b) {
                return drawRank_[a.x] != drawRank_[b.x] ? drawRank_[a.x] < drawRank_[b.x] : a.y < b.y;
            });
        }
        glm::dvec3 c(0.0);
        double t = 1.0;
        for (glm::uvec2 id : layers) {
            glm::dvec4 v = shade(id);
            c = v.a * glm::dvec3(v) + (1.0 - v.a) * c;
            t *= 1.0 - v.a;
        }
        added += c, transmitted += t;
    }
    const double n = double(sampleLayers.size());
    return added / n + (transmitted / n) * opaque;
}

Frame Renderer::render(const Settings& s) const {
    Frame f;
    f.width = s.width, f.height = s.height, f.samples = s.samples;
    f.linear.assign(size_t(s.width) * s.height, glm::dvec3(0));
    f.lightReached.assign(size_t(s.width) * s.height, 0);
    f.ids.assign(size_t(s.width) * s.height * s.samples, glm::uvec2(kNone));
    f.srgb = {s.width, s.height, std::vector<uint8_t>(size_t(s.width) * s.height * 4, 255)};
    const CameraRays rays(s.camera, s.width, s.height);
    const auto locations = standardSampleLocations(s.samples);
    const glm::dvec3 clear = dvec(scene_.clearColor);
    std::atomic<uint32_t> nextRow{0};
    auto worker = [&] {
        for (uint32_t y = nextRow++; y < s.height; y = nextRow++)
            for (uint32_t x = 0; x < s.width; ++x) {
                const size_t px = size_t(y) * s.width + x;
                glm::uvec2* ids = &f.ids[px * s.samples];
                std::vector<std::vector<glm::uvec2>> layers(transparency_ ? s.samples : 0);
                for (uint32_t k = 0; k < s.samples; ++k)
                    ids[k] = cast(rays, glm::dvec2(x, y) + locations[k], transparency_ ? &layers[k] : nullptr);
                glm::dvec3 sum(0);
                bool lit = false;
                for (uint32_t k = 0; k < s.samples; ++k) {
                    if (ids[k].x == kNone) { sum += clear; continue; }
                    bool first = std::find(ids, ids + k, ids[k]) == ids + k;
                    if (!first) continue;
                    double weight = double(std::count(ids + k, ids + s.samples, ids[k]));
                    sum += weight * shadeRecord(s, rays, glm::uvec2(x, y), ids[k].x, ids[k].y, lit);
                }
                f.linear[px] = sum / double(s.samples);
                if (transparency_) f.linear[px] = compositeLayers(s, rays, glm::uvec2(x, y), layers, f.linear[px]);
                f.lightReached[px] = lit;
                for (int c = 0; c < 3; ++c) f.srgb.pixels[px * 4 + c] = encodeSrgb8(f.linear[px][c]);
            }
    };
    std::vector<std::thread> pool;
    const uint32_t threads = std::clamp(std::thread::hardware_concurrency(), 1u, 4u);
    for (uint32_t i = 1; i < threads; ++i) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
    return f;
}

std::vector<std::vector<uint32_t>> cullTileLights(const Scene& scene, const CameraRays& rays, uint32_t samples,
                                                  const std::vector<double>& depth, double radiusScale,
                                                  double depthSlop) {
    constexpr uint32_t kTileW = 16, kTileH = 8, kCells = 32;
    const uint32_t w = rays.width, h = rays.height;
    const uint32_t tilesX = (w + kTileW - 1) / kTileW, tilesY = (h + kTileH - 1) / kTileH;
    std::vector<std::vector<uint32_t>> lists(size_t(tilesX) * tilesY);
    const double tanX = glm::length(rays.right), tanY = glm::length(rays.down);
    const glm::dvec3 axisX = rays.right / tanX, axisY = rays.down / tanY;
    for (uint32_t ty = 0; ty < tilesY; ++ty)
        for (uint32_t tx = 0; tx < tilesX; ++tx) {
            const glm::uvec2 p0(tx * kTileW, ty * kTileH), p1 = glm::min(p0 + glm::uvec2(kTileW, kTileH), glm::uvec2(w, h));
            // Depth bounds of the tile's covered samples.
            double zMin = INFINITY, zMax = 0;
            for (uint32_t y = p0.y; y < p1.y; ++y)
                for (uint32_t x = p0.x; x < p1.x; ++x)
                    for (uint32_t k = 0; k < samples; ++k)
                        if (double z = depth[(size_t(y) * w + x) * samples + k]; z > 0) zMin = std::min(zMin, z), zMax = std::max(zMax, z);
            if (zMax == 0) continue;  // no geometry: empty list
            const double cellsPerUnit = kCells / std::max(zMax - zMin, 1e-6);
            auto cell = [&](double c) { return uint32_t(std::clamp(c, 0.0, double(kCells - 1))); };
            // Occupied depth cells (32 slices between zMin and zMax).
            uint32_t mask = 0;
            for (uint32_t y = p0.y; y < p1.y; ++y)
                for (uint32_t x = p0.x; x < p1.x; ++x)
                    for (uint32_t k = 0; k < samples; ++k) {
                        double z = depth[(size_t(y) * w + x) * samples + k];
                        if (z <= 0) continue;
                        double e = std::abs(depthSlop) * std::max(z, zMax);
                        uint32_t lo = cell((z - e - zMin) * cellsPerUnit), hi = cell((z + e - zMin) * cellsPerUnit);
                        if (depthSlop >= 0) for (uint32_t c = lo; c <= hi; ++c) mask |= 1u << c;
                        else if (lo == hi) mask |= 1u << lo;
                    }
            // Side planes through the eye and the tile's edges, pointing inwards.
            auto ray = [&](double x, double y) { return rays.through({x, y}); };
            glm::dvec3 c00 = ray(p0.x, p0.y), c10 = ray(p1.x, p0.y), c01 = ray(p0.x, p1.y), c11 = ray(p1.x, p1.y);
            glm::dvec3 centre = ray(0.5 * (p0.x + p1.x), 0.5 * (p0.y + p1.y));
            glm::dvec3 planes[4] = {glm::normalize(glm::cross(c00, c01)), glm::normalize(glm::cross(c10, c00)),
                                    glm::normalize(glm::cross(c11, c10)), glm::normalize(glm::cross(c01, c11))};
            for (auto& pl : planes)
                if (glm::dot(pl, centre) < 0) pl = -pl;
            // The tile's view-space box between zMin and zMax.
            glm::dvec2 ndc0 = glm::dvec2(p0) / glm::dvec2(w, h) * 2.0 - 1.0, ndc1 = glm::dvec2(p1) / glm::dvec2(w, h) * 2.0 - 1.0;
            glm::dvec2 tan2(tanX, tanY);
            glm::dvec2 a = ndc0 * tan2 * zMin, b = ndc0 * tan2 * zMax, c = ndc1 * tan2 * zMin, d = ndc1 * tan2 * zMax;
            glm::dvec3 boxMin(glm::min(glm::min(a, b), glm::min(c, d)), zMin), boxMax(glm::max(glm::max(a, b), glm::max(c, d)), zMax);
            auto& list = lists[size_t(ty) * tilesX + tx];
            auto toView = [&](glm::dvec3 w) { return glm::dvec3(glm::dot(w, axisX), glm::dot(w, axisY), glm::dot(w, rays.forward)); };
            const glm::dvec3 tileCentre = 0.5 * (boxMin + boxMax);
            const double tileRadius = 0.5 * glm::length(boxMax - boxMin) * radiusScale;
            for (uint32_t l = 0; l < scene.lights.size(); ++l) {
                const Light& light = scene.lights[l];
                if (light.type == LightType::Directional) {  // reaches every covered tile
                    list.push_back(l);
                    continue;
                }
                glm::dvec3 apex = dvec(light.position) - rays.origin, axis = glm::normalize(dvec(light.direction));
                double range = light.radius, cosO = std::cos(double(light.outerCone)), sinO = std::sin(double(light.outerCone));
                // A spot's sphere: the smallest around its sector (apex, rim and cap).
                glm::dvec3 cw = apex;
                double r = range;
                if (light.type == LightType::Spot) {
                    if (cosO < std::sqrt(0.5)) cw = apex + axis * (range * cosO), r = range * sinO;
                    else cw = apex + axis * (range / (2.0 * cosO)), r = range / (2.0 * cosO);
                }
                r *= radiusScale;
                glm::dvec3 cv = toView(cw);
                glm::dvec3 nearest = glm::clamp(cv, boxMin, boxMax);
                bool hit = glm::dot(cv - nearest, cv - nearest) <= r * r;
                for (auto& pl : planes) hit = hit && glm::dot(pl, cw) >= -r;
                if (!hit) continue;
                // Some occupied cell within the sphere's depth range.
                uint32_t c0 = cell((cv.z - r - zMin) * cellsPerUnit), c1 = cell((cv.z + r - zMin) * cellsPerUnit);
                uint32_t span = c1 - c0 == 31 ? 0xFFFFFFFFu : ((1u << (c1 - c0 + 1)) - 1) << c0;
                if (!(span & mask)) continue;
                if (light.type == LightType::Spot) {
                    // The tile box's bounding sphere against the cone: its centre's
                    // distance outside the cone's side, ahead of the cap, behind the apex.
                    glm::dvec3 v = tileCentre - toView(apex), dir = toView(axis);
                    double along = glm::dot(v, dir);
                    double outside = cosO * std::sqrt(std::max(glm::dot(v, v) - along * along, 0.0)) - along * sinO;
                    if (outside > tileRadius || along > tileRadius + range * radiusScale || along < -tileRadius) continue;
                }
                list.push_back(l);
            }
        }
    return lists;
}

}  // namespace vb::test::ref
