// Patches (paper §5.1): the tessellated scene in every pipeline.
//  - The generated triangles, counted by a pipeline-statistics query, equal
//    the count the spec's ring construction fixes (scene.h patchTriangleCount).
//  - Decoding: each covered sample's (patch, UV), run through the domain
//    stage on the CPU (shared/patch.h, the height map filtered by hand as
//    fragments/patch.glsl does) at the generated vertices around the UV,
//    lands on the sample's depth.
//  - The three pipelines draw the same picture at 1 and 4 spp.
//  - An independent oracle: the patches tessellated on the CPU where the
//    spec puts the vertices, ray-cast with Embree, name each pixel centre's
//    patch and UV as the visibility buffer does.
//  - Levels the device cannot tessellate are one error line.
#include <algorithm>
#include <array>
#include <cmath>

#include <glm/gtc/packing.hpp>

#include "gpu_test.h"
#include "raycast.h"
#include "reference_renderer.h"
#include "scene/procgen.h"
#include "shared/patch.h"

namespace vb::test {
namespace {

const Scene& tessellated() { return paperScene("tessellated"); }

// Instances [begin, end) of the tessellated scene: 0 the terrain, 1-8 the
// rocks, then the spheres (a level-64 frame of the whole scene is 70 million
// triangles, of the terrain alone 7 million).
Scene someInstances(size_t begin, size_t end) {
    Scene s = tessellated();
    s.instances = std::vector<Instance>(s.instances.begin() + begin, s.instances.begin() + end);
    return s;
}

TEST_F(GpuTest, GeneratedTrianglesMatchTheSpecRingCounts) {
    if (!gpu().info().tessellation || !gpu().info().pipelineStatistics) GTEST_SKIP() << "no tessellation or statistics";
    GpuScene gs(gpu(), tessellated());
    const uint64_t patches = gs.stats().patches;
    ASSERT_EQ(patches, gs.stats().rasterizedTriangles);  // every instance of the scene is patches
    for (uint32_t level : {1u, 2u, 3u, 8u}) {
        FrameSettings s = smallFrame(tessellated(), 1, 64, 36);
        s.tessLevel = level;
        const float l = float(level);
        EXPECT_EQ(countRasterizedTriangles(gpu(), gs, s), patches * patchTriangleCount(l, l, l, l, 64)) << "level " << level;
    }
}

TEST(PatchTriangleCount, FollowsTheRings) {
    // Uniform levels: 1 triangle; a fan of 6; 9 + 3 outer-strip + 1; rings 8, 6, 4, 2.
    EXPECT_EQ(patchTriangleCount(1, 1, 1, 1, 64), 1u);
    EXPECT_EQ(patchTriangleCount(2, 2, 2, 2, 64), 6u);
    EXPECT_EQ(patchTriangleCount(3, 3, 3, 3, 64), 13u);
    EXPECT_EQ(patchTriangleCount(8, 8, 8, 8, 64), 42u + 30u + 18u + 6u);
    // Equal spacing rounds up; the maximum clamps; inner 1 under an outer 2 counts as 2.
    EXPECT_EQ(patchTriangleCount(2.2f, 2.9f, 3.0f, 3.0f, 64), 13u);
    EXPECT_EQ(patchTriangleCount(1000, 1000, 1000, 1000, 8), 96u);
    EXPECT_EQ(patchTriangleCount(2, 1, 1, 1, 64), 4u);  // 4 outer vertices around the centre
}

// The height map's R at uv, bilinear on level 0 and repeating: fragments/patch.glsl's patchHeight.
float heightAt(const Texture& t, glm::vec2 uv) {
    glm::vec2 p = uv * glm::vec2(t.width, t.height) - 0.5f;
    glm::vec2 base = glm::floor(p), f = p - base;
    auto texel = [&](int x, int y) {
        x = ((x % int(t.width)) + int(t.width)) % int(t.width);
        y = ((y % int(t.height)) + int(t.height)) % int(t.height);
        return float(t.mips[0][(size_t(y) * t.width + size_t(x)) * 4]) / 255.0f;
    };
    int x = int(base.x), y = int(base.y);
    return glm::mix(glm::mix(texel(x, y), texel(x + 1, y), f.x), glm::mix(texel(x, y + 1), texel(x + 1, y + 1), f.x), f.y);
}

// The domain point of (instance, patch) at stored weights, in world space.
glm::vec3 domainPoint(const Scene& scene, glm::uvec2 id, glm::vec2 uv) {
    const Instance& inst = scene.instances[id.x];
    const Mesh& mesh = scene.meshes[inst.mesh];
    const Material& mat = scene.materials[inst.material];
    const Vertex& a = mesh.vertices[mesh.indices[3 * id.y]];
    const Vertex& b = mesh.vertices[mesh.indices[3 * id.y + 1]];
    const Vertex& c = mesh.vertices[mesh.indices[3 * id.y + 2]];
    glm::vec3 w = vbgl::patchWeights(uv);
    vbgl::PatchPoint p = vbgl::patchBase(a.position, b.position, c.position, a.normal, b.normal, c.normal, a.uv, b.uv,
                                         c.uv, w, mat.phongShape);
    float h = mat.heightTexture >= 0 ? heightAt(scene.textures[size_t(mat.heightTexture)], p.uv) : 0.0f;
    return glm::vec3(inst.transform * glm::vec4(vbgl::patchDisplaced(p, h, mat.heightTexture >= 0 ? mat.displacement : 0.0f), 1.0f));
}

// The level of a world-space edge a-b: fragments/patch.glsl's
// patchEdgeLevel, the oracle's own copy.
float edgeLevel(const FrameConstants& fc, glm::vec3 a, glm::vec3 b) {
    if (fc.tessEdgePixels <= 0.0f) return fc.tessLevel;
    const float pixelsPerUnit = float(fc.height) / (2.0f * glm::length(fc.cameraDown));
    const float dist = std::max(glm::distance(0.5f * (a + b), fc.cameraPos), fc.nearPlane);
    return std::clamp(glm::distance(a, b) * pixelsPerUnit / (dist * fc.tessEdgePixels), 1.0f, fc.tessMaxLevel);
}

// The point of the generated triangle that holds the stored weights, in
// world space: the patch's levels as the hull stage sets them, the cell of
// generated vertices around the weights (shared/patch.h), their domain
// points, and of the cell's two cuts the triangle whose point at the weights
// projects nearest one of `targets`, screen points (the cut is the
// implementation's): the pixel's sample locations, where the visibility pass
// takes the UV. `distance` gets how far from the nearest, in pixels.
glm::vec3 generatedPoint(const Scene& scene, const FrameConstants& fc, glm::uvec2 id, glm::vec2 uv,
                         const std::vector<glm::vec2>& targets, float* distance = nullptr) {
    const Instance& inst = scene.instances[id.x];
    const Mesh& mesh = scene.meshes[inst.mesh];
    glm::vec3 c[3];
    for (int i = 0; i < 3; ++i) c[i] = glm::vec3(inst.transform * glm::vec4(mesh.vertices[mesh.indices[3 * id.y + i]].position, 1));
    const float e0 = edgeLevel(fc, c[1], c[2]), e1 = edgeLevel(fc, c[2], c[0]), e2 = edgeLevel(fc, c[0], c[1]);
    const float top = fc.tessMaxLevel;
    const glm::vec3 outer(vbgl::patchSpacedLevel(e0, top), vbgl::patchSpacedLevel(e1, top), vbgl::patchSpacedLevel(e2, top));
    const float inner = vbgl::patchSpacedLevel(std::max({e0, e1, e2}), top);
    const glm::vec3 w = vbgl::patchWeights(uv);
    const vbgl::PatchCell cell = vbgl::patchCell(w, outer, inner);
    glm::vec3 best(0);
    float bestError = 1e30f;
    for (uint32_t cut = 0; cut < (cell.corners == 4 ? 2u : 1u); ++cut) {
        const glm::uvec3 t = vbgl::patchCutTriangle(cell, w, cut);
        const glm::vec3 corner[3] = {vbgl::patchCellCorner(cell, t.x), vbgl::patchCellCorner(cell, t.y), vbgl::patchCellCorner(cell, t.z)};
        const glm::vec3 l = vbgl::patchTriangleWeights(corner[0], corner[1], corner[2], w);
        glm::vec3 p(0);
        for (int i = 0; i < 3; ++i) p += l[i] * domainPoint(scene, id, glm::vec2(corner[i]));
        const glm::vec4 clip = fc.viewProj * glm::vec4(p, 1);
        const glm::vec2 at = (glm::vec2(clip) / clip.w * 0.5f + 0.5f) * glm::vec2(fc.width, fc.height);
        float error = 1e30f;
        for (glm::vec2 t : targets) error = std::min(error, glm::dot(at - t, at - t));
        if (error < bestError) bestError = error, best = p;
    }
    if (distance) *distance = std::sqrt(bestError);
    return best;
}

// The Vulkan spec's triangle tessellation at one uniform integer level n
// with equal spacing, in barycentric weights (corner 0, 1, 2): concentric
// rings, ring k's corners at weight 2k/(3n) of the two far corners each
// (where the lines perpendicular to the outer edges through the subdivision
// points nearest a corner meet), its sides cut into n - 2k equal segments,
// the centre a point where n is even. The spec fixes these vertices but not
// which triangles fill the strip between two rings: between a ring's corner
// triangles the strip is a row of quads, and each quad's diagonal is the
// implementation's choice. `flip` picks one diagonal for every quad or the
// other; the test takes, per pixel, the triangulation that agrees better:
// the pixel lies in one quad, cut one way or the other. (Cut differently,
// the patch named is the same but near the patch's edges; the UV is not,
// where the quad is far from flat and seen at a grazing angle.)
std::vector<std::array<glm::vec3, 3>> tessellateUniform(uint32_t n, bool flip) {
    std::vector<std::array<glm::vec3, 3>> out;
    if (n == 1) return {{glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1)}};
    auto ringPoint = [&](uint32_t k, uint32_t side, uint32_t j) {  // point j of side `side` of ring k
        float w = 2.0f * float(k) / (3.0f * float(n));
        glm::vec3 c[3] = {{1 - 2 * w, w, w}, {w, 1 - 2 * w, w}, {w, w, 1 - 2 * w}};
        uint32_t m = n - 2 * k;
        return glm::mix(c[side], c[(side + 1) % 3], float(j) / float(m));
    };
    for (uint32_t k = 0; 2 * k < n; ++k) {
        const uint32_t m = n - 2 * k;
        if (m == 1) {  // the innermost triangle
            out.push_back({ringPoint(k, 0, 0), ringPoint(k, 1, 0), ringPoint(k, 2, 0)});
            break;
        }
        for (uint32_t side = 0; side < 3; ++side) {
            auto o = [&](uint32_t j) { return ringPoint(k, side, j); };
            if (m == 2) {  // a fan around the centre
                const glm::vec3 centre(1.0f / 3.0f);
                out.push_back({o(0), o(1), centre});
                out.push_back({o(1), o(2), centre});
                continue;
            }
            auto in = [&](uint32_t j) { return ringPoint(k + 1, side, j); };
            out.push_back({o(0), o(1), in(0)});
            for (uint32_t j = 1; j + 1 < m; ++j) {  // the quad o(j), o(j + 1), in(j), in(j - 1)
                if (!flip) {
                    out.push_back({o(j), o(j + 1), in(j)});
                    out.push_back({o(j), in(j), in(j - 1)});
                } else {
                    out.push_back({o(j), o(j + 1), in(j - 1)});
                    out.push_back({o(j + 1), in(j), in(j - 1)});
                }
            }
            out.push_back({o(m - 1), o(m), in(m - 2)});
        }
    }
    return out;
}

// patchCell against the spec's vertices: at uniform levels, for weights
// all over the patch, the cell's triangle holding them is a generated
// triangle of the matching triangulation: cut b-d of tessellateUniform(n,
// true) (the corner quads' usual cut, the strip quads' flip), cut a-c of
// tessellateUniform(n, false) except in the corner quads (whose a-c cut
// neither triangulation makes).
TEST(PatchCell, FindsTheGeneratedTriangleHoldingTheWeights) {
    auto same = [](glm::vec3 a, glm::vec3 b) { return glm::all(glm::lessThan(glm::abs(a - b), glm::vec3(1e-5f))); };
    uint32_t seed = 7;
    auto next = [&] { seed = seed * 1664525u + 1013904223u; return float(seed >> 8) / float(1u << 24); };
    for (uint32_t n = 1; n <= 11; ++n) {
        const std::vector<std::array<glm::vec3, 3>> patterns[2] = {tessellateUniform(n, false), tessellateUniform(n, true)};
        auto isRingCorner = [&](glm::vec3 p) {
            for (uint32_t k = 0; 2 * k < n; ++k) {
                const float c = 2.0f * float(k) / (3.0f * float(n));
                for (int i = 0; i < 3; ++i) {
                    glm::vec3 corner(c);
                    corner[i] = 1 - 2 * c;
                    if (same(p, corner)) return true;
                }
            }
            return false;
        };
        uint64_t wrong = 0, corners = 0;
        for (int i = 0; i < 4000; ++i) {
            float u = next(), v = next();
            if (u + v > 1) u = 1 - u, v = 1 - v;
            const glm::vec3 w(u, v, 1 - u - v);
            const float l = float(n);
            const vbgl::PatchCell cell = vbgl::patchCell(w, glm::vec3(l), l);
            const bool cornerQuad = cell.corners == 4 && isRingCorner(cell.b);
            corners += cornerQuad;
            for (uint32_t cut = 0; cut < 2; ++cut) {
                if (cut == 0 && cornerQuad) continue;
                const glm::uvec3 t = vbgl::patchCutTriangle(cell, w, cut);
                const std::array<glm::vec3, 3> tri = {vbgl::patchCellCorner(cell, t.x), vbgl::patchCellCorner(cell, t.y),
                                                      vbgl::patchCellCorner(cell, t.z)};
                const glm::vec3 inside = vbgl::patchTriangleWeights(tri[0], tri[1], tri[2], w);
                bool generated = false;
                for (const auto& p : patterns[cut]) {
                    int matched = 0;
                    for (const glm::vec3& a : tri)
                        for (const glm::vec3& b : p) matched += same(a, b);
                    generated = generated || matched == 3;
                }
                wrong += !generated || !glm::all(glm::greaterThanEqual(inside, glm::vec3(-1e-5f)));
            }
        }
        EXPECT_EQ(wrong, 0u) << "level " << n;
        if (n >= 3) {
            EXPECT_GT(corners, 0u) << "level " << n;
        }
    }
}

// The weights' generated triangles of one patch instance, as a mesh, and per
// generated triangle its patch and its corners' weights.
struct OracleMesh {
    Mesh mesh;
    std::vector<uint32_t> patch;
    std::vector<std::array<glm::vec3, 3>> weights;
};

OracleMesh tessellatedMesh(const Scene& scene, const Instance& inst, const std::vector<std::array<glm::vec3, 3>>& pattern) {
    const Mesh& src = scene.meshes[inst.mesh];
    const Material& mat = scene.materials[inst.material];
    OracleMesh o;
    o.mesh.name = src.name + " tessellated";
    for (uint32_t p = 0; p < src.triangleCount(); ++p) {
        const Vertex& a = src.vertices[src.indices[3 * p]];
        const Vertex& b = src.vertices[src.indices[3 * p + 1]];
        const Vertex& c = src.vertices[src.indices[3 * p + 2]];
        for (const auto& tri : pattern) {
            for (const glm::vec3& w : tri) {
                vbgl::PatchPoint q = vbgl::patchBase(a.position, b.position, c.position, a.normal, b.normal, c.normal,
                                                     a.uv, b.uv, c.uv, w, mat.phongShape);
                float h = mat.heightTexture >= 0 ? heightAt(scene.textures[size_t(mat.heightTexture)], q.uv) : 0.0f;
                glm::vec3 pos = vbgl::patchDisplaced(q, h, mat.heightTexture >= 0 ? mat.displacement : 0.0f);
                o.mesh.indices.push_back(uint32_t(o.mesh.vertices.size()));
                o.mesh.vertices.push_back({pos, q.normal, q.uv});
            }
            o.patch.push_back(p);
            o.weights.push_back(tri);
        }
    }
    return o;
}

class PatchOracleTest : public GpuTest, public ::testing::WithParamInterface<uint32_t> {};

// Patch IDs agree on >= 99.5% of the pixels both cover; the UVs within 1e-3
// where the patches agree.
TEST_P(PatchOracleTest, PatchesAndUvsMatchEmbree) {
    if (!gpu().info().tessellation) GTEST_SKIP() << "no tessellation";
    const uint32_t level = GetParam();
    const Scene& scene = tessellated();
    FrameSettings s = smallFrame(scene, 1);
    s.tessLevel = level;
    RenderedFrame f = renderVisibility(scene, s);

    struct Cut {
        std::vector<OracleMesh> meshes;
        std::vector<RayHit> hits;
    };
    Cut cuts[2];
    for (bool flip : {false, true}) {
        const auto pattern = tessellateUniform(level, flip);
        ASSERT_EQ(pattern.size(), patchTriangleCount(float(level), float(level), float(level), float(level), 64));
        Scene cpu = scene;
        cpu.meshes.clear();
        for (Instance& inst : cpu.instances) {
            cuts[flip].meshes.push_back(tessellatedMesh(scene, inst, pattern));
            cpu.meshes.push_back(cuts[flip].meshes.back().mesh);
            inst.mesh = uint32_t(cpu.meshes.size() - 1);
        }
        cuts[flip].hits = RayCaster(cpu, 0.0f).castPrimary(s.camera, s.width, s.height);
    }
    uint64_t both = 0, samePatch = 0, uvWithin = 0, coverDiffers = 0;
    double worstUv = 0;
    for (size_t i = 0; i < cuts[0].hits.size(); ++i) {
        glm::uvec2 id = f.readback.ids[i];
        const bool gpuHit = id.x != vbgl::kBackgroundId;
        if (cuts[0].hits[i].hit() != gpuHit) coverDiffers++;
        if (!cuts[0].hits[i].hit() || !gpuHit) continue;
        both++;
        // Of the two cuts, the one naming the same patch with the nearer UV.
        double err = 1e30;
        for (const Cut& c : cuts) {
            const RayHit& e = c.hits[i];
            if (!e.hit() || id.x != e.instance || id.y != c.meshes[e.instance].patch[e.triangle]) continue;
            const auto& w = c.meshes[e.instance].weights[e.triangle];
            glm::vec3 uvw = (1 - e.u - e.v) * w[0] + e.u * w[1] + e.v * w[2];
            glm::vec2 gpuUv = f.readback.patchUv[i];
            err = std::min(err, double(std::max(std::abs(gpuUv.x - uvw.x), std::abs(gpuUv.y - uvw.y))));
        }
        if (err == 1e30) continue;
        samePatch++;
        uvWithin += err <= 1e-3;
        worstUv = std::max(worstUv, err);
    }
    const auto& hits = cuts[0].hits;
    ASSERT_GT(both, hits.size() / 2);
    double agree = double(samePatch) / double(both), uvShare = double(uvWithin) / double(samePatch);
    std::printf("[patch oracle] level %u: patch agrees on %.3f%% of %llu pixels both cover (coverage differs on %llu); "
                "UV within 1e-3 on %.3f%% of those (worst %.2e)\n",
                level, 100.0 * agree, (unsigned long long)both, (unsigned long long)coverDiffers, 100.0 * uvShare, worstUv);
    EXPECT_GE(agree, 0.995);
    EXPECT_GE(uvShare, 0.995);
    EXPECT_LE(coverDiffers, hits.size() / 200);
}

INSTANTIATE_TEST_SUITE_P(Levels, PatchOracleTest, ::testing::Values(1u, 2u, 7u),
                         [](const auto& info) { return "level" + std::to_string(info.param); });

struct DecodeCase {
    const char* name;
    size_t begin, end;  // instances of the tessellated scene (0, 0: all)
    uint32_t level;
    float edgePixels;
    double minFraction;  // of covered samples within 1e-4
    bool closeUp;        // the camera 5 units from the first instance
};

class PatchDecodeTest : public GpuTest, public ::testing::WithParamInterface<DecodeCase> {};

// 1e-4 of the depth range [0, 1], for >= 99.5% of covered samples. The
// depth is the generated triangle's, so the point recomputed from (patch,
// UV) is the generated triangle's (generatedPoint), as the deferred pass
// recomputes it. (The surface's own point at the UV parts from the depth by
// the triangle's chord error: at level 1, where a generated triangle is the
// whole patch, 92.8% of samples within 1e-4, the worst 2.7e-4.)
TEST_P(PatchDecodeTest, DomainPointsLandOnTheDepth) {
    const DecodeCase c = GetParam();
    if (!gpu().info().tessellation) GTEST_SKIP() << "no tessellation";
    Scene scene = c.end ? someInstances(c.begin, c.end) : tessellated();
    FrameSettings s = smallFrame(scene, 1);
    if (c.closeUp) {
        glm::vec3 at(scene.instances[0].transform[3]);
        s.camera.target = at;
        s.camera.position = at + glm::vec3(0.0f, 2.0f, 5.0f);
    }
    s.tessLevel = c.level;
    s.tessEdgePixels = c.edgePixels;
    s.depthReadback = true;
    RenderedFrame f = renderVisibility(scene, s);
    std::vector<float> depth = readDepth(gpu(), *f.pipeline);
    const FrameConstants fc = f.scene->frameConstants(s);
    uint64_t covered = 0, within = 0;
    double worst = 0;
    for (uint32_t y = 0; y < s.height; ++y)
        for (uint32_t x = 0; x < s.width; ++x) {
            size_t i = size_t(y) * s.width + x;
            glm::uvec2 id = f.readback.ids[i];
            if (id.x == vbgl::kBackgroundId) continue;
            const glm::vec2 centre(float(x) + 0.5f, float(y) + 0.5f);
            glm::vec4 clip = fc.viewProj * glm::vec4(generatedPoint(scene, fc, id, f.readback.patchUv[i], {centre}), 1.0f);
            double err = std::abs(double(clip.z / clip.w) - double(depth[i]));
            covered++;
            within += err <= 1e-4;
            worst = std::max(worst, err);
        }
    ASSERT_GT(covered, uint64_t(s.width) * s.height / 20);
    double fraction = double(within) / double(covered);
    std::printf("[patch decode] %s: %.3f%% of %llu covered samples within 1e-4 of their depth (worst %.2e)\n", c.name,
                100.0 * fraction, (unsigned long long)covered, worst);
    EXPECT_GE(fraction, c.minFraction) << c.name;
}

INSTANTIATE_TEST_SUITE_P(Levels, PatchDecodeTest,
                         ::testing::Values(DecodeCase{"level1", 0, 0, 1, 0, 0.995, false},
                                           DecodeCase{"level7", 0, 0, 7, 0, 0.995, false},
                                           // One rock close up: 80 patches of 6144 triangles.
                                           DecodeCase{"level64", 1, 2, 64, 0, 0.995, true},
                                           DecodeCase{"adaptive4px", 0, 0, 8, 4.0f, 0.995, false}),
                         [](const auto& info) { return std::string(info.param.name); });

// At 4 spp the visibility pass stores the UV of the fragment's first covered
// sample (visibility_pass.frag.glsl), not the pixel centre's, which a
// generated triangle smaller than the pixel extrapolates. Each covered
// sample's generated point at its stored UV then lands on one of its pixel's
// standard sample locations, within 1/64 px for >= 99.5% of covered samples
// (the UV's half-float rounding moves it along the triangle). Measured at
// 320x180, level 8: 99.97%. (The pixel centre's UV stored instead: 37.9%.)
TEST_F(GpuTest, PatchUvsLieOnACoveredSample4spp) {
    if (!gpu().info().tessellation) GTEST_SKIP() << "no tessellation";
    if (!gpu().info().standardSampleLocations) GTEST_SKIP() << "sample locations not the standard ones";
    VB_REQUIRE_SAMPLES(4);
    const Scene& scene = tessellated();
    FrameSettings s = smallFrame(scene, 4);
    RenderedFrame f = renderVisibility(scene, s);
    const FrameConstants fc = f.scene->frameConstants(s);
    const auto locations = ref::standardSampleLocations(4);
    uint64_t covered = 0, within = 0;
    float worst = 0;
    for (uint32_t y = 0; y < s.height; ++y)
        for (uint32_t x = 0; x < s.width; ++x) {
            std::vector<glm::vec2> targets;
            for (glm::dvec2 l : locations) targets.push_back(glm::vec2(x, y) + glm::vec2(l));
            for (uint32_t k = 0; k < 4; ++k) {
                const size_t i = (size_t(y) * s.width + x) * 4 + k;
                if (f.readback.ids[i].x == vbgl::kBackgroundId) continue;
                float d = 0;
                generatedPoint(scene, fc, f.readback.ids[i], f.readback.patchUv[i], targets, &d);
                covered++;
                within += d <= 1.0f / 64.0f;
                worst = std::max(worst, d);
            }
        }
    ASSERT_GT(covered, uint64_t(s.width) * s.height);
    const double fraction = double(within) / double(covered);
    std::printf("[patch samples] 4 spp: %.3f%% of %llu covered samples' UVs within 1/64 px of a sample location (worst %.3f px)\n",
                100.0 * fraction, (unsigned long long)covered, worst);
    EXPECT_GE(fraction, 0.995);
}

// The visibility pipeline shades the generated triangle it finds again
// around the stored UV (shade_record.glsl), as the raster pipelines shade
// it. Measured at 320x180, level 8: 1 spp PSNR 55.6/61.9 dB (G-buffer/
// forward), 0.033%/0.031% of pixels over 4/255; 4 spp 50.2/51.2 dB,
// 0.073%/0.076%; G-buffer and forward agree on all but 0.002%. Held to the
// issue's 0.1%. (With the pixel centre's UV stored instead of the first
// covered sample's, 4 spp measured 0.54%: the centre's UV of a generated
// triangle smaller than a pixel, seen at a grazing angle, lies far outside
// it, measured past 10 times the patch, where the cell around it holds other
// triangles.)
constexpr PictureBound kTessellated1spp{50.0, 0.001};
constexpr PictureBound kTessellated4spp{45.0, 0.001};

TEST_F(GpuTest, TessellatedPipelinesAgree) {
    if (!gpu().info().tessellation) GTEST_SKIP() << "no tessellation";
    expectSamePictures(tessellated(), 1, "tessellated 1spp", nullptr, kTessellated1spp);
}

TEST_F(GpuTest, TessellatedPipelinesAgree4spp) {
    if (!gpu().info().tessellation) GTEST_SKIP() << "no tessellation";
    VB_REQUIRE_SAMPLES(4);
    expectSamePictures(tessellated(), 4, "tessellated 4spp", nullptr, kTessellated4spp);
}

// The grazing checkerboard (gpu_test.h) as displaced patches: a 16 x 16 grid
// of them, bumps of a quarter unit on a 4-unit wavelength. The visibility
// pipeline's texture LOD comes from the neighbouring pixels' rays on the
// generated triangle it finds again, the raster pipelines' from the
// generated triangles' 2x2-quad derivatives. Measured at 320x180, level 16:
// 1 spp PSNR 56.4/55.8 dB (G-buffer/forward), no pixel over 4/255; 4 spp
// the same. Held to 0.1%, the plain path's bound.
constexpr PictureBound kDisplacedChecker{50.0, 0.001};

Scene displacedCheckerboard() {
    Scene scene = grazingCheckerboard();
    const Mesh plane = scene.meshes[0];  // corners 0..3, uv 0..100
    Mesh grid;
    grid.name = "displaced checkerboard";
    const int n = 16;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            float u = float(i) / n, v = float(j) / n;
            glm::vec3 p = glm::mix(glm::mix(plane.vertices[0].position, plane.vertices[1].position, u),
                                   glm::mix(plane.vertices[3].position, plane.vertices[2].position, u), v);
            grid.vertices.push_back({p, {0, 1, 0}, {100.0f * u, 100.0f * v}});
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            uint32_t a = uint32_t(j * (n + 1) + i), b = a + 1, c = a + uint32_t(n + 1), d = c + 1;
            grid.indices.insert(grid.indices.end(), {a, d, b, a, c, d});
        }
    scene.meshes[0] = grid;
    Texture height = procgen::heightTexture("bumps", 1, 1, 5);
    scene.textures.push_back(height);
    Material& m = scene.materials[0];
    m.patches = true;
    m.heightTexture = int32_t(scene.textures.size() - 1);
    m.displacement = 0.25f;
    return scene;
}

TEST_F(GpuTest, DisplacedCheckerboardLodMatchesHardwareDerivatives) {
    if (!gpu().info().tessellation) GTEST_SKIP() << "no tessellation";
    Scene scene = displacedCheckerboard();
    FrameSettings s = smallFrame(scene, 1);
    s.tessLevel = 16;
    expectSamePictures(scene, s, "displaced checkerboard 1spp", kDisplacedChecker);
    if (!supports(4)) return;
    s.samples = 4;
    expectSamePictures(scene, s, "displaced checkerboard 4spp", kDisplacedChecker);
}

// Single-sided patch materials cull the generated triangles that face away,
// as their patches would: the tessellator's winding follows the patch's
// (Vulkan's upper-left domain origin reverses OpenGL's sense of cw/ccw).
// The scene seen from outside and above draws the same pixels either way.
TEST_F(GpuTest, SingleSidedPatchesKeepTheirFrontFaces) {
    if (!gpu().info().tessellation) GTEST_SKIP() << "no tessellation";
    Scene oneSided = tessellated();
    for (Material& m : oneSided.materials) m.doubleSided = false;
    FrameSettings s = smallFrame(tessellated(), 1);
    RenderedFrame both = renderVisibility(tessellated(), s), front = renderVisibility(oneSided, s);
    uint64_t same = 0, covered = 0;
    for (size_t i = 0; i < both.readback.ids.size(); ++i) {
        covered += both.readback.ids[i].x != vbgl::kBackgroundId;
        same += both.readback.ids[i] == front.readback.ids[i] && both.readback.ids[i].x != vbgl::kBackgroundId;
    }
    EXPECT_GT(covered, both.readback.ids.size() / 2);
    EXPECT_GE(double(same), 0.999 * double(covered)) << same << " of " << covered;
}

TEST_F(GpuTest, TessellationLevelsTheDeviceLacksAreRefused) {
    if (!gpu().info().tessellation) GTEST_SKIP() << "no tessellation";
    GpuScene gs(gpu(), tessellated());
    FrameSettings s = smallFrame(tessellated(), 1, 32, 18);
    s.tessLevel = gpu().info().maxTessellationLevel + 1;
    try {
        makeRenderer(PipelineKind::Visibility, gpu(), gs, s);
        FAIL() << "level above the maximum accepted";
    } catch (const Error& e) {
        EXPECT_EQ(e.exitCode, 2);
        EXPECT_NE(std::string(e.what()).find("maxTessellationGenerationLevel"), std::string::npos) << e.what();
    }
    s.tessLevel = 0;
    EXPECT_THROW(makeRenderer(PipelineKind::Forward, gpu(), gs, s), Error);
}

}  // namespace
}  // namespace vb::test
