#include "render/resolve_pass.h"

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
    pass->interleave_ = interleave;
    // Bindings: 0 the accumulation, 1 the pixels, 2 the counters, 3-6 the G-buffer, 7 the emission.
    auto readout = FrameReadout::create(ctx, accumulation.desc().width, accumulation.desc().height,
                                        {{0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
                                         {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
                                         {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
                                         {7, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE}},
                                        3, gbufferTargets, sizeof(ResolvePush), resolve_comp, sizeof(resolve_comp));
    if (!readout) return readout.status();
    pass->readout_ = std::move(*readout);
    auto counters = GpuBuffer::create(ctx, 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
    if (!counters) return counters.status();
    pass->counters_ = std::move(*counters);

    const VkDescriptorSet set = pass->readout_.set();
    VkDescriptorImageInfo image{VK_NULL_HANDLE, accumulation.view(), VK_IMAGE_LAYOUT_GENERAL};
    VkDescriptorBufferInfo buffers[2] = {{pass->readout_.pixels(), 0, VK_WHOLE_SIZE},
                                         {pass->counters_.handle(), 0, VK_WHOLE_SIZE}};
    writeImageDescriptors(ctx, set, 0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, &image, 1);
    writeBufferDescriptors(ctx, set, 1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, buffers, 2);
    VkDescriptorImageInfo emissionImage{VK_NULL_HANDLE, emission.view(), VK_IMAGE_LAYOUT_GENERAL};
    writeImageDescriptors(ctx, set, 7, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, &emissionImage, 1);
    return pass;
}

void ResolvePass::record(VkCommandBuffer cmd, float scale, glm::vec3 cameraPosition, float pixelAngle) const {
    vkCmdFillBuffer(cmd, counters_.handle(), 0, 16, 0);
    VkMemoryBarrier toCompute{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    toCompute.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    toCompute.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                         VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1, &toCompute, 0, nullptr, 0, nullptr);
    readout_.record(cmd, ResolvePush{readout_.width(), readout_.height(), scale, interleave_,
                                     glm::vec4(cameraPosition, pixelAngle)});
    // The next pass's G-buffer and shading overwrite what this read (write after read).
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, 0, 0,
                         nullptr, 0, nullptr, 0, nullptr);
}

Image ResolvePass::image() const { return readout_.image(); }

uint32_t ResolvePass::nonFiniteCount() const { return *static_cast<const uint32_t*>(counters_.mapped()); }

}  // namespace irad
