// CPU ray-casting oracle (tests/support/raycast.h) on tiny hand-built scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>

#include "raycast.h"

namespace vb::test {
namespace {

Mesh quadMesh(const char* name, glm::vec2 lo, glm::vec2 hi) {
    Mesh m;
    m.name = name;
    const glm::vec3 n(0, 0, 1);
    m.vertices = {{{lo.x, lo.y, 0}, n, {0, 0}},
                  {{hi.x, lo.y, 0}, n, {1, 0}},
                  {{hi.x, hi.y, 0}, n, {1, 1}},
                  {{lo.x, hi.y, 0}, n, {0, 1}}};
    // Triangle 0 is below the diagonal lo-hi, triangle 1 above it.
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

Material staticMaterial() {
    Material m;
    m.name = "static";
    return m;
}

// Instance 0: unit quad [-1,1]^2 at z = 0. Instance 1: the same quad at z = -2.
// Instance 2: triangle (0,0,0),(1,0,0),(0,1,0) scaled by 2, rotated 90 degrees
// about +y and moved to x = 10, so its world vertices are (10,0,0), (10,0,-2), (10,2,0).
Scene testScene() {
    Scene s;
    s.name = "raycast_test";
    s.materials = {staticMaterial()};
    s.meshes.push_back(quadMesh("quad", {-1, -1}, {1, 1}));
    Mesh tri;
    tri.name = "tri";
    tri.vertices = {{{0, 0, 0}, {0, 0, 1}, {0, 0}}, {{1, 0, 0}, {0, 0, 1}, {1, 0}}, {{0, 1, 0}, {0, 0, 1}, {0, 1}}};
    tri.indices = {0, 1, 2};
    s.meshes.push_back(tri);

    Instance front;
    front.mesh = 0;
    Instance back;
    back.mesh = 0;
    back.transform = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -2));
    Instance turned;
    turned.mesh = 1;
    turned.transform = glm::translate(glm::mat4(1.0f), glm::vec3(10, 0, 0)) *
                       glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), glm::vec3(0, 1, 0)) *
                       glm::scale(glm::mat4(1.0f), glm::vec3(2.0f));
    s.instances = {front, back, turned};
    return s;
}

void expectNear(glm::vec3 a, glm::vec3 b, float tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

// Hit point rebuilt from Embree's barycentrics must match origin + t*dir, and
// the double-precision rayBarycentrics must agree with Embree's u, v.
void checkHitConsistency(const RayCaster& rc, glm::vec3 origin, glm::vec3 dir, const RayHit& h) {
    ASSERT_TRUE(h.hit());
    const auto tri = rc.worldTriangle(h.instance, h.triangle);
    const glm::vec3 fromBary = (1.0f - h.u - h.v) * tri[0] + h.u * tri[1] + h.v * tri[2];
    const glm::vec3 fromT = origin + h.t * dir;
    const float scale = std::max(1.0f, glm::length(fromT));
    expectNear(fromBary, fromT, 1e-5f * scale);
    const glm::vec3 b = rayBarycentrics(tri[0], tri[1], tri[2], origin, dir);
    EXPECT_NEAR(b.x, 1.0f - h.u - h.v, 1e-5f);
    EXPECT_NEAR(b.y, h.u, 1e-5f);
    EXPECT_NEAR(b.z, h.v, 1e-5f);
    EXPECT_NEAR(b.x + b.y + b.z, 1.0f, 1e-6f);
}

TEST(RayCastTest, HitsExpectedTriangle) {
    const Scene s = testScene();
    const RayCaster rc(s, 0.0f);
    const glm::vec3 down(0, 0, -1);

    RayHit h = rc.cast({0.5f, -0.5f, 5}, down, 0.0f, 100.0f);
    EXPECT_EQ(h.instance, 0u);
    EXPECT_EQ(h.triangle, 0u);
    EXPECT_NEAR(h.t, 5.0f, 1e-5f);
    // p = p0 + u(p1-p0) + v(p2-p0) with p0=(-1,-1), p1=(1,-1), p2=(1,1): (0.5,-0.5) -> u=0.5, v=0.25.
    EXPECT_NEAR(h.u, 0.5f, 1e-6f);
    EXPECT_NEAR(h.v, 0.25f, 1e-6f);

    h = rc.cast({-0.5f, 0.5f, 5}, down, 0.0f, 100.0f);
    EXPECT_EQ(h.instance, 0u);
    EXPECT_EQ(h.triangle, 1u);

    // Scaled + rotated instance: world vertices (10,0,0), (10,0,-2), (10,2,0).
    const auto tri = rc.worldTriangle(2, 0);
    expectNear(tri[0], {10, 0, 0}, 1e-5f);
    expectNear(tri[1], {10, 0, -2}, 1e-5f);
    expectNear(tri[2], {10, 2, 0}, 1e-5f);
    h = rc.cast({15, 0.5f, -0.5f}, {-1, 0, 0}, 0.0f, 100.0f);
    EXPECT_EQ(h.instance, 2u);
    EXPECT_EQ(h.triangle, 0u);
    EXPECT_NEAR(h.t, 5.0f, 1e-5f);
    EXPECT_NEAR(h.u, 0.25f, 1e-6f);
    EXPECT_NEAR(h.v, 0.25f, 1e-6f);
    checkHitConsistency(rc, {15, 0.5f, -0.5f}, {-1, 0, 0}, h);
}

TEST(RayCastTest, NearerInstanceWins) {
    const Scene s = testScene();
    const RayCaster rc(s, 0.0f);
    RayHit h = rc.cast({0.2f, 0.3f, 5}, {0, 0, -1}, 0.0f, 100.0f);
    EXPECT_EQ(h.instance, 0u);
    EXPECT_NEAR(h.t, 5.0f, 1e-5f);
    // From behind, the back copy is nearer.
    h = rc.cast({0.2f, 0.3f, -5}, {0, 0, 1}, 0.0f, 100.0f);
    EXPECT_EQ(h.instance, 1u);
    EXPECT_NEAR(h.t, 3.0f, 1e-5f);
    // tnear past the front quad: the back one.
    h = rc.cast({0.2f, 0.3f, 5}, {0, 0, -1}, 5.5f, 100.0f);
    EXPECT_EQ(h.instance, 1u);
    EXPECT_NEAR(h.t, 7.0f, 1e-5f);
    // A non-unit direction: t is in units of |dir|.
    h = rc.cast({0.2f, 0.3f, 5}, {0, 0, -2}, 0.0f, 100.0f);
    EXPECT_EQ(h.instance, 0u);
    EXPECT_NEAR(h.t, 2.5f, 1e-5f);
}

TEST(RayCastTest, MissIsInvalid) {
    const Scene s = testScene();
    const RayCaster rc(s, 0.0f);
    RayHit h = rc.cast({5, 5, 5}, {0, 0, -1}, 0.0f, 100.0f);
    EXPECT_FALSE(h.hit());
    EXPECT_EQ(h.instance, 0xFFFFFFFFu);
    EXPECT_EQ(h.triangle, 0xFFFFFFFFu);
    // tfar short of the quad.
    h = rc.cast({0, 0, 5}, {0, 0, -1}, 0.0f, 4.9f);
    EXPECT_FALSE(h.hit());
    // Pointing away.
    h = rc.cast({0, 0, 5}, {0, 0, 1}, 0.0f, 100.0f);
    EXPECT_FALSE(h.hit());
}

TEST(RayCastTest, BarycentricsReconstructHitPoint) {
    const Scene s = testScene();
    const RayCaster rc(s, 0.0f);
    const glm::vec3 origin(0.3f, -0.2f, 6.0f);
    int hits = 0;
    for (int i = 0; i < 21; ++i) {
        for (int j = 0; j < 21; ++j) {
            const glm::vec3 target(-1.2f + 0.12f * i, -1.2f + 0.12f * j, -1.0f);
            const glm::vec3 dir = glm::normalize(target - origin);
            const RayHit h = rc.cast(origin, dir, 0.0f, 100.0f);
            if (!h.hit()) continue;
            ++hits;
            EXPECT_EQ(h.instance, 0u);
            checkHitConsistency(rc, origin, dir, h);
        }
    }
    EXPECT_GT(hits, 200);
    // Oblique rays onto the rotated triangle.
    for (int i = 1; i < 10; ++i) {
        const glm::vec3 o(14.0f, 3.0f, 2.0f);
        const glm::vec3 target(10.0f, 0.1f * i, -0.1f * i);
        const glm::vec3 dir = glm::normalize(target - o);
        const RayHit h = rc.cast(o, dir, 0.0f, 100.0f);
        EXPECT_EQ(h.instance, 2u);
        checkHitConsistency(rc, o, dir, h);
    }
}

TEST(RayCastTest, RayBarycentricsPlain) {
    const glm::vec3 p0(0, 0, 0), p1(1, 0, 0), p2(0, 1, 0);
    glm::vec3 b = rayBarycentrics(p0, p1, p2, {0.25f, 0.5f, 3}, {0, 0, -1});
    expectNear(b, {0.25f, 0.25f, 0.5f}, 1e-7f);
    // Outside the triangle: not clamped.
    b = rayBarycentrics(p0, p1, p2, {2, 0, 3}, {0, 0, -1});
    expectNear(b, {-1, 2, 0}, 1e-7f);
    // Parallel ray: NaN.
    b = rayBarycentrics(p0, p1, p2, {0, 0, 3}, {1, 0, 0});
    EXPECT_TRUE(std::isnan(b.x));
}

// Camera at +z looking at the origin; the quad [-20,0]x[-20,20] at z = 0
// covers exactly the left half of the image.
TEST(RayCastTest, PrimaryLeftHalf) {
    Scene s;
    s.materials = {staticMaterial()};
    s.meshes.push_back(quadMesh("left", {-20, -20}, {0, 20}));
    s.instances.push_back(Instance{});
    const RayCaster rc(s, 0.0f);
    Camera cam;
    cam.position = {0, 0, 5};
    cam.target = {0, 0, 0};
    cam.fovYDegrees = 60.0f;
    const uint32_t w = 64, h = 48;
    const auto hits = rc.castPrimary(cam, w, h);
    ASSERT_EQ(hits.size(), size_t(w) * h);

    const glm::mat4 view = glm::lookAt(cam.position, cam.target, cam.up);
    const glm::mat4 proj = glm::perspective(glm::radians(cam.fovYDegrees), float(w) / float(h), cam.nearPlane, cam.farPlane);
    for (uint32_t y = 0; y < h; ++y) {
        for (uint32_t x = 0; x < w; ++x) {
            const RayHit& hit = hits[size_t(y) * w + x];
            EXPECT_EQ(hit.hit(), x < w / 2) << "pixel " << x << "," << y;
            if (!hit.hit()) continue;
            EXPECT_EQ(hit.instance, 0u);
            // The hit point projects back onto the pixel centre with glm's matrices.
            const RayCaster::Ray r = RayCaster::primaryRay(cam, w, h, x, y);
            EXPECT_NEAR(glm::length(r.dir), 1.0f, 1e-6f);
            const glm::vec3 p = r.origin + hit.t * r.dir;
            EXPECT_NEAR(p.z, 0.0f, 1e-5f);
            const glm::vec4 clip = proj * view * glm::vec4(p, 1.0f);
            const glm::vec3 ndc = glm::vec3(clip) / clip.w;
            EXPECT_NEAR(ndc.x, 2.0f * (x + 0.5f) / w - 1.0f, 1e-5f);
            EXPECT_NEAR(ndc.y, 1.0f - 2.0f * (y + 0.5f) / h, 1e-5f);
            EXPECT_GT(ndc.z, 0.0f);
            EXPECT_LT(ndc.z, 1.0f);
            checkHitConsistency(rc, r.origin, r.dir, hit);
        }
    }
}

// A triangle only in the upper half of the image: row 0 is the top.
TEST(RayCastTest, PrimaryRowZeroIsTop) {
    Scene s;
    s.materials = {staticMaterial()};
    Mesh m;
    m.name = "upper";
    m.vertices = {{{-50, 0, 0}, {0, 0, 1}, {0, 0}}, {{50, 0, 0}, {0, 0, 1}, {1, 0}}, {{0, 50, 0}, {0, 0, 1}, {0, 1}}};
    m.indices = {0, 1, 2};
    s.meshes.push_back(m);
    s.instances.push_back(Instance{});
    const RayCaster rc(s, 0.0f);
    Camera cam;
    cam.position = {0, 0, 5};
    const uint32_t w = 40, h = 30;
    const auto hits = rc.castPrimary(cam, w, h);
    for (uint32_t y = 0; y < h; ++y) {
        for (uint32_t x = 0; x < w; ++x) {
            EXPECT_EQ(hits[size_t(y) * w + x].hit(), y < h / 2) << "pixel " << x << "," << y;
        }
    }
}

// Geometry closer than the near plane or beyond the far plane is not hit;
// tnear/tfar are distances to those planes along each (oblique) ray.
TEST(RayCastTest, PrimaryNearFarClip) {
    Scene s;
    s.materials = {staticMaterial()};
    s.meshes.push_back(quadMesh("big", {-100, -100}, {100, 100}));
    Instance tooNear, inside, tooFar;
    tooNear.transform = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 4.5f));   // 0.5 from the eye
    inside.transform = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 2.0f));    // 3 from the eye
    tooFar.transform = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -10.0f));  // 15 from the eye
    s.instances = {tooNear, inside, tooFar};
    const RayCaster rc(s, 0.0f);
    Camera cam;
    cam.position = {0, 0, 5};
    cam.nearPlane = 1.0f;
    cam.farPlane = 10.0f;
    const auto hits = rc.castPrimary(cam, 16, 16);
    for (const RayHit& hit : hits) EXPECT_EQ(hit.instance, 1u);
    // Only the far quad in range of tfar: nothing.
    s.instances = {tooNear, tooFar};
    const RayCaster rc2(s, 0.0f);
    for (const RayHit& hit : rc2.castPrimary(cam, 16, 16)) EXPECT_FALSE(hit.hit());
    // Corner ray: tnear = near / cos(angle to the view axis).
    const RayCaster::Ray r = RayCaster::primaryRay(cam, 16, 16, 0, 0);
    EXPECT_NEAR(r.tnear * -r.dir.z, cam.nearPlane, 1e-5f);
    EXPECT_NEAR(r.tfar * -r.dir.z, cam.farPlane, 1e-4f);
    EXPECT_LT(r.dir.x, 0.0f);  // left
    EXPECT_GT(r.dir.y, 0.0f);  // top
}

// The oracle sways foliage by its own definition (foliage_sway.h): its
// triangles are the canopy at time 1.7 as worked out from the formula (the
// numbers below), and agree with the GPU's header (vb::worldPosition) to fp32.
TEST(RayCastTest, SwaysFoliageAtTime) {
    Scene s;
    Material leaf = staticMaterial();
    leaf.name = "leaf";
    leaf.vertex = VertexShader::Foliage;
    leaf.vertexParams = {0.1f, 2.0f};
    s.materials = {staticMaterial(), leaf};
    s.meshes.push_back(quadMesh("canopy", {-1, 0.5f}, {1, 1.5f}));
    Instance tree;
    tree.material = 1;
    tree.transform = glm::translate(glm::mat4(1.0f), glm::vec3(3, 0, 0));
    s.instances = {tree};
    const float time = 1.7f;
    const RayCaster rc(s, time);
    const Mesh& mesh = s.meshes[0];
    // Vertex (x, y, 0) at world (x + 3, y, 0), phase 0.37 (x + 3), offset
    // 0.1 y^2 (sin(2 * 1.7 + phase), 0, 0.6 cos(0.7 * 2 * 1.7 + 1.3 phase)).
    const glm::vec3 expected[4] = {{1.978984765f, 0.5f, -0.014699784f},
                                   {3.975350347f, 0.5f, -0.005956970f},
                                   {3.778153121f, 1.5f, -0.053612727f},
                                   {1.810862884f, 1.5f, -0.132298052f}};
    float maxWind = 0.0f;  // displacement from the static transform
    for (uint32_t t = 0; t < mesh.triangleCount(); ++t) {
        const auto tri = rc.worldTriangle(0, t);
        for (int k = 0; k < 3; ++k) {
            const uint32_t index = mesh.indices[3 * t + k];
            const Vertex& v = mesh.vertices[index];
            expectNear(tri[k], expected[index], 2e-6f);
            expectNear(tri[k], worldPosition(s, tree, v, time), 2e-6f);  // a few fp32 ulps at |x| = 4
            maxWind = std::max(maxWind, glm::length(tri[k] - glm::vec3(tree.transform * glm::vec4(v.position, 1.0f))));
        }
        // Aim at the animated centroid.
        const glm::vec3 c = (tri[0] + tri[1] + tri[2]) / 3.0f;
        const glm::vec3 o = c + glm::vec3(0, 0, 5);
        const RayHit h = rc.cast(o, glm::normalize(c - o), 0.0f, 100.0f);
        EXPECT_EQ(h.instance, 0u);
        EXPECT_EQ(h.triangle, t);
        checkHitConsistency(rc, o, glm::normalize(c - o), h);
    }
    EXPECT_GT(maxWind, 1e-2f);  // the wind really moved the canopy
}

TEST(RayCastTest, BadIndexThrows) {
    Scene s;
    s.materials = {staticMaterial()};
    Mesh m = quadMesh("bad", {0, 0}, {1, 1});
    m.indices[4] = 7;
    s.meshes.push_back(m);
    s.instances.push_back(Instance{});
    EXPECT_THROW(RayCaster(s, 0.0f), std::runtime_error);
}

TEST(RayCastTest, EmptySceneMisses) {
    Scene s;
    const RayCaster rc(s, 0.0f);
    EXPECT_FALSE(rc.cast({0, 0, 0}, {0, 0, -1}, 0.0f, 100.0f).hit());
    const auto hits = rc.castPrimary(Camera{}, 8, 4);
    ASSERT_EQ(hits.size(), 32u);
    for (const RayHit& h : hits) EXPECT_FALSE(h.hit());
}

}  // namespace
}  // namespace vb::test
