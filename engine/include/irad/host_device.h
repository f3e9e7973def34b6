// Handing irad a host engine's Vulkan device. The only public header with Vulkan types.
//
// Contract:
// - The host keeps ownership: irad never destroys the instance, device or queue, and the host
//   must keep them alive until the irad::Renderer made on them is destroyed.
// - The device must be Vulkan 1.2 with these features enabled at vkCreateDevice:
//   VkPhysicalDeviceVulkan12Features::shaderOutputLayer and VkPhysicalDeviceFeatures::depthClamp
//   (irad checks that the physical device supports them; it cannot see what was enabled).
// - queueFamily must support graphics and compute; irad submits to `queue` from the thread
//   that calls Renderer::render and waits on its own fence before returning, so no irad work is
//   in flight between calls. If other threads of the host submit to the same queue, the host must
//   serialise those submissions with irad's calls (Vulkan requires external synchronisation of
//   a VkQueue).
// - getInstanceProcAddr is the host's loader entry point; irad loads every function it calls
//   through it. All renderers in one process must come from the same loader.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>

namespace irad {

struct HostDevice {
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physicalDevice = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    uint32_t queueFamily = 0;
    VkQueue queue = VK_NULL_HANDLE;
    PFN_vkGetInstanceProcAddr getInstanceProcAddr = nullptr;
};

// A session's accumulation image, for a host that reads the result on the GPU. Its texels hold
// the sum of the rendered passes; radiance (and coverage) = texel * scale, scale being
// passes / passes done (0 before any pass). The image belongs to the session and lives as long
// as it; it is in `layout` whenever no irad work is pending, last written by the
// colour-attachment-output stage, so a host reading it needs only a barrier from that stage.
// With RenderSettings::interleave > 1 it holds only the VPLs' light, before the resolve's
// filter (the tiles' classes show as a pattern) and without emission and coverage: hosts that
// interleave read the filtered image through RenderSession::readback().
struct GpuAccumulation {
    VkImage image = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    VkImageLayout layout = VK_IMAGE_LAYOUT_GENERAL;
    VkFormat format = VK_FORMAT_R32G32B32A32_SFLOAT;
    uint32_t width = 0, height = 0;
    float scale = 0;
};

}  // namespace irad
