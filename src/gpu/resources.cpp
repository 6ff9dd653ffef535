#include "gpu/resources.h"

#include <utility>

#include <fmt/format.h>

namespace vb {

namespace {
// One dedicated allocation; running out of memory is a user-facing error.
VkDeviceMemory allocate(const Context& ctx, const VkMemoryRequirements& req, VkMemoryPropertyFlags flags,
                        const std::string& what, bool deviceAddress = false) {
    VkMemoryAllocateFlagsInfo fi{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO};
    fi.flags = VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT;
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, deviceAddress ? &fi : nullptr};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = ctx.findMemoryType(req.memoryTypeBits, flags);
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkResult r = vkAllocateMemory(ctx.device(), &ai, nullptr, &memory);
    if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY)
        throw Error(fmt::format("out of memory allocating {} ({} bytes)", what, req.size));
    VK_CHECK(r);
    return memory;
}

// Some drivers (lavapipe) commit the memory only when it is bound.
void bindFailed(VkResult r, const std::string& what, VkDeviceSize bytes) {
    if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY)
        throw Error(fmt::format("out of memory binding {} ({} bytes)", what, bytes));
    VK_CHECK(r);
}
}  // namespace

Buffer::Buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, Memory memory, std::string name)
    : device_(ctx.device()), size_(size), name_(std::move(name)) {
    if (size > ctx.info().maxStorageBufferRange && (usage & VK_BUFFER_USAGE_STORAGE_BUFFER_BIT))
        throw Error(fmt::format("buffer '{}' needs {} bytes, more than the device's maxStorageBufferRange ({} bytes)",
                                name_, size, ctx.info().maxStorageBufferRange));
    if (size > ctx.info().maxBufferSize)
        throw Error(fmt::format("buffer '{}' needs {} bytes, more than the device's maxBufferSize ({} bytes)", name_,
                                size, ctx.info().maxBufferSize));
    const bool deviceAddress = usage & VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;
    VkBufferCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    ci.size = size;
    ci.usage = usage;
    ci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VK_CHECK(vkCreateBuffer(device_, &ci, nullptr, &buffer_));
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device_, buffer_, &req);
    memory_ = allocate(ctx, req, memory == Memory::Host ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
                                             : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT,
                       "buffer '" + name_ + "'", deviceAddress);
    bindFailed(vkBindBufferMemory(device_, buffer_, memory_, 0), "buffer '" + name_ + "'", req.size);
    if (deviceAddress) {
        VkBufferDeviceAddressInfo ai{VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO, nullptr, buffer_};
        address_ = vkGetBufferDeviceAddress(device_, &ai);
    }
    if (memory == Memory::Host) VK_CHECK(vkMapMemory(device_, memory_, 0, VK_WHOLE_SIZE, 0, &mapped_));
}

Buffer::~Buffer() {
    if (buffer_) vkDestroyBuffer(device_, buffer_, nullptr);
    if (memory_) vkFreeMemory(device_, memory_, nullptr);
}

Buffer& Buffer::operator=(Buffer&& o) noexcept {
    std::swap(device_, o.device_);
    std::swap(buffer_, o.buffer_);
    std::swap(memory_, o.memory_);
    std::swap(size_, o.size_);
    std::swap(mapped_, o.mapped_);
    std::swap(address_, o.address_);
    std::swap(name_, o.name_);
    return *this;
}

uint32_t formatBytes(VkFormat f) {
    switch (f) {
        case VK_FORMAT_R8G8B8A8_UNORM: case VK_FORMAT_R8G8B8A8_SRGB: case VK_FORMAT_R32_UINT:
        case VK_FORMAT_D32_SFLOAT: case VK_FORMAT_R32_SFLOAT: case VK_FORMAT_R16G16_SFLOAT: return 4;
        case VK_FORMAT_R32G32_UINT: case VK_FORMAT_R16G16B16A16_SFLOAT: return 8;
        case VK_FORMAT_R32G32B32A32_SFLOAT: return 16;
        default: throw Error("formatBytes: format not used by visbuf", 1);
    }
}

VkImageAspectFlags Image::aspect() const {
    return desc_.format == VK_FORMAT_D32_SFLOAT ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
}

namespace {
VkImageCreateInfo imageInfo(const ImageDesc& desc) {
    VkImageCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ci.imageType = VK_IMAGE_TYPE_2D;
    ci.format = desc.format;
    ci.extent = {desc.width, desc.height, 1};
    ci.mipLevels = desc.mipLevels;
    ci.arrayLayers = 1;
    ci.samples = desc.samples;
    ci.tiling = VK_IMAGE_TILING_OPTIMAL;
    ci.usage = desc.usage;
    ci.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    return ci;
}
}  // namespace

VkDeviceSize imageMemoryBytes(const Context& ctx, const ImageDesc& desc) {
    const VkImageCreateInfo ci = imageInfo(desc);
    VkDeviceImageMemoryRequirements q{VK_STRUCTURE_TYPE_DEVICE_IMAGE_MEMORY_REQUIREMENTS, nullptr, &ci};
    VkMemoryRequirements2 req{VK_STRUCTURE_TYPE_MEMORY_REQUIREMENTS_2};
    vkGetDeviceImageMemoryRequirements(ctx.device(), &q, &req);
    return req.memoryRequirements.size;
}

VkDeviceSize bufferMemoryBytes(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage) {
    VkBufferCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    ci.size = size;
    ci.usage = usage;
    ci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VkDeviceBufferMemoryRequirements q{VK_STRUCTURE_TYPE_DEVICE_BUFFER_MEMORY_REQUIREMENTS, nullptr, &ci};
    VkMemoryRequirements2 req{VK_STRUCTURE_TYPE_MEMORY_REQUIREMENTS_2};
    vkGetDeviceBufferMemoryRequirements(ctx.device(), &q, &req);
    return req.memoryRequirements.size;
}

Image::Image(const Context& ctx, const ImageDesc& desc) : device_(ctx.device()), desc_(desc) {
    const VkImageCreateInfo ci = imageInfo(desc);
    VK_CHECK(vkCreateImage(device_, &ci, nullptr, &image_));
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(device_, image_, &req);
    memory_ = allocate(ctx, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, "image '" + desc.name + "'");
    bytes_ = req.size;
    bindFailed(vkBindImageMemory(device_, image_, memory_, 0), "image '" + desc.name + "'", req.size);
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = image_;
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = desc.format;
    vi.subresourceRange = {aspect(), 0, desc.mipLevels, 0, 1};
    VK_CHECK(vkCreateImageView(device_, &vi, nullptr, &view_));
}

Image::~Image() {
    if (view_) vkDestroyImageView(device_, view_, nullptr);
    if (image_) vkDestroyImage(device_, image_, nullptr);
    if (memory_) vkFreeMemory(device_, memory_, nullptr);
}

Image& Image::operator=(Image&& o) noexcept {
    std::swap(device_, o.device_);
    std::swap(image_, o.image_);
    std::swap(view_, o.view_);
    std::swap(memory_, o.memory_);
    std::swap(bytes_, o.bytes_);
    std::swap(desc_, o.desc_);
    return *this;
}

Buffer uploadBuffer(const Context& ctx, const void* data, VkDeviceSize size, VkBufferUsageFlags usage, std::string name) {
    Buffer staging(ctx, size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, Memory::Host, name + " (staging)");
    std::memcpy(staging.mapped(), data, size);
    Buffer dst(ctx, size, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, Memory::Device, std::move(name));
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        VkBufferCopy region{0, 0, size};
        vkCmdCopyBuffer(cmd, staging.handle(), dst.handle(), 1, &region);
        // Later submissions read it from any stage.
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT);
    });
    return dst;
}

std::vector<uint8_t> readBuffer(const Context& ctx, const Buffer& buffer) {
    Buffer host(ctx, buffer.size(), VK_BUFFER_USAGE_TRANSFER_DST_BIT, Memory::Host, buffer.name() + " (readback)");
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        // Shaders of an earlier submission wrote it; the host reads the copy.
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
        VkBufferCopy region{0, 0, buffer.size()};
        vkCmdCopyBuffer(cmd, buffer.handle(), host.handle(), 1, &region);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                      VK_ACCESS_2_HOST_READ_BIT);
    });
    std::vector<uint8_t> out(buffer.size());
    std::memcpy(out.data(), host.mapped(), out.size());
    return out;
}

void imageBarrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from, VkImageLayout to,
                  VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess, VkPipelineStageFlags2 dstStage,
                  VkAccessFlags2 dstAccess, uint32_t mipLevels) {
    VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
    b.srcStageMask = srcStage;
    b.srcAccessMask = srcAccess;
    b.dstStageMask = dstStage;
    b.dstAccessMask = dstAccess;
    b.oldLayout = from;
    b.newLayout = to;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image;
    b.subresourceRange = {aspect, 0, mipLevels, 0, 1};
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.imageMemoryBarrierCount = 1;
    dep.pImageMemoryBarriers = &b;
    vkCmdPipelineBarrier2(cmd, &dep);
}

void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess) {
    VkMemoryBarrier2 b{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    b.srcStageMask = srcStage;
    b.srcAccessMask = srcAccess;
    b.dstStageMask = dstStage;
    b.dstAccessMask = dstAccess;
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.memoryBarrierCount = 1;
    dep.pMemoryBarriers = &b;
    vkCmdPipelineBarrier2(cmd, &dep);
}

}  // namespace vb

namespace vb {

VkRenderingAttachmentInfo attachmentInfo(VkImageView view, VkImageLayout layout, VkAttachmentLoadOp load,
                                         VkAttachmentStoreOp store) {
    VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    a.imageView = view;
    a.imageLayout = layout;
    a.loadOp = load;
    a.storeOp = store;
    return a;
}

VkRenderingAttachmentInfo clearedColorAttachment(VkImageView target, VkImageView resolve, VkImageLayout layout,
                                                 VkClearColorValue clear) {
    VkRenderingAttachmentInfo a = attachmentInfo(target, layout, VK_ATTACHMENT_LOAD_OP_CLEAR,
                                                 resolve ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE);
    a.clearValue.color = clear;
    if (resolve) {
        a.resolveMode = VK_RESOLVE_MODE_AVERAGE_BIT;
        a.resolveImageView = resolve;
        a.resolveImageLayout = layout;
    }
    return a;
}

void beginRendering(VkCommandBuffer cmd, uint32_t width, uint32_t height,
                    const std::vector<VkRenderingAttachmentInfo>& colors, const VkRenderingAttachmentInfo* depth) {
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {width, height}};
    ri.layerCount = 1;
    ri.colorAttachmentCount = uint32_t(colors.size());
    ri.pColorAttachments = colors.data();
    ri.pDepthAttachment = depth;
    vkCmdBeginRendering(cmd, &ri);
    VkViewport vp{0, 0, float(width), float(height), 0, 1};
    VkRect2D scissor{{0, 0}, {width, height}};
    vkCmdSetViewport(cmd, 0, 1, &vp);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
}

}  // namespace vb
