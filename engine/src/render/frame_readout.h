// What the resolve (resolve_pass.h) and a part's readback (part_images.h) share: a compute
// shader run over the frame in 8x8 tiles that writes RGBA32F pixels into a host-visible buffer,
// with one descriptor set whose G-buffer targets are read through a nearest sampler. Owns its
// pipeline, sampler, descriptor set and pixel buffer.
#pragma once

#include <array>
#include <vector>

#include "irad/image.h"
#include "vk/pipeline_builder.h"
#include "vk/vk_memory.h"

namespace irad {

class FrameReadout {
public:
    struct Binding {
        uint32_t binding;
        VkDescriptorType type;
    };
    // The shader's set 0 is `bindings` (the caller writes them) and the G-buffer targets
    // (position, normal, albedo, emission; in SHADER_READ_ONLY_OPTIMAL), combined image samplers
    // at gbufferBinding .. gbufferBinding + 3, written here; its pool holds exactly these.
    // pushBytes: the shader's push constants.
    static Result<FrameReadout> create(const VulkanContext& ctx, uint32_t width, uint32_t height,
                                       const std::vector<Binding>& bindings, uint32_t gbufferBinding,
                                       const std::array<VkImageView, 4>& gbufferTargets, uint32_t pushBytes,
                                       const uint32_t* code, size_t codeBytes);

    // Binds the pipeline and the set, pushes `push`, dispatches over the frame and makes the
    // shader's writes visible to the host.
    template <class Push>
    void record(VkCommandBuffer cmd, const Push& push) const {
        record(cmd, &push, uint32_t(sizeof(push)));
    }
    // After the recorded work has completed: the pixel buffer as an image.
    Image image() const;

    VkDescriptorSet set() const { return set_.set; }
    VkBuffer pixels() const { return pixels_.handle(); }
    uint32_t width() const { return width_; }
    uint32_t height() const { return height_; }

private:
    void record(VkCommandBuffer cmd, const void* push, uint32_t pushBytes) const;
    uint32_t width_ = 0, height_ = 0;
    GpuBuffer pixels_;
    OwnedSampler sampler_;
    OwnedSetLayout setLayout_;
    OwnedPipelineLayout layout_;
    OwnedPipeline pipeline_;
    OwnedDescriptorSet set_;
};

}  // namespace irad
