// Patches (paper §5.1): the tessellated scene in every pipeline.
//  - The generated triangles, counted by a pipeline-statistics query, equal
//    the count the spec's ring construction fixes (scene.h patchTriangleCount).
//  - Decoding: each covered sample's (patch, UV), run through the domain
//    stage on the CPU (shared/patch.h, the height map filtered by hand as
//    fragments/patch.glsl does), lands on the sample's depth.
//  - The three pipelines draw the same picture at 1 and 4 spp.
//  - Levels the device cannot tessellate are one error line.
#include <algorithm>
#include <cmath>

#include <glm/gtc/packing.hpp>

#include "gpu_test.h"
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
// domain point at the UV is the patch's surface; the depth is the generated
// triangle's: they part by the triangle's chord error, which the finer
// levels shrink. At level 1 a generated triangle is the whole patch, flat
// through its three displaced corners: measured 92.8% within 1e-4, the
// worst 2.7e-4, so level 1 is held to 90% (paper §5.1's design, not the
// decoding: at level 7 every sample is within 2.5e-5).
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
            glm::vec4 clip = fc.viewProj * glm::vec4(domainPoint(scene, id, f.readback.patchUv[i]), 1.0f);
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
                         ::testing::Values(DecodeCase{"level1", 0, 0, 1, 0, 0.90, false},
                                           DecodeCase{"level7", 0, 0, 7, 0, 0.995, false},
                                           // One rock close up: 80 patches of 6144 triangles.
                                           DecodeCase{"level64", 1, 2, 64, 0, 0.995, true},
                                           DecodeCase{"adaptive4px", 0, 0, 8, 4.0f, 0.995, false}),
                         [](const auto& info) { return std::string(info.param.name); });

// The chord error again: the raster pipelines shade the generated triangles'
// points, the visibility pipeline the surface's at the UV (moved along its
// tangent plane onto the pixel centre's ray). Measured at 320x180, level 8:
// 1 spp PSNR 52.2/53.7 dB (G-buffer/forward), 0.32%/0.30% of pixels over
// 4/255; 4 spp 42.6/40.7 dB, 1.37%/1.87%, on patch edges and silhouettes
// (at 4 spp forward shades each generated triangle in a pixel, the other two
// each patch: G-buffer and forward differ by 1.28% themselves).
constexpr PictureBound kTessellated1spp{50.0, 0.004};
constexpr PictureBound kTessellated4spp{40.0, 0.025};

TEST_F(GpuTest, TessellatedPipelinesAgree) {
    if (!gpu().info().tessellation) GTEST_SKIP() << "no tessellation";
    expectSamePictures(tessellated(), 1, "tessellated 1spp", nullptr, kTessellated1spp);
}

TEST_F(GpuTest, TessellatedPipelinesAgree4spp) {
    if (!gpu().info().tessellation) GTEST_SKIP() << "no tessellation";
    VB_REQUIRE_SAMPLES(4);
    expectSamePictures(tessellated(), 4, "tessellated 4spp", nullptr, kTessellated4spp);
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
