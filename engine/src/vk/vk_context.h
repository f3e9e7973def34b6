// The Vulkan instance, device and queue irad renders with, headless (no surface, no
// extensions required). Owns every handle it creates; not copyable; the destructor waits for
// the device to go idle. With validation on, the Khronos layer's errors are counted and the
// first one kept, so a render can fail on them.
#pragma once

#include "vk/vk_dispatch.h"

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "irad/host_device.h"
#include "irad/renderer.h"

namespace irad {

// Turns a failed Vulkan call into a Status naming the call and the result code.
#define IRAD_VK_TRY(call)                                                                  \
    do {                                                                                   \
        VkResult irad_vk_result_ = (call);                                                 \
        if (irad_vk_result_ != VK_SUCCESS)                                                 \
            return Status::failure(ErrorCode::Vulkan, std::string("Vulkan: ") + #call + " failed: " +       \
                                   ::irad::vkResultName(irad_vk_result_));                 \
    } while (0)

const char* vkResultName(VkResult result);

class VulkanContext {
public:
    // Standalone: irad creates (and owns) its own headless instance and device. extraFeatures:
    // core features beyond irad's own that the device must support and gets enabled, for a
    // caller with shaders of its own (tests/bench's cube-map lookups).
    static Result<std::unique_ptr<VulkanContext>> create(const DeviceOptions& options,
                                                         const VkPhysicalDeviceFeatures& extraFeatures = {});
    // On the host's instance, device and queue: irad owns only its command pool and fence.
    static Result<std::unique_ptr<VulkanContext>> createOnHost(const HostDevice& host);
    ~VulkanContext();
    VulkanContext(const VulkanContext&) = delete;
    VulkanContext& operator=(const VulkanContext&) = delete;

    VkDevice device() const { return device_; }
    VkPhysicalDevice physicalDevice() const { return physical_; }
    VkQueue queue() const { return queue_; }
    uint32_t queueFamily() const { return queueFamily_; }
    VkCommandPool commandPool() const { return commandPool_; }
    const VkPhysicalDeviceProperties& properties() const { return properties_; }
    const std::string& deviceName() const { return deviceName_; }

    uint32_t memoryType(uint32_t typeBits, VkMemoryPropertyFlags wanted) const;

    uint64_t validationErrors() const { return validationErrors_.load(); }
    std::string firstValidationError() const;

    // Submits a command buffer and waits for it.
    Status submitAndWait(VkCommandBuffer cmd) const;
    // A primary command buffer from commandPool(); the caller frees it (vkFreeCommandBuffers).
    Result<VkCommandBuffer> allocateCommandBuffer() const;
    // Resets `cmd`, records it once with `record`, submits it and waits for it.
    Status recordAndSubmit(VkCommandBuffer cmd, const std::function<void(VkCommandBuffer)>& record) const;

private:
    VulkanContext() = default;
    Status createInstance(bool validation);
    Status pickDevice(const std::string& preferred, const VkPhysicalDeviceFeatures& extraFeatures);
    Status createDevice(const VkPhysicalDeviceFeatures& extraFeatures);
    Status createCommandObjects();
    static VKAPI_ATTR VkBool32 VKAPI_CALL onValidationMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                              VkDebugUtilsMessageTypeFlagsEXT type,
                                                              const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                              void* user);

    bool ownsDevice_ = true;
    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkPhysicalDevice physical_ = VK_NULL_HANDLE;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    uint32_t queueFamily_ = 0;
    VkCommandPool commandPool_ = VK_NULL_HANDLE;
    VkFence fence_ = VK_NULL_HANDLE;
    VkPhysicalDeviceProperties properties_{};
    VkPhysicalDeviceMemoryProperties memory_{};
    std::string deviceName_;
    std::atomic<uint64_t> validationErrors_{0};
    mutable std::mutex messageMutex_;
    std::string firstValidationError_;
};

}  // namespace irad
