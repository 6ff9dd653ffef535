// Cluster culling (common/cluster_cull_pass.h, cluster_cull.comp.glsl),
// frustum and occlusion (two phases against the depth pyramid,
// common/depth_pyramid_pass.h):
//  - it never removes a visible triangle: every sample's ID with culling
//    equals the ID without, on every paper scene, glass, the tessellated
//    scene, the reference tests' scene files and along 30-frame camera paths
//    through the warehouse and the ecosystem (animated foliage included), at
//    1 and 4 spp; occlusion culling in every frame of a renderer (the first
//    without history, the next drawing all in view early, then what the
//    frame before saw);
//  - the history of triangle culling loses what the camera no longer sees
//    within two rounds of refresh turns, to what a new renderer keeps;
//  - the depth pyramid holds the farthest depth of the pixels each texel covers;
//  - every pipeline draws from the same culled draws: each pipeline's
//    picture with culling is its picture without, to the bit;
//  - it culls: frustum and cone counts on the paper scenes, and the counts
//    add up to the draw slots;
//  - a device without the features it needs gets one error line.
#include <algorithm>
#include <filesystem>
#include <map>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/packing.hpp>

#include "gpu_test.h"
#include "scene/load.h"
#include "scene/procgen.h"
#include "shared/cluster.h"

namespace vb::test {
namespace {

// Samples whose ID (or patch UV) differs between two frames of a scene.
uint64_t differing(const FrameReadback& a, const FrameReadback& b) {
    EXPECT_EQ(a.ids.size(), b.ids.size());
    uint64_t differ = 0;
    for (size_t i = 0; i < a.ids.size() && i < b.ids.size(); ++i) {
        differ += a.ids[i] != b.ids[i];
        // Patch UVs where there is a patch (the background's word is a NaN).
        if (!a.patchUv.empty() && a.ids[i].x != vbgl::kBackgroundId)
            differ += glm::packHalf2x16(a.patchUv[i]) != glm::packHalf2x16(b.patchUv[i]);
    }
    return differ;
}

// Frames occlusion culling renders to check every phase: the first has no
// history (its early phase draws nothing), the second draws everything the
// first found in view early, the third only what the second saw.
constexpr int kOcclusionFrames = 3;

// Every sample's ID (and patch UV) with culling `mode` against without, in
// each frame of one renderer; `stats`: the last frame's counts.
uint64_t differingSamples(GpuScene& gs, FrameSettings s, Culling mode, vbgl::CullStats* stats = nullptr) {
    s.culling = Culling::Off;
    auto off = makeRenderer(PipelineKind::Visibility, gpu(), gs, s);
    off->render();
    const FrameReadback a = readFrame(gpu(), *off);
    EXPECT_GT(a.coveredPixels(), 0u) << "nothing in view";
    s.culling = mode;
    auto on = makeRenderer(PipelineKind::Visibility, gpu(), gs, s);
    uint64_t differ = 0;
    for (int f = 0; f < (mode == Culling::Occlusion ? kOcclusionFrames : 1); ++f) {
        on->render();
        differ += differing(a, readFrame(gpu(), *on));
    }
    if (stats) *stats = readBufferAs<vbgl::CullStats>(gpu(), *on->cullStats()).at(0);
    return differ;
}

uint64_t differingSamples(const Scene& scene, const FrameSettings& s, Culling mode, vbgl::CullStats* stats = nullptr) {
    GpuScene gs(gpu(), scene);
    return differingSamples(gs, s, mode, stats);
}

class CullingTest : public GpuTest, public ::testing::WithParamInterface<SceneCase> {};

TEST_P(CullingTest, NeverRemovesAVisibleTriangle) {
    const SceneCase c = GetParam();
    VB_REQUIRE_SAMPLES(c.samples);
    if (c.scene == "tessellated" && !gpu().info().tessellation) GTEST_SKIP() << "no tessellation";
    const Scene& scene = paperScene(c.scene);
    GpuScene gs(gpu(), scene);
    uint32_t clusterDrawn = 0;  // occlusion culling's drawn triangles without the triangle steps
    for (auto [mode, triangles] : {std::pair{Culling::Frustum, false}, {Culling::Occlusion, false}, {Culling::Occlusion, true}}) {
        const std::string m = cullingName(mode) + (triangles ? " with triangle culling" : "");
        vbgl::CullStats st{};
        FrameSettings s = smallFrame(scene, c.samples);
        s.triangleCulling = triangles;
        EXPECT_EQ(differingSamples(gs, s, mode, &st), 0u) << c.scene << " " << m;
        // Every slot counted once, as culled by one test or drawn.
        EXPECT_EQ(st.clusters, gs.slotCount()) << m;
        EXPECT_EQ(st.frustumClusters + st.coneClusters + st.occlusionClusters + st.drawnClusters, st.clusters) << m;
        EXPECT_EQ(st.frustumTriangles + st.coneTriangles + st.occlusionTriangles + st.drawnTriangles + st.hiddenTriangles,
                  st.triangles) << m;
        EXPECT_LE(st.lateClusters, st.drawnClusters) << m;
        std::printf("[culling] %s %u spp %s: %u clusters, %u triangles; frustum culled %u (%u triangles), cone %u (%u), "
                    "occlusion %u (%u), drawn %u (%u; late %u), hidden triangles of drawn clusters %u\n",
                    c.scene.c_str(), c.samples, m.c_str(), st.clusters, st.triangles, st.frustumClusters,
                    st.frustumTriangles, st.coneClusters, st.coneTriangles, st.occlusionClusters, st.occlusionTriangles,
                    st.drawnClusters, st.drawnTriangles, st.lateClusters, st.hiddenTriangles);
        if (mode == Culling::Frustum) { EXPECT_EQ(st.occlusionClusters + st.lateClusters + st.hiddenTriangles, 0u); }
        if (!triangles) { EXPECT_EQ(st.hiddenTriangles, 0u) << m; }
        if (mode == Culling::Occlusion && !triangles) clusterDrawn = st.drawnTriangles;
        // The procedural scenes' materials are double-sided: no cone test there.
        if (c.scene == "warehouse" || c.scene == "ecosystem") {
            EXPECT_GT(st.frustumClusters, 0u) << c.scene;
            // The third frame's early phase drew what the second saw: the rest is hidden (the camera stands still).
            if (mode == Culling::Occlusion) { EXPECT_GT(st.occlusionClusters, st.clusters / 20) << c.scene; }
            // The triangle steps leave out hidden triangles of the clusters they draw.
            if (triangles) { EXPECT_LT(st.drawnTriangles, clusterDrawn * 9 / 10) << c.scene; }
            if (triangles) { EXPECT_GT(st.hiddenTriangles, 0u) << c.scene; }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Scenes, CullingTest,
                         ::testing::Values(SceneCase{"warehouse", 1}, SceneCase{"warehouse", 4}, SceneCase{"ecosystem", 1},
                                           SceneCase{"ecosystem", 4}, SceneCase{"spheres", 1}, SceneCase{"spheres", 4},
                                           SceneCase{"glass", 4}, SceneCase{"tessellated", 1}, SceneCase{"atrium", 1},
                                           SceneCase{"props", 4}),
                         caseName<SceneCase>);

// A camera path through the scene: 30 frames from the scene's camera
// turning once around and moving inside it, the foliage swaying with the
// frame's time, 1 and 4 spp alternating. One renderer per mode and sample
// count follows the path, so occlusion culling's early phase draws what was
// visible two frames before, from another camera.
TEST_F(GpuTest, CullingAlongACameraPathKeepsEveryId) {
    constexpr int kFrames = 30;
    for (const char* name : {"warehouse", "ecosystem"}) {
        const Scene& scene = paperScene(name);
        GpuScene gs(gpu(), scene);
        std::map<std::pair<uint32_t, int>, std::unique_ptr<Renderer>> renderers;
        uint64_t occluded = 0, late = 0, repeated = 0, hidden = 0, lateTriangles = 0;
        for (int frame = 0; frame < kFrames; ++frame) {
            FrameSettings s = smallFrame(scene, frame % 2 ? 4 : 1, 160, 90);
            if (s.samples > 1 && !gpu().info().supportsSamples(s.samples)) s.samples = 1;
            const float t = float(frame) / float(kFrames);
            const glm::vec3 dir = s.camera.target - s.camera.position;
            const glm::mat4 turn = glm::rotate(glm::mat4(1.0f), 6.2831853f * t, glm::vec3(0, 1, 0));
            s.camera.position += 0.5f * t * dir;
            s.camera.target = s.camera.position + glm::vec3(turn * glm::vec4(dir, 0.0f));
            s.time = 0.7f * float(frame);
            // Off, frustum, occlusion, and occlusion with the triangle steps.
            FrameReadback frames[4];
            for (int k = 0; k < 4; ++k) {
                const Culling mode = k == 3 ? Culling::Occlusion : Culling(k);
                auto& r = renderers[{s.samples, k}];
                if (!r) s.culling = mode, s.triangleCulling = k == 3, r = makeRenderer(PipelineKind::Visibility, gpu(), gs, s);
                r->setView(s.camera, s.time);
                r->render();
                frames[k] = readFrame(gpu(), *r);
                if (mode == Culling::Occlusion) {
                    const auto st = readBufferAs<vbgl::CullStats>(gpu(), *r->cullStats()).at(0);
                    occluded += st.occlusionClusters, late += st.lateClusters, repeated += st.redrawnClusters;
                    if (k == 3) hidden += st.hiddenTriangles, lateTriangles += st.lateTriangles;
                }
            }
            EXPECT_GT(frames[0].coveredPixels(), 0u) << name << " frame " << frame;
            EXPECT_EQ(differing(frames[0], frames[1]), 0u) << name << " frustum, frame " << frame;
            EXPECT_EQ(differing(frames[0], frames[2]), 0u) << name << " occlusion, frame " << frame;
            EXPECT_EQ(differing(frames[0], frames[3]), 0u) << name << " occlusion with triangle culling, frame " << frame;
        }
        // The path culls by occlusion and finds newly visible clusters late
        // (and repeats early ones after them: without that, a warehouse
        // sample two boxes share the depth of goes to the wrong one).
        std::printf("[culling] %s path: %llu clusters occlusion-culled, %llu drawn late, %llu repeated late\n", name,
                    (unsigned long long)occluded, (unsigned long long)late, (unsigned long long)repeated);
        std::printf("[culling] %s path with triangle culling: %llu triangles hidden in drawn clusters, %llu drawn late\n",
                    name, (unsigned long long)hidden, (unsigned long long)lateTriangles);
        EXPECT_GT(occluded, 0u) << name;
        EXPECT_GT(late, 0u) << name;
        EXPECT_GT(hidden, 0u) << name;
    }
}

// The late phase tests the triangles the early phase drew once in
// kHistoryRefreshFrames frames a slot: a triangle hidden after the camera
// moves stays drawn until its turn; after two rounds of turns (the first
// may test against an early depth without what the late phase drew) the
// history is what a renderer that only ever saw the new view keeps: both
// converge on the triangles the final depth does not hide. The camera
// steps sideways through the warehouse, so boxes seen before go behind
// others.
TEST_F(GpuTest, CullingPrunesTheHistoryByTheRefreshTurns) {
    const Scene& scene = paperScene("warehouse");
    GpuScene gs(gpu(), scene);
    FrameSettings s = smallFrame(scene, 1, 160, 90);
    s.culling = Culling::Occlusion;
    s.triangleCulling = true;
    const Camera before = s.camera;
    const glm::vec3 dir = glm::normalize(before.target - before.position);
    const glm::vec3 side = glm::normalize(glm::cross(dir, before.up));
    Camera after = before;
    after.position += 2.0f * side;
    after.target += 2.0f * side;
    auto drawn = [&](Renderer& r) { return readBufferAs<vbgl::CullStats>(gpu(), *r.cullStats()).at(0).drawnTriangles; };
    auto moved = makeRenderer(PipelineKind::Visibility, gpu(), gs, s);
    for (int frame = 0; frame < 3; ++frame) moved->render();
    moved->setView(after, s.time);
    moved->render();
    const uint32_t stale = drawn(*moved);
    for (uint32_t frame = 1; frame < 2 * vbgl::kHistoryRefreshFrames; ++frame) moved->render();
    const uint32_t pruned = drawn(*moved);
    // A new renderer draws all in view late in its first frame, early in its
    // second, which tests them all again (drawn late the frame before), so
    // its third draws what the final depth shows, as later ones do.
    s.camera = after;
    auto fresh = makeRenderer(PipelineKind::Visibility, gpu(), gs, s);
    for (int frame = 0; frame < 3; ++frame) fresh->render();
    const uint32_t third = drawn(*fresh);
    for (uint32_t frame = 3; frame < 2 + vbgl::kHistoryRefreshFrames; ++frame) fresh->render();
    std::printf("[culling] warehouse, a step aside: %u triangles drawn the frame after, %u after %u frames; a new "
                "renderer: %u in its third frame, %u in its %uth\n",
                stale, pruned, 2 * vbgl::kHistoryRefreshFrames, third, drawn(*fresh), 2 + vbgl::kHistoryRefreshFrames);
    EXPECT_GT(stale, pruned);
    EXPECT_EQ(pruned, drawn(*fresh));
    EXPECT_EQ(third, drawn(*fresh));
}

// An instance of more slots than a shader loop may walk on llvmpipe (65535
// iterations): the 0.25 px^2 triangle grid of a 1080-line frame, 2^21
// triangles in one instance. Its runs come from spans of slots
// (kClusterSpanSlots), one draw count each; walked whole, it drew nothing.
TEST_F(GpuTest, CullingDrawsAnInstanceOfManySlots) {
    const Scene scene = procgen::makeTriangleGrid(0.25f, 1080);
    GpuScene gs(gpu(), scene);
    ASSERT_GT(gs.slotCount(), 65535u);
    ASSERT_GT(gs.spanCount(), 64u);
    for (Culling mode : {Culling::Frustum, Culling::Occlusion})
        EXPECT_EQ(differingSamples(gs, smallFrame(scene, 1), mode), 0u) << cullingName(mode);
    FrameSettings s = smallFrame(scene, 1);
    s.triangleCulling = true;
    EXPECT_EQ(differingSamples(gs, s, Culling::Occlusion), 0u) << "occlusion with triangle culling";
}

// The depth pyramid, read back after a frame whose late phase drew nothing
// (the third, the camera still): level 0 is the farthest depth of each 2x2
// pixels, each next level the farthest of the 2x2 texels below it, at an
// odd frame size; at 4 spp, after the levels, every pixel's farthest sample
// (level 0 the farthest of its 2x2 pixels').
TEST_F(GpuTest, DepthPyramidHoldsTheFarthestDepthBelowEachTexel) {
    const Scene& scene = paperScene("warehouse");
    GpuScene gs(gpu(), scene);
    FrameSettings s = smallFrame(scene, 1, 157, 89);
    s.culling = Culling::Occlusion;
    s.depthReadback = true;
    auto r = makeRenderer(PipelineKind::Depth, gpu(), gs, s);
    for (int f = 0; f < kOcclusionFrames; ++f) r->render();
    ASSERT_EQ(readBufferAs<vbgl::CullStats>(gpu(), *r->cullStats()).at(0).lateClusters, 0u);
    const std::vector<float> depth = readDepth(gpu(), *r);
    const std::vector<float> pyramid = readBufferAs<float>(gpu(), *r->graph().findBuffer(res::kDepthPyramid));
    const uint32_t w0 = (s.width + 1) / 2, h0 = (s.height + 1) / 2, levels = vbgl::depthPyramidLevels(w0, h0);
    EXPECT_EQ(levels, 8u);  // 79x45 ... 1x1
    const uint32_t pixelsAt = vbgl::depthPyramidPixels(w0, h0);
    ASSERT_EQ(pixelsAt, vbgl::depthPyramidOffset(w0, h0, levels));
    ASSERT_EQ(pyramid.size(), pixelsAt);
    uint64_t wrong = 0, partial = 0;
    for (uint32_t l = 0; l < levels; ++l) {
        const uint32_t w = vbgl::depthPyramidSize(w0, l), h = vbgl::depthPyramidSize(h0, l), span = 2u << l;
        for (uint32_t y = 0; y < h; ++y)
            for (uint32_t x = 0; x < w; ++x) {
                float far = 0.0f;
                for (uint32_t py = y * span; py < std::min((y + 1) * span, s.height); ++py)
                    for (uint32_t px = x * span; px < std::min((x + 1) * span, s.width); ++px)
                        far = std::max(far, depth[size_t(py) * s.width + px]);
                wrong += pyramid[vbgl::depthPyramidOffset(w0, h0, l) + y * w + x] != far;
                partial += far < 1.0f;
            }
    }
    EXPECT_EQ(wrong, 0u);
    EXPECT_GT(partial, 0u) << "no texel is covered";

    FrameSettings ms = smallFrame(scene, 4, 157, 89);
    ms.culling = Culling::Occlusion;
    auto r4 = makeRenderer(PipelineKind::Depth, gpu(), gs, ms);
    for (int f = 0; f < kOcclusionFrames; ++f) r4->render();
    const std::vector<float> p4 = readBufferAs<float>(gpu(), *r4->graph().findBuffer(res::kDepthPyramid));
    ASSERT_EQ(p4.size(), pixelsAt + size_t(ms.width) * ms.height);
    uint64_t wrong4 = 0, covered4 = 0;
    for (uint32_t y = 0; y < h0; ++y)
        for (uint32_t x = 0; x < w0; ++x) {
            float far = 0.0f;
            for (uint32_t py = 2 * y; py < std::min(2 * y + 2, ms.height); ++py)
                for (uint32_t px = 2 * x; px < std::min(2 * x + 2, ms.width); ++px)
                    far = std::max(far, p4[pixelsAt + size_t(py) * ms.width + px]);
            wrong4 += p4[y * w0 + x] != far;
            covered4 += far < 1.0f;
        }
    EXPECT_EQ(wrong4, 0u) << "4 spp: level 0 against the pixels after the levels";
    EXPECT_GT(covered4, 0u);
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
            // Occlusion: each frame of a renderer, both phases (the G-buffer's and the prepass's) in the last;
            // with the triangle steps, forward's colour pass draws both phases' triangles from the culled indices.
            s.culling = Culling::Occlusion;
            for (bool triangles : {false, true}) {
                s.triangleCulling = triangles;
                auto r = makeRenderer(k, gpu(), gs, s);
                for (int f = 0; f < kOcclusionFrames; ++f) {
                    r->render();
                    EXPECT_TRUE(readColorRGBA8(gpu(), r->color()) == off.image.pixels)
                        << name << " " << pipelineName(k) << " occlusion" << (triangles ? " with triangle culling" : "")
                        << ", frame " << f;
                }
            }
            s.triangleCulling = false;
        }
        for (Culling mode : {Culling::Frustum, Culling::Occlusion}) {
            s.culling = mode;
            expectSamePictures(gs, s, std::string(name) + " " + cullingName(mode));
        }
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
            for (Culling mode : {Culling::Frustum, Culling::Occlusion})
                EXPECT_EQ(differingSamples(scene, smallFrame(scene, spp), mode), 0u)
                    << f << ", " << spp << " spp, " << cullingName(mode);
            FrameSettings s = smallFrame(scene, spp);
            s.triangleCulling = true;
            EXPECT_EQ(differingSamples(scene, s, Culling::Occlusion), 0u) << f << ", " << spp << " spp, triangle culling";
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
            EXPECT_EQ(differingSamples(scene, s, Culling::Frustum, &st), 0u) << "view " << view << ", " << spp << " spp";
            coneCulled += st.coneClusters;
            std::printf("[culling] 2CylinderEngine view %d %u spp: %u clusters; frustum %u, cone %u, drawn %u\n", view,
                        spp, st.clusters, st.frustumClusters, st.coneClusters, st.drawnClusters);
        }
    }
    EXPECT_GT(coneCulled, 0u);
}

// The same file mirrored about its centre: a mirrored instance's front faces
// wind clockwise (kSlotMirrored), which the triangle step's back-face test
// and the cluster step's cone follow; no ID changes.
TEST_F(GpuTest, CullingKeepsEveryIdOfMirroredSingleSidedInstances) {
    if (!std::filesystem::exists(assimpGltf2("2CylinderEngine-glTF-Binary/2CylinderEngine.glb")))
        GTEST_SKIP() << "assimp-testmodels not installed";
    Scene scene = loadScene(assimpGltf2("2CylinderEngine-glTF-Binary/2CylinderEngine.glb"));
    Bounds bounds;
    for (const Instance& inst : scene.instances) {
        Bounds m = meshBounds(scene.meshes[inst.mesh]);
        if (!m.empty()) m = m.transformed(inst.transform), bounds.add(m.lo), bounds.add(m.hi);
    }
    const glm::mat4 mirror = glm::translate(glm::mat4(1.0f), bounds.centre()) *
                             glm::scale(glm::mat4(1.0f), glm::vec3(-1.0f, 1.0f, 1.0f)) *
                             glm::translate(glm::mat4(1.0f), -bounds.centre());
    for (Instance& inst : scene.instances) inst.transform = mirror * inst.transform;
    uint64_t hidden = 0;
    for (uint32_t spp : {1u, 4u}) {
        if (!gpu().info().supportsSamples(spp)) continue;
        FrameSettings s = smallFrame(scene, spp);
        s.triangleCulling = true;
        vbgl::CullStats st{};
        EXPECT_EQ(differingSamples(scene, s, Culling::Occlusion, &st), 0u) << spp << " spp";
        hidden += st.hiddenTriangles;
    }
    EXPECT_GT(hidden, 0u);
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
    EXPECT_THROW(checkCulling(d, Culling::Occlusion), Error);
    EXPECT_EQ(defaultCulling(d), Culling::Off);  // the command line's default falls back
    d.drawIndirectFirstInstance = true;
    EXPECT_EQ(defaultCulling(d), Culling::Occlusion);
    EXPECT_THROW(parseCulling("occlusionx"), Error);
}

}  // namespace
}  // namespace vb::test
