// Vulkan instance, device selection and the one queue every pass uses.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/error.h"

#define VK_CHECK(expr)                                                              \
    do {                                                                            \
        VkResult vk_check_result_ = (expr);                                         \
        if (vk_check_result_ != VK_SUCCESS) ::vb::vkFail(#expr, vk_check_result_, __FILE__, __LINE__); \
    } while (0)

namespace vb {

[[noreturn]] void vkFail(const char* expr, VkResult result, const char* file, int line);
const char* vkResultName(VkResult result);

// What the renderer needs to know about a physical device. `sampleCounts` is
// the intersection over every attachment format and usage the pipelines use
// (ID color targets, depth, sampled integer and depth images).
struct DeviceInfo {
    uint32_t index = 0;
    std::string name;
    std::string typeName;
    VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
    uint32_t apiVersion = 0;
    std::string driverName, driverInfo;
    VkSampleCountFlags sampleCounts = 0;
    bool timestamps = false;
    uint32_t timestampValidBits = 0;
    float timestampPeriodNs = 0;
    uint32_t maxComputeWorkGroupCountX = 0;
    uint64_t maxStorageBufferRange = 0;
    uint32_t maxUniformBufferRange = 0;            // (the lights as a uniform block where they fit)
    uint64_t minUniformBufferOffsetAlignment = 0;  // (each material's parameters, a range of one buffer)
    uint64_t maxBufferSize = 0;  // maintenance4's maxBufferSize and maxMemoryAllocationSize, the smaller
    uint64_t maxAllocationBytes = 0;  // maxMemoryAllocationSize (images are one allocation each too)
    uint64_t deviceMemoryBytes = 0;   // the largest device-local heap: what a frame's resources must fit
    uint32_t maxComputeSharedMemory = 0;
    uint32_t maxComputeWorkGroupInvocations = 0;
    uint32_t maxPerStageSampledImages = 0;
    uint32_t subgroupSize = 0;
    bool robustness2 = false;
    bool multiDrawIndirect = false;
    bool drawIndirectFirstInstance = false;  // (cluster draws carry their first triangle there)
    bool drawIndirectCount = false;          // (an instance's cluster draws are counted on the GPU)
    bool fragmentStores = false;    // fragmentStoresAndAtomics (the material-depth shading strategy)
    bool sampleRateShading = false; // (its material depth at more than 1 sample per pixel)
    bool tessellation = false;      // tessellationShader (patches, paper §5.1)
    uint32_t maxTessellationLevel = 0;  // maxTessellationGenerationLevel
    bool pipelineStatistics = false;    // pipelineStatisticsQuery (counting generated triangles)
    bool standardSampleLocations = false;  // (where a patch sample's UV is taken, shared/sample_locations.h)
    // The compute rasterizer (render/culling.h, Raster): 64-bit integers and
    // their atomics on storage buffers, and the rasterizer's subpixel grid.
    bool shaderInt64 = false;
    bool shaderBufferInt64Atomics = false;
    uint32_t subPixelPrecisionBits = 0;
    std::vector<std::string> missing;  // required features or limits this device lacks

    std::vector<uint32_t> supportedSampleCounts() const;
    bool supportsSamples(uint32_t n) const { return (sampleCounts & n) != 0; }
};

struct ContextOptions {
    std::string device;        // index or name substring; empty = best
    bool validation = false;   // VK_LAYER_KHRONOS_validation, errors counted
    bool syncValidation = false;
    bool robust = false;       // require robustBufferAccess2
    bool untrustedInput = false;  // a scene file is drawn: robustBufferAccess2 on wherever present
    // For a window (the viewer): extensions the window system needs, and a
    // surface made from the new instance; the queue family must then present
    // to it. The Context owns and destroys the surface.
    std::vector<std::string> instanceExtensions, deviceExtensions;
    std::function<VkSurfaceKHR(VkInstance)> createSurface;
};

class Context {
public:
    explicit Context(const ContextOptions& options = {});
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    VkInstance instance() const { return instance_; }
    VkPhysicalDevice physical() const { return physical_; }
    VkDevice device() const { return device_; }
    VkQueue queue() const { return queue_; }
    uint32_t queueFamily() const { return queueFamily_; }
    const DeviceInfo& info() const { return info_; }
    const std::vector<DeviceInfo>& devices() const { return devices_; }
    bool robustEnabled() const { return robustEnabled_; }
    VkSurfaceKHR surface() const { return surface_; }  // ContextOptions::createSurface's, or null

    // Validation messages of error severity seen so far (0 when validation is off).
    uint32_t validationErrors() const { return validationErrors_; }
    const std::vector<std::string>& validationMessages() const { return validationMessages_; }

    // Records with `record` into a fresh command buffer, submits and waits.
    void submitAndWait(const std::function<void(VkCommandBuffer)>& record) const;

    // Throws vb::Error (exit 2) naming the supported counts if `samples` is not one.
    void requireSamples(uint32_t samples) const;

    uint32_t findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags flags) const;

    static VkBool32 VKAPI_PTR debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                            VkDebugUtilsMessageTypeFlagsEXT types,
                                            const VkDebugUtilsMessengerCallbackDataEXT* data, void* user);

private:
    void init(const ContextOptions& options);
    void destroy();

    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkSurfaceKHR surface_ = VK_NULL_HANDLE;
    VkPhysicalDevice physical_ = VK_NULL_HANDLE;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    uint32_t queueFamily_ = 0;
    VkCommandPool pool_ = VK_NULL_HANDLE;
    DeviceInfo info_;
    std::vector<DeviceInfo> devices_;
    bool robustEnabled_ = false;
    uint32_t validationErrors_ = 0;
    std::vector<std::string> validationMessages_;
};

// Lists devices without creating one (for `visbuf info`).
std::vector<DeviceInfo> enumerateDevices();

}  // namespace vb
