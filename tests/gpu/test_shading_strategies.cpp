// Every shading strategy of the visibility pipeline shades the same records
// with the same fragments: per paper scene at 1 and 4 samples, each strategy's
// per-pixel shading-sample counts equal a CPU count of unique IDs (§3.3), its
// image matches the visibility golden (the paper strategy's, golden tolerance),
// the paper strategy's image (tight bound below) and the G-buffer's and
// forward's (the cross-pipeline bound of the strategies: PSNR >= 40 dB and at
// most 0.1% of pixels over 4/255).
//
// Strategy vs paper, measured on lavapipe: "pixel" is byte-identical (the
// same arithmetic, the same half rounding); "material-depth" differs by at
// most 3/255 on up to half the pixels of a picture (>= 54 dB): it writes each
// record's color where the paper blends onto the clear color and subtracts it
// again, and at 4 samples the resolve averages what the paper's records sum,
// so the last bit of the half-float color rounds differently.
#include "gpu_test.h"

namespace vb::test {
namespace {

constexpr PictureBound kVsPaper{50.0, 0.0};  // not one pixel over 4/255
constexpr PictureBound kCrossPipeline{40.0, 0.001};

class ShadingStrategyTest : public GpuTest, public ::testing::WithParamInterface<SceneCase> {};

TEST_P(ShadingStrategyTest, SameRecordsAndPictures) {
    const SceneCase c = GetParam();
    VB_REQUIRE_SAMPLES(c.samples);
    const Scene& scene = paperScene(c.scene);
    const std::string label = c.scene + " " + std::to_string(c.samples) + "spp";
    FrameSettings s = smallFrame(scene, c.samples);
    GpuScene gs(gpu(), scene);
    const Rgba8Image gbuffer = renderWith(PipelineKind::GBuffer, gs, s).image;
    const Rgba8Image forward = renderWith(PipelineKind::Forward, gs, s).image;
    Rgba8Image paper;
    for (ShadingStrategy strategy : allShadingStrategies()) {
        const std::string name = label + " " + shadingName(strategy);
        s.shading = strategy;
        auto r = makeRenderer(PipelineKind::Visibility, gpu(), gs, s);
        r->render();
        const FrameReadback rb = readFrame(gpu(), *r);
        const std::vector<uint32_t> expected = cpuUniqueIdCounts(rb);
        ASSERT_EQ(rb.shadingCounts.size(), expected.size());
        uint64_t fewer = 0, more = 0;
        for (size_t i = 0; i < expected.size(); ++i) fewer += rb.shadingCounts[i] < expected[i], more += rb.shadingCounts[i] > expected[i];
        EXPECT_EQ(fewer + more, 0u) << name << ": shading-sample counts differ from the CPU's in " << fewer
                                    << " pixels with fewer, " << more << " with more";
        const Rgba8Image img{s.width, s.height, readColorRGBA8(gpu(), r->color())};
        expectMatchesGolden(c.scene + "_" + std::to_string(c.samples) + "spp", img);
        if (strategy == ShadingStrategy::Paper) paper = img;
        struct Pair { const char* what; const Rgba8Image* other; PictureBound bound; };
        for (Pair p : {Pair{"paper", &paper, kVsPaper}, Pair{"gbuffer", &gbuffer, kCrossPipeline},
                       Pair{"forward", &forward, kCrossPipeline}}) {
            ImageDifference d = compareImages(img, *p.other, kChannelThreshold);
            std::printf("[strategies] %s vs %s: PSNR %.2f dB, %.4f%% over %d/255 (max %d)\n", name.c_str(), p.what,
                        d.psnr, 100.0 * d.fractionOver, kChannelThreshold, d.maxChannelDiff);
            EXPECT_GE(d.psnr, p.bound.minPsnr) << name << " vs " << p.what;
            EXPECT_LE(d.fractionOver, p.bound.maxFractionOver) << name << " vs " << p.what;
        }
    }
}

// The bins strategy's bins against a CPU recomputation from the read-back
// IDs: each of §3.3's records (a pixel's unique ID) is in the bin of its
// rank and material exactly once, the bins lie one after another in bin
// order, the scatter filled each, and each bin's dispatch covers its
// records with fewer than a row of idle groups; with a narrow dispatch
// width, so the dispatches are two-dimensional, and a frame whose right
// tiles are partial, the picture is still the paper strategy's.
TEST_P(ShadingStrategyTest, BinsHoldEveryRecordOnce) {
    const SceneCase c = GetParam();
    VB_REQUIRE_SAMPLES(c.samples);
    const Scene& scene = paperScene(c.scene);
    const std::string label = c.scene + " " + std::to_string(c.samples) + "spp";
    FrameSettings s = smallFrame(scene, c.samples, 314, 180);
    s.maxGroupsX = 5;
    GpuScene gs(gpu(), scene);
    const Rgba8Image paper = renderWith(PipelineKind::Visibility, gs, s).image;
    s.shading = ShadingStrategy::Bins;
    auto r = makeRenderer(PipelineKind::Visibility, gpu(), gs, s);
    r->render();
    const FrameReadback rb = readFrame(gpu(), *r);

    const uint32_t materials = uint32_t(scene.materials.size());
    std::vector<std::vector<uint32_t>> expected(size_t(materials) * c.samples);
    for (uint32_t y = 0; y < s.height; ++y)
        for (uint32_t x = 0; x < s.width; ++x) {
            const uint32_t tile = (y / kTileHeight) * rb.tilesX + x / kTileWidth;
            const uint32_t local = (y % kTileHeight) * kTileWidth + x % kTileWidth;
            uint32_t rank = 0;
            for (uint32_t i = 0; i < c.samples; ++i) {
                const glm::uvec2 id = rb.id(x, y, i);
                bool first = id.x != vbgl::kBackgroundId;
                for (uint32_t t = 0; t < i; ++t) first = first && recordKey(rb, x, y, t) != recordKey(rb, x, y, i);
                if (!first) continue;
                const uint32_t bin = rank++ * materials + rb.instanceMaterial[id.x];
                expected[bin].push_back((tile << vbgl::kBinTileShift) | (local << 3) | i);
            }
        }
    ASSERT_EQ(rb.bins.work.size(), expected.size()) << label;
    uint64_t offset = 0, records = 0;
    for (size_t b = 0; b < expected.size(); ++b) {
        const vbgl::BinWork& w = rb.bins.work[b];
        ASSERT_EQ(w.count, expected[b].size()) << label << ": bin " << b;
        EXPECT_EQ(w.offset, offset) << label << ": bin " << b;
        EXPECT_EQ(w.cursor, offset + w.count) << label << ": bin " << b << " not filled";
        std::vector<uint32_t> got(rb.bins.records.begin() + w.offset, rb.bins.records.begin() + w.offset + w.count);
        std::sort(got.begin(), got.end());
        std::sort(expected[b].begin(), expected[b].end());
        EXPECT_EQ(got, expected[b]) << label << ": bin " << b;
        const uint32_t groups = (w.count + vbgl::kBinGroupSize - 1) / vbgl::kBinGroupSize;
        const vbgl::DispatchArgs& d = rb.bins.dispatch[b];
        EXPECT_LE(d.x, 5u);
        EXPECT_EQ(d.z, 1u);
        EXPECT_GE(uint64_t(d.x) * d.y, groups) << label << ": bin " << b;
        EXPECT_LT(uint64_t(d.x) * d.y - groups, std::max(d.y, 1u)) << label << ": bin " << b << " idles a row";
        offset += w.count;
        records += w.count;
    }
    EXPECT_GT(records, 0u);
    const Rgba8Image img{s.width, s.height, readColorRGBA8(gpu(), r->color())};
    ImageDifference d = compareImages(img, paper, kChannelThreshold);
    EXPECT_GE(d.psnr, kVsPaper.minPsnr) << label;
    EXPECT_LE(d.fractionOver, kVsPaper.maxFractionOver) << label;
    std::printf("[bins] %s: %llu records in %zu bins, vs paper %.2f dB\n", label.c_str(),
                (unsigned long long)records, expected.size(), d.psnr);
}

// The default: pixel at 1 sample, bins above. Bins past the device's
// maxStorageBufferRange: the default falls back to the paper strategy, and
// asking for bins is one error naming the limit (before anything is allocated).
TEST_F(GpuTest, BinsPastTheStorageBufferRangeFallBackOrAreRefused) {
    const DeviceInfo& info = gpu().info();
    EXPECT_EQ(defaultShading(info, 1, 320, 180), ShadingStrategy::Pixel);
    for (uint32_t n : {2u, 4u, 8u})
        if (supports(n)) { EXPECT_EQ(defaultShading(info, n, 320, 180), ShadingStrategy::Bins) << n; }
    uint32_t samples = 0;
    for (uint32_t n : {1u, 2u, 4u, 8u})
        if (supports(n) && !binsFit(info, n, 16384, 16384)) samples = n;
    if (samples == 0) GTEST_SKIP() << "the bins of a 16384x16384 frame fit this device at every sample count";
    EXPECT_EQ(defaultShading(info, samples, 16384, 16384), samples == 1 ? ShadingStrategy::Pixel : ShadingStrategy::Paper);
    const Scene& scene = paperScene("spheres");
    GpuScene gs(gpu(), scene);
    FrameSettings s = smallFrame(scene, samples, 16384, 16384);
    s.shading = ShadingStrategy::Bins;
    try {
        makeRenderer(PipelineKind::Visibility, gpu(), gs, s);
        ADD_FAILURE() << "bins past maxStorageBufferRange were built";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("shading strategy 'bins'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("maxStorageBufferRange"), std::string::npos) << e.what();
    }
}

// The material-count sweep's scenes draw the spheres picture itself (1 is
// one material for every sphere, another picture), and each material's
// shading ran: the default strategy at 1 sample.
TEST_F(GpuTest, MaterialSweepScenesDrawTheSpheresPicture) {
    const Scene& spheres = paperScene("spheres");
    FrameSettings s = smallFrame(spheres, 1, 160, 90);
    const std::vector<uint8_t> reference = renderVisibility(spheres, s).color;
    for (const char* name : {"spheres-16m", "spheres-1024m"}) {
        Scene scene = makeProceduralScene(name);
        RenderedFrame f = renderVisibility(scene, s);
        EXPECT_EQ(f.color, reference) << name;
        uint32_t shaded = 0;
        for (uint32_t count : f.readback.worklist.tileCount) shaded += count > 0;
        EXPECT_GT(shaded, scene.materials.size() / 2) << name << ": materials with tiles";
    }
}

std::vector<SceneCase> cases() {
    std::vector<SceneCase> out;
    for (const char* scene : {"warehouse", "ecosystem", "spheres", "tessellated", "atrium", "props"})
        for (uint32_t spp : {1u, 4u}) out.push_back({scene, spp});
    return out;
}
INSTANTIATE_TEST_SUITE_P(Scenes, ShadingStrategyTest, ::testing::ValuesIn(cases()), caseName<SceneCase>);

}  // namespace
}  // namespace vb::test
