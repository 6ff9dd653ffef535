// The window's swapchain, the overlay's render pass over its images, and
// rebuilding both when the window changes size or the swapchain goes out of date.
#pragma once

#include <vector>

#include "gpu/context.h"

namespace vb::view {

enum class SurfaceFormatChoice { Srgb, Unorm };

class Swapchain {
public:
    Swapchain(const Context& ctx, bool vsync, SurfaceFormatChoice choice);
    ~Swapchain();
    Swapchain(const Swapchain&) = delete;
    Swapchain& operator=(const Swapchain&) = delete;

    // Rebuilds for a framebuffer size (the surface's own extent wins where it
    // has one); false while the surface has no area (minimised). Waits for the device.
    bool rebuild(uint32_t width, uint32_t height);
    void setVsync(bool vsync) { vsync_ = vsync; }
    bool vsync() const { return vsync_; }

    VkSwapchainKHR handle() const { return swapchain_; }
    VkFormat format() const { return format_.format; }
    bool srgb() const;  // the format encodes linear values to sRGB on write
    VkExtent2D extent() const { return extent_; }
    VkPresentModeKHR presentMode() const { return presentMode_; }
    uint32_t minImageCount() const { return minImages_; }
    uint32_t imageCount() const { return uint32_t(images_.size()); }
    VkImage image(uint32_t i) const { return images_[i]; }
    // Overlay pass: loads the image (TRANSFER_DST layout), ends in PRESENT_SRC.
    VkRenderPass renderPass() const { return renderPass_; }
    VkFramebuffer framebuffer(uint32_t i) const { return framebuffers_[i]; }
    uint32_t generation() const { return generation_; }  // increments on every rebuild

private:
    void destroyImages();
    const Context& ctx_;
    bool vsync_;
    VkSurfaceFormatKHR format_{};
    VkPresentModeKHR presentMode_ = VK_PRESENT_MODE_FIFO_KHR;
    VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
    VkExtent2D extent_{0, 0};
    uint32_t minImages_ = 2, generation_ = 0;
    std::vector<VkImage> images_;
    std::vector<VkImageView> views_;
    std::vector<VkFramebuffer> framebuffers_;
    VkRenderPass renderPass_ = VK_NULL_HANDLE;
};

const char* presentModeName(VkPresentModeKHR mode);

}  // namespace vb::view
