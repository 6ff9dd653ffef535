// The worklist read back equals a CPU recomputation from the read-back
// visibility buffer (paper §3.2), and the per-pixel shading-sample counts of
// the shading pass equal a CPU count of unique IDs (§3.3).
#include <set>

#include "gpu_test.h"

namespace vb::test {
namespace {

using Case = SceneCase;

class WorklistTest : public GpuTest, public ::testing::WithParamInterface<Case> {};

TEST_P(WorklistTest, MatchesCpuRecomputation) {
    const Case c = GetParam();
    VB_REQUIRE_SAMPLES(c.samples);
    const Scene& scene = paperScene(c.scene);
    RenderedFrame f = renderVisibility(scene, smallFrame(scene, c.samples));
    const FrameReadback& r = f.readback;
    const uint32_t materials = uint32_t(scene.materials.size());

    // Every raw word names a triangle of the scene or is the background. The
    // raw words, not r.ids: readFrame already maps out-of-range IDs to
    // background. Decoded here by the layout's definition (id_layout.h).
    const IdLayout& layout = f.scene->ids();
    const std::vector<uint32_t> raw = readRawIds(gpu(), *f.pipeline);
    const size_t words = layout.wide ? 2 : 1, count = size_t(r.width) * r.height * r.samples;
    ASSERT_EQ(raw.size(), count * words);
    for (size_t i = 0; i < count; ++i) {
        uint64_t instance, triangle;
        if (layout.wide) {
            if (raw[2 * i] == vbgl::kBackgroundId && raw[2 * i + 1] == vbgl::kBackgroundId) continue;
            instance = raw[2 * i], triangle = raw[2 * i + 1];
        } else {
            if (raw[i] == vbgl::kBackgroundId) continue;
            instance = raw[i] >> layout.triangleBits, triangle = raw[i] & ((1ull << layout.triangleBits) - 1);
        }
        ASSERT_LT(instance, scene.instances.size()) << "sample " << i << " raw " << raw[words * i];
        ASSERT_LT(triangle, scene.meshes[scene.instances[instance].mesh].triangleCount()) << "sample " << i;
        ASSERT_EQ(r.ids[i], glm::uvec2(uint32_t(instance), uint32_t(triangle))) << "sample " << i;
    }

    // CPU: the set of (tile, material) with at least one sample.
    std::set<std::pair<uint32_t, uint32_t>> expected;
    for (uint32_t y = 0; y < r.height; ++y)
        for (uint32_t x = 0; x < r.width; ++x)
            for (uint32_t s = 0; s < r.samples; ++s) {
                glm::uvec2 id = r.id(x, y, s);
                if (id.x == vbgl::kBackgroundId) continue;
                uint32_t tile = (y / vbgl::kTileHeight) * r.tilesX + x / vbgl::kTileWidth;
                expected.insert({tile, scene.instances[id.x].material});
            }
    ASSERT_FALSE(expected.empty());

    const WorklistReadback& w = r.worklist;
    ASSERT_EQ(w.recordCount, expected.size());
    std::multiset<std::pair<uint32_t, uint32_t>> got(w.records.begin(), w.records.end());
    EXPECT_EQ(got.size(), expected.size());
    EXPECT_TRUE(std::equal(got.begin(), got.end(), expected.begin(), expected.end())) << "records differ";

    // Sorted list: per material, offset = exclusive prefix sum, its tiles exactly, dispatch = count.
    uint32_t offset = 0;
    EXPECT_TRUE(w.dispatchZOk);
    const uint32_t maxX = gpu().info().maxComputeWorkGroupCountX;
    for (uint32_t m = 0; m < materials; ++m) {
        std::set<uint32_t> tiles;
        for (auto& [t, mm] : expected)
            if (mm == m) tiles.insert(t);
        EXPECT_EQ(w.tileCount[m], tiles.size()) << "material " << m;
        EXPECT_EQ(w.tileOffset[m], offset) << "material " << m;
        // One workgroup per tile, two-dimensional past the device's X limit.
        const uint64_t rows = (tiles.size() + maxX - 1) / maxX;
        EXPECT_EQ(w.dispatchY[m], rows) << "material " << m;
        EXPECT_EQ(w.dispatchX[m], rows ? (tiles.size() + rows - 1) / rows : 0) << "material " << m;
        ASSERT_LE(uint64_t(offset) + w.tileCount[m], w.tileList.size()) << "material " << m;
        std::multiset<uint32_t> listed(w.tileList.begin() + offset, w.tileList.begin() + offset + w.tileCount[m]);
        EXPECT_TRUE(std::equal(listed.begin(), listed.end(), tiles.begin(), tiles.end())) << "material " << m;
        offset += w.tileCount[m];
    }
    EXPECT_EQ(offset, w.recordCount);
}

TEST_P(WorklistTest, ShadingSamplesMatchUniqueIds) {
    const Case c = GetParam();
    VB_REQUIRE_SAMPLES(c.samples);
    const Scene& scene = paperScene(c.scene);
    RenderedFrame f = renderVisibility(scene, smallFrame(scene, c.samples));
    const FrameReadback& r = f.readback;
    ASSERT_EQ(r.shadingCounts.size(), size_t(r.width) * r.height);
    const std::vector<uint32_t> expected = cpuUniqueIdCounts(r);
    uint64_t mismatches = 0, total = 0, multi = 0;
    for (size_t i = 0; i < expected.size(); ++i) {
        mismatches += r.shadingCounts[i] != expected[i];
        total += expected[i];
        multi += expected[i] > 1;
    }
    EXPECT_EQ(mismatches, 0u);
    EXPECT_GT(total, 0u);
    if (c.samples > 1) {
        EXPECT_GT(multi, 0u) << "no pixel with more than one shading sample at " << c.samples << " spp";
    }
}

INSTANTIATE_TEST_SUITE_P(Scenes, WorklistTest,
                         ::testing::ValuesIn(paperSceneCases()),
                         caseName<Case>);

}  // namespace
}  // namespace vb::test

namespace vb::test {
namespace {

// A material covering more tiles than one dispatch dimension holds is shaded
// with a two-dimensional indirect dispatch: same image as a 1D one.
TEST_F(GpuTest, TwoDimensionalShadingDispatchMatches) {
    const Scene& scene = paperScene("warehouse");
    FrameSettings s = smallFrame(scene, 1);
    RenderedFrame wide = renderVisibility(scene, s);
    s.maxGroupsX = 7;
    RenderedFrame folded = renderVisibility(scene, s);
    bool folds = false;
    for (size_t m = 0; m < folded.readback.worklist.dispatchY.size(); ++m) {
        EXPECT_LE(folded.readback.worklist.dispatchX[m], 7u);
        folds |= folded.readback.worklist.dispatchY[m] > 1;
    }
    EXPECT_TRUE(folds) << "no material needed a second row";
    EXPECT_EQ(wide.color, folded.color);
    EXPECT_EQ(wide.readback.shadingCounts, folded.readback.shadingCounts);
}

}  // namespace
}  // namespace vb::test
