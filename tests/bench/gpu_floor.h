// The bare GPU work one VPL needs, in the smallest pipelines that do it, on irad's own Vulkan
// context: depth-only cube faces (FloorShadows) and a full-screen additive light pass over a
// G-buffer (FloorShading). Each run records `reps` repetitions into one command buffer, brackets
// each with the same timestamps irad's RenderSession writes (top of pipe before, bottom of pipe
// after), submits once and waits: both the wall time and the timestamp sum come back.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "bench_scenes.h"
#include "vk/pipeline_builder.h"
#include "vk/vk_context.h"
#include "vk/vk_memory.h"

namespace irad::bench {

struct GpuTiming {
    double wallSeconds = 0;       // submit to fence, all reps
    double cpuSeconds = 0;        // CPU time the process (lavapipe's threads) spent meanwhile
    double timestampSeconds = 0;  // sum over reps of (bottom - top)
};

// CPU seconds used by every thread of this process so far (CLOCK_PROCESS_CPUTIME_ID): on a
// machine shared with other work, the cost measure that their load disturbs least.
double processCpuSeconds();

// A command buffer and a timestamp pool. The floor passes own their other Vulkan objects
// (vk/pipeline_builder.h's owned handles) and wait for the device to go idle before those go.
class GpuWork {
public:
    explicit GpuWork(const VulkanContext& ctx) : ctx_(ctx) {}
    ~GpuWork();
    GpuWork(const GpuWork&) = delete;
    GpuWork& operator=(const GpuWork&) = delete;

    Status init();
    // Records rep r with record(cmd, r), r = 0 .. reps-1 (reps <= 256).
    Result<GpuTiming> time(uint32_t reps, const std::function<void(VkCommandBuffer, uint32_t)>& record);
    // Records once, submits, waits (set-up work).
    Status once(const std::function<void(VkCommandBuffer)>& record);
    const VulkanContext& ctx() const { return ctx_; }

private:
    const VulkanContext& ctx_;
    VkCommandBuffer cmd_ = VK_NULL_HANDLE;
    VkQueryPool pool_ = VK_NULL_HANDLE;
};

class FloorShadows {
public:
    struct Variant {
        int faces = 5;             // instances per cube (5: the back face is never drawn)
        bool cullLast = false;     // with faces = 6: draw face 5 but clip it in the vertex shader (irad)
        bool linearDepth = false;  // fragment shader writes distance / far to gl_FragDepth (irad);
                                   // else no fragment shader: reversed-Z hardware depth near / ma
        bool perCube = false;      // one render pass per cube instead of one layered pass for all
    };
    // One cube slot per VPL (its frame: tangent, bitangent, normal, faces as irad lays them out).
    static Result<std::unique_ptr<FloorShadows>> create(const VulkanContext& ctx, const TriangleSoup& soup,
                                                        const std::vector<Vpl>& vpls, uint32_t resolution,
                                                        float nearPlane, float farPlane);
    ~FloorShadows();
    // reps times: all `cubes` (<= the VPL count) cube maps of the variant.
    Result<GpuTiming> run(const Variant& variant, uint32_t cubes, uint32_t reps);

    uint32_t cubeCount() const { return uint32_t(vpls_.size()); }
    const std::vector<Vpl>& vpls() const { return vpls_; }
    VkImageView cubeArrayView() const { return cubeView_; }
    VkImageView layerArrayView() const { return depth_.view(); }
    uint32_t resolution() const { return resolution_; }
    float farPlane() const { return far_; }
    float nearPlane() const { return near_; }
    // The VPL's shadow-map frame: tangent, bitangent, normal (rows of the map's rotation).
    static void frameOf(glm::vec3 n, glm::vec3& t, glm::vec3& b);

private:
    explicit FloorShadows(const VulkanContext& ctx) : work_(ctx) {}
    Result<VkPipeline> pipeline(const Variant& v);
    GpuWork work_;
    std::vector<Vpl> vpls_;
    uint32_t resolution_ = 0;
    float far_ = 1, near_ = 0;
    uint32_t indexCount_ = 0;
    GpuBuffer vertices_, indices_, faces_, centres_;
    GpuImage depth_;
    VkImageView cubeView_ = VK_NULL_HANDLE;  // owned by depth_
    OwnedRenderPass renderPass_;
    OwnedFramebuffer layered_;
    std::vector<OwnedImageView> cubeLayers_;  // a cube's 6 layers, the attachment of its perCube_
    std::vector<OwnedFramebuffer> perCube_;
    OwnedSetLayout setLayout_;
    OwnedPipelineLayout layout_;
    OwnedDescriptorSet set_;
    OwnedShader vs_, linearFs_;
    std::vector<std::pair<int, OwnedPipeline>> pipelines_;  // key: faces | cull << 4 | linear << 5
};

// How the light pass gets its lights and runs its loop (shaders/floor_shade.frag, .comp).
enum class LightFormulation {
    Storage,    // storage buffer, looped (the floor before: lavapipe loads it lane by lane)
    Uniform,    // uniform block, looped
    Lean,       // uniform block, 9 of the 18 components read, the frame rebuilt: the floor
    Unrolled,   // lean, the count a specialisation constant, the loop unrolled
    Rejection,  // lean; per pixel only the lights that face it are evaluated
    Half,       // uniform block of lights packed in 16-bit floats (position 32-bit)
    Compute,    // compute shader, 8x8 tiles, the lights staged in shared memory per tile
};
const char* formulationName(LightFormulation f);
inline constexpr LightFormulation kLightFormulations[] = {
    LightFormulation::Storage,   LightFormulation::Uniform, LightFormulation::Lean,   LightFormulation::Unrolled,
    LightFormulation::Rejection, LightFormulation::Half,    LightFormulation::Compute};

struct LightPassVariant {
    int lookup = 0;       // 0: samplerCubeArray, 1: face by hand + texelFetch, 2: none (shaders/floor_shade.frag)
    bool linear = false;  // maps in irad's distance / far encoding instead of reversed-Z near / ma
    LightFormulation formulation = LightFormulation::Lean;
};

class FloorShading {
public:
    // A G-buffer of the soup seen through clipFromWorld (reversed-Z, irad's camera) and the
    // lights of `shadows`' VPLs (power split evenly), sampling its cube maps.
    static Result<std::unique_ptr<FloorShading>> create(const VulkanContext& ctx, const TriangleSoup& soup,
                                                        const FloorShadows& shadows, const glm::mat4& clipFromWorld,
                                                        uint32_t width, uint32_t height);
    ~FloorShading();
    // reps times: the G-buffer pass.
    Result<GpuTiming> runGBuffer(uint32_t reps);
    using LightVariant = LightPassVariant;
    // reps times: `passes` full-screen passes of `lightsPerPass` lights each (one render pass each).
    Result<GpuTiming> runLights(uint32_t lightsPerPass, uint32_t passes, uint32_t reps, LightVariant v = {});

    // Renders the 32-light image three ways and compares them: irad's encoding (linear maps,
    // cube lookup) against reversed-Z hardware depth with the cube lookup, and that against the
    // hand-picked texelFetch. Re-renders `shadows`' maps.
    struct VisibilityCheck {
        double relL1ReversedZ = 0;   // sum |B - A| / sum |A|, A: irad's encoding, B: reversed Z
        double pixelsReversedZ = 0;  // fraction of covered pixels where they differ by > 1 %
        double relL1Fetch = 0;       // sum |C - B| / sum |B|, C: texelFetch on reversed Z
        double pixelsFetch = 0;
    };
    Result<VisibilityCheck> checkVisibility(FloorShadows& shadows);

    // Renders the 32-light image with each of kLightFormulations (after `shadows`' default maps)
    // and compares it with the first's, the storage buffer's: relRMSE over the covered pixels' RGB, and the
    // largest per-pixel difference relative to the image's mean.
    struct FormulationError {
        double relRmse = 0, maxRelative = 0;
    };
    Result<std::vector<FormulationError>> checkFormulations(FloorShadows& shadows);

private:
    explicit FloorShading(const VulkanContext& ctx) : work_(ctx) {}
    // create's steps, in order.
    Status uploadGeometry(const VulkanContext& ctx, const TriangleSoup& soup);
    Status uploadLights(const VulkanContext& ctx, const FloorShadows& shadows);
    Status createTargets(const VulkanContext& ctx);
    Status createPasses(const VulkanContext& ctx);
    Status bindResources(const VulkanContext& ctx, const FloorShadows& shadows);
    Status createPipelines(const VulkanContext& ctx);
    Status clearAccumulation();
    Result<VkPipeline> lightPipeline(LightVariant v, uint32_t lights);
    Result<std::vector<float>> renderAndRead(uint32_t lights, LightVariant v);
    GpuWork work_;
    uint32_t shadowResolution_ = 0;
    // Records the light pass: `lights` lights from `base`, one render pass (or dispatch).
    void recordLights(VkCommandBuffer cmd, VkPipeline pipeline, bool compute, uint32_t base, uint32_t lights) const;
    uint32_t width_ = 0, height_ = 0, lights_ = 0, indexCount_ = 0;
    glm::mat4 clipFromWorld_{1.0f};
    float nearPlane_ = 0, invFar_ = 1;
    GpuBuffer vertices_, indices_, lightBuffer_, packedLights_;
    GpuImage targets_[3], depth_, accumulation_;
    OwnedSampler sampler_;
    OwnedRenderPass gbufferPass_, lightPass_;
    OwnedFramebuffer gbufferFb_, lightFb_;
    OwnedPipelineLayout gbufferLayout_, lightLayout_;
    OwnedSetLayout setLayout_;
    OwnedDescriptorSet set_;
    OwnedShader lightVs_, lightFs_;
    OwnedPipeline gbufferPipeline_;
    std::vector<std::pair<int, OwnedPipeline>> lightPipelines_;
};

}  // namespace irad::bench
