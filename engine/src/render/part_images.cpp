#include "render/part_images.h"

#include <cstring>

#include "irad_shaders/part_readback.comp.spv.h"

namespace irad {
namespace {

struct ReadbackPush {
    uint32_t width, height, source;
};

// One command buffer from irad's pool, recorded by `record`, submitted and waited for.
template <class Record>
Status runOnce(const VulkanContext& ctx, VkCommandBuffer& cmd, Record record) {
    if (!cmd) {
        VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        alloc.commandPool = ctx.commandPool();
        alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        alloc.commandBufferCount = 1;
        IRAD_VK_TRY(vkAllocateCommandBuffers(ctx.device(), &alloc, &cmd));
    }
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    IRAD_VK_TRY(vkResetCommandBuffer(cmd, 0));
    IRAD_VK_TRY(vkBeginCommandBuffer(cmd, &begin));
    record(cmd);
    IRAD_VK_TRY(vkEndCommandBuffer(cmd));
    return ctx.submitAndWait(cmd);
}

}  // namespace

Result<std::unique_ptr<PartReadback>> PartReadback::create(const VulkanContext& ctx, const GpuImage& accumulation,
                                                           const GpuImage& emission,
                                                           const std::array<VkImageView, 4>& gbufferTargets) {
    std::unique_ptr<PartReadback> r(new PartReadback());
    r->ctx_ = &ctx;
    r->width_ = accumulation.desc().width;
    r->height_ = accumulation.desc().height;
    auto pixels = GpuBuffer::create(ctx, VkDeviceSize(r->width_) * r->height_ * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                    true);
    if (!pixels) return pixels.status();
    r->pixels_ = std::move(*pixels);
    auto sampler = createNearestSampler(ctx);
    if (!sampler) return sampler.status();
    r->sampler_ = std::move(*sampler);
    const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
    auto setLayout = createSetLayout(ctx, {{0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, cs},
                                           {1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, cs},
                                           {2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, cs},
                                           {3, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, cs},
                                           {4, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, cs},
                                           {5, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, cs},
                                           {6, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs}});
    if (!setLayout) return setLayout.status();
    r->setLayout_ = std::move(*setLayout);
    auto layout = createPipelineLayout(ctx, {r->setLayout_.get()}, sizeof(ReadbackPush), cs);
    if (!layout) return layout.status();
    r->layout_ = std::move(*layout);
    auto pipeline = createComputePipeline(ctx, part_readback_comp, sizeof(part_readback_comp), r->layout_.get());
    if (!pipeline) return pipeline.status();
    r->pipeline_ = std::move(*pipeline);
    auto set = createDescriptorSet(ctx, r->setLayout_.get(),
                                   {{VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 2},
                                    {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4},
                                    {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1}});
    if (!set) return set.status();
    r->set_ = std::move(*set);
    VkDescriptorImageInfo storage[2] = {{VK_NULL_HANDLE, accumulation.view(), VK_IMAGE_LAYOUT_GENERAL},
                                        {VK_NULL_HANDLE, emission.view(), VK_IMAGE_LAYOUT_GENERAL}};
    writeImageDescriptors(ctx, r->set_.set, 0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, storage, 2);
    VkDescriptorImageInfo targets[4];
    for (size_t i = 0; i < 4; ++i)
        targets[i] = {r->sampler_.get(), gbufferTargets[i], VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    writeImageDescriptors(ctx, r->set_.set, 2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, targets, 4);
    VkDescriptorBufferInfo buffer{r->pixels_.handle(), 0, VK_WHOLE_SIZE};
    writeBufferDescriptors(ctx, r->set_.set, 6, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &buffer, 1);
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
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.get());
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_.get(), 0, 1, &set_.set, 0, nullptr);
        ReadbackPush push{width_, height_, uint32_t(source)};
        vkCmdPushConstants(cmd, layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
        vkCmdDispatch(cmd, (width_ + 7) / 8, (height_ + 7) / 8, 1);
        VkMemoryBarrier toHost{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        toHost.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
        toHost.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &toHost, 0,
                             nullptr, 0, nullptr);
    });
    if (!s) return s;
    Image image(width_, height_);
    std::memcpy(image.rgba.data(), pixels_.mapped(), image.rgba.size() * sizeof(float));
    return image;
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
