#include "render/renderer.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/packing.hpp>

#include "render/gbuffer/gbuffer_pipeline.h"
#include "render/forward/forward_pipeline.h"
#include "render/visibility/visibility_pipeline.h"

namespace vb {

uint8_t linearToSrgb8(float v) {
    v = std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f);
    float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
    return uint8_t(std::lround(s * 255.0f));
}

std::vector<uint8_t> readColorRGBA8(const Context& ctx, const Image& color) {
    const ImageDesc& d = color.desc();
    Buffer host(ctx, uint64_t(d.width) * d.height * 8, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, "color readback");
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {d.width, d.height, 1};
        vkCmdCopyImageToBuffer(cmd, color.handle(), VK_IMAGE_LAYOUT_GENERAL, host.handle(), 1, &region);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                      VK_ACCESS_2_HOST_READ_BIT);
    });
    const uint16_t* half = static_cast<const uint16_t*>(host.mapped());
    std::vector<uint8_t> out(uint64_t(d.width) * d.height * 4);
    for (uint64_t i = 0; i < uint64_t(d.width) * d.height; ++i) {
        for (int c = 0; c < 3; ++c) out[4 * i + c] = linearToSrgb8(glm::unpackHalf1x16(half[4 * i + c]));
        out[4 * i + 3] = 255;
    }
    return out;
}

FrameResult timedFrame(const Context& ctx, GpuScene& scene, const FrameSettings& settings, GpuTimer& timer,
                       const std::function<void(VkCommandBuffer)>& passes) {
    scene.setFrame(scene.frameConstants(settings));
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        timer.reset(cmd);
        uint32_t frame = timer.begin(cmd, "frame");
        passes(cmd);
        timer.end(cmd, frame);
    });
    return frameResult(timer.results());
}

FrameResult frameResult(std::vector<PassTime> passes) {
    FrameResult r;
    r.passes = std::move(passes);
    for (auto& p : r.passes)
        if (p.name == "frame") r.frameMs = p.ms;
    return r;
}

Image makeTarget(const Context& ctx, const TargetDesc& d, uint32_t width, uint32_t height, VkImageUsageFlags usage) {
    return Image(ctx, {d.format, width, height, 1, VkSampleCountFlagBits(d.samples), usage, d.name});
}

std::vector<ResourceInfo> targetResources(const std::vector<TargetDesc>& targets, uint32_t width, uint32_t height) {
    std::vector<ResourceInfo> out;
    for (auto& t : targets) out.push_back({t.name, t.bytes(width, height)});
    return out;
}

std::unique_ptr<Renderer> makeRenderer(PipelineKind kind, const Context& ctx, GpuScene& scene, const FrameSettings& s) {
    switch (kind) {
        case PipelineKind::Visibility: return std::make_unique<VisibilityPipeline>(ctx, scene, s);
        case PipelineKind::GBuffer: return std::make_unique<GBufferPipeline>(ctx, scene, s);
        case PipelineKind::Forward: return std::make_unique<ForwardPipeline>(ctx, scene, s, false);
        case PipelineKind::Depth: return std::make_unique<ForwardPipeline>(ctx, scene, s, true);
    }
    return nullptr;
}

}  // namespace vb
