#include "render/shadow_pass.h"

#include <algorithm>

#include "irad_shaders/shadow.frag.spv.h"
#include "irad_shaders/shadow.vert.spv.h"
#include "render/gpu_types.h"

namespace irad {

struct ShadowPush {
    glm::mat4 model;
    float nearPlane, invFar, mapRadius;
    uint32_t firstSlot;  // of the render pass: its framebuffer's layer 0
    glm::vec4 sceneCenter;
    float guardScale;    // shadow.vert: a cube face spans cubeFaceSpan(resolution) in its coordinates
};

namespace {

constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
constexpr VkFormat kNormalFormat = VK_FORMAT_R32_UINT;  // octahedral, 2 x 16 bits (common.glsl)

// The 6 layers of each of `count` slots from `first`, as an attachment of one render pass.
Result<OwnedImageView> slotsView(const VulkanContext& ctx, const GpuImage& image, VkFormat format,
                                 VkImageAspectFlags aspect, uint32_t first, uint32_t count) {
    VkImageViewCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    info.image = image.handle();
    info.viewType = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
    info.format = format;
    info.subresourceRange = {aspect, 0, 1, 6 * first, 6 * count};
    VkImageView view = VK_NULL_HANDLE;
    IRAD_VK_TRY(vkCreateImageView(ctx.device(), &info, nullptr, &view));
    return OwnedImageView(ctx.device(), view);
}

// The normals' attachment, if any, then the depth (createRenderPass's order).
Result<OwnedFramebuffer> slotsFramebuffer(const VulkanContext& ctx, VkRenderPass renderPass,
                                          const std::vector<VkImageView>& views, uint32_t resolution, uint32_t count) {
    VkFramebufferCreateInfo fb{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fb.renderPass = renderPass;
    fb.attachmentCount = uint32_t(views.size());
    fb.pAttachments = views.data();
    fb.width = fb.height = resolution;
    fb.layers = 6 * count;
    VkFramebuffer framebuffer;
    IRAD_VK_TRY(vkCreateFramebuffer(ctx.device(), &fb, nullptr, &framebuffer));
    return OwnedFramebuffer(ctx.device(), framebuffer);
}

}  // namespace

Result<std::unique_ptr<ShadowPass>> ShadowPass::create(const VulkanContext& ctx, uint32_t resolution, uint32_t slots,
                                                       uint32_t slotsPerRenderPass, VkBuffer vpls,
                                                       VkDeviceSize passBytes, bool normals) {
    std::unique_ptr<ShadowPass> pass(new ShadowPass());
    pass->resolution_ = resolution;
    pass->hasNormals_ = normals;
    pass->slotsPerRenderPass_ = std::clamp<uint32_t>(slotsPerRenderPass, 1, slots);
    ImageDesc desc;
    desc.format = kDepthFormat;
    desc.width = desc.height = resolution;
    desc.layers = 6 * slots;
    desc.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
    desc.aspect = VK_IMAGE_ASPECT_DEPTH_BIT;
    auto depth = GpuImage::create(ctx, desc);
    if (!depth) return depth.status();
    pass->depth_ = std::move(*depth);
    desc.format = kNormalFormat;
    if (!normals) desc.width = desc.height = 1;
    desc.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
    desc.aspect = VK_IMAGE_ASPECT_COLOR_BIT;
    auto normalImage = GpuImage::create(ctx, desc);
    if (!normalImage) return normalImage.status();
    pass->normals_ = std::move(*normalImage);

    const std::vector<VkFormat> colors = normals ? std::vector<VkFormat>{kNormalFormat} : std::vector<VkFormat>{};
    auto rp = createRenderPass(ctx, colors, kDepthFormat, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                               VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    if (!rp) return rp.status();
    pass->renderPass_ = std::move(*rp);
    for (uint32_t first = 0; first < slots; first += pass->slotsPerRenderPass_) {
        uint32_t count = std::min(pass->slotsPerRenderPass_, slots - first);
        auto depthView = slotsView(ctx, pass->depth_, kDepthFormat, VK_IMAGE_ASPECT_DEPTH_BIT, first, count);
        if (!depthView) return depthView.status();
        std::vector<VkImageView> attachments;
        if (normals) {
            auto normalView = slotsView(ctx, pass->normals_, kNormalFormat, VK_IMAGE_ASPECT_COLOR_BIT, first, count);
            if (!normalView) return normalView.status();
            attachments.push_back(normalView->get());
            pass->views_.push_back(std::move(*normalView));
        }
        attachments.push_back(depthView->get());
        auto fb = slotsFramebuffer(ctx, pass->renderPass_.get(), attachments, resolution, count);
        if (!fb) return fb.status();
        pass->views_.push_back(std::move(*depthView));
        pass->framebuffers_.push_back(std::move(*fb));
    }

    auto setLayout = createSetLayout(
        ctx, {{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, VK_SHADER_STAGE_VERTEX_BIT}});
    if (!setLayout) return setLayout.status();
    pass->setLayout_ = std::move(*setLayout);
    auto layout = createPipelineLayout(ctx, {pass->setLayout_.get()}, sizeof(ShadowPush), VK_SHADER_STAGE_VERTEX_BIT);
    if (!layout) return layout.status();
    pass->layout_ = std::move(*layout);
    auto vs = createShader(ctx, shadow_vert, sizeof(shadow_vert));
    if (!vs) return vs.status();
    auto fs = createShader(ctx, shadow_frag, sizeof(shadow_frag));
    if (!fs) return fs.status();
    GraphicsPipelineDesc pd;
    pd.vertex = vs->get();  // the rasteriser writes the depth (shadow.vert)
    if (normals) {
        pd.fragment = fs->get();  // and the surface's normal (shadow.frag)
        pd.colorAttachments = 1;
    }
    const uint32_t passStride = uint32_t(passBytes / sizeof(GpuVpl));  // the uniform block's records
    VkSpecializationMapEntry strideEntry{0, 0, sizeof(uint32_t)};
    VkSpecializationInfo specialization{1, &strideEntry, sizeof(passStride), &passStride};
    pd.vertexSpecialization = &specialization;
    pd.vertexInput.stride = kVertexStride;
    pd.vertexInput.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0}};
    pd.layout = pass->layout_.get();
    pd.renderPass = pass->renderPass_.get();
    pd.depthTest = true;
    pd.depthCompare = VK_COMPARE_OP_GREATER;  // nearer is larger
    // Geometry nearer than the near plane is drawn at the nearest depth instead of clipped: a
    // wall closer to a VPL than near would otherwise leave a hole in its map through which the
    // VPL lights what lies behind the wall (shadow.vert; the VPL's own surface is kept below
    // near by toGpuInput's lift).
    pd.depthClamp = true;
    auto pipeline = createGraphicsPipeline(ctx, pd);
    if (!pipeline) return pipeline.status();
    pass->pipeline_ = std::move(*pipeline);

    auto set = createDescriptorSet(ctx, pass->setLayout_.get(), {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, 1}});
    if (!set) return set.status();
    pass->set_ = std::move(*set);
    VkDescriptorBufferInfo info{vpls, 0, passBytes};
    writeBufferDescriptors(ctx, pass->set_.set, 0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, &info, 1);
    return pass;
}

void ShadowPass::recordInitialLayout(VkCommandBuffer cmd) const {
    for (const GpuImage* image : {&depth_, &normals_})
        transitionImage(cmd, *image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                        VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, 0, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT,
                        VK_ACCESS_SHADER_READ_BIT);
}

void ShadowPass::record(VkCommandBuffer cmd, const GpuScene& scene, uint32_t vplOffset, uint32_t vplCount,
                        const ShadowFrame& frame, const std::vector<ShadowView>& views, ShadowWork& work) const {
    VkClearValue clear[2] = {};  // nothing drawn: infinitely far, and no normal
    VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    begin.renderPass = renderPass_.get();
    begin.renderArea = {{0, 0}, {resolution_, resolution_}};
    begin.clearValueCount = hasNormals_ ? 2 : 1;
    begin.pClearValues = clear;
    VkViewport viewport{0, 0, float(resolution_), float(resolution_), 0, 1};
    VkRect2D scissor{{0, 0}, {resolution_, resolution_}};
    // Bound state outlasts render passes within a command buffer: bound once for all slots.
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_.get());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_.get(), 0, 1, &set_.set, 1, &vplOffset);
    std::vector<uint64_t> perSlot(vplCount, 0);
    std::vector<ShadowRange> ranges;
    for (uint32_t first = 0, group = 0; first < vplCount; first += slotsPerRenderPass_, ++group) {
        const uint32_t count = std::min(slotsPerRenderPass_, vplCount - first);
        begin.framebuffer = framebuffers_[group].get();
        vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
        for (const Draw& d : scene.draws()) {
            ShadowPush push{d.model, frame.nearPlane, frame.invFar, frame.sceneRadius, first,
                            glm::vec4(frame.sceneCenter, 0), 1.0f / cubeFaceSpan(resolution_)};
            vkCmdPushConstants(cmd, layout_.get(), VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(push), &push);
            VkDeviceSize offset = 0;
            vkCmdBindVertexBuffers(cmd, 0, 1, &d.vertices, &offset);
            if (!d.shadow) {
                vkCmdBindIndexBuffer(cmd, d.indices, 0, VK_INDEX_TYPE_UINT32);
                // Instance 6 slot + face, for the slots first .. first + count - 1.
                vkCmdDrawIndexed(cmd, d.indexCount, 6 * count, 0, 0, 6 * first);
                for (uint32_t s = first; s < first + count; ++s) perSlot[s] += d.indexCount / 3;
                ++work.draws;
                continue;
            }
            // A large mesh: each VPL its own levels and chunks, its 6 faces one instanced draw each.
            vkCmdBindIndexBuffer(cmd, d.shadowIndices, 0, VK_INDEX_TYPE_UINT32);
            for (uint32_t s = first; s < first + count; ++s) {
                ranges.clear();
                chooseShadowRanges(*d.shadow, d.model, views[s], ranges);
                for (const ShadowRange& r : ranges) {
                    vkCmdDrawIndexed(cmd, r.indexCount, 6, r.firstIndex, 0, 6 * s);
                    perSlot[s] += r.indexCount / 3;
                    ++work.draws;
                }
            }
        }
        vkCmdEndRenderPass(cmd);
    }
    for (uint64_t t : perSlot) {
        work.triangles += t;
        work.maxTrianglesPerVpl = std::max(work.maxTrianglesPerVpl, t);
    }
}

}  // namespace irad
