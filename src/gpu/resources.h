// Buffers and images with dedicated allocations (a renderer this size needs no
// allocator), staging uploads and readbacks.
#pragma once

#include <cstring>
#include <string>
#include <vector>

#include "gpu/context.h"

namespace vb {

// Where a buffer lives: device-local, or host-visible, mapped and coherent
// (readback and small per-frame data).
enum class Memory { Device, Host };

class Buffer {
public:
    Buffer() = default;
    Buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, Memory memory, std::string name);
    ~Buffer();
    Buffer(Buffer&& o) noexcept { *this = std::move(o); }
    Buffer& operator=(Buffer&& o) noexcept;

    VkBuffer handle() const { return buffer_; }
    VkDeviceSize size() const { return size_; }
    void* mapped() const { return mapped_; }
    // Shaders' pointer to it (buffers made with VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT).
    VkDeviceAddress address() const { return address_; }
    const std::string& name() const { return name_; }
    explicit operator bool() const { return buffer_ != VK_NULL_HANDLE; }

private:
    VkDevice device_ = VK_NULL_HANDLE;
    VkBuffer buffer_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    VkDeviceSize size_ = 0;
    void* mapped_ = nullptr;
    VkDeviceAddress address_ = 0;
    std::string name_;
};

struct ImageDesc {
    VkFormat format = VK_FORMAT_UNDEFINED;
    uint32_t width = 1, height = 1, mipLevels = 1;
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
    VkImageUsageFlags usage = 0;
    std::string name;
};

// The memory an image or buffer would take, asked of the device before
// anything is created (maintenance4, core in Vulkan 1.3).
VkDeviceSize imageMemoryBytes(const Context& ctx, const ImageDesc& desc);
VkDeviceSize bufferMemoryBytes(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage);

class Image {
public:
    Image() = default;
    Image(const Context& ctx, const ImageDesc& desc);
    ~Image();
    Image(Image&& o) noexcept { *this = std::move(o); }
    Image& operator=(Image&& o) noexcept;

    VkImage handle() const { return image_; }
    VkImageView view() const { return view_; }
    const ImageDesc& desc() const { return desc_; }
    VkImageAspectFlags aspect() const;
    VkDeviceSize bytes() const { return bytes_; }  // allocation size
    explicit operator bool() const { return image_ != VK_NULL_HANDLE; }

private:
    VkDevice device_ = VK_NULL_HANDLE;
    VkImage image_ = VK_NULL_HANDLE;
    VkImageView view_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    VkDeviceSize bytes_ = 0;
    ImageDesc desc_;
};

// Bytes per texel of the formats the renderer creates.
uint32_t formatBytes(VkFormat format);

// Device-local buffer filled from `data` through a staging buffer.
Buffer uploadBuffer(const Context& ctx, const void* data, VkDeviceSize size, VkBufferUsageFlags usage, std::string name);
template <class T>
Buffer uploadVector(const Context& ctx, const std::vector<T>& v, VkBufferUsageFlags usage, std::string name) {
    T dummy{};
    return v.empty() ? uploadBuffer(ctx, &dummy, sizeof(T), usage, std::move(name))
                     : uploadBuffer(ctx, v.data(), v.size() * sizeof(T), usage, std::move(name));
}

// Copies a whole device buffer back to the host.
std::vector<uint8_t> readBuffer(const Context& ctx, const Buffer& buffer);
template <class T>
std::vector<T> readBufferAs(const Context& ctx, const Buffer& buffer) {
    auto bytes = readBuffer(ctx, buffer);
    std::vector<T> out(bytes.size() / sizeof(T));
    std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
    return out;
}

// One image layout transition / memory dependency (synchronization2).
void imageBarrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from, VkImageLayout to,
                  VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess, VkPipelineStageFlags2 dstStage,
                  VkAccessFlags2 dstAccess, uint32_t mipLevels = VK_REMAINING_MIP_LEVELS);
void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess);

}  // namespace vb

namespace vb {

// One attachment of a dynamic-rendering pass (clear values set by the caller).
VkRenderingAttachmentInfo attachmentInfo(VkImageView view, VkImageLayout layout, VkAttachmentLoadOp load,
                                         VkAttachmentStoreOp store);
// A color attachment cleared to `clear`; with `resolve` (not VK_NULL_HANDLE)
// `target` is multisampled, averaged into `resolve` at the end and not stored.
VkRenderingAttachmentInfo clearedColorAttachment(VkImageView target, VkImageView resolve, VkImageLayout layout,
                                                 VkClearColorValue clear);
// Begins rendering over the whole width x height with viewport and scissor set to it.
void beginRendering(VkCommandBuffer cmd, uint32_t width, uint32_t height,
                    const std::vector<VkRenderingAttachmentInfo>& colors, const VkRenderingAttachmentInfo* depth);

}  // namespace vb
