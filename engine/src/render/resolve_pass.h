// Vulkan compute resolves the accumulation image into a host-visible linear buffer and counts
// non-finite values; with interleaved sampling it also filters the tiles' classes back together
// (shaders/resolve.comp), reading the G-buffer of the last pass. Owns its pipeline, sampler,
// descriptor set and buffers.
#pragma once

#include <array>

#include "irad/image.h"
#include "render/frame_readout.h"
#include "render/gbuffer_pass.h"
#include "vk/vk_memory.h"

namespace irad {

class ResolvePass {
public:
    static Result<std::unique_ptr<ResolvePass>> create(const VulkanContext& ctx, const GpuImage& accumulation,
                                                       const GpuImage& emission, const GBufferPass& gbuffer,
                                                       uint32_t interleave);
    // The same on G-buffer targets given as views (position, normal, albedo, emission), in
    // SHADER_READ_ONLY_OPTIMAL: a sum of shards' parts resolved without a session (irad/shard.h).
    static Result<std::unique_ptr<ResolvePass>> create(const VulkanContext& ctx, const GpuImage& accumulation,
                                                       const GpuImage& emission,
                                                       const std::array<VkImageView, 4>& gbufferTargets,
                                                       uint32_t interleave);
    ResolvePass(const ResolvePass&) = delete;
    ResolvePass& operator=(const ResolvePass&) = delete;

    // scale multiplies radiance and coverage: passes / passes done for a running estimate.
    // camera: the camera position and a pixel's angular size, for the filter's footprint.
    void record(VkCommandBuffer cmd, float scale, glm::vec3 cameraPosition, float pixelAngle) const;
    // After the recorded work has completed: the image, and how many values were not finite.
    Image image() const;
    uint32_t nonFiniteCount() const;

private:
    ResolvePass() = default;
    uint32_t interleave_ = 1;
    FrameReadout readout_;
    GpuBuffer counters_;
};

}  // namespace irad
