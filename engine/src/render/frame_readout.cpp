#include "render/frame_readout.h"

#include <algorithm>
#include <cstring>

namespace irad {

Result<FrameReadout> FrameReadout::create(const VulkanContext& ctx, uint32_t width, uint32_t height,
                                          const std::vector<Binding>& bindings, uint32_t gbufferBinding,
                                          const std::array<VkImageView, 4>& gbufferTargets, uint32_t pushBytes,
                                          const uint32_t* code, size_t codeBytes) {
    std::vector<BindingDesc> all;
    for (const Binding& b : bindings) all.push_back({b.binding, b.type, VK_SHADER_STAGE_COMPUTE_BIT});
    for (uint32_t i = 0; i < 4; ++i)
        all.push_back({gbufferBinding + i, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_COMPUTE_BIT});
    std::sort(all.begin(), all.end(), [](const BindingDesc& a, const BindingDesc& b) { return a.binding < b.binding; });
    FrameReadout r;
    r.width_ = width;
    r.height_ = height;
    auto sampler = createNearestSampler(ctx);
    if (!sampler) return sampler.status();
    r.sampler_ = std::move(*sampler);
    auto pixels = GpuBuffer::create(ctx, VkDeviceSize(width) * height * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    if (!pixels) return pixels.status();
    r.pixels_ = std::move(*pixels);
    auto setLayout = createSetLayout(ctx, all);
    if (!setLayout) return setLayout.status();
    r.setLayout_ = std::move(*setLayout);
    auto layout = createPipelineLayout(ctx, {r.setLayout_.get()}, pushBytes, VK_SHADER_STAGE_COMPUTE_BIT);
    if (!layout) return layout.status();
    r.layout_ = std::move(*layout);
    auto pipeline = createComputePipeline(ctx, code, codeBytes, r.layout_.get());
    if (!pipeline) return pipeline.status();
    r.pipeline_ = std::move(*pipeline);
    auto set = createDescriptorSet(ctx, r.setLayout_.get(), poolSizesOf(all));
    if (!set) return set.status();
    r.set_ = std::move(*set);
    VkDescriptorImageInfo targets[4];
    for (size_t i = 0; i < 4; ++i)
        targets[i] = {r.sampler_.get(), gbufferTargets[i], VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    writeImageDescriptors(ctx, r.set_.set, gbufferBinding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, targets, 4);
    return r;
}

void FrameReadout::record(VkCommandBuffer cmd, const void* push, uint32_t pushBytes) const {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.get());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_.get(), 0, 1, &set_.set, 0, nullptr);
    vkCmdPushConstants(cmd, layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, pushBytes, push);
    vkCmdDispatch(cmd, (width_ + 7) / 8, (height_ + 7) / 8, 1);
    VkMemoryBarrier toHost{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    toHost.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    toHost.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &toHost, 0,
                         nullptr, 0, nullptr);
}

Image FrameReadout::image() const {
    Image img(width_, height_);
    std::memcpy(img.rgba.data(), pixels_.mapped(), img.rgba.size() * sizeof(float));
    return img;
}

}  // namespace irad
