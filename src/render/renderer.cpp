#include "render/renderer.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/packing.hpp>

#include <fmt/format.h>

namespace vb {

uint8_t linearToSrgb8(float v) {
    v = std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f);
    float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
    return uint8_t(std::lround(s * 255.0f));
}

namespace {
// A 1-sample image the frame graph exported in GENERAL layout, copied to a host buffer.
Buffer copyToHost(const Context& ctx, const Image& image, VkImageAspectFlags aspect, uint32_t texelBytes, const char* name) {
    const ImageDesc& d = image.desc();
    Buffer host(ctx, uint64_t(d.width) * d.height * texelBytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, Memory::Host, name);
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        // The frame graph leaves exported images visible to every command (Renderer's exports).
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
        VkBufferImageCopy region{};
        region.imageSubresource = {aspect, 0, 0, 1};
        region.imageExtent = {d.width, d.height, 1};
        vkCmdCopyImageToBuffer(cmd, image.handle(), VK_IMAGE_LAYOUT_GENERAL, host.handle(), 1, &region);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                      VK_ACCESS_2_HOST_READ_BIT);
    });
    return host;
}
}  // namespace

std::vector<uint8_t> readColorRGBA8(const Context& ctx, const Image& color) {
    const ImageDesc& d = color.desc();
    Buffer host = copyToHost(ctx, color, VK_IMAGE_ASPECT_COLOR_BIT, 8, "color readback");
    const uint16_t* half = static_cast<const uint16_t*>(host.mapped());
    std::vector<uint8_t> out(uint64_t(d.width) * d.height * 4);
    for (uint64_t i = 0; i < uint64_t(d.width) * d.height; ++i) {
        for (int c = 0; c < 3; ++c) out[4 * i + c] = linearToSrgb8(glm::unpackHalf1x16(half[4 * i + c]));
        out[4 * i + 3] = 255;
    }
    return out;
}

Renderer::Renderer(const Context& ctx, GpuScene& scene, const FrameSettings& s, PipelineDesc desc)
    : ctx_(ctx), scene_(scene), settings_(s), name_(std::move(desc.name)), passes_(std::move(desc.passes)), graph_(ctx) {
    ctx.requireSamples(s.samples);
    checkTessellation(ctx.info(), scene.scene(), s);
    for (const TargetDesc& t : desc.targets)
        graph_.createImage(t.name, {t.format, s.width, s.height, 1, VkSampleCountFlagBits(t.samples), 0, t.name});
    for (auto& p : passes_) p->declare(graph_);
    // Read after the frame: the color by copies and blits, the IDs by the readback shader.
    if (graph_.has(res::kColor)) graph_.exportImage(res::kColor, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    if (graph_.has(res::kDepth) && s.samples == 1 && s.depthReadback)  // readDepth: a 1-sample image copies to a buffer
        graph_.exportImage(res::kDepth, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    if (graph_.has(res::kVisibilityIds))
        graph_.exportImage(res::kVisibilityIds, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_IMAGE_USAGE_SAMPLED_BIT);
    graph_.compile(fmt::format("the {}x{} {}-spp frame", s.width, s.height, s.samples));
    for (auto& p : passes_) p->build(graph_);
    timer_ = std::make_unique<GpuTimer>(ctx, graph_.scopeCount() + 1);  // + the "frame" scope
}

Renderer::~Renderer() = default;

FrameResult Renderer::render() {
    scene_.setFrame(scene_.frameConstants(settings_));
    ctx_.submitAndWait([&](VkCommandBuffer cmd) {
        timer_->reset(cmd);
        uint32_t frame = timer_->begin(cmd, "frame");
        graph_.execute(cmd, *timer_);
        timer_->end(cmd, frame);
    });
    FrameResult r;
    // A pass recorded in two phases (occlusion culling) opens its scope twice: one time, summed.
    for (const PassTime& t : timer_->results()) {
        auto same = std::find_if(r.passes.begin(), r.passes.end(), [&](const PassTime& p) { return p.name == t.name; });
        if (same == r.passes.end()) r.passes.push_back(t);
        else same->ms += t.ms;
    }
    for (auto& p : r.passes)
        if (p.name == "frame") r.frameMs = p.ms;
    return r;
}

std::vector<float> readDepth(const Context& ctx, const Renderer& pipeline) {
    const Image* depth = pipeline.graph().findImage(res::kDepth);
    if (!depth || pipeline.settings().samples != 1 || !pipeline.settings().depthReadback)
        throw Error(fmt::format("the {} pipeline has no 1-sample depth buffer made readable (FrameSettings::depthReadback)",
                                pipeline.name()), 1);
    const ImageDesc& d = depth->desc();
    Buffer host = copyToHost(ctx, *depth, VK_IMAGE_ASPECT_DEPTH_BIT, 4, "depth readback");
    const float* p = static_cast<const float*>(host.mapped());
    return std::vector<float>(p, p + size_t(d.width) * d.height);
}

uint64_t Renderer::renderCountingPrimitives() {
    if (!ctx_.info().pipelineStatistics)
        throw Error(fmt::format("device '{}' lacks pipelineStatisticsQuery: cannot count rasterized triangles", ctx_.info().name));
    VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qi.queryType = VK_QUERY_TYPE_PIPELINE_STATISTICS;
    qi.queryCount = 1;
    qi.pipelineStatistics = VK_QUERY_PIPELINE_STATISTIC_CLIPPING_INVOCATIONS_BIT;
    VkQueryPool pool;
    VK_CHECK(vkCreateQueryPool(ctx_.device(), &qi, nullptr, &pool));
    scene_.setFrame(scene_.frameConstants(settings_));
    ctx_.submitAndWait([&](VkCommandBuffer cmd) {
        vkCmdResetQueryPool(cmd, pool, 0, 1);
        timer_->reset(cmd);
        vkCmdBeginQuery(cmd, pool, 0, 0);
        graph_.execute(cmd, *timer_);
        vkCmdEndQuery(cmd, pool, 0);
    });
    uint64_t count = 0;
    VkResult r = vkGetQueryPoolResults(ctx_.device(), pool, 0, 1, sizeof count, &count, sizeof count,
                                       VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT);
    vkDestroyQueryPool(ctx_.device(), pool, nullptr);
    VK_CHECK(r);
    return count;
}

uint64_t countRasterizedTriangles(const Context& ctx, GpuScene& scene, const FrameSettings& settings) {
    return makeRenderer(PipelineKind::Depth, ctx, scene, settings)->renderCountingPrimitives();
}

std::vector<ResourceInfo> Renderer::resources() const {
    std::vector<ResourceInfo> out;
    for (auto& [name, bytes] : graph_.resourceBytes()) out.push_back({name, bytes});
    return out;
}

const Image& Renderer::color() const {
    const Image* c = graph_.findImage(res::kColor);
    if (!c) throw Error(fmt::format("the {} pipeline renders no image (use it for timings)", name_));
    return *c;
}

std::unique_ptr<Renderer> makeRenderer(PipelineKind kind, const Context& ctx, GpuScene& scene, const FrameSettings& settings) {
    FrameSettings s = settings;
    // The triangle steps bind the culled index buffer whole, and their test
    // names a triangle by its slot in 32 bits: a scene past
    // maxStorageBufferRange or with more slots is culled cluster by cluster only.
    if (s.cullsTriangles() && scene.culledIndexCount() * sizeof(uint32_t) > ctx.info().maxStorageBufferRange) {
        fmt::print(stderr, "note: triangle culling off: the culled index buffer ({} bytes) exceeds maxStorageBufferRange\n",
                   scene.culledIndexCount() * sizeof(uint32_t));
        s.triangleCulling = false;
    }
    if (s.cullsTriangles() && scene.slotCount() > vbgl::kTriangleTestMaxSlots) {
        fmt::print(stderr, "note: triangle culling off: {} cluster slots exceed the triangle test's {}\n", scene.slotCount(),
                   vbgl::kTriangleTestMaxSlots);
        s.triangleCulling = false;
    }
    return std::make_unique<Renderer>(ctx, scene, s, pipelineDesc(kind, ctx, scene, s));
}

}  // namespace vb
