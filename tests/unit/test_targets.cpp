// Memory accounting from the resource descriptions alone (no GPU): paper §2,
// "for a 1080p frame with 8x sampling, our buffer is 64 MB, compared with
// 398 MB for a 24-byte-per-sample g-buffer" (1920*1080*8*4 bytes = 66.4e6,
// i.e. 63.3 MiB, which the paper rounds to 64 MB; 1920*1080*8*24 = 398.1e6).
#include <gtest/gtest.h>

#include "core/error.h"
#include "render/culling.h"
#include "render/shading_strategy.h"
#include "render/targets.h"
#include "render/transparency.h"

namespace vb {
namespace {

TEST(Targets, PaperMemoryAt1080p) {
    const uint32_t w = 1920, h = 1080;
    for (uint32_t s : {1u, 2u, 4u, 8u}) {
        auto vis = pipelineTargets(PipelineKind::Visibility, s, false);
        auto gb = pipelineTargets(PipelineKind::GBuffer, s, false);
        EXPECT_EQ(findTarget(vis, "visibility IDs").bytes(w, h), uint64_t(w) * h * s * 4) << s;
        EXPECT_EQ(targetBytes(gb, "gbuffer ", w, h), uint64_t(w) * h * s * 24) << s;  // Listing 1
        EXPECT_EQ(findTarget(gb, "gbuffer IDs").bytes(w, h), findTarget(vis, "visibility IDs").bytes(w, h));
        EXPECT_EQ(findTarget(vis, "color").bytes(w, h), uint64_t(w) * h * 8);  // Figure 2: 8 bytes per pixel
    }
    auto vis8 = pipelineTargets(PipelineKind::Visibility, 8, false);
    auto gb8 = pipelineTargets(PipelineKind::GBuffer, 8, false);
    EXPECT_EQ(findTarget(vis8, "visibility IDs").bytes(w, h), 66'355'200u);  // "64 MB"
    EXPECT_EQ(targetBytes(gb8, "gbuffer ", w, h), 398'131'200u);            // "398 MB"
}

TEST(Targets, GBufferLayoutIsListing1) {
    auto gb = pipelineTargets(PipelineKind::GBuffer, 4, false);
    EXPECT_EQ(findTarget(gb, "gbuffer position").bytesPerTexel, 8u);
    EXPECT_EQ(findTarget(gb, "gbuffer normal").bytesPerTexel, 4u);
    EXPECT_EQ(findTarget(gb, "gbuffer diffuse").bytesPerTexel, 4u);
    EXPECT_EQ(findTarget(gb, "gbuffer specular").bytesPerTexel, 4u);
    EXPECT_EQ(findTarget(gb, "gbuffer IDs").bytesPerTexel, 4u);
    for (auto& t : gb) EXPECT_EQ(t.samples, t.name == "color" ? 1u : 4u) << t.name;
}

// Scenes with emissive textures: one more 4-byte target, 28 bytes per sample.
TEST(Targets, EmissiveTexturesAddOneGBufferTarget) {
    const uint32_t w = 1920, h = 1080;
    auto gb = pipelineTargets(PipelineKind::GBuffer, 8, false, true);
    EXPECT_EQ(findTarget(gb, "gbuffer emissive").bytesPerTexel, 4u);
    EXPECT_EQ(targetBytes(gb, "gbuffer ", w, h), uint64_t(w) * h * 8 * 28);
    for (auto& t : pipelineTargets(PipelineKind::GBuffer, 8, false)) EXPECT_NE(t.name, "gbuffer emissive");
}

TEST(Targets, WideIdsDoubleTheIdTarget) {
    auto vis = pipelineTargets(PipelineKind::Visibility, 4, true);
    EXPECT_EQ(findTarget(vis, "visibility IDs").bytesPerTexel, 8u);
    EXPECT_EQ(findTarget(vis, "visibility IDs").format, VK_FORMAT_R32G32_UINT);
}

TEST(Targets, ForwardAndDepth) {
    EXPECT_EQ(pipelineTargets(PipelineKind::Depth, 4, false).size(), 1u);
    auto fw = pipelineTargets(PipelineKind::Forward, 4, false);
    EXPECT_EQ(findTarget(fw, "color (multisampled)").bytes(100, 100), 100u * 100 * 4 * 8);
    EXPECT_EQ(pipelineTargets(PipelineKind::Forward, 1, false).size(), 2u);  // no resolve target at 1 sample
    EXPECT_EQ(parsePipeline("gbuffer"), PipelineKind::GBuffer);
    EXPECT_THROW(parsePipeline("deferred"), std::exception);
}

// Every option's names round-trip, in the order they are listed, and an
// unknown name is one line naming the option and the known names, status 2.
TEST(NameTables, NamesRoundTripAndUnknownNamesAreOneLine) {
    auto check = [](const auto& values, const std::vector<std::string>& names, auto name, auto parse) {
        ASSERT_EQ(values.size(), names.size());
        for (size_t i = 0; i < values.size(); ++i) {
            EXPECT_EQ(name(values[i]), names[i]);
            EXPECT_EQ(parse(names[i]), values[i]);
        }
    };
    check(allPipelines(), pipelineNames(), pipelineName, parsePipeline);
    check(allShadingStrategies(), shadingNames(), shadingName, parseShading);
    check(std::vector{Culling::Off, Culling::Frustum, Culling::Occlusion}, cullingNames(), cullingName, parseCulling);
    check(std::vector{Raster::Hardware, Raster::Compute, Raster::Hybrid}, rasterNames(), rasterName, parseRaster);
    check(std::vector{TransparencyMethod::Sorted, TransparencyMethod::Oit, TransparencyMethod::Stochastic},
          transparencyNames(), transparencyName, parseTransparency);
    EXPECT_EQ(shadingNames(), (std::vector<std::string>{"paper", "pixel", "material-depth", "bins"}));
    auto message = [](auto parse) {
        try {
            parse("nope");
        } catch (const Error& e) {
            EXPECT_EQ(e.exitCode, 2);
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(message(parseShading), "unknown shading strategy 'nope' (strategies: paper, pixel, material-depth, bins)");
    EXPECT_EQ(message(parsePipeline), "unknown pipeline 'nope' (pipelines: visibility, gbuffer, forward, depth)");
    EXPECT_EQ(message(parseTransparency), "unknown transparency method 'nope' (methods: sorted, oit, stochastic)");
    EXPECT_EQ(message(parseCulling), "unknown culling 'nope' (known: off, frustum, occlusion)");
    EXPECT_EQ(message(parseRaster), "unknown raster mode 'nope' (known: hardware, compute, hybrid)");
}

}  // namespace
}  // namespace vb
