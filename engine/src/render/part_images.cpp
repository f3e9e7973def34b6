#include "render/part_images.h"

#include <cstring>

#include "irad_shaders/part_readback.comp.spv.h"

namespace irad {
namespace {

struct ReadbackPush {
    uint32_t width, height, source;
};

// One command buffer from irad's pool (allocated on first use), recorded by `record`,
// submitted and waited for.
template <class Record>
Status runOnce(const VulkanContext& ctx, VkCommandBuffer& cmd, Record record) {
    if (!cmd) {
        auto allocated = ctx.allocateCommandBuffer();
        if (!allocated) return allocated.status();
        cmd = *allocated;
    }
    return ctx.recordAndSubmit(cmd, record);
}

}  // namespace

Result<std::unique_ptr<PartReadback>> PartReadback::create(const VulkanContext& ctx, const GpuImage& accumulation,
                                                           const GpuImage& emission,
                                                           const std::array<VkImageView, 4>& gbufferTargets) {
    std::unique_ptr<PartReadback> r(new PartReadback());
    r->ctx_ = &ctx;
    // Bindings: 0 the accumulation, 1 the emission, 2-5 the G-buffer, 6 the pixels.
    auto readout = FrameReadout::create(ctx, accumulation.desc().width, accumulation.desc().height,
                                        {{0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
                                         {1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
                                         {6, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}},
                                        2, gbufferTargets, sizeof(ReadbackPush), part_readback_comp,
                                        sizeof(part_readback_comp));
    if (!readout) return readout.status();
    r->readout_ = std::move(*readout);
    const VkDescriptorSet set = r->readout_.set();
    VkDescriptorImageInfo storage[2] = {{VK_NULL_HANDLE, accumulation.view(), VK_IMAGE_LAYOUT_GENERAL},
                                        {VK_NULL_HANDLE, emission.view(), VK_IMAGE_LAYOUT_GENERAL}};
    writeImageDescriptors(ctx, set, 0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, storage, 2);
    VkDescriptorBufferInfo buffer{r->readout_.pixels(), 0, VK_WHOLE_SIZE};
    writeBufferDescriptors(ctx, set, 6, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &buffer, 1);
    return r;
}

PartReadback::~PartReadback() {
    if (cmd_) vkFreeCommandBuffers(ctx_->device(), ctx_->commandPool(), 1, &cmd_);
}

Result<Image> PartReadback::read(Source source) {
    Status s = runOnce(*ctx_, cmd_, [&](VkCommandBuffer cmd) {
        // The passes' colour writes (and anything earlier) before this shader reads.
        VkMemoryBarrier before{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        before.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_SHADER_WRITE_BIT;
        before.dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                             VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1, &before, 0, nullptr, 0, nullptr);
        readout_.record(cmd, ReadbackPush{readout_.width(), readout_.height(), uint32_t(source)});
    });
    if (!s) return s;
    return readout_.image();
}

Result<GpuImage> uploadImage(const VulkanContext& ctx, const Image& image, VkImageUsageFlags usage,
                             VkImageLayout layout) {
    ImageDesc desc;
    desc.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    desc.width = image.width;
    desc.height = image.height;
    desc.usage = usage | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    auto target = GpuImage::create(ctx, desc);
    if (!target) return target.status();
    const VkDeviceSize bytes = VkDeviceSize(image.rgba.size()) * sizeof(float);
    auto staging = GpuBuffer::create(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
    if (!staging) return staging.status();
    std::memcpy(staging->mapped(), image.rgba.data(), bytes);
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    Status s = runOnce(ctx, cmd, [&](VkCommandBuffer c) {
        transitionImage(c, *target, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                        VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, 0, VK_PIPELINE_STAGE_TRANSFER_BIT,
                        VK_ACCESS_TRANSFER_WRITE_BIT);
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {image.width, image.height, 1};
        vkCmdCopyBufferToImage(c, staging->handle(), target->handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                               &region);
        transitionImage(c, *target, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, layout, VK_PIPELINE_STAGE_TRANSFER_BIT,
                        VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                        VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
    });
    if (cmd) vkFreeCommandBuffers(ctx.device(), ctx.commandPool(), 1, &cmd);
    if (!s) return s;
    return std::move(*target);
}

}  // namespace irad
