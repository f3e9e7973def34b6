// Uploads the walk's VPLs once and lets a compute shader (shaders/vpl_setup.comp) derive the
// per-light data the passes read: each map's frame, its slot, and the per-pass layout (VPL i in
// pass i % passes, so every pass holds an even share of every level and a partial accumulation
// is already an estimate of the whole). Owns both buffers and its pipeline.
//
// The inputs are uploaded in record order (input r is the VPL of record r, padding where a pass
// has fewer VPLs than its stride), so that both buffers can be bound in windows of the same
// records: a storage-buffer binding may span at most maxStorageBufferRange (128 MiB on
// lavapipe, 1.4 M records), and one dispatch per window expands any number of VPLs.
#pragma once

#include <vector>

#include "lights/shadow_frame.h"
#include "lights/vpl.h"
#include "vk/pipeline_builder.h"
#include "vk/vk_memory.h"

namespace irad {

class VplSetupPass {
public:
    // passStride: GpuVpl records from one pass's start to the next, chosen so that
    // passStride * sizeof(GpuVpl) meets the device's storage-buffer offset alignment.
    // frame: the shadow maps' near plane, from which each one-sided surface VPL is lifted
    // (toGpuInput).
    static Result<std::unique_ptr<VplSetupPass>> create(const VulkanContext& ctx, const std::vector<Vpl>& vpls,
                                                        uint32_t passes, uint32_t passStride,
                                                        const ShadowFrame& frame);
    VplSetupPass(const VplSetupPass&) = delete;
    VplSetupPass& operator=(const VplSetupPass&) = delete;

    // Records the expansion; afterwards the records are visible to vertex and fragment shaders.
    void record(VkCommandBuffer cmd, glm::vec3 sceneCenter, float sceneRadius) const;

    VkBuffer records() const { return records_.handle(); }

private:
    VplSetupPass() = default;
    uint32_t count_ = 0, passes_ = 1, passStride_ = 1;
    uint64_t records_count_ = 0;  // passes * passStride
    uint64_t window_ = 1;         // records per window (a multiple of passStride)
    GpuBuffer inputs_, records_;
    OwnedSetLayout setLayout_;
    OwnedPipelineLayout layout_;
    OwnedPipeline pipeline_;
    std::vector<OwnedDescriptorSet> sets_;  // one per window
};

}  // namespace irad
