// RenderSession's state: the scene copy, its walk's VPLs on the GPU, and the passes.
#pragma once

#include <memory>

#include "irad/session.h"
#include "irad/shard.h"
#include "lights/shadow_frame.h"
#include "render/gbuffer_pass.h"
#include "render/gpu_scene.h"
#include "render/resolve_pass.h"
#include "render/shading_pass.h"
#include "render/shadow_pass.h"
#include "render/vpl_setup_pass.h"
#include "scene/camera_setup.h"
#include "scene/scene_geometry.h"
#include "vk/vk_context.h"

namespace irad {

struct RenderSession::Impl {
    static Result<std::unique_ptr<Impl>> prepare(const VulkanContext& ctx, const Scene& scene,
                                                 const RenderSettings& settings);
    static Result<std::unique_ptr<RenderSession>> begin(const VulkanContext& ctx, const Scene& scene,
                                                        const RenderSettings& settings, const ProgressCallback& progress);
    // begin()'s walk and passes. With a shard, only that shard's passes (irad/shard.h) are made,
    // and the walk's VPLs are hashed (vplSetHash) for the part's identity. Pass p samples the
    // pixel at Halton point p + 1 + jitterOffset (see beginWithVpls); there are at least
    // minPasses passes.
    static Result<std::unique_ptr<Impl>> walkAndCreate(const VulkanContext& ctx, const Scene& scene,
                                                       const RenderSettings& settings, const ProgressCallback& progress,
                                                       const Shard* shard, uint64_t jitterOffset = 0,
                                                       uint32_t minPasses = kMinPasses);
    // Begins a session on VPLs the caller made instead of a walk (the dynamic renderer's
    // frames, irad/dynamic.h): the scene is drawn and shaded with exactly these VPLs. With
    // `gpuScene` given, the session draws that scene instead of uploading its own (it must
    // hold this scene's meshes and materials; its draws' transforms are the caller's to keep
    // current, GpuScene::updateTransforms). Pass p samples the pixel at Halton point
    // p + 1 + jitterOffset (begin(): p + 1), so that consecutive frames, superposed, sample
    // different sub-pixel positions.
    static Result<std::unique_ptr<RenderSession>> beginWithVpls(const VulkanContext& ctx, const Scene& scene,
                                                                const RenderSettings& settings,
                                                                const std::vector<Vpl>& vpls,
                                                                std::shared_ptr<GpuScene> gpuScene = nullptr,
                                                                uint64_t jitterOffset = 0);
    ~Impl();

    // At least this many passes, so that even a handful of VPLs (or none) sees that many jittered
    // pixel samples: the jitter is what antialiases edges and directly seen emitters.
    static constexpr uint32_t kMinPasses = 16;

    // The passes a session of `vpls` VPLs with these settings has on this device.
    static uint32_t passCountFor(const VulkanContext& ctx, const RenderSettings& settings, uint64_t vpls,
                                 uint32_t minPasses = kMinPasses);

    // The passes of all `vpls`; only `shard`'s of them are rendered, uploaded and counted.
    Status createPasses(const std::vector<Vpl>& vpls, const Shard* shard = nullptr);
    void writeCameras();
    // The sub-pixel jitter (pixels, -0.5 .. 0.5) of the step-th pass rendered.
    glm::vec2 jitterOfStep(uint32_t step) const;
    uint32_t vplsInPass(uint32_t pass) const;
    // The VPLs of a pass, slot by slot, as the shadow pass picks large meshes' levels for them.
    std::vector<ShadowView> shadowViewsOfPass(uint32_t pass) const;
    void recordPassRange(VkCommandBuffer target, uint32_t first, uint32_t n, bool timestamps);
    Status renderPasses(uint32_t count, const ProgressCallback& progress);
    uint32_t recordPasses(VkCommandBuffer hostCmd, uint32_t count);
    Result<Image> readback();
    Status restart(const Camera* camera);
    Status checkValidation() const;

    // Passes recorded per submission; the session waits for each before recording the next.
    static constexpr uint32_t kPassesPerSubmit = 8;

    const VulkanContext* ctx = nullptr;
    RenderSettings settings;
    Scene scene;
    std::unique_ptr<SceneGeometry> geometry;
    CameraSetup camera;
    ShadowFrame frame;
    RenderStats stats;
    uint64_t vplCount = 0;
    std::vector<Vpl> vpls;  // the session's VPLs, as uploaded (renderVisibilityOracle reads them)
    uint32_t batch = 1, passes = 1, passStride = 1, done = 0;
    std::vector<uint32_t> order;  // passes in the order they are rendered
    // Sharded (irad/shard.h): this session's passes 0 .. passes - 1 are the render's passes
    // firstPass .. firstPass + passes - 1 of totalPasses; cameraOf[step] is the jitter (camera
    // buffer entry) the whole render gives the pass it renders at that step. Unsharded:
    // firstPass 0, totalPasses = passes, cameraOf[step] = step mod the jitters.
    Shard shard;
    uint32_t totalPasses = 1, firstPass = 0;
    uint64_t totalVplCount = 0;
    uint64_t vplSetHash = 0;  // of all the walk's VPLs, for a shard's part (0 otherwise)
    std::vector<uint32_t> cameraOf;
    bool rendersLastPass = true;  // holds the pass the whole render draws last (its G-buffer)
    uint64_t jitterOffset = 0;    // see beginWithVpls
    uint32_t minPasses = kMinPasses;  // see walkAndCreate
    bool setupRecorded = false;
    std::shared_ptr<GpuScene> gpuScene;  // shared between the frames of a dynamic rendering
    std::unique_ptr<VplSetupPass> vplSetup;
    GpuBuffer cameraBuffer;
    std::unique_ptr<ShadowPass> shadow;
    std::unique_ptr<GBufferPass> gbuffer;
    std::unique_ptr<ShadingPass> shading;
    std::unique_ptr<ResolvePass> resolve;
    ShadingPush push;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkQueryPool queryPool = VK_NULL_HANDLE;
};

}  // namespace irad
