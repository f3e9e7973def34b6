// Renderer::beginReplicated's body, on the renderer's context.
#pragma once

#include <memory>

#include "irad/replicated_render.h"
#include "vk/vk_context.h"

namespace irad {

Result<std::unique_ptr<ReplicatedRender>> beginReplicatedOn(const VulkanContext& ctx, const Scene& scene,
                                                            const RenderSettings& settings);

}  // namespace irad
