// Renderer::renderPart and Renderer::resolvePart on a Vulkan context (irad/shard.h).
#pragma once

#include "irad/shard.h"
#include "vk/vk_context.h"

namespace irad {

Result<RenderPart> renderPartOn(const VulkanContext& ctx, const Scene& scene, const RenderSettings& settings,
                                Shard shard, RenderStats* stats, const ProgressCallback& progress);
Result<Image> resolvePartOn(const VulkanContext& ctx, const RenderPart& part);

}  // namespace irad
