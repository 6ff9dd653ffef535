// Cluster culling (common/cluster_cull_pass.h, cluster_cull.comp.glsl):
//  - it never removes a visible triangle: every sample's ID with culling
//    equals the ID without, on every paper scene, glass, the tessellated
//    scene, the reference tests' scene files and along 30-frame camera paths
//    through the warehouse and the ecosystem (animated foliage included), at
//    1 and 4 spp;
//  - every pipeline draws from the same culled draws: each pipeline's
//    picture with culling is its picture without, to the bit;
//  - it culls: frustum and cone counts on the paper scenes, and the counts
//    add up to the draw slots;
//  - a device without the features it needs gets one error line.
#include <filesystem>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/packing.hpp>

#include "gpu_test.h"
#include "scene/load.h"

namespace vb::test {
namespace {

// Every sample's ID (and patch UV) with frustum culling against without.
uint64_t differingSamples(GpuScene& gs, FrameSettings s, vbgl::CullStats* stats = nullptr) {
    s.culling = Culling::Off;
    auto off = makeRenderer(PipelineKind::Visibility, gpu(), gs, s);
    off->render();
    const FrameReadback a = readFrame(gpu(), *off);
    EXPECT_GT(a.coveredPixels(), 0u) << "nothing in view";
    s.culling = Culling::Frustum;
    auto on = makeRenderer(PipelineKind::Visibility, gpu(), gs, s);
    on->render();
    const FrameReadback b = readFrame(gpu(), *on);
    EXPECT_EQ(a.ids.size(), b.ids.size());
    uint64_t differ = 0;
    for (size_t i = 0; i < a.ids.size(); ++i) {
        differ += a.ids[i] != b.ids[i];
        // Patch UVs where there is a patch (the background's word is a NaN).
        if (!a.patchUv.empty() && a.ids[i].x != vbgl::kBackgroundId)
            differ += glm::packHalf2x16(a.patchUv[i]) != glm::packHalf2x16(b.patchUv[i]);
    }
    if (stats) *stats = readBufferAs<vbgl::CullStats>(gpu(), *on->cullStats()).at(0);
    return differ;
}

uint64_t differingSamples(const Scene& scene, const FrameSettings& s, vbgl::CullStats* stats = nullptr) {
    GpuScene gs(gpu(), scene);
    return differingSamples(gs, s, stats);
}

class CullingTest : public GpuTest, public ::testing::WithParamInterface<SceneCase> {};

TEST_P(CullingTest, NeverRemovesAVisibleTriangle) {
    const SceneCase c = GetParam();
    VB_REQUIRE_SAMPLES(c.samples);
    if (c.scene == "tessellated" && !gpu().info().tessellation) GTEST_SKIP() << "no tessellation";
    const Scene& scene = paperScene(c.scene);
    vbgl::CullStats st{};
    EXPECT_EQ(differingSamples(scene, smallFrame(scene, c.samples), &st), 0u) << c.scene;
    // Every slot counted once, as culled by one test or drawn.
    GpuScene gs(gpu(), scene);
    EXPECT_EQ(st.clusters, gs.slotCount());
    EXPECT_EQ(st.frustumClusters + st.coneClusters + st.drawnClusters, st.clusters);
    EXPECT_EQ(st.frustumTriangles + st.coneTriangles + st.drawnTriangles, st.triangles);
    std::printf("[culling] %s %u spp: %u clusters, %u triangles; frustum culled %u (%u triangles), cone %u (%u), drawn %u (%u)\n",
                c.scene.c_str(), c.samples, st.clusters, st.triangles, st.frustumClusters, st.frustumTriangles,
                st.coneClusters, st.coneTriangles, st.drawnClusters, st.drawnTriangles);
    // The procedural scenes' materials are double-sided: no cone test there.
    if (c.scene == "warehouse" || c.scene == "ecosystem") {
        EXPECT_GT(st.frustumClusters, 0u) << c.scene;
    }
}

INSTANTIATE_TEST_SUITE_P(Scenes, CullingTest,
                         ::testing::Values(SceneCase{"warehouse", 1}, SceneCase{"warehouse", 4}, SceneCase{"ecosystem", 1},
                                           SceneCase{"ecosystem", 4}, SceneCase{"spheres", 1}, SceneCase{"spheres", 4},
                                           SceneCase{"glass", 4}, SceneCase{"tessellated", 1}),
                         caseName<SceneCase>);

// A camera path through the scene: 30 frames from the scene's camera
// turning once around and moving inside it, the foliage swaying with the
// frame's time, 1 and 4 spp alternating.
TEST_F(GpuTest, CullingAlongACameraPathKeepsEveryId) {
    constexpr int kFrames = 30;
    for (const char* name : {"warehouse", "ecosystem"}) {
        const Scene& scene = paperScene(name);
        GpuScene gs(gpu(), scene);
        for (int frame = 0; frame < kFrames; ++frame) {
            FrameSettings s = smallFrame(scene, frame % 2 ? 4 : 1, 160, 90);
            if (s.samples > 1 && !gpu().info().supportsSamples(s.samples)) s.samples = 1;
            const float t = float(frame) / float(kFrames);
            const glm::vec3 dir = s.camera.target - s.camera.position;
            const glm::mat4 turn = glm::rotate(glm::mat4(1.0f), 6.2831853f * t, glm::vec3(0, 1, 0));
            s.camera.position += 0.5f * t * dir;
            s.camera.target = s.camera.position + glm::vec3(turn * glm::vec4(dir, 0.0f));
            s.time = 0.7f * float(frame);
            EXPECT_EQ(differingSamples(gs, s), 0u) << name << " frame " << frame;
        }
    }
}

// Every pipeline draws from the one culling pass's draws: its picture is
// its own picture without culling.
TEST_F(GpuTest, CulledPicturesEqualUnculledInEveryPipeline) {
    for (const char* name : {"warehouse", "ecosystem"}) {
        const Scene& scene = paperScene(name);
        GpuScene gs(gpu(), scene);
        FrameSettings s = smallFrame(scene, 1);
        for (PipelineKind k : {PipelineKind::Visibility, PipelineKind::GBuffer, PipelineKind::Forward}) {
            s.culling = Culling::Off;
            PipelineImage off = renderWith(k, gs, s);
            s.culling = Culling::Frustum;
            PipelineImage on = renderWith(k, gs, s);
            EXPECT_TRUE(off.image.pixels == on.image.pixels) << name << " " << pipelineName(k);
        }
        s.culling = Culling::Frustum;
        expectSamePictures(gs, s, std::string(name) + " culled");
    }
}

// The scene files of the reference tests, from their own cameras, at 1
// and 4 spp: no ID changes.
TEST_F(GpuTest, CullingKeepsEveryIdOfTheSceneFiles) {
    for (const char* f : {"2CylinderEngine-glTF-Binary/2CylinderEngine.glb", "BoxTextured-glTF/BoxTextured.gltf",
                          "BoxTexcoords-glTF/boxTexcoords.gltf", "ClearCoat-glTF/ClearCoatTest.gltf",
                          "cameras/Cameras.gltf", "textureTransform/TextureTransformTest.gltf"}) {
        if (!std::filesystem::exists(assimpGltf2(f))) GTEST_SKIP() << "assimp-testmodels not installed";
        Scene scene = loadScene(assimpGltf2(f));
        for (uint32_t spp : {1u, 4u}) {
            if (!gpu().info().supportsSamples(spp)) continue;
            EXPECT_EQ(differingSamples(scene, smallFrame(scene, spp)), 0u) << f << ", " << spp << " spp";
        }
    }
}

// A scene file with single-sided materials: the cones cull, and no ID
// changes, also seen from behind and from close by.
TEST_F(GpuTest, ConesCullBackFacingClustersOfSingleSidedFiles) {
    if (!std::filesystem::exists(assimpGltf2("2CylinderEngine-glTF-Binary/2CylinderEngine.glb")))
        GTEST_SKIP() << "assimp-testmodels not installed";
    Scene scene = loadScene(assimpGltf2("2CylinderEngine-glTF-Binary/2CylinderEngine.glb"));
    FrameSettings s = smallFrame(scene, 1);
    Bounds bounds;
    for (const Instance& inst : scene.instances) {
        Bounds m = meshBounds(scene.meshes[inst.mesh]);
        if (!m.empty()) m = m.transformed(inst.transform), bounds.add(m.lo), bounds.add(m.hi);
    }
    const glm::vec3 centre = bounds.centre(), eye = s.camera.position;
    uint64_t coneCulled = 0;
    for (int view = 0; view < 3; ++view) {
        // The file's camera, then from the other side, then from close by.
        s.camera.target = centre;
        if (view == 1) s.camera.position = 2.0f * centre - eye;
        if (view == 2) s.camera.position = centre + 0.3f * (eye - centre);
        for (uint32_t spp : {1u, 4u}) {
            if (!gpu().info().supportsSamples(spp)) continue;
            s.samples = spp;
            vbgl::CullStats st{};
            EXPECT_EQ(differingSamples(scene, s, &st), 0u) << "view " << view << ", " << spp << " spp";
            coneCulled += st.coneClusters;
            std::printf("[culling] 2CylinderEngine view %d %u spp: %u clusters; frustum %u, cone %u, drawn %u\n", view,
                        spp, st.clusters, st.frustumClusters, st.coneClusters, st.drawnClusters);
        }
    }
    EXPECT_GT(coneCulled, 0u);
}

TEST(Culling, DevicesWithoutIndirectFirstInstanceAreRefused) {
    DeviceInfo d;
    d.name = "test device";
    d.multiDrawIndirect = true;
    d.drawIndirectCount = true;
    d.drawIndirectFirstInstance = false;
    EXPECT_NO_THROW(checkCulling(d, Culling::Off));
    try {
        checkCulling(d, Culling::Frustum);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  "culling 'frustum' draws clusters indirectly and needs multiDrawIndirect, drawIndirectFirstInstance "
                  "and drawIndirectCount, which device 'test device' lacks");
        EXPECT_EQ(e.exitCode, 2);
    }
    EXPECT_THROW(parseCulling("occlusionx"), Error);
}

}  // namespace
}  // namespace vb::test
