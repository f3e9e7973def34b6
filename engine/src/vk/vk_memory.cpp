#include "vk/vk_memory.h"

#include <utility>

namespace irad {

static Result<VkDeviceMemory> allocate(const VulkanContext& ctx, VkMemoryRequirements req, VkMemoryPropertyFlags flags) {
    uint32_t type = ctx.memoryType(req.memoryTypeBits, flags);
    if (type == UINT32_MAX) return Status::failure(ErrorCode::UnsupportedDevice, "Vulkan: no memory type fits the request");
    VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    info.allocationSize = req.size;
    info.memoryTypeIndex = type;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkResult r = vkAllocateMemory(ctx.device(), &info, nullptr, &memory);
    if (r != VK_SUCCESS)
        return Status::failure(ErrorCode::OutOfMemory, "Vulkan: could not allocate " + std::to_string(req.size >> 20) + " MiB (" +
                               vkResultName(r) + ")");
    return memory;
}

Result<GpuBuffer> GpuBuffer::create(const VulkanContext& ctx, VkDeviceSize size, VkBufferUsageFlags usage,
                                    bool hostVisible) {
    GpuBuffer b;
    b.device_ = ctx.device();
    b.size_ = size;
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = size ? size : 16;
    info.usage = usage;
    IRAD_VK_TRY(vkCreateBuffer(b.device_, &info, nullptr, &b.buffer_));
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(b.device_, b.buffer_, &req);
    VkMemoryPropertyFlags flags = hostVisible
                                      ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
                                      : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
    auto memory = allocate(ctx, req, flags);
    if (!memory) return memory.status();
    b.memory_ = *memory;
    IRAD_VK_TRY(vkBindBufferMemory(b.device_, b.buffer_, b.memory_, 0));
    if (hostVisible) IRAD_VK_TRY(vkMapMemory(b.device_, b.memory_, 0, VK_WHOLE_SIZE, 0, &b.mapped_));
    return b;
}

GpuBuffer& GpuBuffer::operator=(GpuBuffer&& other) noexcept {
    std::swap(device_, other.device_);
    std::swap(buffer_, other.buffer_);
    std::swap(memory_, other.memory_);
    std::swap(size_, other.size_);
    std::swap(mapped_, other.mapped_);
    return *this;
}

GpuBuffer::~GpuBuffer() {
    if (buffer_) vkDestroyBuffer(device_, buffer_, nullptr);
    if (memory_) vkFreeMemory(device_, memory_, nullptr);
}

static VkImageViewType defaultViewType(const ImageDesc& d) {
    return d.layers > 1 ? VK_IMAGE_VIEW_TYPE_2D_ARRAY : VK_IMAGE_VIEW_TYPE_2D;
}

static Result<VkImageView> createView(VkDevice device, VkImage image, const ImageDesc& d, VkImageViewType type) {
    VkImageViewCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    info.image = image;
    info.viewType = type;
    info.format = d.format;
    info.subresourceRange = {d.aspect, 0, 1, 0, d.layers};
    VkImageView view = VK_NULL_HANDLE;
    IRAD_VK_TRY(vkCreateImageView(device, &info, nullptr, &view));
    return view;
}

Result<GpuImage> GpuImage::create(const VulkanContext& ctx, const ImageDesc& desc) {
    GpuImage img;
    img.device_ = ctx.device();
    img.desc_ = desc;
    VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.flags = desc.cubeCompatible ? VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT : 0;
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = desc.format;
    info.extent = {desc.width, desc.height, 1};
    info.mipLevels = 1;
    info.arrayLayers = desc.layers;
    info.samples = VK_SAMPLE_COUNT_1_BIT;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = desc.usage;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    IRAD_VK_TRY(vkCreateImage(img.device_, &info, nullptr, &img.image_));
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(img.device_, img.image_, &req);
    auto memory = allocate(ctx, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    if (!memory) return memory.status();
    img.memory_ = *memory;
    IRAD_VK_TRY(vkBindImageMemory(img.device_, img.image_, img.memory_, 0));
    auto view = createView(img.device_, img.image_, desc, defaultViewType(desc));
    if (!view) return view.status();
    img.view_ = *view;
    return img;
}

Result<VkImageView> GpuImage::addView(VkImageViewType type) {
    for (VkImageView& slot : extraViews_) {
        if (slot) continue;
        auto view = createView(device_, image_, desc_, type);
        if (!view) return view.status();
        slot = *view;
        return slot;
    }
    return Status::failure(ErrorCode::Internal, "GpuImage: too many views");
}

GpuImage& GpuImage::operator=(GpuImage&& other) noexcept {
    std::swap(device_, other.device_);
    std::swap(image_, other.image_);
    std::swap(memory_, other.memory_);
    std::swap(view_, other.view_);
    std::swap(extraViews_, other.extraViews_);
    std::swap(desc_, other.desc_);
    return *this;
}

void GpuImage::destroy() {
    for (VkImageView v : extraViews_)
        if (v) vkDestroyImageView(device_, v, nullptr);
    if (view_) vkDestroyImageView(device_, view_, nullptr);
    if (image_) vkDestroyImage(device_, image_, nullptr);
    if (memory_) vkFreeMemory(device_, memory_, nullptr);
}

GpuImage::~GpuImage() { destroy(); }

void transitionImage(VkCommandBuffer cmd, const GpuImage& image, VkImageLayout from, VkImageLayout to,
                     VkPipelineStageFlags srcStage, VkAccessFlags srcAccess, VkPipelineStageFlags dstStage,
                     VkAccessFlags dstAccess) {
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.srcAccessMask = srcAccess;
    b.dstAccessMask = dstAccess;
    b.oldLayout = from;
    b.newLayout = to;
    b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image.handle();
    b.subresourceRange = {image.desc().aspect, 0, 1, 0, image.desc().layers};
    vkCmdPipelineBarrier(cmd, srcStage, dstStage, 0, 0, nullptr, 0, nullptr, 1, &b);
}

}  // namespace irad
