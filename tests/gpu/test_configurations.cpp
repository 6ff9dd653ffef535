// Every configuration the CLI accepts, over several frames: pipeline x
// shading strategy x culling (off, frustum, occlusion with and without its
// triangle steps) x rasterizer x transparency method, at every sample count
// the device has, on a small frame whose size is not a multiple of a tile.
// State carried between frames (culling history, refresh turns, pyramids,
// counters left by earlier draws) is where a single-frame test is blind: a
// configuration once drew black from its second frame while every test
// passed. Each frame's picture must equal the renderer's first to the bit
// (stochastic transparency keeps its seed, so it too), and the first must be
// the G-buffer's (kSamePicture, the bench's bound). The depth pipeline's
// depth buffer stands in for its picture at 1 spp. What the CLI refuses
// (compute raster without culling, OIT outside the visibility pipeline, ...)
// is refused here too, with exit status 2, and counted.
#include <cstdio>
#include <map>
#include <set>

#include <fmt/format.h>

#include "gpu_test.h"

namespace vb::test {
namespace {

// Frames per renderer: the first without history, the second drawing all
// the first saw early, the third only what the second saw, and a fourth past
// a round of refresh turns (kHistoryRefreshFrames) for some slots.
constexpr int kFrames = 4;

struct Config {
    PipelineKind kind;
    FrameSettings settings;
};

std::vector<Config> everyConfiguration(const GpuScene& gs, FrameSettings base) {
    std::vector<Config> out;
    std::vector<TransparencyMethod> methods = {TransparencyMethod::Sorted};
    if (gs.hasTransparency())
        for (const std::string& m : transparencyNames())
            if (parseTransparency(m) != TransparencyMethod::Sorted) methods.push_back(parseTransparency(m));
    struct Cull { Culling mode; bool triangles; };
    const std::vector<Cull> culls = {{Culling::Off, true}, {Culling::Frustum, true}, {Culling::Occlusion, true},
                                     {Culling::Occlusion, false}};
    for (PipelineKind kind : allPipelines())
        for (TransparencyMethod method : methods)
            for (Cull c : culls)
                for (const std::string& rn : rasterNames())
                    for (ShadingStrategy strategy : allShadingStrategies()) {
                        // The rasterizer and the strategy are the visibility pipeline's alone.
                        const Raster raster = parseRaster(rn);
                        if (kind != PipelineKind::Visibility && (raster != Raster::Hardware || strategy != ShadingStrategy::Paper))
                            continue;
                        // The depth pipeline draws no transparent surface.
                        if (kind == PipelineKind::Depth && method != TransparencyMethod::Sorted) continue;
                        FrameSettings s = base;
                        s.transparency = method;
                        s.culling = c.mode;
                        s.triangleCulling = c.triangles;
                        s.raster = raster;
                        s.shading = strategy;
                        if (c.mode != Culling::Occlusion && !c.triangles) continue;  // the same as with them
                        out.push_back({kind, s});
                    }
    return out;
}

std::string describe(const Config& c) {
    const FrameSettings& s = c.settings;
    return fmt::format("{} {} spp, shading {}, culling {}{}, raster {}, transparency {}", pipelineName(c.kind),
                       s.samples, shadingName(s.shading), cullingName(s.culling),
                       s.culling == Culling::Occlusion && !s.triangleCulling ? " (clusters only)" : "",
                       rasterName(s.raster), transparencyName(s.transparency));
}

class ConfigurationTest : public GpuTest, public ::testing::WithParamInterface<SceneCase> {};

TEST_P(ConfigurationTest, EveryFrameDrawsTheFirstFramesPicture) {
    const SceneCase c = GetParam();
    VB_REQUIRE_SAMPLES(c.samples);
    const Scene& scene = paperScene(c.scene);
    GpuScene gs(gpu(), scene);
    FrameSettings base = smallFrame(scene, c.samples, 136, 76);  // 8.5 x 9.5 tiles
    base.shadingStats = false;
    base.depthReadback = c.samples == 1;
    // The references: the G-buffer's picture, unculled, per transparency method it has (sorted otherwise).
    std::map<TransparencyMethod, Rgba8Image> reference;
    for (TransparencyMethod m : {TransparencyMethod::Sorted, TransparencyMethod::Stochastic}) {
        if (!pipelineHasTransparency(PipelineKind::GBuffer, m, c.samples)) continue;
        FrameSettings s = base;
        s.transparency = m;
        reference[m] = renderWith(PipelineKind::GBuffer, gs, s).image;
    }
    uint32_t rendered = 0, refused = 0;
    std::set<std::string> names;
    for (const Config& config : everyConfiguration(gs, base)) {
        const std::string label = c.scene + ": " + describe(config);
        std::unique_ptr<Renderer> r;
        try {
            r = makeRenderer(config.kind, gpu(), gs, config.settings);
        } catch (const Error& e) {
            EXPECT_EQ(e.exitCode, 2) << label << ": " << e.what();  // refused as the CLI refuses it
            ++refused;
            continue;
        }
        ++rendered;
        names.insert(r->name());
        const bool picture = config.kind != PipelineKind::Depth;
        if (!picture && !config.settings.depthReadback) continue;  // nothing to read at this sample count
        Rgba8Image first;
        std::vector<float> firstDepth;
        for (int f = 0; f < kFrames; ++f) {
            r->render();
            if (!picture) {
                std::vector<float> depth = readDepth(gpu(), *r);
                if (f == 0) firstDepth = depth;
                else EXPECT_TRUE(depth == firstDepth) << label << ": frame " << f + 1 << "'s depth differs from the first's";
                continue;
            }
            Rgba8Image img{base.width, base.height, readColorRGBA8(gpu(), r->color())};
            if (f == 0) {
                first = img;
                const TransparencyMethod m = config.settings.transparency;
                const Rgba8Image& ref = reference.count(m) ? reference[m] : reference[TransparencyMethod::Sorted];
                ImageDifference d = compareImages(img, ref, kChannelThreshold);
                // OIT against the sorted G-buffer: the layers past its lists differ (the OIT tests' 40 dB).
                const PictureBound bound = reference.count(m) ? kSamePicture : PictureBound{40.0, 1.0};
                EXPECT_TRUE(bound.holds(d)) << label << ": first frame vs the G-buffer's, PSNR " << d.psnr << " dB, "
                                            << 100.0 * d.fractionOver << "% over " << kChannelThreshold << "/255";
                continue;
            }
            ImageDifference d = compareImages(img, first, 0);
            EXPECT_EQ(d.maxChannelDiff, 0) << label << ": frame " << f + 1 << " differs from the first ("
                                           << 100.0 * d.fractionOver << "% of pixels, PSNR " << d.psnr << " dB)";
        }
    }
    std::printf("[configurations] %s %u spp: %u configurations rendered %d frames each (%zu pipeline names), %u refused\n",
                c.scene.c_str(), c.samples, rendered, kFrames, names.size(), refused);
    // Every name is a configuration of its own: none collapsed into another.
    EXPECT_EQ(names.size(), rendered);
    EXPECT_GE(rendered, 40u);
}

std::vector<SceneCase> cases() {
    std::vector<SceneCase> out;
    // Glass: transparent surfaces, every method. Warehouse: occluders, so
    // occlusion culling's phases and history all draw.
    for (const char* scene : {"glass", "warehouse"})
        for (uint32_t spp : {1u, 2u, 4u, 8u}) out.push_back({scene, spp});
    return out;
}

INSTANTIATE_TEST_SUITE_P(Scenes, ConfigurationTest, ::testing::ValuesIn(cases()), caseName<SceneCase>);

}  // namespace
}  // namespace vb::test
