// What the camera sees, rendered once per accumulation pass through that pass's jittered pixel
// centre: world position and coverage, shading normal, albedo and emitted radiance, and for the
// glTF BRDF (scene/brdf.h) a fifth target with f0 and alpha. Reversed-Z
// D32 depth with an infinite far plane, so depth precision does not depend on scene scale.
// Owns its targets, render pass, framebuffer and pipeline.
#pragma once

#include "render/gpu_scene.h"

namespace irad {

class GBufferPass {
public:
    static Result<std::unique_ptr<GBufferPass>> create(const VulkanContext& ctx, const GpuScene& scene, uint32_t width,
                                                       uint32_t height, VkBuffer cameras, VkDeviceSize camerasSize,
                                                       bool specular = false);
    GBufferPass(const GBufferPass&) = delete;
    GBufferPass& operator=(const GBufferPass&) = delete;

    void record(VkCommandBuffer cmd, const GpuScene& scene, uint32_t camera) const;

    // position, normal, albedo, emission; with specular(), 4: f0 (rgb) and alpha
    VkImageView target(int i) const { return targets_[i].view(); }
    bool specular() const { return targetCount_ == 5; }

private:
    GBufferPass() = default;
    uint32_t width_ = 0, height_ = 0;
    int targetCount_ = 4;
    GpuImage targets_[5];
    GpuImage depth_;
    OwnedRenderPass renderPass_;
    OwnedFramebuffer framebuffer_;
    OwnedSetLayout setLayout_;
    OwnedPipelineLayout layout_;
    OwnedPipeline pipeline_;
    OwnedDescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace irad
