#include "render/vpl_setup_pass.h"

#include "irad_shaders/vpl_setup.comp.spv.h"
#include "lights/shadow_frame.h"
#include "render/gpu_types.h"

namespace irad {

namespace {

// A one-sided surface VPL is uploaded lifted off its surface by twice the near plane: its own
// surface then lies below every one of its cube faces' near planes instead of edge-on through
// the eye, so the maps can draw what is nearer than near at the nearest depth (depth clamp)
// rather than clip it, and a wall closer to the VPL than near still occludes. 2 near is
// 2e-5 of the scene radius: the VPL's light moves by that much.
VplInput toGpuInput(const Vpl& vpl, const ShadowFrame& frame) {
    VplInput v;
    const bool lifted = vpl.kind == VplKind::Surface && !vpl.doubleSided;
    const glm::vec3 position = lifted ? vpl.position + 2.0f * frame.nearPlane * vpl.normal : vpl.position;
    v.position = glm::vec4(position, float(uint32_t(vpl.kind)));
    v.axis = glm::vec4(vpl.normal, vpl.doubleSided ? 1.0f : 0.0f);
    v.power = glm::vec4(vpl.power, float(vpl.level));
    v.cone = glm::vec4(vpl.cosInner, vpl.cosOuter, 0, 0);
    return v;
}

}  // namespace

struct VplSetupPush {
    uint32_t count, firstRecord, passStride;
    float mapRadius;
    glm::vec4 sceneCenter;
};

Result<std::unique_ptr<VplSetupPass>> VplSetupPass::create(const VulkanContext& ctx, const std::vector<Vpl>& vpls,
                                                           uint32_t passes, uint32_t passStride,
                                                           const ShadowFrame& frame) {
    std::unique_ptr<VplSetupPass> pass(new VplSetupPass());
    pass->count_ = uint32_t(vpls.size());
    pass->passes_ = passes;
    pass->passStride_ = passStride;
    const uint64_t records = uint64_t(passes) * passStride;
    pass->records_count_ = records;

    // Windows: whole passes, within maxStorageBufferRange for both record sizes, starting at
    // offsets the device's storage-buffer alignment allows, and within one dispatch's groups.
    const auto& limits = ctx.properties().limits;
    const uint64_t align = std::max<uint64_t>(1, limits.minStorageBufferOffsetAlignment);
    const uint64_t byRange = uint64_t(limits.maxStorageBufferRange) / std::max(sizeof(GpuVpl), sizeof(VplInput));
    const uint64_t byGroups = uint64_t(limits.maxComputeWorkGroupCount[0]) * 64;
    uint64_t window = std::max<uint64_t>(passStride, std::min(byRange, byGroups) / passStride * passStride);
    while (window > passStride && ((window * sizeof(GpuVpl)) % align || (window * sizeof(VplInput)) % align))
        window -= passStride;
    if ((window * sizeof(GpuVpl)) % align || (window * sizeof(VplInput)) % align) window = std::max<uint64_t>(window, records);
    pass->window_ = window;

    auto inputs = GpuBuffer::create(ctx, std::max<uint64_t>(1, records) * sizeof(VplInput),
                                    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    if (!inputs) return inputs.status();
    pass->inputs_ = std::move(*inputs);
    auto* in = static_cast<VplInput*>(pass->inputs_.mapped());
    VplInput padding{};
    padding.position.w = -1.0f;  // no VPL: the shader skips it
    for (uint64_t r = 0; r < records; ++r) in[r] = padding;
    // VPL i goes to pass i % passes, slot i / passes.
    for (size_t i = 0; i < vpls.size(); ++i)
        in[uint64_t(i % passes) * passStride + i / passes] = toGpuInput(vpls[i], frame);
    // Read as a storage buffer by the shadow pass, as a uniform block by the shading pass.
    auto recordBuffer = GpuBuffer::create(ctx, std::max<uint64_t>(1, records) * sizeof(GpuVpl),
                                          VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                          false);
    if (!recordBuffer) return recordBuffer.status();
    pass->records_ = std::move(*recordBuffer);

    auto setLayout = createSetLayout(ctx, {{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                                           {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT}});
    if (!setLayout) return setLayout.status();
    pass->setLayout_ = std::move(*setLayout);
    auto layout = createPipelineLayout(ctx, {pass->setLayout_.get()}, sizeof(VplSetupPush), VK_SHADER_STAGE_COMPUTE_BIT);
    if (!layout) return layout.status();
    pass->layout_ = std::move(*layout);
    auto pipeline = createComputePipeline(ctx, vpl_setup_comp, sizeof(vpl_setup_comp), pass->layout_.get());
    if (!pipeline) return pipeline.status();
    pass->pipeline_ = std::move(*pipeline);
    for (uint64_t first = 0; first < std::max<uint64_t>(1, records); first += window) {
        const uint64_t n = std::min(window, std::max<uint64_t>(1, records) - first);
        auto set = createDescriptorSet(ctx, pass->setLayout_.get(), {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2}});
        if (!set) return set.status();
        VkDescriptorBufferInfo buffers[2] = {{pass->inputs_.handle(), first * sizeof(VplInput), n * sizeof(VplInput)},
                                             {pass->records_.handle(), first * sizeof(GpuVpl), n * sizeof(GpuVpl)}};
        writeBufferDescriptors(ctx, set->set, 0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, buffers, 2);
        pass->sets_.push_back(std::move(*set));
    }
    return pass;
}

void VplSetupPass::record(VkCommandBuffer cmd, glm::vec3 sceneCenter, float sceneRadius) const {
    if (count_ > 0) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.get());
        for (size_t w = 0; w < sets_.size(); ++w) {
            const uint64_t first = uint64_t(w) * window_;
            const uint32_t n = uint32_t(std::min(window_, records_count_ - first));
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_.get(), 0, 1, &sets_[w].set, 0, nullptr);
            VplSetupPush push{n, uint32_t(first), passStride_, sceneRadius, glm::vec4(sceneCenter, 0)};
            vkCmdPushConstants(cmd, layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
            vkCmdDispatch(cmd, (n + 63) / 64, 1, 1);
        }
    }
    VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    barrier.dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                         VK_PIPELINE_STAGE_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, 0, 1, &barrier, 0,
                         nullptr, 0, nullptr);
}

}  // namespace irad
