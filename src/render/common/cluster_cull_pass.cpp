#include "render/common/cluster_cull_pass.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "render/resource_names.h"
#include "shared/cluster.h"

namespace vb {

ClusterCullPass::ClusterCullPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s, CullStep step,
                                 bool allDraws)
    : ScenePass(ctx, scene, s), step_(step), allDraws_(allDraws) {}

uint32_t ClusterCullPass::phase() const {
    if (step_ == CullStep::Late) return vbgl::kCullPhaseLate;
    return settings_.culling == Culling::Occlusion ? vbgl::kCullPhaseEarly : vbgl::kCullPhaseFrustum;
}

void ClusterCullPass::addRuns(FrameGraph& g, const char* name, ClusterPhase phase, uint32_t mask) {
    const uint64_t slots = std::max(scene_.slotCount(), 1u), spans = std::max(scene_.spanCount(), 1u);
    auto [draws, counts] = clusterDrawNames(settings_.culling, phase);
    g.createBuffer(draws, slots * sizeof(vbgl::ClusterDrawArgs));
    g.createBuffer(counts, spans * sizeof(uint32_t));
    const size_t k = runSteps_.size();
    runSteps_.push_back({phase, mask});
    const bool culled = settings_.cullsTriangles();
    std::vector<Access> accesses = {{res::kClusterVisible, Use::StorageRead},
                                    {draws, Use::StorageWrite},
                                    {counts, Use::StorageWrite},
                                    {res::kCullStats, Use::StorageReadWrite}};
    if (culled) accesses.push_back({res::kClusterMasks, Use::StorageRead});
    g.addStep({name, StepKind::Compute, accesses, {"culling", "culling: runs"},
               [this, k, culled](VkCommandBuffer cmd) {
                   const uint32_t push[5] = {scene_.spanCount(), runSteps_[k].mask,
                                             runSteps_[k].phase == ClusterPhase::Late ? 1u : 0u, scene_.slotCount(),
                                             culled ? 1u : 0u};
                   bindSets(cmd, runs_, {scene_.sceneSet(), runSteps_[k].set});
                   pushConstants(cmd, runs_, push);
                   vkCmdDispatch(cmd, (push[0] + vbgl::kClusterCullGroup - 1) / vbgl::kClusterCullGroup, 1, 1);
               }});
}

void ClusterCullPass::declare(FrameGraph& g) {
    const uint64_t slots = std::max(scene_.slotCount(), 1u);
    const bool occlusion = settings_.culling == Culling::Occlusion;
    std::vector<Access> cull;
    if (step_ == CullStep::First) {
        g.createBuffer(res::kClusterVisible, slots * sizeof(uint32_t));
        g.createBuffer(res::kCullStats, sizeof(vbgl::CullStats));
        // Every slot is tested: the totals are known here, and an atomic
        // for each slot on the GPU is what they would cost (1.1 ms each on
        // the ecosystem on lavapipe).
        g.addStep({"cull stats clear", StepKind::Transfer, {{res::kCullStats, Use::TransferDst}}, {"culling"},
                   [this, &g](VkCommandBuffer cmd) {
                       vbgl::CullStats totals{};
                       totals.clusters = scene_.slotCount();
                       totals.triangles = uint32_t(scene_.culledIndexCount() / 3);
                       totals.frame = frame_++;
                       vkCmdUpdateBuffer(cmd, g.buffer(res::kCullStats).handle(), 0, sizeof totals, &totals);
                   }});
        // Occlusion: the early step reads what the late phase drew the frame before.
        cull = {{res::kClusterVisible, occlusion ? Use::StorageReadWrite : Use::StorageWrite},
                {res::kCullStats, Use::StorageReadWrite}};
        // (cluster_cull.comp.glsl's first variant reads the history, never the pyramid.)
        if (settings_.raster != Raster::Hardware) {
            // Each phase's clusters for the compute rasterizer, and its dispatch (x counted on the GPU).
            g.createBuffer(res::kComputeRasterList, 2 * slots * sizeof(uint32_t));
            g.createBuffer(res::kComputeRasterArgs, 2 * vbgl::kComputeRasterArgsStride * sizeof(uint32_t));
            g.addStep({"compute raster arguments clear", StepKind::Transfer, {{res::kComputeRasterArgs, Use::TransferDst}},
                       {"culling"}, [this, &g](VkCommandBuffer cmd) {
                           const uint32_t args[2 * vbgl::kComputeRasterArgsStride] = {0, 1, 1, 0, 0, 1, 1, 0};
                           vkCmdUpdateBuffer(cmd, g.buffer(res::kComputeRasterArgs).handle(), 0, sizeof args, args);
                       }});
            cull.push_back({res::kComputeRasterList, Use::StorageWrite});
            cull.push_back({res::kComputeRasterArgs, Use::StorageReadWrite});
        }
        if (occlusion) {
            g.createBuffer(res::kClusterHistory, slots * sizeof(uint32_t));
            // Nothing was visible before a renderer's first frame; later frames keep what the late phase wrote.
            g.addStep({"cluster history clear", StepKind::Transfer,
                       {{res::kClusterHistory, Use::TransferDst}, {res::kClusterVisible, Use::TransferDst}}, {"culling"},
                       [this, &g](VkCommandBuffer cmd) {
                           if (historyCleared_) return;
                           vkCmdFillBuffer(cmd, g.buffer(res::kClusterHistory).handle(), 0, VK_WHOLE_SIZE, 0);
                           vkCmdFillBuffer(cmd, g.buffer(res::kClusterVisible).handle(), 0, VK_WHOLE_SIZE, 0);
                           historyCleared_ = true;
                       }});
            cull.push_back({res::kClusterHistory, Use::StorageRead});
        }
        if (settings_.cullsTriangles()) {
            // The triangle steps' buffers; the culled index buffer is bound whole as storage.
            const uint64_t indexBytes = std::max<uint64_t>(scene_.culledIndexCount(), 1) * sizeof(uint32_t);
            if (indexBytes > ctx_.info().maxStorageBufferRange)
                throw Error(fmt::format("triangle culling: the culled index buffer ({} bytes) exceeds the device's "
                                        "maxStorageBufferRange ({} bytes); makeRenderer turns triangle culling off there",
                                        indexBytes, ctx_.info().maxStorageBufferRange), 1);
            g.createBuffer(res::kCulledIndices, indexBytes);
            g.createBuffer(res::kClusterMasks, slots * sizeof(uint32_t));
            g.createBuffer(res::kTriangleCullList, 2 * slots * sizeof(uint32_t));
            // The late test's list: at most every triangle of the slots.
            g.createBuffer(res::kTriangleTestList, std::max<uint64_t>(scene_.culledIndexCount() / 3, 1) * sizeof(uint32_t));
            g.createBuffer(res::kTriangleTestSeen, slots * sizeof(uint32_t));
            // No culled index is written before a renderer's first frame; later frames keep what the steps wrote.
            g.addStep({"culled index masks clear", StepKind::Transfer, {{res::kClusterMasks, Use::TransferDst}},
                       {"culling"}, [this, &g](VkCommandBuffer cmd) {
                           if (masksCleared_) return;
                           vkCmdFillBuffer(cmd, g.buffer(res::kClusterMasks).handle(), 0, VK_WHOLE_SIZE, 0);
                           masksCleared_ = true;
                       }});
            cull.push_back({res::kTriangleCullList, Use::StorageWrite});
        }
    } else {
        cull = {{res::kClusterVisible, Use::StorageReadWrite},
                {res::kCullStats, Use::StorageReadWrite},
                {res::kClusterHistory, Use::StorageReadWrite},
                {res::kDepthPyramid, Use::StorageRead}};
        if (settings_.cullsTriangles()) {
            cull.push_back({res::kTriangleCullList, Use::StorageReadWrite});
            cull.push_back({res::kTriangleTestList, Use::StorageWrite});
            cull.push_back({res::kTriangleTestSeen, Use::StorageWrite});
        }
        if (settings_.raster != Raster::Hardware) {
            cull.push_back({res::kComputeRasterList, Use::StorageReadWrite});
            cull.push_back({res::kComputeRasterArgs, Use::StorageReadWrite});
        }
    }
    const bool late = step_ == CullStep::Late;
    g.addStep({late ? "cluster culling: late" : occlusion ? "cluster culling: early" : "cluster culling",
               StepKind::Compute, cull, {"culling", late ? "culling: clusters late" : "culling: clusters early"},
               [this](VkCommandBuffer cmd) {
                   const uint32_t slots = scene_.slotCount();
                   if (slots == 0) return;
                   const vbgl::ClusterCullPush push = cullPush();
                   bindSets(cmd, cull_, {scene_.sceneSet(), set_});
                   pushConstants(cmd, cull_, push);
                   vkCmdDispatch(cmd, (slots + vbgl::kClusterCullGroup - 1) / vbgl::kClusterCullGroup, 1, 1);
               }});
    if (settings_.cullsTriangles()) addTriangleStep(g);
    if (!late) {
        addRuns(g, occlusion ? "cluster runs: early" : "cluster runs", occlusion ? ClusterPhase::Early : ClusterPhase::All,
                vbgl::kSlotDrawnEarly);
        return;
    }
    addRuns(g, "cluster runs: late", ClusterPhase::Late, vbgl::kSlotDrawnLate);
    if (allDraws_) addRuns(g, "cluster runs: all", ClusterPhase::All, vbgl::kSlotDrawnEarly | vbgl::kSlotDrawnLate);
}

// The triangle steps of the phase (triangle_cull.comp.glsl): they read the
// cluster step's lists and write the culled indices the draws read. The
// late phase's test comes first, its triangles an invocation each.
void ClusterCullPass::addTriangleStep(FrameGraph& g) {
    const bool late = step_ == CullStep::Late;
    // A fixed number of workgroups walk a list whose length only the GPU knows.
    auto dispatch = [this](VkCommandBuffer cmd, const Pipeline& pipeline, uint32_t entries) {
        if (entries == 0) return;
        bindSets(cmd, pipeline, {scene_.sceneSet(), triangleSet_});
        pushConstants(cmd, pipeline, cullPush());
        const uint32_t groups = (entries + vbgl::kClusterCullGroup - 1) / vbgl::kClusterCullGroup;
        vkCmdDispatch(cmd, std::min({groups, vbgl::kTriangleCullGroups, ctx_.info().maxComputeWorkGroupCountX}), 1, 1);
    };
    if (late)
        g.addStep({"triangle culling: test", StepKind::Compute,
                   {{res::kTriangleTestList, Use::StorageRead},
                    {res::kTriangleTestSeen, Use::StorageReadWrite},
                    {res::kCullStats, Use::StorageRead},
                    {res::kDepthPyramid, Use::StorageRead},
                    {res::kDepth, Use::Sampled}},
                   {"culling", "culling: triangles test"}, [this, dispatch](VkCommandBuffer cmd) {
                       dispatch(cmd, tests_, uint32_t(std::min<uint64_t>(scene_.culledIndexCount() / 3, 0xFFFFFFFFu)));
                   }});
    std::vector<Access> accesses = {{res::kTriangleCullList, Use::StorageRead},
                                    {res::kCullStats, Use::StorageReadWrite},
                                    {res::kCulledIndices, Use::StorageReadWrite},
                                    {res::kClusterMasks, Use::StorageReadWrite}};
    if (late) {
        accesses.push_back({res::kClusterVisible, Use::StorageReadWrite});
        accesses.push_back({res::kClusterHistory, Use::StorageReadWrite});
        accesses.push_back({res::kTriangleTestSeen, Use::StorageRead});
        if (settings_.raster != Raster::Hardware) {
            accesses.push_back({res::kComputeRasterList, Use::StorageReadWrite});
            accesses.push_back({res::kComputeRasterArgs, Use::StorageReadWrite});
        }
    } else {
        accesses.push_back({res::kClusterVisible, Use::StorageRead});
        accesses.push_back({res::kClusterHistory, Use::StorageRead});
    }
    g.addStep({late ? "triangle culling: late" : "triangle culling: early", StepKind::Compute, accesses,
               {"culling", late ? "culling: triangles late" : "culling: triangles early"},
               [this, dispatch](VkCommandBuffer cmd) { dispatch(cmd, triangles_, scene_.slotCount()); }});
}

vbgl::ClusterCullPush ClusterCullPass::cullPush() const {
    vbgl::ClusterCullPush push{};
    push.slotCount = scene_.slotCount();
    push.phase = phase();
    push.pyramidWidth = vbgl::depthPyramidBase(settings_.width);
    push.pyramidHeight = vbgl::depthPyramidBase(settings_.height);
    push.pyramidLevels = vbgl::depthPyramidLevels(push.pyramidWidth, push.pyramidHeight);
    push.raster = uint32_t(settings_.raster);
    push.computeArea = settings_.computeRasterArea;
    push.triangles = settings_.cullsTriangles() ? 1u : 0u;
    push.snapMargin = std::ldexp(1.0f, 1 - int(std::max(ctx_.info().subPixelPrecisionBits, 1u)));
    return push;
}

// The set both pipelines share; `phase`'s draws. Occlusion's buffers stand in
// by "cluster visibility" where a step does not read them (frustum culling).
void ClusterCullPass::bindPassSet(DescriptorWriter& w, const FrameGraph& g, ClusterPhase phase) const {
    auto [draws, counts] = clusterDrawNames(settings_.culling, phase);
    const Buffer& visible = g.buffer(res::kClusterVisible);
    const Buffer* pyramid = g.findBuffer(res::kDepthPyramid);
    const Buffer* history = g.findBuffer(res::kClusterHistory);
    const Buffer* computeList = g.findBuffer(res::kComputeRasterList);
    const Buffer* computeArgs = g.findBuffer(res::kComputeRasterArgs);
    const Buffer* list = g.findBuffer(res::kTriangleCullList);
    const Buffer* indices = g.findBuffer(res::kCulledIndices);
    const Buffer* masks = g.findBuffer(res::kClusterMasks);
    const Buffer* tests = g.findBuffer(res::kTriangleTestList);
    const Buffer* seen = g.findBuffer(res::kTriangleTestSeen);
    w.storage(vbgl::kBindClusterClusters, scene_.clusters())
        .storage(vbgl::kBindClusterSlots, scene_.clusterSlots())
        .storage(vbgl::kBindClusterDraws, g.buffer(draws))
        .storage(vbgl::kBindClusterStats, g.buffer(res::kCullStats))
        .storage(vbgl::kBindClusterVisible, visible)
        .storage(vbgl::kBindClusterSpans, scene_.clusterSpans())
        .storage(vbgl::kBindClusterCounts, g.buffer(counts))
        .storage(vbgl::kBindClusterPyramid, pyramid ? *pyramid : visible)
        .storage(vbgl::kBindClusterHistory, history ? *history : visible)
        .storage(vbgl::kBindClusterComputeList, computeList ? *computeList : visible)
        .storage(vbgl::kBindClusterComputeArgs, computeArgs ? *computeArgs : visible)
        .storage(vbgl::kBindClusterTriangleList, list ? *list : visible)
        .storage(vbgl::kBindClusterIndices, indices ? *indices : visible)
        .storage(vbgl::kBindClusterMasks, masks ? *masks : visible)
        .storage(vbgl::kBindClusterTriangleItems, tests ? *tests : visible)
        .storage(vbgl::kBindClusterTriangleSeen, seen ? *seen : visible);
}

void ClusterCullPass::build(const FrameGraph& g) {
    const VkDescriptorType storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    std::vector<BindingDesc> pass;
    for (uint32_t b : {vbgl::kBindClusterClusters, vbgl::kBindClusterSlots, vbgl::kBindClusterDraws,
                       vbgl::kBindClusterStats, vbgl::kBindClusterVisible, vbgl::kBindClusterSpans,
                       vbgl::kBindClusterCounts, vbgl::kBindClusterPyramid, vbgl::kBindClusterHistory,
                       vbgl::kBindClusterComputeList, vbgl::kBindClusterComputeArgs, vbgl::kBindClusterTriangleList,
                       vbgl::kBindClusterIndices, vbgl::kBindClusterMasks, vbgl::kBindClusterTriangleItems,
                       vbgl::kBindClusterTriangleSeen})
        pass.push_back({b, storage});
    const std::vector<std::vector<BindingDesc>> sets = {sceneSetBindings(), pass};
    cull_ = Pipeline(ctx_.device(), sets, sizeof(vbgl::ClusterCullPush));
    cull_.createCompute(step_ == CullStep::Late ? spv::cluster_cull_comp_late : spv::cluster_cull_comp_first);
    const bool late = step_ == CullStep::Late;
    if (settings_.cullsTriangles()) {
        // The late test also reads the early phase's depth, sample by sample.
        std::vector<BindingDesc> triangleSet = pass;
        if (late) triangleSet.push_back({vbgl::kBindClusterDepth, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER});
        const SpecConstants spec = SpecConstants()
                                       .set(vbgl::kSpecGeometryByAddress, scene_.geometryByAddress() ? 1u : 0u)
                                       .set(vbgl::kSpecSamples, settings_.samples);
        triangles_ = Pipeline(ctx_.device(), {sceneSetBindings(), triangleSet}, sizeof(vbgl::ClusterCullPush));
        triangles_.createCompute(late ? spv::triangle_cull_comp_late : spv::triangle_cull_comp_early, spec);
        if (late) {
            tests_ = Pipeline(ctx_.device(), {sceneSetBindings(), triangleSet}, sizeof(vbgl::ClusterCullPush));
            tests_.createCompute(settings_.samples > 1 ? spv::triangle_cull_comp_test_ms1 : spv::triangle_cull_comp_test_ms0,
                                 spec);
        }
    }
    runs_ = Pipeline(ctx_.device(), sets, 5 * sizeof(uint32_t));
    runs_.createCompute(spv::cluster_runs_comp);
    pool_ = DescriptorPool(ctx_.device(), uint32_t(2 + runSteps_.size()));
    set_ = pool_.allocate(cull_.setLayout(vbgl::kSetPass));
    DescriptorWriter w(set_);
    bindPassSet(w, g, runSteps_.front().phase);
    w.update(ctx_.device());
    if (settings_.cullsTriangles()) {
        triangleSet_ = pool_.allocate(triangles_.setLayout(vbgl::kSetPass));
        DescriptorWriter tw(triangleSet_);
        bindPassSet(tw, g, runSteps_.front().phase);
        if (late)
            tw.sampled(vbgl::kBindClusterDepth, g.image(res::kDepth).view(), FrameGraph::layout(Use::Sampled),
                       scene_.nearestSampler());
        tw.update(ctx_.device());
    }
    for (Runs& r : runSteps_) {
        r.set = pool_.allocate(runs_.setLayout(vbgl::kSetPass));
        DescriptorWriter rw(r.set);
        bindPassSet(rw, g, r.phase);
        rw.update(ctx_.device());
    }
}

}  // namespace vb
