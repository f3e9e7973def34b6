// The accumulation: a full-screen pass per batch that shades every G-buffer pixel with the
// batch's VPLs (each tested against its shadow map) and adds the result, plus this pass's share
// of the directly seen emission and coverage, into the RGBA32F accumulation image with
// ONE/ONE blending (with interleaved sampling, emission and coverage into a second image).
// Owns the accumulation images, render pass, framebuffer and pipeline.
// The receivers' BRDF follows the G-buffer: Lambertian rho/pi, or glTF's metallic-roughness
// BRDF (scene/brdf.h) when the G-buffer has its specular target (a specialisation of
// shade.frag; the camera position comes from the camera buffer).
#pragma once

#include "render/gbuffer_pass.h"
#include "render/shadow_pass.h"

namespace irad {

// Which VPL kinds the scene has; the pipeline is specialised to exactly these.
struct LightKinds {
    bool surface = false, punctual = false, directional = false;
};

// shade.frag's push constants, in the same order (the vec4 first, where std430 puts it).
struct ShadingPush {
    glm::vec4 sceneCenter{0};
    uint32_t vplCount = 0;
    float emissionWeight = 0;
    float invFar = 1;
    float maxGeometryTerm = 0;  // ClampKind::GeometryTerm: G <= this; 0: off
    float mapRadius = 1;
    float minDistance2 = 0;     // ClampKind::Distance: G = cos cos / max(d^2, this); 0: off
    float nearPlane = 0;        // the cube maps store near / (major-axis distance)
    uint32_t classOffset = 0;   // the pass's rotation of VPLs over the tile's pixel classes
};
static_assert(sizeof(ShadingPush) == 48, "ShadingPush must match shade.frag's push constants");

class ShadingPass {
public:
    static Result<std::unique_ptr<ShadingPass>> create(const VulkanContext& ctx, uint32_t width, uint32_t height,
                                                       const GBufferPass& gbuffer, const ShadowPass& shadows,
                                                       VkBuffer vpls, VkDeviceSize passBytes, LightKinds kinds,
                                                       VkBuffer cameras, VkDeviceSize camerasSize, uint32_t interleave);
    ShadingPass(const ShadingPass&) = delete;
    ShadingPass& operator=(const ShadingPass&) = delete;

    // Clears the accumulation image (leaves it in GENERAL layout, ready to blend into).
    void recordClear(VkCommandBuffer cmd) const;
    // Shades with the VPLs at byte `vplOffset` of the VPL buffer (push.vplCount of them), read as
    // a uniform block of passBytes (at most the device's maxUniformBufferRange).
    void record(VkCommandBuffer cmd, const ShadingPush& push, uint32_t vplOffset) const;

    const GpuImage& accumulation() const { return accumulation_; }
    // Emission seen directly and coverage, when interleaved sampling keeps them apart (else 0).
    const GpuImage& emission() const { return emission_; }

private:
    ShadingPass() = default;
    uint32_t width_ = 0, height_ = 0;
    GpuImage accumulation_, emission_;
    OwnedSampler sampler_;
    OwnedRenderPass renderPass_;
    OwnedFramebuffer framebuffer_;
    OwnedSetLayout setLayout_;
    OwnedPipelineLayout layout_;
    OwnedPipeline pipeline_;
    OwnedDescriptorSet set_;
};

}  // namespace irad
