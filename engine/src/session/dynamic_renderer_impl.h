// DynamicRenderer's state: the dynamic walk (scene state, Embree, generations), the GPU scene
// shared by the frames' sessions, and the last F resolved frame images.
#pragma once

#include <deque>
#include <memory>

#include "irad/dynamic.h"
#include "render/gpu_scene.h"
#include "vk/vk_context.h"
#include "walk/fixed_length_walk.h"

namespace irad {

struct DynamicRenderer::Impl {
    static Result<std::unique_ptr<DynamicRenderer>> create(const VulkanContext& ctx, const Scene& scene,
                                                           const DynamicSettings& settings);
    Result<Image> renderFrame(double time, FrameStats* stats);
    void restartAt(uint64_t frame);

    const VulkanContext* ctx = nullptr;
    DynamicSettings settings;
    Scene scene;  // as given: posed anew from it every frame
    std::unique_ptr<DynamicWalk> walk;
    std::shared_ptr<GpuScene> gpuScene;
    std::deque<Image> frames;  // resolved frame images, oldest first, at most F
    std::vector<double> weights;
    // Frame k's passes sample the Halton jitters from k * jitterStride on: the passes of a frame
    // with every path's VPLs (M (levels) + the punctual lights), so that consecutive frames take
    // consecutive runs of the sequence and a frame's jitters depend on nothing but k.
    uint64_t jitterStride = 1;
    RenderLog log;
};

}  // namespace irad
