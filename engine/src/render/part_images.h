// The images a shard's part is made of (irad/shard.h), between the GPU and the host: read back
// as they are after a shard's passes (the accumulation, the emission kept apart, the G-buffer
// targets), and uploaded again to resolve a sum of parts.
#pragma once

#include <array>
#include <memory>

#include "irad/image.h"
#include "render/frame_readout.h"
#include "vk/vk_memory.h"

namespace irad {

class PartReadback {
public:
    enum Source : uint32_t { Accumulation = 0, Emission = 1, GPosition = 2, GNormal = 3, GAlbedo = 4, GEmission = 5 };

    // accumulation and emission in GENERAL layout, the G-buffer targets (position, normal,
    // albedo, emission) in SHADER_READ_ONLY_OPTIMAL, as a session leaves them.
    static Result<std::unique_ptr<PartReadback>> create(const VulkanContext& ctx, const GpuImage& accumulation,
                                                        const GpuImage& emission,
                                                        const std::array<VkImageView, 4>& gbufferTargets);
    PartReadback(const PartReadback&) = delete;
    PartReadback& operator=(const PartReadback&) = delete;
    ~PartReadback();

    // Copies one image, values as stored (16-bit targets widened to float), after all work
    // submitted before has completed.
    Result<Image> read(Source source);

private:
    PartReadback() = default;
    const VulkanContext* ctx_ = nullptr;
    FrameReadout readout_;
    VkCommandBuffer cmd_ = VK_NULL_HANDLE;
};

// A new RGBA32F image holding `image` (usage gets TRANSFER_DST added), left in `layout` and
// visible to compute shaders.
Result<GpuImage> uploadImage(const VulkanContext& ctx, const Image& image, VkImageUsageFlags usage,
                             VkImageLayout layout);

}  // namespace irad
