// Golden images of the paper's scenes and of a few glTF files no one here
// wrote (Debian's assimp-testmodels) at 1 and 4 samples per pixel, and
// determinism (two renders are byte-identical). The visibility pipeline's
// goldens are named <scene>_<n>spp.png; the G-buffer and forward pipelines
// have their own for the paper scenes (gbuffer_..., forward_...), so a change
// that moved all three pipelines alike still shows.
//
// Tolerance: expectMatchesGolden (gpu_test.h). Regenerate with
// VISBUF_UPDATE_GOLDEN=1 after an intended change, and look at the images
// before committing them. The visibility goldens are of the paper's shading
// strategy; test_shading_strategies.cpp holds every strategy to them.
#include <cstdlib>
#include <filesystem>

#include "core/image_io.h"
#include "gpu_test.h"
#include "scene/load.h"

namespace vb::test {
namespace {

struct Case {
    std::string scene;  // golden image name; a procedural scene unless `file` is set
    uint32_t samples;
    std::string file = {};  // under /usr/share/assimp/models/glTF2
    PipelineKind pipeline = PipelineKind::Visibility;
    // Golden file stem and test name: the visibility pipeline's unprefixed.
    std::string name() const {
        std::string prefix = pipeline == PipelineKind::Visibility ? "" : pipelineName(pipeline) + "_";
        return prefix + scene + "_" + std::to_string(samples) + "spp";
    }
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.name(); }

std::vector<uint8_t> render(const Scene& scene, const FrameSettings& s, PipelineKind kind) {
    if (kind == PipelineKind::Visibility) return renderVisibility(scene, s).color;
    GpuScene gs(gpu(), scene);
    return renderWith(kind, gs, s).image.pixels;
}

class GoldenTest : public GpuTest, public ::testing::WithParamInterface<Case> {};

TEST_P(GoldenTest, MatchesGoldenImage) {
    const Case c = GetParam();
    VB_REQUIRE_SAMPLES(c.samples);
    Scene loaded;
    if (!c.file.empty()) {
        std::string path = assimpGltf2(c.file);
        if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " missing: install assimp-testmodels";
        loaded = loadScene(path);
    }
    const Scene& scene = c.file.empty() ? paperScene(c.scene) : loaded;
    FrameSettings s = smallFrame(scene, c.samples);
    s.shadingStats = false;
    s.shading = ShadingStrategy::Paper;
    std::vector<uint8_t> a = render(scene, s, c.pipeline);
    std::vector<uint8_t> b = render(scene, s, c.pipeline);
    EXPECT_EQ(a, b) << "two renders differ";

    Rgba8Image img{s.width, s.height, a};
    if (std::getenv("VISBUF_UPDATE_GOLDEN")) {
        writePng(goldenPath(c.name()), img);
        GTEST_SKIP() << "wrote " << goldenPath(c.name());
    }
    expectMatchesGolden(c.name(), img);
}

INSTANTIATE_TEST_SUITE_P(Scenes, GoldenTest,
                         ::testing::Values(Case{"warehouse", 1}, Case{"warehouse", 4}, Case{"ecosystem", 1},
                                           Case{"ecosystem", 4}, Case{"spheres", 1}, Case{"spheres", 4},
                                           Case{"gltf_2CylinderEngine", 4, "2CylinderEngine-glTF-Binary/2CylinderEngine.glb"},
                                           Case{"gltf_BoxTextured", 1, "BoxTextured-glTF/BoxTextured.gltf"},
                                           Case{"gltf_TextureTransformTest", 4, "textureTransform/TextureTransformTest.gltf"},
                                           Case{"gltf_ClearCoatTest", 4, "ClearCoat-glTF/ClearCoatTest.gltf"},
                                           Case{"glass", 1}, Case{"glass", 4},
                                           Case{"tessellated", 1}, Case{"tessellated", 4},
                                           Case{"atrium", 1}, Case{"atrium", 4}, Case{"props", 1}, Case{"props", 4},
                                           Case{"warehouse", 1, {}, PipelineKind::GBuffer},
                                           Case{"warehouse", 4, {}, PipelineKind::GBuffer},
                                           Case{"ecosystem", 1, {}, PipelineKind::GBuffer},
                                           Case{"ecosystem", 4, {}, PipelineKind::GBuffer},
                                           Case{"spheres", 1, {}, PipelineKind::GBuffer},
                                           Case{"spheres", 4, {}, PipelineKind::GBuffer},
                                           Case{"warehouse", 1, {}, PipelineKind::Forward},
                                           Case{"warehouse", 4, {}, PipelineKind::Forward},
                                           Case{"ecosystem", 1, {}, PipelineKind::Forward},
                                           Case{"ecosystem", 4, {}, PipelineKind::Forward},
                                           Case{"spheres", 1, {}, PipelineKind::Forward},
                                           Case{"spheres", 4, {}, PipelineKind::Forward}),
                         [](const auto& info) { return info.param.name(); });

}  // namespace
}  // namespace vb::test
