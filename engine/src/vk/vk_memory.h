// Buffers and images with their memory, one allocation each (irad creates few, large
// resources). Each object owns its handles and frees them in its destructor; movable, not
// copyable; the VulkanContext must outlive it.
#pragma once

#include <vulkan/vulkan.h>

#include <memory>

#include "vk/vk_context.h"

namespace irad {

class GpuBuffer {
public:
    static Result<GpuBuffer> create(const VulkanContext& ctx, VkDeviceSize size, VkBufferUsageFlags usage,
                                    bool hostVisible);
    GpuBuffer() = default;
    GpuBuffer(GpuBuffer&& other) noexcept { *this = std::move(other); }
    GpuBuffer& operator=(GpuBuffer&& other) noexcept;
    ~GpuBuffer();

    VkBuffer handle() const { return buffer_; }
    VkDeviceSize size() const { return size_; }
    void* mapped() const { return mapped_; }  // host-visible buffers stay mapped

private:
    VkDevice device_ = VK_NULL_HANDLE;
    VkBuffer buffer_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    VkDeviceSize size_ = 0;
    void* mapped_ = nullptr;
};

struct ImageDesc {
    VkFormat format = VK_FORMAT_R32G32B32A32_SFLOAT;
    uint32_t width = 1, height = 1, layers = 1;
    VkImageUsageFlags usage = 0;
    bool cubeCompatible = false;
    VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
};

class GpuImage {
public:
    static Result<GpuImage> create(const VulkanContext& ctx, const ImageDesc& desc);
    GpuImage() = default;
    GpuImage(GpuImage&& other) noexcept { *this = std::move(other); }
    GpuImage& operator=(GpuImage&& other) noexcept;
    ~GpuImage();

    VkImage handle() const { return image_; }
    const ImageDesc& desc() const { return desc_; }
    // A view over all layers (2D, or 2D array when layers > 1).
    VkImageView view() const { return view_; }
    // Creates an extra view of another type over all layers; owned by this image.
    Result<VkImageView> addView(VkImageViewType type);

private:
    void destroy();
    VkDevice device_ = VK_NULL_HANDLE;
    VkImage image_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    VkImageView view_ = VK_NULL_HANDLE;
    VkImageView extraViews_[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};
    ImageDesc desc_;
};

// Records a whole-image layout transition with the given stages and accesses.
void transitionImage(VkCommandBuffer cmd, const GpuImage& image, VkImageLayout from, VkImageLayout to,
                     VkPipelineStageFlags srcStage, VkAccessFlags srcAccess, VkPipelineStageFlags dstStage,
                     VkAccessFlags dstAccess);

}  // namespace irad
