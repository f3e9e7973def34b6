#include "vk/vk_context.h"

#include <cstring>
#include <vector>

namespace irad {

const char* vkResultName(VkResult result) {
    switch (result) {
    case VK_SUCCESS: return "VK_SUCCESS";
    case VK_NOT_READY: return "VK_NOT_READY";
    case VK_TIMEOUT: return "VK_TIMEOUT";
    case VK_ERROR_OUT_OF_HOST_MEMORY: return "VK_ERROR_OUT_OF_HOST_MEMORY";
    case VK_ERROR_OUT_OF_DEVICE_MEMORY: return "VK_ERROR_OUT_OF_DEVICE_MEMORY";
    case VK_ERROR_INITIALIZATION_FAILED: return "VK_ERROR_INITIALIZATION_FAILED";
    case VK_ERROR_DEVICE_LOST: return "VK_ERROR_DEVICE_LOST";
    case VK_ERROR_LAYER_NOT_PRESENT: return "VK_ERROR_LAYER_NOT_PRESENT";
    case VK_ERROR_EXTENSION_NOT_PRESENT: return "VK_ERROR_EXTENSION_NOT_PRESENT";
    case VK_ERROR_FEATURE_NOT_PRESENT: return "VK_ERROR_FEATURE_NOT_PRESENT";
    case VK_ERROR_INCOMPATIBLE_DRIVER: return "VK_ERROR_INCOMPATIBLE_DRIVER";
    case VK_ERROR_FORMAT_NOT_SUPPORTED: return "VK_ERROR_FORMAT_NOT_SUPPORTED";
    default: return "VkResult error";
    }
}

// Whether `have` has every feature `wanted` asks for (VkPhysicalDeviceFeatures is VkBool32s only).
static bool hasFeatures(const VkPhysicalDeviceFeatures& have, const VkPhysicalDeviceFeatures& wanted) {
    constexpr size_t count = sizeof(VkPhysicalDeviceFeatures) / sizeof(VkBool32);
    static_assert(count * sizeof(VkBool32) == sizeof(VkPhysicalDeviceFeatures));
    VkBool32 h[count], w[count];
    std::memcpy(h, &have, sizeof(have));
    std::memcpy(w, &wanted, sizeof(wanted));
    for (size_t i = 0; i < count; ++i)
        if (w[i] && !h[i]) return false;
    return true;
}

// What irad needs of a device (and what the caller asked for beside it), checked before it is chosen.
static std::string missingRequirement(VkPhysicalDevice device, const VkPhysicalDeviceFeatures& extraFeatures = {}) {
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(device, &props);
    if (props.apiVersion < VK_API_VERSION_1_2) return "Vulkan 1.2";
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceFeatures2 f{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    f.pNext = &f12;
    vkGetPhysicalDeviceFeatures2(device, &f);
    if (!f12.shaderOutputLayer) return "shaderOutputLayer (cube faces are layered from the vertex shader)";
    if (!f.features.depthClamp) return "depthClamp (shadow maps keep occluders nearer than their near plane)";
    if (!hasFeatures(f.features, extraFeatures)) return "a feature the caller asked for beside irad's own";
    return {};
}

Result<std::unique_ptr<VulkanContext>> VulkanContext::create(const DeviceOptions& options,
                                                             const VkPhysicalDeviceFeatures& extraFeatures) {
    if (Status s = loadGlobalVulkanFunctions(systemInstanceProcAddr()); !s) return s;
    std::unique_ptr<VulkanContext> ctx(new VulkanContext());
    if (Status s = ctx->createInstance(options.validation); !s) return s;
    if (Status s = ctx->pickDevice(options.preferredDevice, extraFeatures); !s) return s;
    if (Status s = ctx->createDevice(extraFeatures); !s) return s;
    if (Status s = ctx->createCommandObjects(); !s) return s;
    return ctx;
}

Result<std::unique_ptr<VulkanContext>> VulkanContext::createOnHost(const HostDevice& host) {
    if (!host.instance || !host.physicalDevice || !host.device || !host.queue)
        return Status::failure(ErrorCode::InvalidSettings, "host device: instance, physical device, device and queue must all be given");
    if (Status s = loadGlobalVulkanFunctions(host.getInstanceProcAddr); !s) return s;
    if (Status s = loadInstanceVulkanFunctions(host.instance); !s) return s;
    std::unique_ptr<VulkanContext> ctx(new VulkanContext());
    ctx->ownsDevice_ = false;
    ctx->instance_ = host.instance;
    ctx->physical_ = host.physicalDevice;
    ctx->device_ = host.device;
    ctx->queue_ = host.queue;
    ctx->queueFamily_ = host.queueFamily;
    std::string missing = missingRequirement(host.physicalDevice);
    if (!missing.empty()) return Status::failure(ErrorCode::UnsupportedDevice, "host device: the physical device lacks " + missing);
    uint32_t count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(host.physicalDevice, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vkGetPhysicalDeviceQueueFamilyProperties(host.physicalDevice, &count, families.data());
    VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    if (host.queueFamily >= count || (families[host.queueFamily].queueFlags & need) != need)
        return Status::failure(ErrorCode::UnsupportedDevice, "host device: queue family " + std::to_string(host.queueFamily) +
                               " does not support both graphics and compute");
    vkGetPhysicalDeviceProperties(host.physicalDevice, &ctx->properties_);
    vkGetPhysicalDeviceMemoryProperties(host.physicalDevice, &ctx->memory_);
    ctx->deviceName_ = ctx->properties_.deviceName;
    if (Status s = ctx->createCommandObjects(); !s) return s;
    return ctx;
}

VulkanContext::~VulkanContext() {
    if (device_) {
        // irad's own submissions are always waited for; on a host device only its pool and
        // fence are irad's to destroy.
        if (ownsDevice_) vkDeviceWaitIdle(device_);
        if (fence_) vkDestroyFence(device_, fence_, nullptr);
        if (commandPool_) vkDestroyCommandPool(device_, commandPool_, nullptr);
        if (ownsDevice_) vkDestroyDevice(device_, nullptr);
    }
    if (!ownsDevice_) return;
    if (messenger_ && vkDestroyDebugUtilsMessengerEXT) vkDestroyDebugUtilsMessengerEXT(instance_, messenger_, nullptr);
    if (instance_) vkDestroyInstance(instance_, nullptr);
}

static bool layerAvailable(const char* name) {
    uint32_t count = 0;
    vkEnumerateInstanceLayerProperties(&count, nullptr);
    std::vector<VkLayerProperties> layers(count);
    vkEnumerateInstanceLayerProperties(&count, layers.data());
    for (const auto& l : layers)
        if (std::strcmp(l.layerName, name) == 0) return true;
    return false;
}

VKAPI_ATTR VkBool32 VKAPI_CALL VulkanContext::onValidationMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                                  VkDebugUtilsMessageTypeFlagsEXT,
                                                                  const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                                  void* user) {
    auto* ctx = static_cast<VulkanContext*>(user);
    if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
        if (ctx->validationErrors_.fetch_add(1) == 0) {
            std::lock_guard<std::mutex> lock(ctx->messageMutex_);
            ctx->firstValidationError_ = data && data->pMessage ? data->pMessage : "(no message)";
        }
    }
    return VK_FALSE;
}

std::string VulkanContext::firstValidationError() const {
    std::lock_guard<std::mutex> lock(messageMutex_);
    return firstValidationError_;
}

Status VulkanContext::createInstance(bool validation) {
    const char* layer = "VK_LAYER_KHRONOS_validation";
    if (validation && !layerAvailable(layer))
        return Status::failure(ErrorCode::UnsupportedDevice, "validation requested but VK_LAYER_KHRONOS_validation is not installed "
                               "(Debian: apt-get install vulkan-validationlayers)");
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "irad";
    app.pEngineName = "irad";
    app.apiVersion = VK_API_VERSION_1_2;

    VkDebugUtilsMessengerCreateInfoEXT messenger{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    messenger.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT;
    messenger.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                            VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                            VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messenger.pfnUserCallback = onValidationMessage;
    messenger.pUserData = this;
    // Synchronization validation catches missing barriers, which core validation does not.
    VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;
    features.pNext = &messenger;

    const char* extensions[] = {VK_EXT_DEBUG_UTILS_EXTENSION_NAME, VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME};
    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pApplicationInfo = &app;
    if (validation) {
        info.enabledLayerCount = 1;
        info.ppEnabledLayerNames = &layer;
        info.enabledExtensionCount = 2;
        info.ppEnabledExtensionNames = extensions;
        info.pNext = &features;
    }
    VkResult r = vkCreateInstance(&info, nullptr, &instance_);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
        return Status::failure(ErrorCode::UnsupportedDevice, "no Vulkan 1.2 driver found (Debian: apt-get install mesa-vulkan-drivers)");
    IRAD_VK_TRY(r);
    if (Status s = loadInstanceVulkanFunctions(instance_); !s) return s;
    if (validation) {
        if (!vkCreateDebugUtilsMessengerEXT) return Status::failure(ErrorCode::Vulkan, "Vulkan: VK_EXT_debug_utils is missing");
        IRAD_VK_TRY(vkCreateDebugUtilsMessengerEXT(instance_, &messenger, nullptr, &messenger_));
    }
    return {};
}

Status VulkanContext::pickDevice(const std::string& preferred, const VkPhysicalDeviceFeatures& extraFeatures) {
    uint32_t count = 0;
    IRAD_VK_TRY(vkEnumeratePhysicalDevices(instance_, &count, nullptr));
    if (count == 0) return Status::failure(ErrorCode::UnsupportedDevice, "no Vulkan device found (Debian: apt-get install mesa-vulkan-drivers)");
    std::vector<VkPhysicalDevice> devices(count);
    IRAD_VK_TRY(vkEnumeratePhysicalDevices(instance_, &count, devices.data()));
    std::string reasons;
    for (VkPhysicalDevice d : devices) {
        VkPhysicalDeviceProperties props;
        vkGetPhysicalDeviceProperties(d, &props);
        if (!preferred.empty() && std::string(props.deviceName).find(preferred) == std::string::npos) continue;
        std::string missing = missingRequirement(d, extraFeatures);
        if (!missing.empty()) {
            reasons += std::string(reasons.empty() ? "" : "; ") + props.deviceName + " lacks " + missing;
            continue;
        }
        physical_ = d;
        properties_ = props;
        deviceName_ = props.deviceName;
        vkGetPhysicalDeviceMemoryProperties(d, &memory_);
        return {};
    }
    if (!preferred.empty() && reasons.empty()) return Status::failure(ErrorCode::UnsupportedDevice, "no Vulkan device matches '" + preferred + "'");
    return Status::failure(ErrorCode::UnsupportedDevice, "no usable Vulkan device: " + reasons);
}

Status VulkanContext::createDevice(const VkPhysicalDeviceFeatures& extraFeatures) {
    uint32_t count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &count, families.data());
    bool found = false;
    for (uint32_t i = 0; i < count; ++i) {
        VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
        if ((families[i].queueFlags & need) == need) {
            queueFamily_ = i;
            found = true;
            break;
        }
    }
    if (!found) return Status::failure(ErrorCode::UnsupportedDevice, deviceName_ + " has no graphics and compute queue");
    float priority = 1.0f;
    VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue.queueFamilyIndex = queueFamily_;
    queue.queueCount = 1;
    queue.pQueuePriorities = &priority;
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    f12.shaderOutputLayer = VK_TRUE;
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    features.pNext = &f12;
    features.features = extraFeatures;
    features.features.depthClamp = VK_TRUE;
    VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    info.pNext = &features;
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queue;
    IRAD_VK_TRY(vkCreateDevice(physical_, &info, nullptr, &device_));
    vkGetDeviceQueue(device_, queueFamily_, 0, &queue_);
    return {};
}

Status VulkanContext::createCommandObjects() {
    VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pool.queueFamilyIndex = queueFamily_;
    IRAD_VK_TRY(vkCreateCommandPool(device_, &pool, nullptr, &commandPool_));
    VkFenceCreateInfo fence{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    IRAD_VK_TRY(vkCreateFence(device_, &fence, nullptr, &fence_));
    return {};
}

uint32_t VulkanContext::memoryType(uint32_t typeBits, VkMemoryPropertyFlags wanted) const {
    for (uint32_t i = 0; i < memory_.memoryTypeCount; ++i)
        if ((typeBits & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & wanted) == wanted) return i;
    return UINT32_MAX;
}

Result<VkCommandBuffer> VulkanContext::allocateCommandBuffer() const {
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = commandPool_;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    IRAD_VK_TRY(vkAllocateCommandBuffers(device_, &alloc, &cmd));
    return cmd;
}

Status VulkanContext::recordAndSubmit(VkCommandBuffer cmd, const std::function<void(VkCommandBuffer)>& record) const {
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    IRAD_VK_TRY(vkResetCommandBuffer(cmd, 0));
    IRAD_VK_TRY(vkBeginCommandBuffer(cmd, &begin));
    record(cmd);
    IRAD_VK_TRY(vkEndCommandBuffer(cmd));
    return submitAndWait(cmd);
}

Status VulkanContext::submitAndWait(VkCommandBuffer cmd) const {
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    IRAD_VK_TRY(vkResetFences(device_, 1, &fence_));
    IRAD_VK_TRY(vkQueueSubmit(queue_, 1, &submit, fence_));
    IRAD_VK_TRY(vkWaitForFences(device_, 1, &fence_, VK_TRUE, UINT64_MAX));
    return {};
}

}  // namespace irad
