#include "render/resolve_pass.h"

#include <cstring>

#include "irad_shaders/resolve.comp.spv.h"

namespace irad {

struct ResolvePush {
    uint32_t width, height;
    float scale;
    uint32_t interleave;
    glm::vec4 camera;  // xyz: position; w: a pixel's angular size
};

Result<std::unique_ptr<ResolvePass>> ResolvePass::create(const VulkanContext& ctx, const GpuImage& accumulation,
                                                         const GpuImage& emission, const GBufferPass& gbuffer,
                                                         uint32_t interleave) {
    return create(ctx, accumulation, emission, {gbuffer.target(0), gbuffer.target(1), gbuffer.target(2), gbuffer.target(3)},
                  interleave);
}

Result<std::unique_ptr<ResolvePass>> ResolvePass::create(const VulkanContext& ctx, const GpuImage& accumulation,
                                                         const GpuImage& emission,
                                                         const std::array<VkImageView, 4>& gbufferTargets,
                                                         uint32_t interleave) {
    std::unique_ptr<ResolvePass> pass(new ResolvePass());
    pass->width_ = accumulation.desc().width;
    pass->height_ = accumulation.desc().height;
    pass->interleave_ = interleave;
    auto sampler = createNearestSampler(ctx);
    if (!sampler) return sampler.status();
    pass->sampler_ = std::move(*sampler);
    auto pixels = GpuBuffer::create(ctx, VkDeviceSize(pass->width_) * pass->height_ * 16,
                                    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    if (!pixels) return pixels.status();
    pass->pixels_ = std::move(*pixels);
    auto counters = GpuBuffer::create(ctx, 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
    if (!counters) return counters.status();
    pass->counters_ = std::move(*counters);

    auto setLayout = createSetLayout(ctx, {{0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT},
                                           {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                                           {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                                           {3, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_COMPUTE_BIT},
                                           {4, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_COMPUTE_BIT},
                                           {5, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_COMPUTE_BIT},
                                           {6, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_COMPUTE_BIT},
                                           {7, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT}});
    if (!setLayout) return setLayout.status();
    pass->setLayout_ = std::move(*setLayout);
    auto layout = createPipelineLayout(ctx, {pass->setLayout_.get()}, sizeof(ResolvePush), VK_SHADER_STAGE_COMPUTE_BIT);
    if (!layout) return layout.status();
    pass->layout_ = std::move(*layout);
    auto pipeline = createComputePipeline(ctx, resolve_comp, sizeof(resolve_comp), pass->layout_.get());
    if (!pipeline) return pipeline.status();
    pass->pipeline_ = std::move(*pipeline);
    auto set = createDescriptorSet(ctx, pass->setLayout_.get(),
                                   {{VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 2},
                                    {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2},
                                    {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4}});
    if (!set) return set.status();
    pass->set_ = std::move(*set);
    VkDescriptorImageInfo image{VK_NULL_HANDLE, accumulation.view(), VK_IMAGE_LAYOUT_GENERAL};
    VkDescriptorBufferInfo buffers[2] = {{pass->pixels_.handle(), 0, VK_WHOLE_SIZE},
                                         {pass->counters_.handle(), 0, VK_WHOLE_SIZE}};
    writeImageDescriptors(ctx, pass->set_.set, 0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, &image, 1);
    writeBufferDescriptors(ctx, pass->set_.set, 1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, buffers, 2);
    VkDescriptorImageInfo targets[4];
    for (int i = 0; i < 4; ++i)
        targets[i] = {pass->sampler_.get(), gbufferTargets[size_t(i)], VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    writeImageDescriptors(ctx, pass->set_.set, 3, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, targets, 4);
    VkDescriptorImageInfo emissionImage{VK_NULL_HANDLE, emission.view(), VK_IMAGE_LAYOUT_GENERAL};
    writeImageDescriptors(ctx, pass->set_.set, 7, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, &emissionImage, 1);
    return pass;
}

void ResolvePass::record(VkCommandBuffer cmd, float scale, glm::vec3 cameraPosition, float pixelAngle) const {
    vkCmdFillBuffer(cmd, counters_.handle(), 0, 16, 0);
    VkMemoryBarrier toCompute{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    toCompute.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    toCompute.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                         VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1, &toCompute, 0, nullptr, 0, nullptr);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.get());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_.get(), 0, 1, &set_.set, 0, nullptr);
    ResolvePush push{width_, height_, scale, interleave_, glm::vec4(cameraPosition, pixelAngle)};
    vkCmdPushConstants(cmd, layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
    vkCmdDispatch(cmd, (width_ + 7) / 8, (height_ + 7) / 8, 1);
    VkMemoryBarrier toHost{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    toHost.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    toHost.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &toHost, 0,
                         nullptr, 0, nullptr);
    // The next pass's G-buffer and shading overwrite what this read (write after read).
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, 0, 0,
                         nullptr, 0, nullptr, 0, nullptr);
}

Image ResolvePass::image() const {
    Image img(width_, height_);
    std::memcpy(img.rgba.data(), pixels_.mapped(), img.rgba.size() * sizeof(float));
    return img;
}

uint32_t ResolvePass::nonFiniteCount() const { return *static_cast<const uint32_t*>(counters_.mapped()); }

}  // namespace irad
