// Independent oracle: visibility IDs decoded from the GPU buffer agree with an
// Embree primary-ray cast at pixel centres on all but a measured few pixels
// (kAgreement), never many on one instance, and the
// shading pass's barycentrics agree with Embree's where both hit the same
// triangle: on >= 99% of those pixels within 1e-3, and on every one within
// max(1e-3, the fp32 floor of that ray and triangle). Both sides are fp32; a
// 1 cm leaf 100 m away moves by more than 1e-3 in barycentrics for a few
// ulps of ray direction, so a flat 1e-3 on every pixel would test rounding.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu_test.h"
#include "gltf_writer.h"
#include "raycast.h"
#include "scene/clusters.h"
#include "scene/load.h"

namespace vb::test {
namespace {

// Disagreements stay scattered: an instance may have at most 5 wrong pixels
// or, one with many parts (a tree of thousands of leaves, a rack, the wide-ID
// grid behind 40,000 sub-pixel triangles), wrong pixels along its many
// silhouettes up to kMaxWrongShare of its pixels. A wrong ID over a whole
// object (100% of it) fails either way.
constexpr uint32_t kMaxWrongPerInstance = 5;
constexpr double kMaxWrongShare = 0.02;  // measured at most 0.83% (the wide-ID grid; trees 0.71%)

struct OracleResult {
    double agreement = 0;
    // Pixels where the oracle and the pipeline name different instances,
    // counted against each instance either side names (a different triangle
    // of the same instance is an edge between neighbours: counted in
    // `agreement` only). Of the instances with more than kMaxWrongPerInstance,
    // the largest share of the instance's pixels that is wrong, and which.
    uint32_t worstInstanceWrong = 0, worstInstance = kNoHit;
    double worstWrongShare = 0;
    double maxBaryError = 0;
    double worstRatio = 0;  // barycentric error over its bound (1e-3 or the fp32 floor, whichever is larger)
    uint64_t hits = 0, within1e3 = 0;
};

OracleResult compareWithEmbree(const Scene& scene, const Camera& camera, float time, uint32_t w = 320, uint32_t h = 180,
                               Raster raster = Raster::Hardware) {
    FrameSettings s = smallFrame(scene, 1, w, h);
    if (raster != Raster::Hardware) s.culling = Culling::Frustum, s.raster = raster;
    s.camera = camera;
    s.time = time;
    s.barycentrics = true;
    RenderedFrame f = renderVisibility(scene, s);
    RayCaster caster(scene, time);
    auto hits = caster.castPrimary(camera, w, h);
    OracleResult out;
    uint64_t agree = 0;
    std::map<uint32_t, uint32_t> wrongPerInstance, oraclePixels, pipelinePixels;
    static_assert(kNoHit == vbgl::kBackgroundId);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            const RayHit& e = hits[size_t(y) * w + x];
            glm::uvec2 id = f.readback.id(x, y, 0);
            bool same = e.hit() ? (id.x == e.instance && id.y == e.triangle) : id.x == vbgl::kBackgroundId;
            agree += same;
            if (e.hit()) oraclePixels[e.instance]++;
            if (id.x != vbgl::kBackgroundId) pipelinePixels[id.x]++;
            if (id.x != e.instance) {  // kNoHit == kBackgroundId: both mean a miss
                if (e.hit()) wrongPerInstance[e.instance]++;
                if (id.x != vbgl::kBackgroundId) wrongPerInstance[id.x]++;
            }
            if (same && e.hit()) {
                glm::vec2 b = f.readback.barycentrics[size_t(y) * w + x];
                double err = std::max(std::abs(b.x - e.u), std::abs(b.y - e.v));
                // fp32 floor: a few ulps of ray direction move the hit by
                // t*eps/cos(theta) across the plane, i.e. that over the
                // triangle's smallest altitude in barycentrics. Tiny far
                // leaves (1 cm at 100 m) reach 1e-3 that way.
                auto tri = caster.worldTriangle(e.instance, e.triangle);
                glm::dvec3 p0(tri[0]), p1(tri[1]), p2(tri[2]);
                glm::dvec3 n = glm::cross(p1 - p0, p2 - p0);
                double area2 = glm::length(n);
                double longest = std::max({glm::length(p1 - p0), glm::length(p2 - p1), glm::length(p0 - p2)});
                double altitude = area2 / longest;
                auto ray = RayCaster::primaryRay(camera, w, h, x, y);
                double cosTheta = std::abs(glm::dot(n / area2, glm::dvec3(ray.dir)));
                double floor = 4.0 * 0x1p-23 * double(e.t) / (std::max(cosTheta, 1e-6) * altitude);
                double bound = std::max(1e-3, floor);
                out.worstRatio = std::max(out.worstRatio, err / bound);
                out.within1e3 += err <= 1e-3;
                out.maxBaryError = std::max(out.maxBaryError, err);
                out.hits++;
            }
        }
    out.agreement = double(agree) / double(w * h);
    for (auto [instance, wrong] : wrongPerInstance) {
        if (wrong <= kMaxWrongPerInstance) continue;
        double share = double(wrong) / double(std::max(oraclePixels[instance], pipelinePixels[instance]));
        if (share > out.worstWrongShare) out.worstWrongShare = share, out.worstInstanceWrong = wrong, out.worstInstance = instance;
    }
    return out;
}

Camera orbit(const Camera& c, float radians, float scale) {
    Camera o = c;
    glm::vec3 d = c.position - c.target;
    o.position = c.target + scale * glm::vec3(glm::rotate(glm::mat4(1.0f), radians, c.up) * glm::vec4(d, 0.0f));
    return o;
}

// ID agreement per scene and camera, 0.1 percentage point below what
// lavapipe measures at 320x180 (in the comment; 0.1 pp is 58 pixels), or the
// earlier 99.5% floor where that is higher.
// The disagreements are pixel centres on or within fp32 of an edge, where
// the rasterizer's fixed-point edge functions and Embree's watertight test
// may pick different neighbours, and sub-pixel leaves and debris.
struct AgreementBound {
    const char* scene;
    double camera[2];  // the scene camera at time 0; orbited at time 2.5
};
constexpr AgreementBound kAgreement[] = {
    {"warehouse", {0.99788, 0.99891}},  // measured 99.8889%, 99.9913%
    {"ecosystem", {0.995, 0.99525}},    // measured 99.5833%, 99.6250%
    {"spheres", {0.99813, 0.99808}},    // measured 99.9132%, 99.9080%
};

class OracleTest : public GpuTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(OracleTest, IdsAndBarycentricsMatchEmbree) {
    const Scene& scene = paperScene(GetParam());
    const AgreementBound* bound = nullptr;
    for (const AgreementBound& b : kAgreement)
        if (GetParam() == b.scene) bound = &b;
    ASSERT_NE(bound, nullptr);
    struct View { Camera camera; float time; };
    std::vector<View> views = {{scene.camera, 0.0f}, {orbit(scene.camera, 0.5f, 0.8f), 2.5f}};
    for (size_t i = 0; i < views.size(); ++i) {
        OracleResult r = compareWithEmbree(scene, views[i].camera, views[i].time);
        SCOPED_TRACE("camera " + std::to_string(i));
        EXPECT_GE(r.agreement, bound->camera[i]);
        EXPECT_LE(r.worstWrongShare, kMaxWrongShare) << r.worstInstanceWrong << " wrong pixels on instance " << r.worstInstance;
        EXPECT_GT(r.hits, 320u * 180u / 4) << "camera sees too little geometry to be a useful check";
        EXPECT_LE(r.worstRatio, 1.0) << "a barycentric differs by more than max(1e-3, fp32 floor)";
        EXPECT_GE(double(r.within1e3), 0.99 * double(r.hits)) << "fewer than 99% of shared hits within 1e-3";
        std::printf("[oracle] %s camera %zu: %.4f%% of pixels agree, %u wrong on instance %u (%.2f%% of it); barycentrics within 1e-3 on %.3f%% of %llu "
                    "shared hits, max error %.2e, worst error/bound %.2f\n",
                    GetParam().c_str(), i, 100.0 * r.agreement, r.worstInstanceWrong, r.worstInstance, 100.0 * r.worstWrongShare, 100.0 * double(r.within1e3) / double(r.hits),
                    (unsigned long long)r.hits, r.maxBaryError, r.worstRatio);
    }
}

// The compute rasterizer's IDs (every cluster it can take) against Embree
// too, at the scene cameras: the floor the issue sets, 99.5%.
TEST_P(OracleTest, ComputeRasterIdsMatchEmbree) {
    const Scene& scene = paperScene(GetParam());
    for (Raster r : {Raster::Compute, Raster::Hybrid}) {
        OracleResult o = compareWithEmbree(scene, scene.camera, 0.0f, 320, 180, r);
        std::printf("[oracle] %s raster %s: %.4f%% of pixels agree\n", GetParam().c_str(), rasterName(r).c_str(),
                    100.0 * o.agreement);
        EXPECT_GE(o.agreement, 0.995) << rasterName(r);
    }
}

INSTANTIATE_TEST_SUITE_P(Scenes, OracleTest, ::testing::Values("warehouse", "ecosystem", "spheres"),
                         [](const auto& info) { return info.param; });

// A scene whose instances x triangles overflow 32 bits switches to 64-bit IDs
// and still decodes to what Embree sees.
TEST_F(GpuTest, WideIdsMatchEmbree) {
    Scene scene;
    scene.name = "wide-ids";
    Mesh grid;  // 256 x 256 x 2 = 2^17 triangles: 17 triangle bits, 15 instance bits
    const uint32_t n = 256;
    for (uint32_t y = 0; y <= n; ++y)
        for (uint32_t x = 0; x <= n; ++x)
            grid.vertices.push_back({{float(x) / n - 0.5f, float(y) / n - 0.5f, 0.0f}, {0, 0, 1}, {float(x) / n, float(y) / n}});
    for (uint32_t y = 0; y < n; ++y)
        for (uint32_t x = 0; x < n; ++x) {
            uint32_t a = y * (n + 1) + x, b = a + 1, c = a + n + 1, d = c + 1;
            grid.indices.insert(grid.indices.end(), {a, b, d, a, d, c});
        }
    Mesh tri;
    tri.vertices = {{{0, 0, 0}, {0, 0, 1}, {0, 0}}, {{1, 0, 0}, {0, 0, 1}, {1, 0}}, {{0, 1, 0}, {0, 0, 1}, {0, 1}}};
    tri.indices = {0, 1, 2};
    scene.meshes = {grid, tri};
    scene.materials.resize(2);
    scene.materials[1].diffuse = {0.9f, 0.3f, 0.2f};
    scene.instances.push_back({glm::scale(glm::mat4(1.0f), glm::vec3(4.0f)), 0, 0});
    // 40000 small triangles in front of the grid: more instances than 15 bits hold.
    for (uint32_t i = 0; i < 40000; ++i) {
        float x = float(i % 200) / 200.0f * 3.0f - 1.5f, y = float(i / 200) / 200.0f * 3.0f - 1.5f;
        glm::mat4 t = glm::translate(glm::mat4(1.0f), {x, y, 0.5f}) * glm::scale(glm::mat4(1.0f), glm::vec3(0.01f));
        scene.instances.push_back({t, 1, 1});
    }
    scene.lights.push_back({{0, 0, 3}, 20.0f, {5, 5, 5}});
    scene.camera.position = {0, 0, 3};
    scene.camera.target = {0, 0, 0};
    scene.camera.fovYDegrees = 70;

    GpuScene probe(gpu(), scene);
    ASSERT_TRUE(probe.ids().wide) << probe.ids().describe();
    EXPECT_FALSE(probe.geometryByAddress());
    OracleResult r = compareWithEmbree(scene, scene.camera, 0.0f);
    std::printf("[oracle] wide ids: %.4f%% of pixels agree, %u wrong on instance %u (%.2f%% of it), max error %.2e\n",
                100.0 * r.agreement, r.worstInstanceWrong, r.worstInstance, 100.0 * r.worstWrongShare, r.maxBaryError);
    EXPECT_GE(r.agreement, 0.995);  // measured 99.5781%
    EXPECT_LE(r.worstWrongShare, kMaxWrongShare) << r.worstInstanceWrong << " wrong pixels on instance " << r.worstInstance;
    EXPECT_LE(r.maxBaryError, 1e-3);  // large triangles near the camera: no fp32 floor to speak of

    // The bins strategy decodes the wide IDs as the paper strategy does: the same picture.
    for (uint32_t samples : {1u, 4u}) {
        if (!supports(samples)) continue;
        FrameSettings s = smallFrame(scene, samples);
        const Rgba8Image paper = renderWith(PipelineKind::Visibility, probe, s).image;
        s.shading = ShadingStrategy::Bins;
        const ImageDifference d = compareImages(renderWith(PipelineKind::Visibility, probe, s).image, paper, kChannelThreshold);
        EXPECT_GE(d.psnr, 50.0) << samples << " spp";
        EXPECT_EQ(d.fractionOver, 0.0) << samples << " spp";
    }
}

// Geometry past maxStorageBufferRange (128 MiB on lavapipe): the shaders
// reach vertices and indices by device address (elsewhere by storage
// buffer: the wide-ID scene above), so a grid whose vertices lie
// beyond the first 128 MiB still shades from the right corners. A first mesh
// of unreferenced vertices (but for one triangle at its end) pushes the grid
// there; the barycentrics the shading pass derives from the loaded corners
// and the IDs match Embree, and every pipeline draws the same picture.
TEST_F(GpuTest, GeometryPastMaxStorageBufferRangeMatchesEmbree) {
    const uint64_t limit = gpu().info().maxStorageBufferRange;
    if (limit > (uint64_t(1) << 30)) GTEST_SKIP() << "maxStorageBufferRange " << limit << " B: too large to exceed in a test";
    Scene scene;
    scene.name = "past-storage-range";
    Mesh pad;
    const uint32_t padCount = uint32_t(limit / sizeof(Vertex)) + 1024;
    pad.vertices.resize(padCount, Vertex{{0, 0, 0}, {0, 0, 1}, {0, 0}});
    pad.vertices[padCount - 3].position = {-1.6f, 0.9f, 0.2f};
    pad.vertices[padCount - 2].position = {-0.6f, 0.9f, 0.2f};
    pad.vertices[padCount - 1].position = {-1.6f, 1.6f, 0.2f};
    pad.indices = {padCount - 3, padCount - 2, padCount - 1};
    Mesh grid;
    const uint32_t n = 64;
    for (uint32_t y = 0; y <= n; ++y)
        for (uint32_t x = 0; x <= n; ++x) {
            float u = float(x) / n, v = float(y) / n;
            glm::vec3 p(u * 7.0f - 3.5f, v * 4.0f - 2.0f, 0.3f * std::sin(6.0f * u) * v);  // fills most of the view
            grid.vertices.push_back({p, glm::normalize(glm::vec3(u - 0.5f, v - 0.5f, 1.0f)), {u, v}});
        }
    for (uint32_t y = 0; y < n; ++y)
        for (uint32_t x = 0; x < n; ++x) {
            uint32_t a = y * (n + 1) + x, b = a + 1, c = a + n + 1, d = c + 1;
            grid.indices.insert(grid.indices.end(), {a, b, d, a, d, c});
        }
    // Compact clusters (a row of the grid would be too wide for the compute rasterizer).
    buildClusters(grid, ClusterOrder::Reorder);
    scene.meshes = {pad, grid};
    scene.materials.resize(2);
    scene.materials[1].surface = SurfaceShader::Checker;
    scene.materials[1].params = {8, 8, 0, 0};
    scene.materials[0].diffuse = {0.9f, 0.3f, 0.2f};
    scene.instances.push_back({glm::mat4(1.0f), 0, 0});
    scene.instances.push_back({glm::mat4(1.0f), 1, 1});
    scene.lights.push_back({{0.5f, 0.5f, 2.5f}, 20.0f, {6, 6, 6}});
    scene.camera.position = {0, 0, 3};
    scene.camera.target = {0, 0, 0};
    scene.camera.fovYDegrees = 70;
    ASSERT_GT(uint64_t(padCount) * sizeof(Vertex), limit);
    ASSERT_TRUE(GpuScene(gpu(), scene).geometryByAddress());

    OracleResult r = compareWithEmbree(scene, scene.camera, 0.0f);
    std::printf("[oracle] %u vertices (%llu MiB): %.4f%% of pixels agree, max barycentric error %.2e over %llu hits\n",
                padCount + uint32_t(grid.vertices.size()), (unsigned long long)(uint64_t(padCount) * sizeof(Vertex) >> 20),
                100.0 * r.agreement, r.maxBaryError, (unsigned long long)r.hits);
    EXPECT_GE(r.agreement, 0.995);
    EXPECT_GT(r.hits, 320u * 180u * 3 / 4);
    EXPECT_LE(r.maxBaryError, 1e-3);
    // The compute rasterizer places its triangles from the position stream,
    // by address too: the IDs it writes match Embree's as well.
    const OracleResult rc = compareWithEmbree(scene, scene.camera, 0.0f, 320, 180, Raster::Compute);
    GpuScene gs(gpu(), scene);
    FrameSettings cs = smallFrame(scene, 1);
    cs.culling = Culling::Frustum;
    cs.raster = Raster::Compute;
    auto cr = makeRenderer(PipelineKind::Visibility, gpu(), gs, cs);
    cr->render();
    const vbgl::CullStats st = readBufferAs<vbgl::CullStats>(gpu(), *cr->cullStats()).at(0);
    std::printf("[oracle] past the range, compute raster: %u of %u triangles, %.4f%% of pixels agree\n",
                st.computeTriangles, st.drawnTriangles, 100.0 * rc.agreement);
    EXPECT_GT(st.computeTriangles, st.drawnTriangles / 2);
    EXPECT_GE(rc.agreement, 0.995);
    expectSamePictures(scene, 1, "geometry past maxStorageBufferRange");
}

// The same switch from a scene file: a generated glTF whose 40,001 nodes and
// 2^17-triangle mesh need more than 32 ID bits.
TEST_F(GpuTest, WideIdsFromAGeneratedGltfFileMatchEmbree) {
    using namespace gltf;
    const uint32_t n = 256;
    std::vector<float> gridPos;
    std::vector<uint32_t> gridIdx;
    for (uint32_t y = 0; y <= n; ++y)
        for (uint32_t x = 0; x <= n; ++x) gridPos.insert(gridPos.end(), {float(x) / n - 0.5f, float(y) / n - 0.5f, 0.0f});
    for (uint32_t y = 0; y < n; ++y)
        for (uint32_t x = 0; x < n; ++x) {
            uint32_t a = y * (n + 1) + x, b = a + 1, c = a + n + 1, d = c + 1;
            gridIdx.insert(gridIdx.end(), {a, b, d, a, d, c});  // counter-clockwise seen from +z
        }
    Bin bin;
    json d = doc();
    size_t po = bin.add(gridPos), io = bin.add(gridIdx), to = bin.add(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0});
    int gp = addAccessor(d, addView(d, po, gridPos.size() * 4), kFloat, gridPos.size() / 3, "VEC3");
    d["accessors"][gp]["min"] = {-0.5, -0.5, 0};
    d["accessors"][gp]["max"] = {0.5, 0.5, 0};
    int gi = addAccessor(d, addView(d, io, gridIdx.size() * 4), kUInt, gridIdx.size(), "SCALAR");
    int tp = addAccessor(d, addView(d, to, 36), kFloat, 3, "VEC3");
    d["meshes"] = json::array({{{"primitives", {{{"attributes", {{"POSITION", gp}}}, {"indices", gi}}}}},
                               {{"primitives", {{{"attributes", {{"POSITION", tp}}}}}}}});
    d["nodes"] = json::array({{{"mesh", 0}, {"scale", {4, 4, 4}}}});
    json roots = json::array({0});
    for (uint32_t i = 0; i < 40000; ++i) {
        float x = float(i % 200) / 200.0f * 3.0f - 1.5f, y = float(i / 200) / 200.0f * 3.0f - 1.5f;
        d["nodes"].push_back({{"mesh", 1}, {"translation", {x, y, 0.5}}, {"scale", {0.01, 0.01, 0.01}}});
        roots.push_back(i + 1);
    }
    d["scenes"] = json::array({{{"nodes", roots}}});
    d["scene"] = 0;
    std::filesystem::path file = std::filesystem::temp_directory_path() / ("visbuf_wide_" + std::to_string(::getpid()) + ".gltf");
    std::ofstream(file) << embedded(d, bin);
    Scene scene = loadScene(file.string());
    std::filesystem::remove(file);
    ASSERT_EQ(scene.instances.size(), 40001u);
    scene.camera.position = {0, 0, 3};
    scene.camera.target = {0, 0, 0};
    scene.camera.fovYDegrees = 70;

    GpuScene probe(gpu(), scene);
    ASSERT_TRUE(probe.ids().wide) << probe.ids().describe();
    OracleResult r = compareWithEmbree(scene, scene.camera, 0.0f);
    std::printf("[oracle] wide ids from glTF: %.4f%% of pixels agree, %u wrong on instance %u (%.2f%% of it), max error %.2e\n",
                100.0 * r.agreement, r.worstInstanceWrong, r.worstInstance, 100.0 * r.worstWrongShare, r.maxBaryError);
    EXPECT_GE(r.agreement, 0.995);  // measured 99.5781%
    EXPECT_LE(r.worstWrongShare, kMaxWrongShare) << r.worstInstanceWrong << " wrong pixels on instance " << r.worstInstance;
    EXPECT_LE(r.maxBaryError, 1e-3);
}

}  // namespace
}  // namespace vb::test
