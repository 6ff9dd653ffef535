// The compute rasterizer (visibility/compute_raster_pass.h,
// compute_raster.comp.glsl) against the hardware rasterizer:
//  - its IDs equal the hardware's on >= 99.9% of samples on every paper
//    scene at 1 and 4 spp, in compute and hybrid mode, with frustum and
//    occlusion culling. Coverage is the hardware's (the same snapping,
//    top-left rule and sample locations). Where a sample differs (measured
//    0.002-0.02%), it is mostly where two surfaces meet within depth
//    rounding (a box standing on a shelf, a stone in the ground): the
//    compute rasterizer interpolates depth in its own float arithmetic, a
//    few ulp from the hardware's, and a tie goes to the larger ID, not the
//    later draw; the test checks that at 1 spp (the pixel centre's ray meets
//    both triangles' planes within 0.1% of each other). The rest lie on an
//    edge two triangles share or on a sub-pixel triangle's edge, where a
//    vertex the two stages place a rounding apart snaps to the next
//    subpixel: at most 0.01% of samples;
//  - it draws: most of the paper scenes' clusters go to compute;
//  - the three pipelines still agree with it (pictures);
//  - what it cannot do is refused in one line (culling off, 64-bit IDs, a
//    device without 64-bit atomics).
#include <set>

#include "gpu_test.h"
#include "raycast.h"
#include "scene/procgen.h"
#include "shared/cluster.h"

namespace vb::test {
namespace {

struct Differences {
    uint64_t samples = 0, covered = 0, differ = 0, sharedEdge = 0, otherSurface = 0, depthTie = 0;
};

// Where the pixel centre's ray meets the triangle's plane.
float planeDistance(const RayCaster& caster, const RayCaster::Ray& ray, glm::uvec2 id) {
    auto t = caster.worldTriangle(id.x, id.y);
    glm::vec3 n = glm::cross(t[1] - t[0], t[2] - t[0]);
    return glm::dot(t[0] - ray.origin, n) / glm::dot(ray.dir, n);
}

// The IDs of `raster` against the hardware's, the same culling, after `frames` frames each.
Differences compareRasters(const Scene& scene, GpuScene& gs, FrameSettings s, Raster raster, int frames,
                           vbgl::CullStats* stats = nullptr) {
    s.raster = Raster::Hardware;
    auto hw = makeRenderer(PipelineKind::Visibility, gpu(), gs, s);
    s.raster = raster;
    auto cr = makeRenderer(PipelineKind::Visibility, gpu(), gs, s);
    for (int f = 0; f < frames; ++f) hw->render(), cr->render();
    const FrameReadback a = readFrame(gpu(), *hw), b = readFrame(gpu(), *cr);
    if (stats) *stats = readBufferAs<vbgl::CullStats>(gpu(), *cr->cullStats()).at(0);
    Differences d;
    d.samples = a.ids.size();
    RayCaster caster(scene, s.time);
    for (size_t i = 0; i < a.ids.size(); ++i) {
        d.covered += a.ids[i].x != vbgl::kBackgroundId;
        if (a.ids[i] == b.ids[i]) continue;
        d.differ++;
        const bool background = a.ids[i].x == vbgl::kBackgroundId || b.ids[i].x == vbgl::kBackgroundId;
        bool edge = false;
        if (!background && a.ids[i].x == b.ids[i].x) {
            const Mesh& m = scene.meshes[scene.instances[a.ids[i].x].mesh];
            std::set<uint32_t> va;
            int shared = 0;
            for (int k = 0; k < 3; ++k) va.insert(m.indices[3 * a.ids[i].y + k]);
            for (int k = 0; k < 3; ++k) shared += va.count(m.indices[3 * b.ids[i].y + k]) ? 1 : 0;
            edge = shared >= 2;
        }
        (edge ? d.sharedEdge : d.otherSurface)++;
        if (s.samples == 1 && !background) {
            const uint32_t px = uint32_t(i) % s.width, py = uint32_t(i) / s.width;
            const RayCaster::Ray ray = RayCaster::primaryRay(s.camera, s.width, s.height, px, py);
            const float ta = planeDistance(caster, ray, a.ids[i]), tb = planeDistance(caster, ray, b.ids[i]);
            d.depthTie += std::abs(ta - tb) <= 1e-3f * std::max(ta, tb);
        }
    }
    return d;
}

class ComputeRasterTest : public GpuTest, public ::testing::WithParamInterface<SceneCase> {};

TEST_P(ComputeRasterTest, IdsEqualTheHardwareRasterizers) {
    const SceneCase c = GetParam();
    VB_REQUIRE_SAMPLES(c.samples);
    const Scene& scene = paperScene(c.scene);
    GpuScene gs(gpu(), scene);
    // Occlusion culling also with the triangle steps, whose late step hands clusters to the compute rasterizer.
    for (auto [culling, triangles] : {std::pair{Culling::Frustum, false}, {Culling::Occlusion, false}, {Culling::Occlusion, true}})
        for (Raster raster : {Raster::Compute, Raster::Hybrid}) {
            FrameSettings s = smallFrame(scene, c.samples);
            s.culling = culling;
            s.triangleCulling = triangles;
            vbgl::CullStats st{};
            const Differences d = compareRasters(scene, gs, s, raster, culling == Culling::Occlusion ? 3 : 1, &st);
            const std::string what = cullingName(culling) + (triangles ? " (triangles)" : "") + " " + rasterName(raster);
            std::printf("[compute raster] %s %u spp %s: %u of %u drawn clusters in compute (%u triangles); %llu of %llu "
                        "samples differ (%.4f%%): %llu on a shared edge, %llu where two surfaces meet (%llu depth ties)\n",
                        c.scene.c_str(), c.samples, what.c_str(), st.computeClusters, st.drawnClusters,
                        st.computeTriangles, (unsigned long long)d.differ, (unsigned long long)d.samples,
                        100.0 * double(d.differ) / double(d.samples), (unsigned long long)d.sharedEdge,
                        (unsigned long long)d.otherSurface, (unsigned long long)d.depthTie);
            EXPECT_GT(d.covered, d.samples / 4) << what;
            EXPECT_LE(double(d.differ), 0.001 * double(d.samples)) << what;
            if (c.samples == 1) {
                EXPECT_LE(double(d.differ - d.depthTie), 1e-4 * double(d.samples)) << what << ": differences away from depth ties";
            }
            if (raster == Raster::Compute) { EXPECT_GT(st.computeClusters, st.drawnClusters / 2) << what; }
            EXPECT_GT(st.computeClusters, 0u) << what;
            EXPECT_LE(st.computeClusters, st.drawnClusters) << what;
        }
}

INSTANTIATE_TEST_SUITE_P(Scenes, ComputeRasterTest,
                         ::testing::Values(SceneCase{"warehouse", 1}, SceneCase{"warehouse", 4}, SceneCase{"ecosystem", 1},
                                           SceneCase{"ecosystem", 4}, SceneCase{"spheres", 1}, SceneCase{"spheres", 4}),
                         caseName<SceneCase>);

// A grid whose quads are 2 pixels square with corners on pixel corners: a
// quad's diagonal runs through pixel centres, so at 1 spp every other
// sample on it lies exactly on the edge the quad's two triangles share, and
// the fill rule alone decides which covers it (at 4 spp, the sample
// locations on the lines). The compute rasterizer's top-left rule must give
// each such sample to the triangle the hardware gives it to.
TEST_F(GpuTest, ComputeRasterFillsSharedEdgesAsTheHardware) {
    const Scene scene = procgen::makeTriangleGrid(2.0f, 180);
    GpuScene gs(gpu(), scene);
    for (uint32_t spp : {1u, 4u}) {
        if (!gpu().info().supportsSamples(spp)) continue;
        FrameSettings s = smallFrame(scene, spp);
        s.culling = Culling::Frustum;
        vbgl::CullStats st{};
        const Differences d = compareRasters(scene, gs, s, Raster::Compute, 1, &st);
        std::printf("[compute raster] 2 px^2 grid %u spp: %u triangles in compute; %llu of %llu samples differ\n", spp,
                    st.computeTriangles, (unsigned long long)d.differ, (unsigned long long)d.samples);
        EXPECT_GT(st.computeTriangles, st.drawnTriangles * 9 / 10);  // clusters at the frame's edge may not fit
        EXPECT_GT(d.covered, d.samples / 2);
        EXPECT_EQ(d.differ, 0u) << spp << " spp";
    }
}

// The pictures: the visibility pipeline rasterizing in compute against
// the G-buffer and forward pipelines (hardware), with the bound
// (40 dB, 0.1% of pixels over 4/255): the few samples whose depth ties
// resolve otherwise (above) shade another surface, 0.03-0.04% of pixels
// over 4/255 measured, past the hardware pipelines' own 0.02% bound.
constexpr PictureBound kComputeRasterPictures{40.0, 0.001};
TEST_F(GpuTest, ComputeRasterPicturesAgreeWithTheOtherPipelines) {
    for (const char* name : {"warehouse", "ecosystem"}) {
        const Scene& scene = paperScene(name);
        GpuScene gs(gpu(), scene);
        for (uint32_t spp : {1u, 4u}) {
            if (!gpu().info().supportsSamples(spp)) continue;
            FrameSettings s = smallFrame(scene, spp);
            s.culling = Culling::Occlusion;
            PipelineImage gb = renderWith(PipelineKind::GBuffer, gs, s), fw = renderWith(PipelineKind::Forward, gs, s);
            for (Raster r : {Raster::Compute, Raster::Hybrid}) {
                s.raster = r;
                PipelineImage vis = renderWith(PipelineKind::Visibility, gs, s);
                for (const PipelineImage* other : {&gb, &fw}) {
                    ImageDifference d = compareImages(vis.image, other->image, kChannelThreshold);
                    std::printf("[pipelines] %s %u spp visibility~%s vs %s: PSNR %.2f dB, %.4f%% over %d/255\n", name, spp,
                                rasterName(r).c_str(), other == &gb ? "gbuffer" : "forward", d.psnr,
                                100.0 * d.fractionOver, kChannelThreshold);
                    EXPECT_GE(d.psnr, kComputeRasterPictures.minPsnr) << name << " " << rasterName(r);
                    EXPECT_LE(d.fractionOver, kComputeRasterPictures.maxFractionOver) << name << " " << rasterName(r);
                }
            }
        }
    }
}

TEST(ComputeRaster, WhatItCannotDoIsRefused) {
    DeviceInfo d;
    d.name = "test device";
    d.shaderInt64 = d.shaderBufferInt64Atomics = d.sampleRateShading = d.standardSampleLocations = true;
    d.subPixelPrecisionBits = 8;
    EXPECT_NO_THROW(checkRaster(d, Raster::Hybrid, Culling::Frustum, 4, true));
    EXPECT_NO_THROW(checkRaster(d, Raster::Hardware, Culling::Off, 4, false));
    auto message = [&](Raster r, Culling c, uint32_t samples, bool narrow) {
        try {
            checkRaster(d, r, c, samples, narrow);
        } catch (const Error& e) {
            EXPECT_EQ(e.exitCode, 2);
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message(Raster::Compute, Culling::Off, 1, true),
              "raster 'compute' rasterizes the clusters culling classifies: it needs --culling frustum or occlusion, not off");
    EXPECT_EQ(message(Raster::Compute, Culling::Occlusion, 1, false),
              "raster 'compute' writes a 32-bit ID and a depth with one 64-bit atomic; this scene needs 64-bit IDs or "
              "patch UVs");
    d.shaderBufferInt64Atomics = false;
    d.sampleRateShading = false;
    EXPECT_EQ(message(Raster::Hybrid, Culling::Frustum, 1, true),
              "raster 'hybrid' needs shaderBufferInt64Atomics, which device 'test device' lacks");
    EXPECT_EQ(message(Raster::Hybrid, Culling::Frustum, 4, true),
              "raster 'hybrid' needs shaderBufferInt64Atomics, sampleRateShading, which device 'test device' lacks");
    EXPECT_THROW(parseRaster("software"), Error);
}

}  // namespace
}  // namespace vb::test
