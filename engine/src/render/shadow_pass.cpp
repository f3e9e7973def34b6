#include "render/shadow_pass.h"

#include "irad_shaders/shadow.vert.spv.h"

namespace irad {

struct ShadowPush {
    glm::mat4 model;
    float nearPlane, invFar, mapRadius, pad;
    glm::vec4 sceneCenter;
};

Result<std::unique_ptr<ShadowPass>> ShadowPass::create(const VulkanContext& ctx, uint32_t resolution, uint32_t slots,
                                                       VkBuffer vpls, VkDeviceSize passBytes) {
    std::unique_ptr<ShadowPass> pass(new ShadowPass());
    pass->resolution_ = resolution;
    ImageDesc desc;
    desc.format = VK_FORMAT_D32_SFLOAT;
    desc.width = desc.height = resolution;
    desc.layers = 6 * slots;
    desc.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
    desc.cubeCompatible = true;
    desc.aspect = VK_IMAGE_ASPECT_DEPTH_BIT;
    auto depth = GpuImage::create(ctx, desc);
    if (!depth) return depth.status();
    pass->depth_ = std::move(*depth);
    auto cube = pass->depth_.addView(VK_IMAGE_VIEW_TYPE_CUBE_ARRAY);
    if (!cube) return cube.status();
    pass->cubeView_ = *cube;

    auto rp = createRenderPass(ctx, {}, VK_FORMAT_D32_SFLOAT, VK_IMAGE_LAYOUT_UNDEFINED,
                               VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    if (!rp) return rp.status();
    pass->renderPass_ = std::move(*rp);
    VkImageView attachment = pass->depth_.view();
    VkFramebufferCreateInfo fb{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fb.renderPass = pass->renderPass_.get();
    fb.attachmentCount = 1;
    fb.pAttachments = &attachment;
    fb.width = fb.height = resolution;
    fb.layers = desc.layers;
    VkFramebuffer framebuffer;
    IRAD_VK_TRY(vkCreateFramebuffer(ctx.device(), &fb, nullptr, &framebuffer));
    pass->framebuffer_ = OwnedFramebuffer(ctx.device(), framebuffer);

    auto setLayout = createSetLayout(
        ctx, {{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC, VK_SHADER_STAGE_VERTEX_BIT}});
    if (!setLayout) return setLayout.status();
    pass->setLayout_ = std::move(*setLayout);
    auto layout = createPipelineLayout(ctx, {pass->setLayout_.get()}, sizeof(ShadowPush), VK_SHADER_STAGE_VERTEX_BIT);
    if (!layout) return layout.status();
    pass->layout_ = std::move(*layout);
    auto vs = createShader(ctx, shadow_vert, sizeof(shadow_vert));
    if (!vs) return vs.status();
    GraphicsPipelineDesc pd;
    pd.vertex = vs->get();  // no fragment shader: the rasteriser writes the depth (shadow.vert)
    pd.vertexInput.stride = kVertexStride;
    pd.vertexInput.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0}};
    pd.layout = pass->layout_.get();
    pd.renderPass = pass->renderPass_.get();
    pd.depthTest = true;
    pd.depthCompare = VK_COMPARE_OP_GREATER;  // nearer is larger
    auto pipeline = createGraphicsPipeline(ctx, pd);
    if (!pipeline) return pipeline.status();
    pass->pipeline_ = std::move(*pipeline);

    auto set = createDescriptorSet(ctx, pass->setLayout_.get(), {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC, 1}});
    if (!set) return set.status();
    pass->set_ = std::move(*set);
    VkDescriptorBufferInfo info{vpls, 0, passBytes};
    writeBufferDescriptors(ctx, pass->set_.set, 0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC, &info, 1);
    return pass;
}

void ShadowPass::record(VkCommandBuffer cmd, const GpuScene& scene, uint32_t vplOffset, uint32_t vplCount,
                        const ShadowFrame& frame) const {
    VkClearValue clear{};
    clear.depthStencil.depth = 0.0f;  // nothing drawn: infinitely far
    VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    begin.renderPass = renderPass_.get();
    begin.framebuffer = framebuffer_.get();
    begin.renderArea = {{0, 0}, {resolution_, resolution_}};
    begin.clearValueCount = 1;
    begin.pClearValues = &clear;
    vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
    VkViewport viewport{0, 0, float(resolution_), float(resolution_), 0, 1};
    VkRect2D scissor{{0, 0}, {resolution_, resolution_}};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_.get());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_.get(), 0, 1, &set_.set, 1, &vplOffset);
    for (const Draw& d : scene.draws()) {
        if (vplCount == 0) break;  // an emission-only pass still clears the maps it samples
        ShadowPush push{d.model, frame.nearPlane, frame.invFar, frame.sceneRadius, 0.0f, glm::vec4(frame.sceneCenter, 0)};
        vkCmdPushConstants(cmd, layout_.get(), VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(push), &push);
        VkDeviceSize offset = 0;
        vkCmdBindVertexBuffers(cmd, 0, 1, &d.vertices, &offset);
        vkCmdBindIndexBuffer(cmd, d.indices, 0, VK_INDEX_TYPE_UINT32);
        vkCmdDrawIndexed(cmd, d.indexCount, 6 * vplCount, 0, 0, 0);
    }
    vkCmdEndRenderPass(cmd);
}

}  // namespace irad
