// Order-independent transparency (--transparency oit, the visibility
// pipeline): against the Embree oracle that composites every layer along each
// sample's ray in depth order (transparency_oracle.h), on generated glTF files
// with up to 16 layers, interpenetrating panes the per-instance sort cannot
// order, and the glass scene; the per-pixel lists read back against the
// oracle's layers; and the overflow policy past 16 layers and a full pool.
// Stochastic transparency (--transparency stochastic, visibility and G-buffer
// pipelines at 4 samples or more): its mean over 64 seeds against the same
// oracle (unbiased), and the two pipelines covering the same samples.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <tuple>

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>

#include "gltf_writer.h"
#include "gpu_test.h"
#include "raycast.h"
#include "reference_renderer.h"
#include "scene/gltf_loader.h"
#include "transparency_oracle.h"

namespace vb::test {
namespace {

FrameSettings oitFrame(const Scene& scene, uint32_t samples) {
    FrameSettings f = smallFrame(scene, samples);
    f.transparency = TransparencyMethod::Oit;
    return f;
}

// A glTF file of `layers` tinted, unlit panes (emission only: base color
// black and fully metallic, so the generated lights add nothing) staggered
// across the view in front of an opaque back wall, so pixels see 0 to
// `layers` of them. Written as a file and loaded as users' files are.
Scene paneFile(int layers) {
    using namespace vb::test::gltf;
    Bin bin;
    json d = quadDoc(bin, 1.0f);
    json quad = d["meshes"][0];
    d["meshes"] = json::array();
    d["nodes"] = json::array();
    d["materials"] = json::array();
    d["scenes"][0]["nodes"] = json::array();
    auto add = [&](json material, glm::vec3 at, float scale) {
        d["materials"].push_back(material);
        json mesh = quad;
        mesh["primitives"][0]["material"] = int(d["materials"].size() - 1);
        d["meshes"].push_back(mesh);
        d["nodes"].push_back({{"mesh", int(d["meshes"].size() - 1)},
                              {"translation", {at.x, at.y, at.z}},
                              {"scale", {scale, scale, scale}}});
        d["scenes"][0]["nodes"].push_back(int(d["nodes"].size() - 1));
    };
    auto material = [](const std::string& name, glm::vec3 emissive, float alpha, bool blend) {
        json m = {{"name", name},
                  {"pbrMetallicRoughness", {{"baseColorFactor", {0.0, 0.0, 0.0, alpha}}, {"metallicFactor", 1.0}}},
                  {"emissiveFactor", {emissive.r, emissive.g, emissive.b}},
                  {"doubleSided", true}};
        if (blend) m["alphaMode"] = "BLEND";
        return m;
    };
    add(material("wall", {0.1f, 0.25f, 0.5f}, 1.0f, false), {0, 0, -8}, 12.0f);
    for (int i = 0; i < layers; ++i) {
        float t = layers > 1 ? float(i) / float(layers - 1) : 0.0f;
        glm::vec3 tint(0.2f + 0.7f * t, 0.9f - 0.6f * t, 0.3f + 0.5f * float(i % 3) / 2.0f);
        // Nearest first in the file, so the file's order is the wrong one to blend in.
        add(material(fmt::format("pane {}", i), tint, 0.12f + 0.03f * float(i % 5), true),
            {-1.2f + 2.4f * t, 0.6f - 1.2f * t, 1.0f - 0.4f * float(i)}, 1.4f);
    }
    std::filesystem::path p = std::filesystem::temp_directory_path() / fmt::format("visbuf_oit_{}_{}.gltf", layers, ::getpid());
    std::ofstream(p) << embedded(d, bin);
    Scene s = loadGltf(p.string());
    std::filesystem::remove(p);
    s.name = fmt::format("{} panes", layers);
    s.camera = cameraOnZ(6.0f, 40.0f);
    s.clearColor = {0.0f, 0.0f, 0.0f};
    return s;
}

TEST_F(GpuTest, OitMatchesTheDepthOrderOracleOnGltfFilesWithUpToSixteenLayers) {
    for (int layers : {4, 16}) {
        const Scene scene = paneFile(layers);
        for (uint32_t samples : {1u, 4u}) {
            if (!supports(samples)) continue;
            FrameSettings f = oitFrame(scene, samples);
            uint32_t maxLayers = 0;
            Rgba8Image want = oracleImage(scene, f, &maxLayers);
            EXPECT_EQ(maxLayers, uint32_t(layers)) << "some pixels should see every pane";
            GpuScene gs(gpu(), scene);
            auto r = makeRenderer(PipelineKind::Visibility, gpu(), gs, f);
            r->render();
            const std::string label = fmt::format("{} layers {} spp", layers, samples);
            expectMatches(want, {f.width, f.height, readColorRGBA8(gpu(), r->color())}, label + " oit vs oracle");
            auto lists = readOit(gpu(), *r, false);
            ASSERT_TRUE(lists);
            if (samples == 1) {
                EXPECT_EQ(lists->maxLayers, uint32_t(layers)) << label;
                EXPECT_EQ(lists->overflowPixels, 0u) << label;
            } else {
                // A node per triangle per pixel: where a pane's diagonal crosses a
                // pixel its two triangles each list a node with their samples.
                EXPECT_GE(lists->maxLayers, uint32_t(layers)) << label;
                EXPECT_LE(lists->maxLayers, uint32_t(2 * layers)) << label;
                EXPECT_LE(lists->overflowPixels, f.width * f.height / 200) << label;
            }
            EXPECT_EQ(lists->dropped(), 0u) << label;
            // The panes do not interpenetrate: the per-instance sort is right too.
            f.transparency = TransparencyMethod::Sorted;
            expectMatches(want, renderWith(PipelineKind::Visibility, gs, f).image, label + " sorted vs oracle");
        }
    }
}

// Two panes crossing each other (and a third through both): no order of
// whole instances is right on both sides of the crossing, the per-pixel one is.
Scene crossedPanes() {
    Scene s;
    s.name = "crossed panes";
    s.meshes = {unitQuad(14.0f), unitQuad(1.8f)};
    s.materials.push_back(unlit("wall", {0.05f, 0.1f, 0.3f}, 1.0f, false));
    s.materials.push_back(unlit("red", {0.95f, 0.1f, 0.05f}, 0.6f, true));
    s.materials.push_back(unlit("green", {0.1f, 0.9f, 0.2f}, 0.6f, true));
    s.materials.push_back(unlit("yellow", {0.9f, 0.9f, 0.1f}, 0.45f, true));
    addInstance(s, 0, 0, {0, 0, -4});
    addInstance(s, 1, 1, {0, 0, 0}, glm::rotate(glm::mat4(1.0f), glm::radians(35.0f), glm::vec3(0, 1, 0)));
    addInstance(s, 1, 2, {0, 0, 0}, glm::rotate(glm::mat4(1.0f), glm::radians(-35.0f), glm::vec3(0, 1, 0)));
    addInstance(s, 1, 3, {0, 0.3f, 0}, glm::rotate(glm::mat4(1.0f), glm::radians(60.0f), glm::vec3(1, 0, 0)));
    s.camera = cameraOnZ(6.0f, 30.0f);
    s.clearColor = {0.0f, 0.0f, 0.0f};
    return s;
}

TEST_F(GpuTest, OitOrdersInterpenetratingPanesWhereTheInstanceSortCannot) {
    const Scene scene = crossedPanes();
    validateScene(scene);
    for (uint32_t samples : {1u, 4u}) {
        if (!supports(samples)) continue;
        FrameSettings f = oitFrame(scene, samples);
        uint32_t maxLayers = 0;
        Rgba8Image want = oracleImage(scene, f, &maxLayers);
        EXPECT_EQ(maxLayers, 3u);
        GpuScene gs(gpu(), scene);
        expectMatches(want, renderWith(PipelineKind::Visibility, gs, f).image, fmt::format("crossed {} spp oit", samples));
        f.transparency = TransparencyMethod::Sorted;
        ImageDifference d = compareImages(want, renderWith(PipelineKind::Visibility, gs, f).image, 4);
        std::printf("[transparency] crossed %u spp sorted: PSNR %.2f dB, %.2f%% over 4/255\n", samples, d.psnr,
                    100.0 * d.fractionOver);
        EXPECT_GT(d.fractionOver, 0.02) << "the per-instance sort should get part of the crossing wrong";
    }
}

// The glass scene (up to 17 layers, textured soft particles, 24 lights)
// against the reference renderer compositing each sample's layers in depth
// order: lit, and unlit (emission only, the exact oracle).
TEST_F(GpuTest, OitMatchesTheDepthOrderReferenceOnGlass) {
    const Scene& lit = paperScene("glass");
    Scene unlitGlass = lit;
    for (Material& m : unlitGlass.materials) {
        m.emissive = m.diffuse;
        m.diffuse = glm::vec3(0.0f);
        m.specular = glm::vec3(0.0f);
    }
    unlitGlass.lights.clear();
    for (const Scene* scene : {&lit, static_cast<const Scene*>(&unlitGlass)}) {
        const bool exact = scene == &unlitGlass;
        ref::Renderer reference(*scene, 0.0f);
        GpuScene gs(gpu(), *scene);
        for (uint32_t samples : {1u, 4u}) {
            if (!supports(samples) || (exact && samples != 1)) continue;
            FrameSettings f = oitFrame(*scene, samples);
            ref::Settings rs;
            rs.width = f.width, rs.height = f.height, rs.samples = samples;
            rs.camera = f.camera;
            rs.layerOrder = ref::Settings::LayerOrder::Depth;
            rs.maxLayers = vbgl::kOitMaxLayers;
            const std::string label = fmt::format("glass {} {} spp oit vs depth-order reference", exact ? "unlit" : "lit", samples);
            Rgba8Image got = renderWith(PipelineKind::Visibility, gs, f).image;
            if (exact) {
                expectMatches(reference.render(rs).srgb, got, label);
            } else {
                ImageDifference d = compareImages(got, reference.render(rs).srgb, 8);
                std::printf("[reference] %s: PSNR %.2f dB, %.4f%% over 8/255 (max %d)\n", label.c_str(), d.psnr,
                            100.0 * d.fractionOver, d.maxChannelDiff);
                EXPECT_GE(d.psnr, 40.0) << label;
            }
        }
    }
}

// The lists hold each pixel's transparent layers: sorted by depth (ties: the
// older node, drawn first, in front), their IDs are the oracle's hits along
// the pixel-centre ray, nearest first.
TEST_F(GpuTest, OitListsReadBackAsTheOraclesLayersInDepthOrder) {
    const Scene& scene = paperScene("glass");
    FrameSettings f = oitFrame(scene, 1);
    GpuScene gs(gpu(), scene);
    auto r = makeRenderer(PipelineKind::Visibility, gpu(), gs, f);
    r->render();
    auto lists = readOit(gpu(), *r, true);
    ASSERT_TRUE(lists);
    EXPECT_EQ(lists->dropped(), 0u);
    RayCaster rc(scene, 0.0f);
    const IdLayout& ids = gs.ids();
    uint64_t want = 0, matched = 0, extra = 0;
    for (uint32_t y = 0; y < f.height; ++y)
        for (uint32_t x = 0; x < f.width; ++x) {
            RayCaster::Ray ray = rc.primaryRay(f.camera, f.width, f.height, x, y);
            RayLayers oracle = layersAlong(scene, rc, ray.origin, ray.dir, ray.tnear, ray.tfar);
            std::vector<std::pair<float, uint32_t>> got;  // (depth, node order: older first)
            std::vector<vbgl::OitNode> nodes = lists->list(x, y, f.width);
            for (size_t i = 0; i < nodes.size(); ++i) got.push_back({nodes[i].depth, uint32_t(nodes.size() - i)});
            std::vector<size_t> order(nodes.size());
            for (size_t i = 0; i < order.size(); ++i) order[i] = i;
            std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return got[a] < got[b]; });
            const size_t n = std::min<size_t>(oracle.layers.size(), vbgl::kOitMaxLayers);
            want += n;
            extra += nodes.size() > oracle.layers.size() ? nodes.size() - oracle.layers.size() : 0;
            for (size_t i = 0; i < n && i < order.size(); ++i) {
                glm::uvec2 id = vbgl::decodeVisId(glm::uvec2(nodes[order[i]].id, 0u), ids.triangleBits, 0u);
                matched += id.x == oracle.layers[i].instance && id.y == oracle.layers[i].triangle;
            }
        }
    std::printf("[oit] glass lists: %llu of %llu oracle layers in place (%.3f%%), %llu extra nodes\n",
                (unsigned long long)matched, (unsigned long long)want, 100.0 * double(matched) / double(want),
                (unsigned long long)extra);
    ASSERT_GT(want, 100000u) << "glass should hold many layers at 320x180";
    EXPECT_GE(double(matched) / double(want), 0.995);
    EXPECT_LE(double(extra) / double(want), 0.005);
}

// 64 panes over the centre: four times the layers a pixel composites. The
// policy: the nearest kOitMaxLayers are composited (the oracle keeping as
// many matches), the pixels are counted, and nothing is written out of
// range (the validation layer, robustness off). A pool too small for the
// fragments drops the rest and counts them.
TEST_F(GpuTest, OitOverflowKeepsTheNearestLayersCountsThePixelsAndBoundsThePool) {
    ASSERT_FALSE(gpu().robustEnabled()) << "the overflow must be safe without robust buffer access";
    Scene scene;
    scene.name = "deep stack";
    scene.meshes = {unitQuad(14.0f), unitQuad(1.0f)};
    scene.materials.push_back(unlit("wall", {0.1f, 0.2f, 0.4f}, 1.0f, false));
    const uint32_t layers = 4 * vbgl::kOitMaxLayers;
    for (uint32_t i = 0; i < layers; ++i) {
        float t = float(i) / float(layers - 1);
        scene.materials.push_back(unlit(fmt::format("pane {}", i), {t, 1.0f - t, 0.5f}, 0.2f, true));
        addInstance(scene, 1, i + 1, {0.01f * float(i), 0.0f, 2.0f - 0.08f * float(i)});
    }
    addInstance(scene, 0, 0, {0, 0, -6});
    scene.camera = cameraOnZ(6.0f, 30.0f);
    validateScene(scene);
    FrameSettings f = oitFrame(scene, 1);
    uint32_t maxLayers = 0;
    Rgba8Image want = oracleImage(scene, f, &maxLayers, vbgl::kOitMaxLayers);
    EXPECT_EQ(maxLayers, layers);
    uint64_t deepPixels = 0;  // more layers than composited, by the oracle
    {
        RayCaster rc(scene, 0.0f);
        for (uint32_t y = 0; y < f.height; ++y)
            for (uint32_t x = 0; x < f.width; ++x) {
                RayCaster::Ray ray = rc.primaryRay(f.camera, f.width, f.height, x, y);
                deepPixels += layersAlong(scene, rc, ray.origin, ray.dir, ray.tnear, ray.tfar).layers.size() >
                              vbgl::kOitMaxLayers;
            }
    }
    GpuScene gs(gpu(), scene);
    auto r = makeRenderer(PipelineKind::Visibility, gpu(), gs, f);
    r->render();
    expectMatches(want, {f.width, f.height, readColorRGBA8(gpu(), r->color())}, "64 layers, nearest 16 kept");
    auto lists = readOit(gpu(), *r, false);
    ASSERT_TRUE(lists);
    EXPECT_EQ(lists->maxLayers, layers);
    EXPECT_EQ(lists->dropped(), 0u);
    EXPECT_NEAR(double(lists->overflowPixels), double(deepPixels), 0.01 * double(deepPixels)) << "pixels past 16";
    EXPECT_GT(deepPixels, 1000u);

    // A pool of a quarter node per pixel: most fragments find none.
    f.oitNodesPerPixel = 0.25f;
    auto small = makeRenderer(PipelineKind::Visibility, gpu(), gs, f);
    small->render();
    auto full = readOit(gpu(), *small, false);
    ASSERT_TRUE(full);
    EXPECT_EQ(full->capacity, f.width * f.height / 4);
    EXPECT_EQ(full->requested, lists->requested) << "the same fragments ask for nodes";
    EXPECT_EQ(full->dropped(), lists->requested - full->capacity);
    EXPECT_EQ(full->layers, uint64_t(full->capacity)) << "the lists hold exactly the pool";
}

// The mean of 64 frames with different seeds against the oracle, per
// channel over the image (the bias: within 2/255) and per pixel; 4 samples
// per pixel make single frames noisy.
TEST_F(GpuTest, StochasticTransparencyIsUnbiasedOverSixtyFourSeeds) {
    VB_REQUIRE_SAMPLES(4);
    for (const Scene& scene : {crossedPanes(), paneFile(4)}) {
        FrameSettings f = smallFrame(scene, 4);
        f.transparency = TransparencyMethod::Stochastic;
        uint32_t maxLayers = 0;
        Rgba8Image want = oracleImage(scene, f, &maxLayers);
        GpuScene gs(gpu(), scene);
        for (PipelineKind kind : {PipelineKind::Visibility, PipelineKind::GBuffer}) {
            auto r = makeRenderer(kind, gpu(), gs, f);
            std::vector<double> sum(size_t(f.width) * f.height * 3, 0.0);
            const uint32_t seeds = 64;
            Rgba8Image first;
            for (uint32_t seed = 0; seed < seeds; ++seed) {
                r->setTransparencySeed(seed);
                r->render();
                Rgba8Image img{f.width, f.height, readColorRGBA8(gpu(), r->color())};
                if (seed == 0) first = img;
                for (size_t i = 0; i < sum.size(); ++i) sum[i] += ref::decodeSrgb8(img.pixels[i / 3 * 4 + i % 3]);
            }
            double bias[3] = {0, 0, 0}, meanAbs = 0, worst = 0;
            for (size_t i = 0; i < sum.size(); ++i) {
                double d = double(linearToSrgb8(float(sum[i] / seeds))) - double(want.pixels[i / 3 * 4 + i % 3]);
                bias[i % 3] += d;
                meanAbs += std::abs(d);
                worst = std::max(worst, std::abs(d));
            }
            const double pixels = double(f.width) * f.height;
            ImageDifference one = compareImages(want, first, 4);
            const std::string label = fmt::format("{} {}", scene.name, pipelineName(kind));
            std::printf("[stochastic] %s: one frame PSNR %.1f dB; mean of %u: bias %.2f %.2f %.2f /255, mean |error| "
                        "%.2f/255, worst %.0f/255\n",
                        label.c_str(), one.psnr, seeds, bias[0] / pixels, bias[1] / pixels, bias[2] / pixels,
                        meanAbs / (3 * pixels), worst);
            for (int c = 0; c < 3; ++c) EXPECT_LE(std::abs(bias[c] / pixels), 2.0) << label << " channel " << c;
            EXPECT_LE(meanAbs / (3 * pixels), 2.0) << label;
        }
    }
}

// The visibility and G-buffer pipelines hash the same samples for each
// fragment, so each frame is the same picture in both.
TEST_F(GpuTest, StochasticTransparencyCoversTheSameSamplesInBothPipelines) {
    VB_REQUIRE_SAMPLES(4);
    const Scene& scene = paperScene("glass");
    GpuScene gs(gpu(), scene);
    FrameSettings f = smallFrame(scene, 4);
    f.transparency = TransparencyMethod::Stochastic;
    for (uint32_t seed : {0u, 7u}) {
        f.transparencySeed = seed;
        Rgba8Image vis = renderWith(PipelineKind::Visibility, gs, f).image;
        Rgba8Image gb = renderWith(PipelineKind::GBuffer, gs, f).image;
        ImageDifference d = compareImages(vis, gb, 4);
        std::printf("[stochastic] glass seed %u visibility vs gbuffer: PSNR %.2f dB, %.4f%% over 4/255\n", seed, d.psnr,
                    100.0 * d.fractionOver);
        EXPECT_GE(d.psnr, 40.0);
        EXPECT_LE(d.fractionOver, 0.001);
    }
    // Another seed covers other samples.
    FrameSettings g = f;
    g.transparencySeed = 1;
    EXPECT_LT(compareImages(renderWith(PipelineKind::Visibility, gs, f).image,
                            renderWith(PipelineKind::Visibility, gs, g).image, 4).psnr, 40.0);
}

TEST_F(GpuTest, StochasticTransparencyIsRefusedBelowFourSamplesAndInTheForwardPipeline) {
    const Scene& scene = paperScene("glass");
    GpuScene gs(gpu(), scene);
    FrameSettings f = smallFrame(scene, 1);
    f.transparency = TransparencyMethod::Stochastic;
    for (auto [kind, samples, what] : {std::tuple{PipelineKind::Visibility, 1u, "at least 4 samples"},
                                       std::tuple{PipelineKind::Forward, 4u, "does not have it"}}) {
        f.samples = samples;
        try {
            makeRenderer(kind, gpu(), gs, f);
            FAIL() << pipelineName(kind) << " accepted stochastic at " << samples << " spp";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
            EXPECT_EQ(e.exitCode, 2);
        }
    }
}

TEST_F(GpuTest, OitIsRefusedOutsideTheVisibilityPipeline) {
    const Scene& scene = paperScene("glass");
    GpuScene gs(gpu(), scene);
    FrameSettings f = oitFrame(scene, 1);
    for (PipelineKind kind : {PipelineKind::GBuffer, PipelineKind::Forward}) {
        try {
            makeRenderer(kind, gpu(), gs, f);
            FAIL() << pipelineName(kind) << " accepted oit";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("does not have it"), std::string::npos) << e.what();
            EXPECT_EQ(e.exitCode, 2);
        }
    }
}

}  // namespace
}  // namespace vb::test
