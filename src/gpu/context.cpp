#include "gpu/context.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include <fmt/core.h>
#include <fmt/format.h>

#include "gpu/pipeline.h"

namespace vb {

const char* vkResultName(VkResult r) {
    switch (r) {
#define VB_CASE(x) case x: return #x;
        VB_CASE(VK_SUCCESS) VB_CASE(VK_NOT_READY) VB_CASE(VK_TIMEOUT) VB_CASE(VK_INCOMPLETE)
        VB_CASE(VK_ERROR_OUT_OF_HOST_MEMORY) VB_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        VB_CASE(VK_ERROR_INITIALIZATION_FAILED) VB_CASE(VK_ERROR_DEVICE_LOST)
        VB_CASE(VK_ERROR_MEMORY_MAP_FAILED) VB_CASE(VK_ERROR_LAYER_NOT_PRESENT)
        VB_CASE(VK_ERROR_EXTENSION_NOT_PRESENT) VB_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
        VB_CASE(VK_ERROR_INCOMPATIBLE_DRIVER) VB_CASE(VK_ERROR_TOO_MANY_OBJECTS)
        VB_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED) VB_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
        VB_CASE(VK_SUBOPTIMAL_KHR) VB_CASE(VK_ERROR_OUT_OF_DATE_KHR) VB_CASE(VK_ERROR_SURFACE_LOST_KHR)
        VB_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
#undef VB_CASE
        default: return "VkResult(?)";
    }
}

void vkFail(const char* expr, VkResult result, const char* file, int line) {
    throw Error(fmt::format("Vulkan call failed: {} returned {} ({}:{})", expr, vkResultName(result), file, line), 1);
}

std::vector<uint32_t> DeviceInfo::supportedSampleCounts() const {
    std::vector<uint32_t> out;
    for (uint32_t n = 1; n <= 64; n *= 2)
        if (sampleCounts & n) out.push_back(n);
    return out;
}

namespace {

const char* typeName(VkPhysicalDeviceType t) {
    switch (t) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
        default: return "other";
    }
}

// Preference of the default device: discrete, integrated, virtual, CPU.
int typeRank(VkPhysicalDeviceType t) {
    switch (t) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
        default: return 4;
    }
}

bool hasExtension(VkPhysicalDevice pd, const char* name) {
    uint32_t n = 0;
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr);
    std::vector<VkExtensionProperties> exts(n);
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, exts.data());
    for (auto& e : exts)
        if (std::strcmp(e.extensionName, name) == 0) return true;
    return false;
}

// Graphics and compute, and presenting to `surface` where one is given.
int findQueueFamily(VkPhysicalDevice pd, VkSurfaceKHR surface = VK_NULL_HANDLE) {
    uint32_t n = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, nullptr);
    std::vector<VkQueueFamilyProperties> fams(n);
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, fams.data());
    for (uint32_t i = 0; i < n; ++i) {
        if (!(fams[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) || !(fams[i].queueFlags & VK_QUEUE_COMPUTE_BIT)) continue;
        VkBool32 present = VK_TRUE;
        if (surface && vkGetPhysicalDeviceSurfaceSupportKHR(pd, i, surface, &present) != VK_SUCCESS) present = VK_FALSE;
        if (present) return int(i);
    }
    return -1;
}

VkSampleCountFlags formatSamples(VkPhysicalDevice pd, VkFormat format, VkImageUsageFlags usage) {
    VkImageFormatProperties props{};
    if (vkGetPhysicalDeviceImageFormatProperties(pd, format, VK_IMAGE_TYPE_2D, VK_IMAGE_TILING_OPTIMAL, usage, 0, &props) != VK_SUCCESS)
        return 0;
    return props.sampleCounts;
}

DeviceInfo describe(VkPhysicalDevice pd, uint32_t index) {
    DeviceInfo d;
    d.index = index;
    VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
    VkPhysicalDeviceMaintenance4Properties m4{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_4_PROPERTIES};
    VkPhysicalDeviceMaintenance3Properties m3{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES, &m4};
    subgroup.pNext = &m3;
    VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES, &subgroup};
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &driver};
    vkGetPhysicalDeviceProperties2(pd, &props);
    const VkPhysicalDeviceLimits& lim = props.properties.limits;
    d.name = props.properties.deviceName;
    d.type = props.properties.deviceType;
    d.typeName = typeName(d.type);
    d.apiVersion = props.properties.apiVersion;
    d.driverName = driver.driverName;
    d.driverInfo = driver.driverInfo;
    d.timestampPeriodNs = lim.timestampPeriod;
    d.maxStorageBufferRange = lim.maxStorageBufferRange;
    d.minUniformBufferOffsetAlignment = lim.minUniformBufferOffsetAlignment;
    d.maxUniformBufferRange = lim.maxUniformBufferRange;
    d.maxBufferSize = std::min<uint64_t>(m4.maxBufferSize, m3.maxMemoryAllocationSize);
    d.maxAllocationBytes = m3.maxMemoryAllocationSize;
    VkPhysicalDeviceMemoryProperties mem;
    vkGetPhysicalDeviceMemoryProperties(pd, &mem);
    for (uint32_t h = 0; h < mem.memoryHeapCount; ++h)
        if (mem.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
            d.deviceMemoryBytes = std::max<uint64_t>(d.deviceMemoryBytes, mem.memoryHeaps[h].size);
    d.maxComputeSharedMemory = lim.maxComputeSharedMemorySize;
    d.maxComputeWorkGroupInvocations = lim.maxComputeWorkGroupInvocations;
    d.maxComputeWorkGroupCountX = lim.maxComputeWorkGroupCount[0];
    d.maxPerStageSampledImages = lim.maxPerStageDescriptorSampledImages;
    d.subgroupSize = subgroup.subgroupSize;

    int family = findQueueFamily(pd);
    if (family >= 0) {
        uint32_t n = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, nullptr);
        std::vector<VkQueueFamilyProperties> fams(n);
        vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, fams.data());
        d.timestampValidBits = fams[family].timestampValidBits;
        d.timestamps = d.timestampValidBits > 0;
    } else {
        d.missing.push_back("a queue family with graphics and compute");
    }

    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &f13};
    VkPhysicalDeviceFeatures2 f{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12};
    VkPhysicalDeviceRobustness2FeaturesEXT rob{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ROBUSTNESS_2_FEATURES_EXT};
    bool robExt = hasExtension(pd, VK_EXT_ROBUSTNESS_2_EXTENSION_NAME);
    if (robExt) f13.pNext = &rob;
    if (d.apiVersion >= VK_API_VERSION_1_3) vkGetPhysicalDeviceFeatures2(pd, &f);

    if (d.apiVersion < VK_API_VERSION_1_3) d.missing.push_back("Vulkan 1.3");
    if (!f13.dynamicRendering) d.missing.push_back("dynamicRendering");
    if (!f13.synchronization2) d.missing.push_back("synchronization2");
    if (!f13.maintenance4) d.missing.push_back("maintenance4");
    if (!f12.scalarBlockLayout) d.missing.push_back("scalarBlockLayout");
    if (!f12.bufferDeviceAddress) d.missing.push_back("bufferDeviceAddress");
    // gl_PrimitiveID in a fragment shader needs the Geometry capability.
    if (!f.features.geometryShader) d.missing.push_back("geometryShader (gl_PrimitiveID in fragment shaders)");
    if (!d.timestamps) d.missing.push_back("timestamps on the graphics queue");
    d.multiDrawIndirect = f.features.multiDrawIndirect;
    d.drawIndirectFirstInstance = f.features.drawIndirectFirstInstance;
    d.drawIndirectCount = f12.drawIndirectCount;
    d.fragmentStores = f.features.fragmentStoresAndAtomics;
    d.sampleRateShading = f.features.sampleRateShading;
    d.tessellation = f.features.tessellationShader;
    d.maxTessellationLevel = d.tessellation ? lim.maxTessellationGenerationLevel : 0;
    d.pipelineStatistics = f.features.pipelineStatisticsQuery;
    d.standardSampleLocations = lim.standardSampleLocations;
    d.shaderInt64 = f.features.shaderInt64;
    d.shaderBufferInt64Atomics = f12.shaderBufferInt64Atomics;
    d.subPixelPrecisionBits = lim.subPixelPrecisionBits;
    d.robustness2 = robExt && rob.robustBufferAccess2 && f.features.robustBufferAccess;

    // Sample counts: every format and usage the pipelines put on a multisampled image.
    VkSampleCountFlags s = lim.framebufferColorSampleCounts & lim.framebufferDepthSampleCounts &
                           lim.sampledImageIntegerSampleCounts & lim.sampledImageDepthSampleCounts &
                           lim.sampledImageColorSampleCounts;
    const VkImageUsageFlags colorUse = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
    s &= formatSamples(pd, VK_FORMAT_R32_UINT, colorUse);
    s &= formatSamples(pd, VK_FORMAT_R32G32_UINT, colorUse);
    s &= formatSamples(pd, VK_FORMAT_D32_SFLOAT, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT);
    s &= formatSamples(pd, VK_FORMAT_R16G16B16A16_SFLOAT, colorUse);
    d.sampleCounts = s & (VK_SAMPLE_COUNT_1_BIT | VK_SAMPLE_COUNT_2_BIT | VK_SAMPLE_COUNT_4_BIT | VK_SAMPLE_COUNT_8_BIT);
    return d;
}

VkInstance createInstance(bool validation, bool sync, bool& debugUtils, const std::vector<std::string>& extra = {}) {
    std::vector<const char*> layers, exts;
    for (auto& e : extra) exts.push_back(e.c_str());
    debugUtils = false;
    if (validation) {
        uint32_t n = 0;
        vkEnumerateInstanceLayerProperties(&n, nullptr);
        std::vector<VkLayerProperties> props(n);
        vkEnumerateInstanceLayerProperties(&n, props.data());
        bool found = std::any_of(props.begin(), props.end(),
                                 [](auto& p) { return std::strcmp(p.layerName, "VK_LAYER_KHRONOS_validation") == 0; });
        if (!found) throw Error("validation requested but VK_LAYER_KHRONOS_validation is not installed (Debian: vulkan-validationlayers)");
        layers.push_back("VK_LAYER_KHRONOS_validation");
        exts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        if (sync) exts.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);  // provided by the layer
        debugUtils = true;
    }
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "visbuf";
    app.apiVersion = VK_API_VERSION_1_3;
    VkValidationFeatureEnableEXT syncFeature = VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = &syncFeature;
    VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ci.pNext = (validation && sync) ? &features : nullptr;
    ci.pApplicationInfo = &app;
    ci.enabledLayerCount = uint32_t(layers.size());
    ci.ppEnabledLayerNames = layers.data();
    ci.enabledExtensionCount = uint32_t(exts.size());
    ci.ppEnabledExtensionNames = exts.data();
    VkInstance instance = VK_NULL_HANDLE;
    VkResult r = vkCreateInstance(&ci, nullptr, &instance);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER) throw Error("no Vulkan 1.3 driver found (install mesa-vulkan-drivers for lavapipe)");
    VK_CHECK(r);
    return instance;
}

std::vector<DeviceInfo> listDevices(VkInstance instance, std::vector<VkPhysicalDevice>& handles) {
    uint32_t n = 0;
    VK_CHECK(vkEnumeratePhysicalDevices(instance, &n, nullptr));
    handles.resize(n);
    VK_CHECK(vkEnumeratePhysicalDevices(instance, &n, handles.data()));
    std::vector<DeviceInfo> out;
    for (uint32_t i = 0; i < n; ++i) out.push_back(describe(handles[i], i));
    return out;
}

}  // namespace

std::vector<DeviceInfo> enumerateDevices() {
    bool dbg = false;
    VkInstance instance = createInstance(false, false, dbg);
    std::vector<VkPhysicalDevice> handles;
    auto out = listDevices(instance, handles);
    vkDestroyInstance(instance, nullptr);
    return out;
}

VkBool32 VKAPI_PTR Context::debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* self = static_cast<Context*>(user);
    if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
        self->validationErrors_++;
        self->validationMessages_.push_back(fmt::format("{}: {}", data->pMessageIdName ? data->pMessageIdName : "", data->pMessage));
        std::fprintf(stderr, "validation error: %s\n", data->pMessage);
    } else if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
        std::fprintf(stderr, "validation warning: %s\n", data->pMessage);
    }
    return VK_FALSE;
}

Context::Context(const ContextOptions& options) {
    try {
        init(options);
    } catch (...) {
        destroy();  // the destructor does not run for a constructor that throws
        throw;
    }
}

void Context::init(const ContextOptions& options) {
    bool debugUtils = false;
    instance_ = createInstance(options.validation, options.syncValidation, debugUtils, options.instanceExtensions);
    if (debugUtils) {
        VkDebugUtilsMessengerCreateInfoEXT ci{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
        ci.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT;
        ci.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT;
        ci.pfnUserCallback = &Context::debugCallback;
        ci.pUserData = this;
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
        VK_CHECK(create(instance_, &ci, nullptr, &messenger_));
    }

    if (options.createSurface) surface_ = options.createSurface(instance_);

    std::vector<VkPhysicalDevice> handles;
    devices_ = listDevices(instance_, handles);
    if (devices_.empty()) throw Error("no Vulkan device found (install mesa-vulkan-drivers for lavapipe)");
    // With a window, the one queue must also present and the device must offer the extensions.
    for (auto& d : devices_) {
        if (surface_ && findQueueFamily(handles[d.index], surface_) < 0) d.missing.push_back("presenting to the window");
        for (auto& e : options.deviceExtensions)
            if (!hasExtension(handles[d.index], e.c_str())) d.missing.push_back(e);
    }

    int chosen = -1;
    if (!options.device.empty()) {
        bool numeric = std::all_of(options.device.begin(), options.device.end(), ::isdigit);
        for (auto& d : devices_) {
            if ((numeric && std::to_string(d.index) == options.device) ||
                (!numeric && d.name.find(options.device) != std::string::npos)) {
                chosen = int(d.index);
                break;
            }
        }
        if (chosen < 0) {
            std::string names;
            for (auto& d : devices_) names += fmt::format("{}{}: {}", names.empty() ? "" : ", ", d.index, d.name);
            throw Error(fmt::format("no Vulkan device matches '{}' (devices: {})", options.device, names));
        }
    } else {
        for (auto& d : devices_) {
            if (!d.missing.empty()) continue;
            if (chosen < 0 || typeRank(d.type) < typeRank(devices_[chosen].type)) chosen = int(d.index);
        }
        if (chosen < 0) chosen = 0;  // report what the first one lacks below
    }
    info_ = devices_[chosen];
    physical_ = handles[chosen];
    if (!info_.missing.empty()) {
        std::string what;
        for (auto& m : info_.missing) what += (what.empty() ? "" : ", ") + m;
        throw Error(fmt::format("device '{}' lacks required features: {}", info_.name, what));
    }
    if (options.robust && !info_.robustness2)
        throw Error(fmt::format("--robust: device '{}' does not support robustBufferAccess2 (VK_EXT_robustness2)", info_.name));
    queueFamily_ = uint32_t(findQueueFamily(physical_, surface_));

    // Enable exactly what the pipelines use.
    VkPhysicalDeviceRobustness2FeaturesEXT rob{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ROBUSTNESS_2_FEATURES_EXT};
    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    f13.dynamicRendering = VK_TRUE;
    f13.synchronization2 = VK_TRUE;
    f13.maintenance4 = VK_TRUE;
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &f13};
    f12.scalarBlockLayout = VK_TRUE;
    f12.bufferDeviceAddress = VK_TRUE;  // the scene's vertices and indices, past maxStorageBufferRange
    f12.drawIndirectCount = info_.drawIndirectCount;
    f12.shaderBufferInt64Atomics = info_.shaderBufferInt64Atomics;
    VkPhysicalDeviceFeatures2 f{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12};
    f.features.geometryShader = VK_TRUE;
    f.features.multiDrawIndirect = info_.multiDrawIndirect;
    f.features.drawIndirectFirstInstance = info_.drawIndirectFirstInstance;
    f.features.fragmentStoresAndAtomics = info_.fragmentStores;
    f.features.sampleRateShading = info_.sampleRateShading;
    f.features.tessellationShader = info_.tessellation;
    f.features.pipelineStatisticsQuery = info_.pipelineStatistics;
    f.features.shaderInt64 = info_.shaderInt64;
    std::vector<const char*> exts;
    for (auto& e : options.deviceExtensions) exts.push_back(e.c_str());
    // robustBufferAccess2 is a second line of defence behind the CPU's scene
    // validation and the shaders' ID checks: on wherever present, except for
    // the program's own procedural scenes on CPU devices, where it doubled
    // every pass's time on llvmpipe (--robust forces it there too).
    bool wantRobust = options.robust || options.untrustedInput || info_.type != VK_PHYSICAL_DEVICE_TYPE_CPU;
    if (info_.robustness2 && wantRobust) {
        rob.robustBufferAccess2 = VK_TRUE;
        f.features.robustBufferAccess = VK_TRUE;
        f13.pNext = &rob;
        exts.push_back(VK_EXT_ROBUSTNESS_2_EXTENSION_NAME);
        robustEnabled_ = true;
    }
    float priority = 1.0f;
    VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qci.queueFamilyIndex = queueFamily_;
    qci.queueCount = 1;
    qci.pQueuePriorities = &priority;
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &f};
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    dci.enabledExtensionCount = uint32_t(exts.size());
    dci.ppEnabledExtensionNames = exts.data();
    VK_CHECK(vkCreateDevice(physical_, &dci, nullptr, &device_));
    vkGetDeviceQueue(device_, queueFamily_, 0, &queue_);

    VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pci.queueFamilyIndex = queueFamily_;
    VK_CHECK(vkCreateCommandPool(device_, &pci, nullptr, &pool_));
}

Context::~Context() { destroy(); }

void Context::destroy() {
    if (device_) {
        vkDeviceWaitIdle(device_);
        vkDestroyCommandPool(device_, pool_, nullptr);
        releasePipelines(device_);
        vkDestroyDevice(device_, nullptr);
    }
    if (surface_) vkDestroySurfaceKHR(instance_, surface_, nullptr);
    surface_ = VK_NULL_HANDLE;
    if (messenger_) {
        auto destroyMessenger = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
        destroyMessenger(instance_, messenger_, nullptr);
    }
    if (instance_) vkDestroyInstance(instance_, nullptr);
    device_ = VK_NULL_HANDLE;
    messenger_ = VK_NULL_HANDLE;
    instance_ = VK_NULL_HANDLE;
}

void Context::submitAndWait(const std::function<void(VkCommandBuffer)>& record) const {
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = pool_;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    VkCommandBuffer cmd;
    VK_CHECK(vkAllocateCommandBuffers(device_, &ai, &cmd));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd, &bi));
    record(cmd);
    VK_CHECK(vkEndCommandBuffer(cmd));
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fence;
    VK_CHECK(vkCreateFence(device_, &fci, nullptr, &fence));
    VkCommandBufferSubmitInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cbi.commandBuffer = cmd;
    VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    si.commandBufferInfoCount = 1;
    si.pCommandBufferInfos = &cbi;
    VkResult r = vkQueueSubmit2(queue_, 1, &si, fence);
    if (r == VK_SUCCESS) r = vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX);
    vkDestroyFence(device_, fence, nullptr);
    vkFreeCommandBuffers(device_, pool_, 1, &cmd);
    VK_CHECK(r);
}

void Context::requireSamples(uint32_t samples) const {
    if (info_.supportsSamples(samples)) return;
    std::string list;
    for (uint32_t n : info_.supportedSampleCounts()) list += (list.empty() ? "" : ", ") + std::to_string(n);
    throw Error(fmt::format("{} samples per pixel are not supported on '{}' (supported: {})", samples, info_.name, list));
}

uint32_t Context::findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags flags) const {
    VkPhysicalDeviceMemoryProperties mp;
    vkGetPhysicalDeviceMemoryProperties(physical_, &mp);
    for (uint32_t i = 0; i < mp.memoryTypeCount; ++i)
        if ((typeBits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & flags) == flags) return i;
    throw Error("no suitable Vulkan memory type", 1);
}

}  // namespace vb
