// Order-independent transparency (paper §1 leaves transparency open, §4
// names order-independent transparency among what cheap visibility samples
// enable): per-pixel linked lists of the transparent layers' visibility IDs
// (Yang et al. 2010; The Forge's first visibility buffer).
#include "render/visibility/oit_visibility_pass.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "render/resource_names.h"
#include "render/visibility/visibility_pass.h"

namespace vb {

uint32_t OitVisibilityPass::capacity(const DeviceInfo& device, const FrameSettings& s) {
    const double wanted = std::ceil(double(s.width) * s.height * std::max(0.0f, s.oitNodesPerPixel));
    const double reach = double(device.maxStorageBufferRange / sizeof(vbgl::OitNode));
    // kOitEnd is never an index.
    return uint32_t(std::clamp(wanted, 1.0, std::min(reach, double(vbgl::kOitEnd - 1))));
}

OitVisibilityPass::OitVisibilityPass(const Context& ctx, const GpuScene& scene, const FrameSettings& s)
    : ScenePass(ctx, scene, s), capacity_(capacity(ctx.info(), s)) {
    if (!ctx.info().fragmentStores)
        throw Error(fmt::format("--transparency oit needs fragmentStoresAndAtomics; device '{}' lacks it", ctx.info().name));
    if (scene.ids().wide)
        throw Error(fmt::format("--transparency oit stores 32-bit visibility IDs; scene '{}' needs 64-bit ones{}",
                                scene.scene().name, scene.ids().patchUv ? " (its patches' UVs)" : ""));
}

void OitVisibilityPass::declare(FrameGraph& g) {
    g.createBuffer(res::kOitHeads, uint64_t(settings_.width) * settings_.height * 4);
    g.createBuffer(res::kOitNodes, uint64_t(capacity_) * sizeof(vbgl::OitNode));
    g.createBuffer(res::kOitCounters, sizeof(vbgl::OitCounters));
    g.addStep({"transparent lists clear", StepKind::Transfer,
               {{res::kOitHeads, Use::TransferDst}, {res::kOitCounters, Use::TransferDst}}, {"transparent visibility"},
               [&g](VkCommandBuffer cmd) {
                   vkCmdFillBuffer(cmd, g.buffer(res::kOitHeads).handle(), 0, VK_WHOLE_SIZE, vbgl::kOitEnd);
                   vkCmdFillBuffer(cmd, g.buffer(res::kOitCounters).handle(), 0, VK_WHOLE_SIZE, 0);
               }});
    g.addStep({"transparent visibility", StepKind::Graphics,
               {{res::kDepth, Use::DepthTest}, {res::kOitHeads, Use::StorageReadWrite},
                {res::kOitNodes, Use::StorageWrite}, {res::kOitCounters, Use::StorageReadWrite}},
               {"transparent visibility"}, [this, &g](VkCommandBuffer cmd) { record(cmd, g); }});
}

void OitVisibilityPass::build(const FrameGraph& g) {
    using namespace vbgl;
    pipeline_ = Pipeline(ctx_.device(),
                         {sceneSetBindings(),
                          oitListBindings(),
                          materialSetBindings()},
                         sizeof(VisibilityDraw));
    Pipeline::GraphicsDesc d;
    d.vertex = spv::visibility_pass_vert_masked;  // position and the base texture's coordinates
    d.fragment = spv::oit_visibility_frag;
    d.depthFormat = g.imageDesc(res::kDepth).format;
    d.samples = VkSampleCountFlagBits(settings_.samples);
    d.depthCompare = VK_COMPARE_OP_LESS_OR_EQUAL;  // as the sorted pass: coplanar decals show over their surface
    d.depthWrite = false;
    d.vertexBindings = {{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX}};
    d.vertexAttributes = {{kAttribPosition, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
                          {kAttribUv, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv)}};
    d.spec.set(kSpecTriBits, scene_.ids().triangleBits).set(kSpecOitCapacity, capacity_);
    pipeline_.createGraphics(d);
    pool_ = DescriptorPool(ctx_.device(), 1);
    set_ = pool_.allocate(pipeline_.setLayout(kSetPass));
    DescriptorWriter w(set_);
    writeOitLists(w, g).update(ctx_.device());
}

std::vector<BindingDesc> oitListBindings() {
    const VkDescriptorType storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    return {{vbgl::kBindOitHeads, storage}, {vbgl::kBindOitNodes, storage}, {vbgl::kBindOitCounters, storage}};
}

DescriptorWriter& writeOitLists(DescriptorWriter& w, const FrameGraph& g) {
    return w.storage(vbgl::kBindOitHeads, g.buffer(res::kOitHeads))
        .storage(vbgl::kBindOitNodes, g.buffer(res::kOitNodes))
        .storage(vbgl::kBindOitCounters, g.buffer(res::kOitCounters));
}

void OitVisibilityPass::record(VkCommandBuffer cmd, const FrameGraph& g) const {
    VkRenderingAttachmentInfo depth = attachmentInfo(g.image(res::kDepth).view(), FrameGraph::layout(Use::DepthTest),
                                                     VK_ATTACHMENT_LOAD_OP_LOAD, VK_ATTACHMENT_STORE_OP_NONE);
    beginRendering(cmd, settings_.width, settings_.height, {}, &depth);
    VkDeviceSize zero = 0;
    VkBuffer vb = scene_.vertexBuffer().handle();
    vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &zero);
    vkCmdBindIndexBuffer(cmd, scene_.indexBuffer().handle(), 0, VK_INDEX_TYPE_UINT32);
    // Any order: the lists are sorted by depth later.
    VisibilityDrawState state;
    for (uint32_t i : scene_.transparentInstances()) {
        state.prepare(cmd, scene_, i, pipeline_, true, set_);
        const GpuScene::Draw& d = scene_.draws()[i];
        vkCmdDrawIndexed(cmd, d.indexCount, 1, d.firstIndex, d.vertexOffset, 0);
    }
    vkCmdEndRendering(cmd);
}

}  // namespace vb
