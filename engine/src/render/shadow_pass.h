// Cube shadow maps for one batch of VPLs: a D32 2D-array image with a slot (6 layers) per
// VPL and beside it the normals of the surfaces its texels see, filled by layered render
// passes of a few slots each, whose draws are instanced once per
// (VPL, face); the vertex shader derives each face's projection from the VPL record and culls
// unneeded faces. Several small render passes, rather than one for the batch, let lavapipe
// rasterise one while it sets up the next (measured 1.5x on the maps, tests/bench).
// Owns its images, render pass, framebuffers and pipeline.
#pragma once

#include "lights/shadow_frame.h"
#include "render/gpu_scene.h"
#include "render/shadow_lod_choice.h"

namespace irad {

// What shadow maps were given: triangles submitted to the VPLs' cubes (each drawn by
// instancing into up to 6 faces, where the rasteriser clips it from all but the faces it
// crosses), the most any one cube was given, and the draws recorded.
struct ShadowWork {
    uint64_t triangles = 0, maxTrianglesPerVpl = 0, draws = 0;
};

class ShadowPass {
public:
    // vpls: the per-pass VPL records, bound `passBytes` at a time with a dynamic offset.
    // slotsPerRenderPass: the slots each render pass fills (shadowSlotsPerRenderPass).
    // normals: also render the seen surfaces' normals (RenderSettings::shadowNormals); without
    // them the normal image is a 1-texel stand-in that keeps the shading pass's binding valid.
    static Result<std::unique_ptr<ShadowPass>> create(const VulkanContext& ctx, uint32_t resolution, uint32_t slots,
                                                      uint32_t slotsPerRenderPass, VkBuffer vpls,
                                                      VkDeviceSize passBytes, bool normals);
    ShadowPass(const ShadowPass&) = delete;
    ShadowPass& operator=(const ShadowPass&) = delete;

    // Puts every slot in the layout the shading reads, once before the first record(): a pass
    // with fewer VPLs than slots leaves the others as they were.
    void recordInitialLayout(VkCommandBuffer cmd) const;
    // Renders the maps of the `vplCount` VPLs at byte `vplOffset` into slots 0 .. vplCount - 1;
    // views[s] is slot s's VPL, which picks the levels of large meshes (shadow_lod_choice.h).
    void record(VkCommandBuffer cmd, const GpuScene& scene, uint32_t vplOffset, uint32_t vplCount,
                const ShadowFrame& frame, const std::vector<ShadowView>& views, ShadowWork& work) const;

    // Every face of every slot, layer 6 slot + face (shade.frag picks the face itself): the
    // depths, and beside them the normals of what each texel sees (shadow.frag).
    VkImageView layerArrayView() const { return depth_.view(); }
    VkImageView normalArrayView() const { return normals_.view(); }
    bool hasNormals() const { return hasNormals_; }
    uint32_t resolution() const { return resolution_; }

private:
    ShadowPass() = default;
    uint32_t resolution_ = 0;
    bool hasNormals_ = false;
    GpuImage depth_, normals_;
    OwnedRenderPass renderPass_;
    uint32_t slotsPerRenderPass_ = 1;
    std::vector<OwnedImageView> views_;  // the layers of each render pass's slots
    std::vector<OwnedFramebuffer> framebuffers_;
    OwnedSetLayout setLayout_;
    OwnedPipelineLayout layout_;
    OwnedPipeline pipeline_;
    OwnedDescriptorSet set_;
};

// Slots a render pass fills: one VPL each while the scene has few draws; scenes of many draws
// share a render pass among more VPLs, since every render pass repeats every draw (~20 us each
// on lavapipe). Measured on lavapipe, shadow-map time of a whole render: Cornell box (1 draw),
// 1 slot 0.36 s, 2: 0.38 s, 32: 0.62 s; 66 draws, 1 slot 0.77 s, 4: 0.68 s, 32: 0.72 s.
inline uint32_t shadowSlotsPerRenderPass(size_t drawCount) { return uint32_t((drawCount + 15) / 16); }

// Bytes one slot takes, to size batches against memory.
inline uint64_t shadowSlotBytes(uint32_t resolution, bool normals) {
    return 6ull * resolution * resolution * (normals ? 4 + 4 : 4);
}

// A cube face's half-width in its own coordinates (sc / ma, tc / ma): one texel wider on every
// side than the 90 degrees a cube needs, so that the 2 x 2 texels around any direction lie on
// the face that direction selects and one textureGather fetches them (shade.frag), with no
// lookups across the face's edge. The face's resolution - 2 inner texels span [-1, 1].
inline float cubeFaceSpan(uint32_t resolution) { return float(resolution) / float(resolution - 2); }

}  // namespace irad
