#include "view/presenter.h"

#include <cstdio>
#include <cstring>

#include <fmt/format.h>

namespace vb::view {

namespace {

VkFormat srgbSiblingOf(VkFormat f) {
    switch (f) {
        case VK_FORMAT_B8G8R8A8_UNORM: return VK_FORMAT_B8G8R8A8_SRGB;
        case VK_FORMAT_R8G8B8A8_UNORM: return VK_FORMAT_R8G8B8A8_SRGB;
        case VK_FORMAT_A8B8G8R8_UNORM_PACK32: return VK_FORMAT_A8B8G8R8_SRGB_PACK32;
        default: return VK_FORMAT_UNDEFINED;
    }
}

// Transfers only; SAMPLED because vb::Image always makes a view, which needs a view-able usage.
constexpr VkImageUsageFlags kImageUsage =
    VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;

bool bgra(VkFormat f) { return f == VK_FORMAT_B8G8R8A8_UNORM || f == VK_FORMAT_B8G8R8A8_SRGB; }

VkFormatFeatureFlags optimalFeatures(VkPhysicalDevice pd, VkFormat f) {
    VkFormatProperties p;
    vkGetPhysicalDeviceFormatProperties(pd, f, &p);
    return p.optimalTilingFeatures;
}

void require(VkPhysicalDevice pd, VkFormat f, VkFormatFeatureFlags need, const char* what) {
    if ((optimalFeatures(pd, f) & need) != need)
        throw Error(fmt::format("this device cannot {} (format {} lacks the features)", what, int(f)));
}

}  // namespace

Presenter::Presenter(const Context& ctx, Swapchain& swapchain) : ctx_(ctx), swapchain_(swapchain) {
    VkDevice dev = ctx.device();
    VkPhysicalDevice pd = ctx.physical();
    // Blits convert formats and scale (resolution scale); query what they need.
    require(pd, VK_FORMAT_R16G16B16A16_SFLOAT, VK_FORMAT_FEATURE_BLIT_SRC_BIT, "blit the rendered color");
    require(pd, VK_FORMAT_R8G8B8A8_SRGB, VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_TRANSFER_DST_BIT,
            "show the debug views");
    const VkFormat sc = swapchain.format();
    if (!swapchain.srgb()) srgbSibling_ = srgbSiblingOf(sc);
    if (srgbSibling_ != VK_FORMAT_UNDEFINED &&
        (optimalFeatures(pd, srgbSibling_) & (VK_FORMAT_FEATURE_BLIT_DST_BIT | VK_FORMAT_FEATURE_TRANSFER_SRC_BIT)) !=
            (VK_FORMAT_FEATURE_BLIT_DST_BIT | VK_FORMAT_FEATURE_TRANSFER_SRC_BIT))
        srgbSibling_ = VK_FORMAT_UNDEFINED;
    if (srgbSibling_ == VK_FORMAT_UNDEFINED) {
        require(pd, sc, VK_FORMAT_FEATURE_BLIT_DST_BIT, "blit onto the window's swapchain images");
        if (!swapchain.srgb())
            std::fprintf(stderr, "visbuf view: warning: swapchain format %d is not sRGB and has no sRGB sibling; "
                                 "the picture is shown without sRGB encoding\n", int(sc));
    }
    const VkFormatFeatureFlags linear = VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
    if (!(optimalFeatures(pd, VK_FORMAT_R16G16B16A16_SFLOAT) & linear) || !(optimalFeatures(pd, VK_FORMAT_R8G8B8A8_SRGB) & linear))
        filter_ = VK_FILTER_NEAREST;

    VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pci.queueFamilyIndex = ctx.queueFamily();
    VK_CHECK(vkCreateCommandPool(dev, &pci, nullptr, &pool_));
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = pool_;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    VK_CHECK(vkAllocateCommandBuffers(dev, &ai, &cmd_));
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VK_CHECK(vkCreateFence(dev, &fci, nullptr, &fence_));
    VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VK_CHECK(vkCreateSemaphore(dev, &sci, nullptr, &acquired_));
}

Presenter::~Presenter() {
    VkDevice dev = ctx_.device();
    vkDeviceWaitIdle(dev);
    for (auto s : rendered_) vkDestroySemaphore(dev, s, nullptr);
    vkDestroySemaphore(dev, acquired_, nullptr);
    vkDestroyFence(dev, fence_, nullptr);
    vkDestroyCommandPool(dev, pool_, nullptr);
}

void Presenter::ensureImages(uint32_t w, uint32_t h, const Source& src) {
    const VkExtent2D e = swapchain_.extent();
    if (srgbSibling_ != VK_FORMAT_UNDEFINED &&
        (!encoded_ || encoded_.desc().width != e.width || encoded_.desc().height != e.height))
        encoded_ = Image(ctx_, {srgbSibling_, e.width, e.height, 1, VK_SAMPLE_COUNT_1_BIT,
                                kImageUsage, "viewer sRGB encode"});
    if (src.pixels && (!upload_ || upload_.desc().width != w || upload_.desc().height != h)) {
        upload_ = Image(ctx_, {VK_FORMAT_R8G8B8A8_SRGB, w, h, 1, VK_SAMPLE_COUNT_1_BIT,
                               kImageUsage, "viewer debug view"});
        uploadStaging_ = Buffer(ctx_, uint64_t(w) * h * 4, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, Memory::Host, "viewer debug view staging");
    }
    // More swapchain images than semaphores: add some (never destroyed while a present may hold one).
    VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    while (rendered_.size() < swapchain_.imageCount()) {
        VkSemaphore s;
        VK_CHECK(vkCreateSemaphore(ctx_.device(), &sci, nullptr, &s));
        rendered_.push_back(s);
    }
}

PresentStatus Presenter::present(const Source& src, const std::function<void(VkCommandBuffer)>& overlay,
                                 Rgba8Image* capture) {
    VkDevice dev = ctx_.device();
    uint32_t index = 0;
    VkResult acquire = vkAcquireNextImageKHR(dev, swapchain_.handle(), UINT64_MAX, acquired_, VK_NULL_HANDLE, &index);
    if (acquire == VK_ERROR_OUT_OF_DATE_KHR) return PresentStatus::Rebuild;  // nothing signalled, nothing to undo
    if (acquire != VK_SUBOPTIMAL_KHR) VK_CHECK(acquire);

    const uint32_t pw = src.pixels ? src.pixels->width : src.color->desc().width;
    const uint32_t ph = src.pixels ? src.pixels->height : src.color->desc().height;
    ensureImages(pw, ph, src);
    const VkExtent2D e = swapchain_.extent();
    const VkImage target = swapchain_.image(index);

    VK_CHECK(vkResetCommandBuffer(cmd_, 0));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd_, &bi));

    VkImage from = VK_NULL_HANDLE;
    VkImageLayout fromLayout = VK_IMAGE_LAYOUT_GENERAL;
    if (src.pixels) {
        std::memcpy(uploadStaging_.mapped(), src.pixels->pixels.data(), size_t(pw) * ph * 4);
        imageBarrier(cmd_, upload_.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                     VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_COPY_BIT,
                     VK_ACCESS_2_TRANSFER_WRITE_BIT);
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {pw, ph, 1};
        vkCmdCopyBufferToImage(cmd_, uploadStaging_.handle(), upload_.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
        imageBarrier(cmd_, upload_.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                     VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
        from = upload_.handle();
        fromLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    } else {
        // The renderer's frame finished (it waits); order its writes before the blit's reads.
        memoryBarrier(cmd_, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
        from = src.color->handle();
    }

    // The swapchain image's old contents are not needed (UNDEFINED); the
    // acquire semaphore is waited for at the transfer stage this barrier starts from.
    imageBarrier(cmd_, target, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                 VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, 0, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                 VK_ACCESS_2_TRANSFER_WRITE_BIT);
    VkImageBlit blit{};
    blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.srcOffsets[1] = {int32_t(pw), int32_t(ph), 1};
    blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.dstOffsets[1] = {int32_t(e.width), int32_t(e.height), 1};
    const VkFilter filter = (pw == e.width && ph == e.height) ? VK_FILTER_NEAREST : filter_;
    if (encoded_) {
        // UNORM swapchain: the blit encodes to sRGB in an sRGB image of the same layout, a copy moves the bytes.
        imageBarrier(cmd_, encoded_.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                     VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, 0,
                     VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
        vkCmdBlitImage(cmd_, from, fromLayout, encoded_.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, filter);
        imageBarrier(cmd_, encoded_.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                     VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
        VkImageCopy copy{};
        copy.srcSubresource = copy.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        copy.extent = {e.width, e.height, 1};
        vkCmdCopyImage(cmd_, encoded_.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target,
                       VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
    } else {
        vkCmdBlitImage(cmd_, from, fromLayout, target, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, filter);
    }

    VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    rp.renderPass = swapchain_.renderPass();
    rp.framebuffer = swapchain_.framebuffer(index);
    rp.renderArea = {{0, 0}, e};
    vkCmdBeginRenderPass(cmd_, &rp, VK_SUBPASS_CONTENTS_INLINE);
    overlay(cmd_);
    vkCmdEndRenderPass(cmd_);

    if (capture) {
        if (!captureBuffer_ || captureBuffer_.size() < uint64_t(e.width) * e.height * 4)
            captureBuffer_ = Buffer(ctx_, uint64_t(e.width) * e.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, Memory::Host,
                                    "viewer capture");
        imageBarrier(cmd_, target, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                     VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                     VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {e.width, e.height, 1};
        vkCmdCopyImageToBuffer(cmd_, target, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, captureBuffer_.handle(), 1, &region);
        imageBarrier(cmd_, target, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                     VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_PIPELINE_STAGE_2_COPY_BIT, 0, VK_PIPELINE_STAGE_2_NONE, 0);
        memoryBarrier(cmd_, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                      VK_ACCESS_2_HOST_READ_BIT);
    }
    VK_CHECK(vkEndCommandBuffer(cmd_));

    VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    wait.semaphore = acquired_;
    wait.stageMask = VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT;
    VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    signal.semaphore = rendered_[index];
    signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    VkCommandBufferSubmitInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cbi.commandBuffer = cmd_;
    VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    si.waitSemaphoreInfoCount = 1;
    si.pWaitSemaphoreInfos = &wait;
    si.commandBufferInfoCount = 1;
    si.pCommandBufferInfos = &cbi;
    si.signalSemaphoreInfoCount = 1;
    si.pSignalSemaphoreInfos = &signal;
    VK_CHECK(vkQueueSubmit2(ctx_.queue(), 1, &si, fence_));

    VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    pi.waitSemaphoreCount = 1;
    pi.pWaitSemaphores = &rendered_[index];
    VkSwapchainKHR sc = swapchain_.handle();
    pi.swapchainCount = 1;
    pi.pSwapchains = &sc;
    pi.pImageIndices = &index;
    VkResult presented = vkQueuePresentKHR(ctx_.queue(), &pi);
    VK_CHECK(vkWaitForFences(dev, 1, &fence_, VK_TRUE, UINT64_MAX));
    VK_CHECK(vkResetFences(dev, 1, &fence_));
    if (presented != VK_SUCCESS && presented != VK_SUBOPTIMAL_KHR && presented != VK_ERROR_OUT_OF_DATE_KHR)
        VK_CHECK(presented);

    if (capture) {
        const uint8_t* p = static_cast<const uint8_t*>(captureBuffer_.mapped());
        capture->width = e.width;
        capture->height = e.height;
        capture->pixels.assign(p, p + size_t(e.width) * e.height * 4);
        const bool swap = bgra(swapchain_.format());
        for (size_t i = 0; i < capture->pixels.size(); i += 4) {
            if (swap) std::swap(capture->pixels[i], capture->pixels[i + 2]);
            capture->pixels[i + 3] = 255;
        }
    }
    return (acquire == VK_SUBOPTIMAL_KHR || presented != VK_SUCCESS) ? PresentStatus::Rebuild : PresentStatus::Ok;
}

}  // namespace vb::view
