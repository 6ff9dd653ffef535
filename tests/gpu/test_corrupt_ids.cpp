// A corrupted visibility buffer (issue: untrusted scenes). The visibility pass
// writes IDs no CPU check saw (FrameSettings::corruptIds: instances past the
// end, triangles past their mesh, random words, the value next to the
// background); every later pass must treat what is out of range as
// background and shade the rest, without losing the device.
//
// What shows that no load left its buffer: every sample the CPU finds out of
// range (the same rule, readback.cpp) has no worklist record and no shading
// record, and a pixel with only such samples is exactly the background; the
// device then renders an uncorrupted frame byte-identical to a fresh one.
// (GPU-assisted validation could check loads directly, but the layer Debian
// ships fails to instrument these shaders: "Invalid back or cross-edge in the CFG".)
#include <set>

#include "gpu_test.h"

namespace vb::test {
namespace {

using Case = SceneCase;

class CorruptIdsTest : public GpuTest, public ::testing::WithParamInterface<Case> {};

TEST_P(CorruptIdsTest, OutOfRangeIdsAreBackgroundAndTheDeviceSurvives) {
    const Case c = GetParam();
    VB_REQUIRE_SAMPLES(c.samples);
    const Scene& scene = paperScene(c.scene);
    FrameSettings s = smallFrame(scene, c.samples, 160, 96);
    GpuScene gs(gpu(), scene);

    FrameSettings bad = s;
    bad.corruptIds = true;
    auto corrupted = makeRenderer(PipelineKind::Visibility, gpu(), gs, bad);
    corrupted->render();
    std::vector<uint32_t> raw = readRawIds(gpu(), *corrupted);
    FrameReadback r = readFrame(gpu(), *corrupted);
    std::vector<uint8_t> color = readColorRGBA8(gpu(), corrupted->color());

    // The corruption happened: valid, invalid and background samples all present.
    const uint32_t words = gs.ids().wide ? 2 : 1;
    uint64_t valid = 0, invalid = 0, background = 0;
    for (size_t i = 0; i < r.ids.size(); ++i) {
        bool bg = raw[words * i] == vbgl::kBackgroundId && (words == 1 || raw[words * i + 1] == vbgl::kBackgroundId);
        if (bg) background++;
        else if (r.ids[i].x == vbgl::kBackgroundId) invalid++;
        else valid++;
    }
    std::printf("[corrupt] %s %u spp: %llu valid, %llu out-of-range, %llu background samples\n", c.scene.c_str(),
                c.samples, (unsigned long long)valid, (unsigned long long)invalid, (unsigned long long)background);
    ASSERT_GT(valid, 0u);
    ASSERT_GT(invalid, valid / 4) << "too few corrupted samples to test";

    // Worklist: exactly the (tile, material) pairs of in-range samples.
    std::set<std::pair<uint32_t, uint32_t>> expected;
    for (uint32_t y = 0; y < r.height; ++y)
        for (uint32_t x = 0; x < r.width; ++x)
            for (uint32_t k = 0; k < r.samples; ++k)
                if (glm::uvec2 id = r.id(x, y, k); id.x != vbgl::kBackgroundId)
                    expected.insert({(y / vbgl::kTileHeight) * r.tilesX + x / vbgl::kTileWidth, scene.instances[id.x].material});
    std::multiset<std::pair<uint32_t, uint32_t>> got(r.worklist.records.begin(), r.worklist.records.end());
    EXPECT_EQ(r.worklist.recordCount, expected.size());
    EXPECT_TRUE(std::equal(got.begin(), got.end(), expected.begin(), expected.end())) << "worklist records differ";

    // Shading: one record per unique in-range ID; pixels with none are the background.
    const glm::vec3 bgLinear = scene.clearColor;
    uint64_t countMismatch = 0, notBackground = 0, emptyPixels = 0;
    for (uint32_t y = 0; y < r.height; ++y)
        for (uint32_t x = 0; x < r.width; ++x) {
            std::set<std::pair<uint32_t, uint32_t>> unique;
            for (uint32_t k = 0; k < r.samples; ++k)
                if (glm::uvec2 id = r.id(x, y, k); id.x != vbgl::kBackgroundId) unique.insert({id.x, id.y});
            countMismatch += r.shadingCounts[size_t(y) * r.width + x] != unique.size();
            if (!unique.empty()) continue;
            emptyPixels++;
            const uint8_t* p = &color[(size_t(y) * r.width + x) * 4];
            for (int ch = 0; ch < 3; ++ch) notBackground += std::abs(int(p[ch]) - int(linearToSrgb8(bgLinear[ch]))) > 1;
        }
    EXPECT_EQ(countMismatch, 0u) << "shading records differ from the in-range IDs";
    EXPECT_GT(emptyPixels, 0u);
    EXPECT_EQ(notBackground, 0u) << "a pixel of out-of-range IDs was shaded";

    // The device is healthy: a clean frame equals one from a fresh pipeline.
    auto again = makeRenderer(PipelineKind::Visibility, gpu(), gs, s);
    again->render();
    std::vector<uint8_t> a = readColorRGBA8(gpu(), again->color());
    RenderedFrame fresh = renderVisibility(scene, s);
    EXPECT_EQ(a, fresh.color) << "rendering after the corrupted frame differs";
}

INSTANTIATE_TEST_SUITE_P(Scenes, CorruptIdsTest,
                         ::testing::Values(Case{"warehouse", 1}, Case{"warehouse", 4}, Case{"spheres", 4}),
                         caseName<Case>);

}  // namespace
}  // namespace vb::test
