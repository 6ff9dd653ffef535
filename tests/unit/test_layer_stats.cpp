// The CPU layer count behind `visbuf scenes` for transparent surfaces:
// nested panes of known screen footprints, one hidden behind the wall, and
// the glass scene's promised depth complexity.
#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "scene/layer_stats.h"
#include "scene/procedural.h"

namespace vb {
namespace {

Mesh square(float half) {
    Mesh m;
    m.vertices = {{{-half, -half, 0}, {0, 0, 1}, {0, 1}}, {{half, -half, 0}, {0, 0, 1}, {1, 1}},
                  {{half, half, 0}, {0, 0, 1}, {1, 0}}, {{-half, half, 0}, {0, 0, 1}, {0, 0}}};
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

TEST(LayerStats, NestedPanesCountTheirFootprintsAndHiddenOnesNothing) {
    Scene s;
    s.meshes = {square(20.0f), square(1.0f)};
    Material wall, glass;
    glass.blend = true;
    s.materials = {wall, glass};
    auto at = [](float z) { return glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, z)); };
    s.instances = {{at(-5), 0, 0}, {at(0), 1, 1}, {at(1), 1, 1}, {at(2), 1, 1}, {at(-6), 1, 1}};
    s.camera = {.position = {0, 0, 5}, .target = {0, 0, 0}, .up = {0, 1, 0}, .fovYDegrees = 90.0f,
                .nearPlane = 0.1f, .farPlane = 50.0f};
    LayerStats l = transparentLayerStats(s, 100, 100);
    ASSERT_EQ(l.maxLayers(), 3u) << "the pane behind the wall must not count";
    EXPECT_EQ(l.coveredPixels, 10000u);
    // The farthest pane, 5 units away, spans NDC +-0.2: 20 x 20 pixel centres, all inside the nearer two.
    EXPECT_EQ(l.histogram[3], 400u);
    // At 4 units +-0.25 (25 x 25 pixels), at 3 units +-1/3 (33.3 pixels a side: 34 centres).
    EXPECT_EQ(l.histogram[3] + l.histogram[2], 25u * 25u);
    EXPECT_EQ(l.histogram[3] + l.histogram[2] + l.histogram[1], 34u * 34u);
    EXPECT_NEAR(l.meanLayersPerCoveredPixel(), (400.0 + 25 * 25 + 34 * 34) / 10000.0, 1e-9);
}

TEST(LayerStats, TheGlassSceneHasPixelsBehindAtLeastEightLayers) {
    Scene s = makeProceduralScene("glass");
    LayerStats l = transparentLayerStats(s, 480, 270);
    EXPECT_EQ(l.coveredPixels, 480u * 270u) << "the room encloses the camera";
    EXPECT_GE(l.maxLayers(), 8u);
    EXPECT_GT(l.histogram[0], 0u) << "some pixels see no glass";
    uint64_t eightOrMore = 0;
    for (size_t k = 8; k < l.histogram.size(); ++k) eightOrMore += l.histogram[k];
    EXPECT_GT(eightOrMore, 100u);
    std::printf("[glass] mean %.2f layers per covered pixel, max %u\n", l.meanLayersPerCoveredPixel(), l.maxLayers());
}

}  // namespace
}  // namespace vb
