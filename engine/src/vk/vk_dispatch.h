// The Vulkan functions irad calls, loaded through a vkGetInstanceProcAddr: the system
// loader's for a standalone renderer, the host's for a renderer on a host-provided device.
// The engine is compiled with VK_NO_PROTOTYPES, so `vkFoo(...)` inside namespace irad calls
// these pointers; their symbols live in namespace irad and never clash with a host's own
// Vulkan symbols. One set per process: every renderer in a process must use the same loader.
#pragma once

#include <vulkan/vulkan.h>

#include "irad/result.h"

namespace irad {

// Functions that need no instance.
#define IRAD_VK_GLOBAL_FUNCTIONS(X) \
    X(vkCreateInstance)             \
    X(vkEnumerateInstanceLayerProperties)

// Everything else, through the instance (loader trampolines work for any of its devices).
#define IRAD_VK_INSTANCE_FUNCTIONS(X)                                                          \
    X(vkAllocateCommandBuffers) X(vkAllocateDescriptorSets) X(vkAllocateMemory)               \
    X(vkBeginCommandBuffer) X(vkBindBufferMemory) X(vkBindImageMemory)                        \
    X(vkCmdBeginRenderPass) X(vkCmdBindDescriptorSets) X(vkCmdBindIndexBuffer)                 \
    X(vkCmdBindPipeline) X(vkCmdBindVertexBuffers) X(vkCmdClearColorImage)                    \
    X(vkCmdCopyBufferToImage) X(vkCmdCopyImage) X(vkCmdDispatch) X(vkCmdDraw)                \
    X(vkCmdDrawIndexed) X(vkCmdEndRenderPass) X(vkCmdFillBuffer) X(vkCmdPipelineBarrier)      \
    X(vkCmdPushConstants) X(vkCmdResetQueryPool) X(vkCmdSetScissor) X(vkCmdSetViewport)       \
    X(vkCmdWriteTimestamp) X(vkCreateBuffer) X(vkCreateCommandPool)                           \
    X(vkCreateComputePipelines) X(vkCreateDescriptorPool) X(vkCreateDescriptorSetLayout)      \
    X(vkCreateDevice) X(vkCreateFence) X(vkCreateFramebuffer) X(vkCreateGraphicsPipelines)    \
    X(vkCreateImage) X(vkCreateImageView) X(vkCreatePipelineLayout) X(vkCreateQueryPool)      \
    X(vkCreateRenderPass) X(vkCreateSampler) X(vkCreateShaderModule) X(vkDestroyBuffer)       \
    X(vkDestroyCommandPool) X(vkDestroyDescriptorPool) X(vkDestroyDescriptorSetLayout)        \
    X(vkDestroyDevice) X(vkDestroyFence) X(vkDestroyFramebuffer) X(vkDestroyImage)            \
    X(vkDestroyImageView) X(vkDestroyInstance) X(vkDestroyPipeline)                           \
    X(vkDestroyPipelineLayout) X(vkDestroyQueryPool) X(vkDestroyRenderPass)                   \
    X(vkDestroySampler) X(vkDestroyShaderModule) X(vkDeviceWaitIdle) X(vkEndCommandBuffer)    \
    X(vkEnumeratePhysicalDevices) X(vkEnumerateDeviceExtensionProperties)                     \
    X(vkFreeCommandBuffers) X(vkFreeMemory) X(vkGetBufferMemoryRequirements)                 \
    X(vkGetDeviceQueue) X(vkGetImageMemoryRequirements) X(vkGetPhysicalDeviceFeatures2)       \
    X(vkGetPhysicalDeviceFormatProperties) X(vkGetPhysicalDeviceMemoryProperties)             \
    X(vkGetPhysicalDeviceProperties) X(vkGetPhysicalDeviceQueueFamilyProperties)              \
    X(vkGetQueryPoolResults) X(vkMapMemory) X(vkQueueSubmit) X(vkQueueWaitIdle)               \
    X(vkResetCommandBuffer) X(vkResetFences) X(vkUpdateDescriptorSets) X(vkWaitForFences)     \
    X(vkCreateDebugUtilsMessengerEXT) X(vkDestroyDebugUtilsMessengerEXT)

#define IRAD_VK_DECLARE(name) extern PFN_##name name;
IRAD_VK_GLOBAL_FUNCTIONS(IRAD_VK_DECLARE)
IRAD_VK_INSTANCE_FUNCTIONS(IRAD_VK_DECLARE)
extern PFN_vkGetInstanceProcAddr vkGetInstanceProcAddr;
#undef IRAD_VK_DECLARE

// The system loader's entry point (libvulkan, linked by the engine).
PFN_vkGetInstanceProcAddr systemInstanceProcAddr();

// Loads the global functions through getProcAddr; fails if a required one is missing.
Status loadGlobalVulkanFunctions(PFN_vkGetInstanceProcAddr getProcAddr);
// Loads every other function through the instance (debug-utils ones may stay null).
Status loadInstanceVulkanFunctions(VkInstance instance);

}  // namespace irad
