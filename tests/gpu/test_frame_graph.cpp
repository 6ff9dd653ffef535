// The frame graph orders the work and makes every barrier (render/frame_graph.h):
// pipelines assembled here from the project's passes and two test passes,
// with no pipeline class involved; a read left out of a declaration is a
// hazard synchronization validation reports, and the declaration makes it clean.
#include <algorithm>

#include "gpu_test.h"
#include "render/common/light_cull_pass.h"
#include "render/visibility/visibility_pass.h"
#include "shaders/test_bindings.h"

namespace vb::test {
namespace {

constexpr const char* kCovered = "covered samples";
constexpr const char* kLightTotal = "tile light total";

// Counts the samples of "visibility IDs" that hold an ID (count_ids.comp.glsl).
class CountIdsPass : public ScenePass {
public:
    CountIdsPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s) : ScenePass(ctx, scene, s) {}
    void declare(FrameGraph& g) override {
        g.createBuffer(kCovered, 4);
        g.addStep({"count clear", StepKind::Transfer, {{kCovered, Use::TransferDst}}, {"count ids"},
                   [&g](VkCommandBuffer cmd) { vkCmdFillBuffer(cmd, g.buffer(kCovered).handle(), 0, VK_WHOLE_SIZE, 0); }});
        g.addStep({"count ids", StepKind::Compute,
                   {{res::kVisibilityIds, Use::Sampled}, {kCovered, Use::StorageReadWrite}},
                   {"count ids"},
                   [this](VkCommandBuffer cmd) {
                       bindSets(cmd, pipeline_, {scene_.sceneSet(), set_});
                       vkCmdDispatch(cmd, (settings_.width + 15) / 16, (settings_.height + 7) / 8, 1);
                   }});
    }
    void build(const FrameGraph& g) override {
        pipeline_ = Pipeline(ctx_.device(),
                             {sceneSetBindings(),
                              {{vbgl::kBindTestIds, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
                               {vbgl::kBindTestOutput, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}}},
                             0);
        pipeline_.createCompute(settings_.samples > 1 ? spv::count_ids_comp_ms1 : spv::count_ids_comp_ms0);
        pool_ = DescriptorPool(ctx_.device(), 1);
        set_ = pool_.allocate(pipeline_.setLayout(vbgl::kSetPass));
        DescriptorWriter(set_)
            .sampled(vbgl::kBindTestIds, g.image(res::kVisibilityIds).view(), FrameGraph::layout(Use::Sampled),
                     scene_.nearestSampler())
            .storage(vbgl::kBindTestOutput, g.buffer(kCovered))
            .update(ctx_.device());
    }

private:
    Pipeline pipeline_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

// Sums the lengths of the "tile light lists" (sum_tile_lights.comp.glsl).
// declareRead = false leaves the read of the lists out of its declaration.
class SumTileLightsPass : public ScenePass {
public:
    SumTileLightsPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s, bool declareRead)
        : ScenePass(ctx, scene, s), declareRead_(declareRead) {}
    void declare(FrameGraph& g) override {
        g.createBuffer(kLightTotal, 4);
        g.addStep({"light total clear", StepKind::Transfer, {{kLightTotal, Use::TransferDst}}, {"light total"},
                   [&g](VkCommandBuffer cmd) { vkCmdFillBuffer(cmd, g.buffer(kLightTotal).handle(), 0, VK_WHOLE_SIZE, 0); }});
        std::vector<Access> accesses = {{kLightTotal, Use::StorageReadWrite}};
        if (declareRead_) accesses.push_back({res::kTileLights, Use::StorageRead});
        g.addStep({"light total", StepKind::Compute, accesses, {"light total"}, [this](VkCommandBuffer cmd) {
                       bindSets(cmd, pipeline_, {scene_.sceneSet(), set_});
                       const uint32_t tiles = ((settings_.width + 15) / 16) * ((settings_.height + 7) / 8);
                       vkCmdDispatch(cmd, (tiles + 63) / 64, 1, 1);
                   }});
    }
    void build(const FrameGraph& g) override {
        pipeline_ = Pipeline(ctx_.device(),
                             {sceneSetBindings(),
                              {{vbgl::kBindTestInput, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
                               {vbgl::kBindTestOutput, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}}},
                             0);
        pipeline_.createCompute(spv::sum_tile_lights_comp);
        pool_ = DescriptorPool(ctx_.device(), 1);
        set_ = pool_.allocate(pipeline_.setLayout(vbgl::kSetPass));
        DescriptorWriter(set_)
            .storage(vbgl::kBindTestInput, g.buffer(res::kTileLights))
            .storage(vbgl::kBindTestOutput, g.buffer(kLightTotal))
            .update(ctx_.device());
    }

private:
    bool declareRead_;
    Pipeline pipeline_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

std::vector<TargetDesc> visibilityTargets(const GpuScene& gs, uint32_t samples) {
    auto all = pipelineTargets(PipelineKind::Visibility, samples, gs.ids().wide);
    return {findTarget(all, res::kDepth), findTarget(all, res::kVisibilityIds)};
}

using FrameGraphTest = GpuTest;

// Visibility pass plus a counting pass, listed in the wrong order: the graph
// runs the counter after the pass that writes what it reads, and its count
// equals the CPU's count of the read-back IDs.
TEST_F(FrameGraphTest, AssemblesAndOrdersAPipelineFromPasses) {
    for (uint32_t samples : {1u, 4u}) {
        if (!supports(samples)) continue;
        const Scene& scene = paperScene("spheres");
        GpuScene gs(gpu(), scene);
        FrameSettings s = smallFrame(scene, samples, 160, 96);
        PipelineDesc d{"counted", visibilityTargets(gs, samples), {}};
        d.passes.push_back(std::make_unique<CountIdsPass>(gpu(), gs, s));
        d.passes.push_back(std::make_unique<VisibilityPass>(gpu(), gs, s, VisibilityOutput::Ids));
        Renderer r(gpu(), gs, s, std::move(d));
        EXPECT_EQ(r.graph().order(), (std::vector<std::string>{"count clear", "visibility", "count ids"}));
        FrameResult times = r.render();
        std::vector<std::string> scopes;
        for (auto& p : times.passes) scopes.push_back(p.name);
        EXPECT_EQ(scopes, (std::vector<std::string>{"frame", "count ids", "visibility"}))
            << "a pass's scope opened twice (its clear, its count) is reported once";
        EXPECT_EQ(r.graph().scopeCount(), 3u) << "consecutive steps share a timer scope, others do not";

        std::vector<uint32_t> raw = readRawIds(gpu(), r);
        const uint64_t expected =
            uint64_t(std::count_if(raw.begin(), raw.end(), [](uint32_t w) { return w != vbgl::kBackgroundId; }));
        const uint32_t covered = readBufferAs<uint32_t>(gpu(), r.graph().buffer(kCovered))[0];
        EXPECT_GT(expected, 0u);
        EXPECT_LT(expected, raw.size());
        EXPECT_EQ(covered, expected) << samples << " spp";
        // Both resources exist under their names, with the usage the declarations needed.
        EXPECT_NE(r.visibilityIds(), nullptr);
        EXPECT_EQ(r.shadingCounts(), nullptr);
    }
}

// With its own context under synchronization validation: the same pipeline
// with and without the declaration of one read.
TEST_F(FrameGraphTest, AnUndeclaredReadIsAHazardTheDeclarationRemoves) {
    ContextOptions o;
    o.validation = true;
    o.syncValidation = true;
    if (const char* d = std::getenv("VISBUF_TEST_DEVICE")) o.device = d;
    Context ctx(o);
    const Scene& scene = paperScene("spheres");
    GpuScene gs(ctx, scene);
    FrameSettings s = smallFrame(scene, 1, 160, 96);
    auto hazards = [&](bool declareRead) {
        PipelineDesc d{"light total", {findTarget(pipelineTargets(PipelineKind::Depth, 1, false), res::kDepth)}, {}};
        d.passes.push_back(std::make_unique<VisibilityPass>(ctx, gs, s, VisibilityOutput::DepthOnly));
        d.passes.push_back(std::make_unique<LightCullPass>(ctx, gs, s));
        d.passes.push_back(std::make_unique<SumTileLightsPass>(ctx, gs, s, declareRead));
        Renderer r(ctx, gs, s, std::move(d));
        const size_t before = ctx.validationMessages().size();
        r.render();
        uint32_t syncHazards = 0;
        for (size_t i = before; i < ctx.validationMessages().size(); ++i)
            syncHazards += ctx.validationMessages()[i].find("SYNC-HAZARD-READ-AFTER-WRITE") != std::string::npos;
        // The total is right when synchronized: the lists' lengths summed on the host.
        if (declareRead) {
            auto lists = readBufferAs<uint32_t>(ctx, r.graph().buffer(res::kTileLights));
            uint64_t total = 0;
            for (size_t t = 0; t < lists.size(); t += vbgl::kTileLightStride) total += lists[t];
            EXPECT_GT(total, 0u);
            EXPECT_EQ(readBufferAs<uint32_t>(ctx, r.graph().buffer(kLightTotal))[0], total);
        }
        return std::make_pair(syncHazards, ctx.validationErrors());
    };
    auto [undeclared, errorsUndeclared] = hazards(false);
    EXPECT_GE(undeclared, 1u) << "the undeclared read of the tile light lists was not reported";
    const uint32_t errorsBefore = errorsUndeclared;
    auto [declared, errorsAfter] = hazards(true);
    EXPECT_EQ(declared, 0u);
    EXPECT_EQ(errorsAfter, errorsBefore) << "the declared pipeline is not validation clean";
}

// Each built-in pipeline's list of passes: its steps in order, the timer
// scopes a frame reports (what the bench reads), its resources by name.
TEST_F(FrameGraphTest, EveryBuiltInPipelineRunsItsPasses) {
    const Scene& scene = paperScene("spheres");
    GpuScene gs(gpu(), scene);
    FrameSettings s = smallFrame(scene, 1, 64, 32);
    struct Expect {
        PipelineKind kind;
        std::vector<std::string> scopes;  // without "frame" and the per-material "shading: <name>"
        bool color, ids, counts;
    };
    for (const Expect& e : {Expect{PipelineKind::Visibility, {"visibility", "light lists", "worklist build", "worklist sort", "shading"}, true, true, true},
                            Expect{PipelineKind::GBuffer, {"gbuffer", "light lists", "lighting"}, true, false, true},
                            Expect{PipelineKind::Forward, {"depth", "light lists", "forward"}, true, false, false},
                            Expect{PipelineKind::Depth, {"depth"}, false, false, false}}) {
        auto r = makeRenderer(e.kind, gpu(), gs, s);
        // The paper strategy (FrameSettings' default) carries its name where it is not the device's default.
        const bool named = e.kind == PipelineKind::Visibility && defaultShading(gpu().info(), 1, s.width, s.height) != ShadingStrategy::Paper;
        // So does culling off (FrameSettings' default) where the device's default is occlusion.
        const bool culled = defaultCulling(gpu().info()) != Culling::Off;
        EXPECT_EQ(r->name(), pipelineName(e.kind) + (named ? ":paper" : "") + (culled ? "@off" : ""));
        FrameResult f = r->render();
        std::vector<std::string> scopes;
        uint32_t materials = 0;
        for (auto& p : f.passes) {
            if (p.name.rfind("shading: ", 0) == 0) ++materials;
            else if (p.name != "frame") scopes.push_back(p.name);
            EXPECT_GE(p.ms, 0.0) << p.name;
        }
        EXPECT_EQ(scopes, e.scopes) << r->name();
        EXPECT_EQ(materials, e.kind == PipelineKind::Visibility ? gs.usedMaterials().size() : 0u) << r->name();
        EXPECT_GT(f.frameMs, 0.0);
        EXPECT_EQ(r->visibilityIds() != nullptr, e.ids) << r->name();
        EXPECT_EQ(r->shadingCounts() != nullptr, e.counts) << r->name();
        std::vector<std::string> names;
        for (auto& res : r->resources()) {
            names.push_back(res.name);
            EXPECT_GT(res.bytes, 0u) << res.name;
        }
        EXPECT_EQ(names.front(), "depth") << r->name();
        EXPECT_EQ(std::count(names.begin(), names.end(), "color"), e.color ? 1 : 0) << r->name();
        if (e.color) {
            auto pixels = readColorRGBA8(gpu(), r->color());
            EXPECT_EQ(pixels.size(), size_t(s.width) * s.height * 4);
        } else {
            EXPECT_THROW(r->color(), Error);
        }
    }
}

// Declarations the graph refuses, each with one line naming the problem.
TEST_F(FrameGraphTest, RefusesWhatItCannotOrder) {
    auto compileError = [&](auto&& declare) -> std::string {
        FrameGraph g(gpu());
        declare(g);
        try {
            g.compile();
        } catch (const Error& e) {
            return e.what();
        }
        return "";
    };
    auto nothing = [](VkCommandBuffer) {};
    EXPECT_NE(compileError([&](FrameGraph& g) {
                  g.createBuffer("a", 4);
                  g.addStep({"reader", StepKind::Compute, {{"a", Use::StorageRead}}, {}, nothing});
              }).find("step 'reader' reads 'a', which no step writes"),
              std::string::npos);
    EXPECT_NE(compileError([&](FrameGraph& g) {
                  g.createBuffer("a", 4);
                  g.createBuffer("b", 4);
                  g.addStep({"x", StepKind::Compute, {{"a", Use::StorageRead}, {"b", Use::StorageWrite}}, {}, nothing});
                  g.addStep({"y", StepKind::Compute, {{"b", Use::StorageRead}, {"a", Use::StorageWrite}}, {}, nothing});
              }).find("cycle"),
              std::string::npos);
    EXPECT_NE(compileError([&](FrameGraph& g) {
                  g.createBuffer("a", 4);
                  g.addStep({"w", StepKind::Compute, {{"a", Use::Sampled}}, {}, nothing});
              }).find("cannot use buffer 'a' as sampled"),
              std::string::npos);
    EXPECT_NE(compileError([&](FrameGraph& g) {
                  g.addStep({"w", StepKind::Compute, {{"missing", Use::StorageWrite}}, {}, nothing});
              }).find("no resource named 'missing'"),
              std::string::npos);
    EXPECT_NE(compileError([&](FrameGraph& g) {
                  g.createImage("img", {VK_FORMAT_R32_UINT, 8, 8, 1, VK_SAMPLE_COUNT_1_BIT, 0, "img"});
                  g.addStep({"t", StepKind::Transfer, {{"img", Use::StorageWrite}}, {}, nothing});
              }).find("cannot use image 'img' as storage write"),
              std::string::npos);
}

// Resources that together exceed the device's memory are refused in one
// line naming the bytes, before any is allocated (no driver failure at
// whichever allocation comes first); one past maxMemoryAllocationSize too.
TEST_F(FrameGraphTest, RefusesResourcesPastTheDeviceMemoryBeforeAllocating) {
    const DeviceInfo& d = gpu().info();
    ASSERT_GT(d.deviceMemoryBytes, 0u);
    // 16384x16384 RGBA32F images of 4 GiB each (never created: the check comes first).
    const ImageDesc big{VK_FORMAT_R32G32B32A32_SFLOAT, 16384, 16384, 1, VK_SAMPLE_COUNT_1_BIT, 0, "big"};
    const uint64_t each = uint64_t(16384) * 16384 * 16;
    const uint32_t count = uint32_t(d.deviceMemoryBytes / each + 1);
    FrameGraph g(gpu());
    for (uint32_t i = 0; i < count; ++i) {
        ImageDesc desc = big;
        desc.name = "big " + std::to_string(i);
        g.createImage(desc.name, desc);
        g.addStep({"write " + desc.name, StepKind::Compute, {{desc.name, Use::StorageWrite}}, {}, [](VkCommandBuffer) {}});
    }
    try {
        g.compile("the test frame");
        FAIL() << "compiled " << count << " images of " << each << " bytes on a device of " << d.deviceMemoryBytes;
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(e.exitCode, 2);
        EXPECT_NE(what.find("the test frame's targets and buffers need"), std::string::npos) << what;
        EXPECT_NE(what.find(std::to_string(d.deviceMemoryBytes) + " bytes"), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
    // One image past the largest allocation the device makes, where that is below 4 GiB.
    if (d.maxAllocationBytes < each && each < d.deviceMemoryBytes) {
        FrameGraph one(gpu());
        one.createImage("big", big);
        one.addStep({"write", StepKind::Compute, {{"big", Use::StorageWrite}}, {}, [](VkCommandBuffer) {}});
        try {
            one.compile();
            FAIL() << "an image past maxMemoryAllocationSize compiled";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("maxMemoryAllocationSize"), std::string::npos) << e.what();
        }
    }
}

// The shader interface is checked against the pipeline layout: a binding of
// the wrong type, a missing binding, a wrong push-constant size fail at creation.
TEST_F(FrameGraphTest, ShaderInterfaceMismatchesFailAtPipelineCreation) {
    auto error = [](auto&& make) -> std::string {
        try {
            make();
        } catch (const Error& e) {
            return e.what();
        }
        return "";
    };
    const VkDescriptorType storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    EXPECT_NE(error([&] {
                  Pipeline p(gpu().device(), {sceneSetBindings(), {{vbgl::kBindTestInput, storage}}}, 0);
                  p.createCompute(spv::sum_tile_lights_comp);
              }).find("sum_tile_lights.comp.spv: 'Out' (set 1, binding 1) is not in the pipeline layout"),
              std::string::npos);
    EXPECT_NE(error([&] {
                  Pipeline p(gpu().device(),
                             {sceneSetBindings(),
                              {{vbgl::kBindTestInput, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE}, {vbgl::kBindTestOutput, storage}}},
                             0);
                  p.createCompute(spv::sum_tile_lights_comp);
              }).find("is a storage buffer in the shader but a storage image in the pipeline layout"),
              std::string::npos);
    EXPECT_NE(error([&] {
                  Pipeline p(gpu().device(),
                             {sceneSetBindings(), {{vbgl::kBindWorklistWork, storage}, {vbgl::kBindWorklistRecords, storage},
                                                   {vbgl::kBindWorklistTileList, storage},
                                                   {vbgl::kBindWorklistDispatch, storage},
                                                   {vbgl::kBindWorklistDraws, storage}}},
                             4);
                  p.createCompute(spv::worklist_sort_comp_plain);
              }).find("the push-constant block is 8 bytes, the pipeline layout has 4"),
              std::string::npos);
    // And the correct layouts make pipelines.
    EXPECT_EQ(error([&] {
                  Pipeline p(gpu().device(), {sceneSetBindings(), {{vbgl::kBindTestInput, storage}, {vbgl::kBindTestOutput, storage}}}, 0);
                  p.createCompute(spv::sum_tile_lights_comp);
              }),
              "");
}

// A layout or pipeline made again with the same inputs is the one made
// before (a renderer built beside another compiles only what is new); any
// input that differs makes a new one.
TEST_F(FrameGraphTest, PipelinesMadeAgainAreShared) {
    const VkDescriptorType storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    const std::vector<std::vector<BindingDesc>> sets = {sceneSetBindings(),
                                                        {{vbgl::kBindTestInput, storage}, {vbgl::kBindTestOutput, storage}}};
    auto make = [&](const std::vector<std::vector<BindingDesc>>& s, uint32_t push, uint32_t spec) {
        Pipeline p(gpu().device(), s, push);
        p.createCompute(spv::sum_tile_lights_comp, SpecConstants().set(900, spec));  // an ID the shader lacks: no effect
        return p;
    };
    const Pipeline a = make(sets, 0, 1), same = make(sets, 0, 1), otherSpec = make(sets, 0, 2);
    EXPECT_EQ(a.handle(), same.handle());
    EXPECT_EQ(a.layout(), same.layout());
    EXPECT_NE(a.handle(), otherSpec.handle());
    EXPECT_EQ(a.layout(), otherSpec.layout());
    std::vector<std::vector<BindingDesc>> more = sets;
    more[1].push_back({vbgl::kBindTestOutput + 1, storage});
    const Pipeline otherLayout = make(more, 0, 1);
    EXPECT_NE(a.layout(), otherLayout.layout());
    EXPECT_NE(a.handle(), otherLayout.handle());
    // Two renderers of one configuration: the second makes no pipeline of its own.
    const Scene& scene = paperScene("spheres");
    GpuScene gs(gpu(), scene);
    const FrameSettings s = smallFrame(scene, 1);
    auto first = makeRenderer(PipelineKind::Visibility, gpu(), gs, s);
    const size_t made = pipelineCount(gpu().device());
    auto second = makeRenderer(PipelineKind::Visibility, gpu(), gs, s);
    EXPECT_EQ(pipelineCount(gpu().device()), made);
    first->render();
    second->render();
    EXPECT_EQ(readColorRGBA8(gpu(), first->color()), readColorRGBA8(gpu(), second->color()));
}

}  // namespace
}  // namespace vb::test
