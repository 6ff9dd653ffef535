// glTF KHR_lights_punctual directional and spot lights in every pipeline:
// generated files with a grey floor, checked at chosen pixels against values
// computed by hand from the extension's definitions (lux for directional
// lights, candela and the smooth cone for spot lights) through the paper's
// BRDF, over the image against the CPU reference renderer, and the tile light
// lists against the cull rule recomputed on the CPU: directional lights in
// every covered tile, spot lights only where their cone can reach.
#include <filesystem>
#include <fstream>
#include <set>

#include <fmt/format.h>
#include <glm/gtc/quaternion.hpp>

#include "core/image_compare.h"
#include "gltf_writer.h"
#include "gpu_test.h"
#include "reference_check.h"
#include "scene/gltf_loader.h"

namespace vb::test {
namespace {

using namespace vb::test::gltf;
namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;
constexpr uint32_t kSize = 96;
constexpr float kHalf = 4.0f;  // the floor spans [-4, 4]^2 at z = 0
constexpr double kCameraZ = 6.0;

struct GltfLight {
    json light;             // the KHR_lights_punctual entry
    glm::vec3 position{0};  // its node's translation
    glm::vec3 direction{0, 0, -1};
};

// The node rotation that turns -Z into `d` (unit).
json rotationTo(glm::vec3 d) {
    glm::quat q(glm::vec3(0, 0, -1), glm::normalize(d));
    return {q.x, q.y, q.z, q.w};
}

Scene loadFloor(const std::string& name, const std::vector<GltfLight>& lights) {
    Bin bin;
    json d = quadDoc(bin, kHalf);
    d["materials"] = json::array({{{"name", "floor"},
                                   {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.8, 0.8, 1.0}}, {"metallicFactor", 0.0}}}}});
    d["extensionsUsed"] = json::array({"KHR_lights_punctual"});
    for (const GltfLight& l : lights) {
        d["extensions"]["KHR_lights_punctual"]["lights"].push_back(l.light);
        int index = int(d["extensions"]["KHR_lights_punctual"]["lights"].size() - 1);
        d["nodes"].push_back({{"translation", {l.position.x, l.position.y, l.position.z}},
                              {"rotation", rotationTo(l.direction)},
                              {"extensions", {{"KHR_lights_punctual", {{"light", index}}}}}});
        d["scenes"][0]["nodes"].push_back(int(d["nodes"].size() - 1));
    }
    fs::path p = fs::temp_directory_path() / fmt::format("visbuf_lights_{}_{}.gltf", ::getpid(), name);
    std::ofstream(p) << embedded(d, bin);
    Scene s = loadGltf(p.string());
    fs::remove(p);
    s.camera.position = {0, 0, float(kCameraZ)};
    s.camera.target = {0, 0, 0};
    s.camera.up = {0, 1, 0};
    s.camera.fovYDegrees = 60;
    s.camera.nearPlane = 0.5f;
    s.camera.farPlane = 20.0f;
    return s;
}

// The floor point a pixel centre sees.
glm::dvec3 floorPoint(uint32_t px, uint32_t py) {
    double t = std::tan(kPi / 6.0) * kCameraZ;
    return {t * ((2.0 * (px + 0.5)) / kSize - 1.0), -t * ((2.0 * (py + 0.5)) / kSize - 1.0), 0.0};
}

// Grey dielectric, roughness 1 (exponent 1), normal +z: one light's share of a pixel, by hand.
double shade(glm::dvec3 p, glm::dvec3 toLight, double irradianceScale) {
    glm::dvec3 n(0, 0, 1), v = glm::normalize(glm::dvec3(0, 0, kCameraZ) - p), h = glm::normalize(toLight + v);
    double ndl = std::max(glm::dot(n, toLight), 0.0);
    double spec = std::max(glm::dot(n, h), 0.0) * 9.0 / (8.0 * kPi);
    return (0.8 / kPi + 0.04 * spec) * irradianceScale * ndl;
}

double ambient() { return 0.03 * 0.8; }

void expectPixels(const Scene& scene, const std::vector<std::pair<glm::uvec2, double>>& want, const std::string& label) {
    ref::Renderer reference(scene, 0.0f);
    for (uint32_t samples : {1u, 4u}) {
        if (!gpu().info().supportsSamples(samples)) continue;
        FrameSettings s = smallFrame(scene, samples, kSize, kSize);
        GpuScene gs(gpu(), scene);
        for (PipelineKind kind : {PipelineKind::Visibility, PipelineKind::GBuffer, PipelineKind::Forward}) {
            const std::string l = fmt::format("{} {}spp {}", label, samples, pipelineName(kind));
            Rgba8Image img = renderWith(kind, gs, s).image;
            for (auto [px, value] : want) {
                int expect = linearToSrgb8(float(value));
                const uint8_t* got = &img.pixels[(px.y * kSize + px.x) * 4];
                for (int c = 0; c < 3; ++c) EXPECT_NEAR(int(got[c]), expect, 3) << l << " pixel " << px.x << "," << px.y;
            }
            expectNearReference(reference, img, s, kind, l);
        }
        expectSamePictures(gs, s, fmt::format("{} {}spp", label, samples));
    }
}

// Lux: the irradiance of a surface facing the light, whatever its distance.
TEST_F(GpuTest, DirectionalLightMatchesTheHandComputedValue) {
    glm::vec3 dir = glm::normalize(glm::vec3(0.6f, 0.0f, -0.8f));
    Scene scene = loadFloor("directional", {{{{"type", "directional"}, {"intensity", 1.5}, {"color", {1, 1, 1}}},
                                             glm::vec3(-20, 3, 40), dir}});
    ASSERT_EQ(scene.lights.size(), 1u);
    EXPECT_EQ(scene.lights[0].type, LightType::Directional);
    std::vector<std::pair<glm::uvec2, double>> want;
    for (glm::uvec2 px : {glm::uvec2(20, 20), glm::uvec2(48, 48), glm::uvec2(80, 60)})
        want.push_back({px, ambient() + shade(floorPoint(px.x, px.y), -glm::dvec3(dir), 1.5)});
    // Far from where the node stands, so a point light there would not give this.
    EXPECT_GT(want[0].second, 0.2);
    expectPixels(scene, want, "directional");
}

// Candela, the 1 / (1 + d^2) falloff in range, and the cone's smooth step
// between cos(outer) and cos(inner), squared.
TEST_F(GpuTest, SpotLightMatchesTheHandComputedValue) {
    const glm::vec3 pos(0.5f, -0.5f, 2.0f);
    const double inner = 0.25, outer = 0.5, range = 12.0, candela = 12.0;
    Scene scene = loadFloor("spot", {{{{"type", "spot"}, {"intensity", candela}, {"range", range},
                                       {"spot", {{"innerConeAngle", inner}, {"outerConeAngle", outer}}}},
                                      pos, glm::vec3(0, 0, -1)}});
    ASSERT_EQ(scene.lights.size(), 1u);
    EXPECT_EQ(scene.lights[0].type, LightType::Spot);
    std::vector<std::pair<glm::uvec2, double>> want;
    int inside = 0, between = 0, outside = 0;
    for (glm::uvec2 px : {glm::uvec2(52, 52), glm::uvec2(60, 56), glm::uvec2(66, 60), glm::uvec2(70, 52), glm::uvec2(20, 30)}) {
        glm::dvec3 p = floorPoint(px.x, px.y), d = glm::dvec3(pos) - p;
        double d2 = glm::dot(d, d), window = std::clamp(1.0 - d2 / (range * range), 0.0, 1.0);
        double angle = std::acos(glm::dot(glm::normalize(-d), glm::dvec3(0, 0, -1)));
        double t = std::clamp((std::cos(angle) - std::cos(outer)) / (std::cos(inner) - std::cos(outer)), 0.0, 1.0);
        inside += angle < inner, between += angle > inner && angle < outer, outside += angle > outer;
        want.push_back({px, ambient() + shade(p, glm::normalize(d), candela * window * window / (1.0 + d2) * t * t)});
    }
    ASSERT_GE(inside, 1);
    ASSERT_GE(between, 1);
    ASSERT_GE(outside, 1);
    expectPixels(scene, want, "spot");
}

// Light lists: equal to the cull rule recomputed on the CPU (with margins
// for fp32), holding every light that reaches a covered sample of the tile;
// a directional light in every covered tile; a narrow spot light in far fewer
// tiles than a point light of its range would be.
TEST_F(GpuTest, LightListsCullSpotLightsByTheirCone) {
    std::vector<GltfLight> lights = {
        {{{"type", "spot"}, {"intensity", 10.0}, {"range", 8.0}, {"spot", {{"innerConeAngle", 0.1}, {"outerConeAngle", 0.3}}}},
         glm::vec3(-2, 1, 3), glm::vec3(0, 0, -1)},
        {{{"type", "spot"}, {"intensity", 10.0}, {"range", 9.0}, {"spot", {{"outerConeAngle", 1.2}}}},
         glm::vec3(2, -2, 2), glm::normalize(glm::vec3(0.3f, 0.2f, -1.0f))},
        {{{"type", "point"}, {"intensity", 3.0}, {"range", 2.5}}, glm::vec3(1, 2, 1), glm::vec3(0, 0, -1)},
        {{{"type", "directional"}, {"intensity", 0.5}}, glm::vec3(0), glm::normalize(glm::vec3(-0.2f, 0.1f, -1.0f))},
    };
    Scene scene = loadFloor("culling", lights);
    ASSERT_EQ(scene.lights.size(), 4u);
    FrameSettings s = smallFrame(scene, 1, 320, 180);
    s.shadingStats = false;
    RenderedFrame f = renderVisibility(scene, s);
    const FrameReadback& rb = f.readback;
    ref::Renderer renderer(scene, 0.0f);
    const ref::CameraRays rays(s.camera, s.width, s.height);
    std::vector<double> depth(size_t(s.width) * s.height, 0.0);
    std::vector<glm::dvec3> point(depth.size());
    for (uint32_t y = 0; y < s.height; ++y)
        for (uint32_t x = 0; x < s.width; ++x) {
            glm::uvec2 id = rb.id(x, y, 0);
            if (id.x == vbgl::kBackgroundId) continue;
            size_t i = size_t(y) * s.width + x;
            point[i] = renderer.planePoint(rays, glm::dvec2(x, y) + 0.5, id.x, id.y);
            depth[i] = glm::dot(point[i] - rays.origin, rays.forward);
        }
    auto must = ref::cullTileLights(scene, rays, 1, depth, 1.0 - 1e-3, -1e-4);
    auto may = ref::cullTileLights(scene, rays, 1, depth, 1.0 + 1e-3, 1e-4);
    // What a spot light of the same range would list as a point light.
    Scene asPoints = scene;
    for (Light& l : asPoints.lights)
        if (l.type == LightType::Spot) l.type = LightType::Point;
    auto sphereOnly = ref::cullTileLights(asPoints, rays, 1, depth, 1.0, 0.0);
    // The loader orders them point, spot, spot, directional.
    ASSERT_EQ(scene.lights[0].type, LightType::Point);
    ASSERT_EQ(scene.lights[3].type, LightType::Directional);
    std::vector<uint32_t> tilesWith(4, 0), sphereTiles(4, 0);
    uint64_t covered = 0, missing = 0, extra = 0, unreached = 0;
    for (uint32_t t = 0; t < rb.tilesX * rb.tilesY; ++t) {
        const uint32_t* g = &rb.tileLights[size_t(t) * vbgl::kTileLightStride];
        std::set<uint32_t> gpu(g + vbgl::kTileLightHeader, g + vbgl::kTileLightHeader + g[0]);
        for (uint32_t l : must[t]) missing += !gpu.count(l);
        std::set<uint32_t> maySet(may[t].begin(), may[t].end());
        for (uint32_t l : gpu) extra += !maySet.count(l), tilesWith[l]++;
        for (uint32_t l : sphereOnly[t]) sphereTiles[l]++;
        // Lights that reach a covered sample of the tile (a spot: inside its outer cone).
        uint32_t tx = t % rb.tilesX, ty = t / rb.tilesX;
        bool any = false;
        for (uint32_t y = ty * 8; y < std::min(s.height, ty * 8 + 8); ++y)
            for (uint32_t x = tx * 16; x < std::min(s.width, tx * 16 + 16); ++x) {
                size_t i = size_t(y) * s.width + x;
                if (depth[i] <= 0) continue;
                any = true;
                for (uint32_t l = 0; l < 3; ++l) {  // all but the directional light
                    const Light& light = scene.lights[l];
                    glm::dvec3 d = glm::dvec3(light.position) - point[i];
                    bool reaches = glm::length(d) < light.radius * (1.0 - 1e-4);
                    if (light.type == LightType::Spot)
                        reaches = reaches && glm::dot(glm::normalize(-d), glm::dvec3(light.direction)) > std::cos(light.outerCone) + 1e-4;
                    if (reaches) unreached += !gpu.count(l);
                }
            }
        covered += any;
        if (any) {
            EXPECT_TRUE(gpu.count(3)) << "tile " << t << " lacks the directional light";
        }
    }
    EXPECT_EQ(missing, 0u) << "lights the cull rule keeps are missing";
    EXPECT_EQ(extra, 0u) << "lights the cull rule drops are listed";
    EXPECT_EQ(unreached, 0u) << "lights reaching a covered sample are missing from its tile";
    EXPECT_EQ(tilesWith[3], covered);
    std::printf("[lights] tiles listing: narrow spot %u (as a sphere %u), wide spot %u (%u), point %u, directional %u of %llu\n",
                tilesWith[1], sphereTiles[1], tilesWith[2], sphereTiles[2], tilesWith[0], tilesWith[3],
                (unsigned long long)covered);
    EXPECT_LT(tilesWith[1] * 2, sphereTiles[1]) << "the narrow cone does not cull";
    EXPECT_LE(tilesWith[2], sphereTiles[2]);
    // Each list's header counts its point and spot lights, listed in that order.
    for (uint32_t t = 0; t < rb.tilesX * rb.tilesY; ++t) {
        const uint32_t* g = &rb.tileLights[size_t(t) * vbgl::kTileLightStride];
        uint32_t points = 0, spots = 0;
        for (uint32_t k = 0; k < g[0]; ++k) {
            LightType type = scene.lights[g[vbgl::kTileLightHeader + k]].type;
            points += type == LightType::Point, spots += type == LightType::Spot;
        }
        EXPECT_EQ(g[1], points) << "tile " << t;
        EXPECT_EQ(g[2], spots) << "tile " << t;
    }
}

}  // namespace
}  // namespace vb::test
