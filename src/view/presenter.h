// Puts a rendered picture on the window: acquire a swapchain image, blit the
// renderer's linear RGBA16F color (or a CPU debug view) onto it, draw the
// overlay, present. One frame in flight: the renderers wait for their own
// frames anyway, and waiting here keeps every image free for the next frame.
#pragma once

#include <functional>

#include "core/image_io.h"
#include "gpu/resources.h"
#include "view/swapchain.h"

namespace vb::view {

enum class PresentStatus { Ok, Rebuild };  // Rebuild: out of date or suboptimal, rebuild the swapchain

class Presenter {
public:
    Presenter(const Context& ctx, Swapchain& swapchain);
    ~Presenter();
    Presenter(const Presenter&) = delete;
    Presenter& operator=(const Presenter&) = delete;

    // The picture: a renderer's color image (GENERAL layout), or sRGB RGBA8
    // pixels from the CPU (debug views) uploaded here.
    struct Source {
        const Image* color = nullptr;
        const Rgba8Image* pixels = nullptr;
    };
    // `overlay` records into the overlay render pass. With `capture`, the
    // finished swapchain image (picture and overlay) is read back into it.
    PresentStatus present(const Source& source, const std::function<void(VkCommandBuffer)>& overlay,
                          Rgba8Image* capture = nullptr);

private:
    void ensureImages(uint32_t pictureW, uint32_t pictureH, const Source& src);
    const Context& ctx_;
    Swapchain& swapchain_;
    VkCommandPool pool_ = VK_NULL_HANDLE;
    VkCommandBuffer cmd_ = VK_NULL_HANDLE;
    VkFence fence_ = VK_NULL_HANDLE;
    VkSemaphore acquired_ = VK_NULL_HANDLE;
    std::vector<VkSemaphore> rendered_;  // one per swapchain image: present may still hold the last one
    VkFormat srgbSibling_ = VK_FORMAT_UNDEFINED;  // for UNORM swapchains: blit encodes into this, then copy
    Image encoded_;                               // swapchain-sized, srgbSibling_
    Image upload_;                                // debug view pixels, R8G8B8A8_SRGB
    Buffer uploadStaging_, captureBuffer_;
    VkFilter filter_ = VK_FILTER_LINEAR;
};

}  // namespace vb::view
