#include "render/gbuffer_pass.h"

#include "irad_shaders/gbuffer.vert.spv.h"
#include "irad_shaders/gbuffer_plain.frag.spv.h"
#include "irad_shaders/gbuffer_plain_specular.frag.spv.h"
#include "irad_shaders/gbuffer_textured.frag.spv.h"
#include "irad_shaders/gbuffer_textured_specular.frag.spv.h"

namespace irad {

struct GBufferPush {
    glm::mat4 model;
    glm::vec4 normalMatrix[3];
    uint32_t material;
    uint32_t mirrored;
    uint32_t camera;
};
static_assert(sizeof(GBufferPush) <= 128, "push constants must fit the 128 bytes every device offers");

// position, normal, albedo, emission, and (the glTF BRDF only) f0 + alpha
static constexpr VkFormat kTargetFormats[5] = {VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_R16G16B16A16_SFLOAT,
                                               VK_FORMAT_R16G16B16A16_SFLOAT, VK_FORMAT_R32G32B32A32_SFLOAT,
                                               VK_FORMAT_R16G16B16A16_SFLOAT};

Result<std::unique_ptr<GBufferPass>> GBufferPass::create(const VulkanContext& ctx, const GpuScene& scene, uint32_t width,
                                                         uint32_t height, VkBuffer cameras, VkDeviceSize camerasSize,
                                                         bool specular) {
    std::unique_ptr<GBufferPass> pass(new GBufferPass());
    pass->width_ = width;
    pass->height_ = height;
    pass->targetCount_ = specular ? 5 : 4;
    const int targets = pass->targetCount_;
    std::vector<VkImageView> attachments;
    for (int i = 0; i < targets; ++i) {
        ImageDesc desc;
        desc.format = kTargetFormats[i];
        desc.width = width;
        desc.height = height;
        desc.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
        auto img = GpuImage::create(ctx, desc);
        if (!img) return img.status();
        pass->targets_[i] = std::move(*img);
        attachments.push_back(pass->targets_[i].view());
    }
    ImageDesc depthDesc;
    depthDesc.format = VK_FORMAT_D32_SFLOAT;
    depthDesc.width = width;
    depthDesc.height = height;
    depthDesc.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
    depthDesc.aspect = VK_IMAGE_ASPECT_DEPTH_BIT;
    auto depth = GpuImage::create(ctx, depthDesc);
    if (!depth) return depth.status();
    pass->depth_ = std::move(*depth);
    attachments.push_back(pass->depth_.view());

    auto rp = createRenderPass(ctx, {kTargetFormats, kTargetFormats + targets}, VK_FORMAT_D32_SFLOAT,
                               VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL);
    if (!rp) return rp.status();
    pass->renderPass_ = std::move(*rp);
    VkFramebufferCreateInfo fb{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fb.renderPass = pass->renderPass_.get();
    fb.attachmentCount = uint32_t(attachments.size());
    fb.pAttachments = attachments.data();
    fb.width = width;
    fb.height = height;
    fb.layers = 1;
    VkFramebuffer framebuffer;
    IRAD_VK_TRY(vkCreateFramebuffer(ctx.device(), &fb, nullptr, &framebuffer));
    pass->framebuffer_ = OwnedFramebuffer(ctx.device(), framebuffer);

    auto setLayout = createSetLayout(ctx, {{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT},
                                           {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT}});
    if (!setLayout) return setLayout.status();
    pass->setLayout_ = std::move(*setLayout);
    std::vector<VkDescriptorSetLayout> sets{pass->setLayout_.get()};
    if (scene.textured()) sets.push_back(scene.textureSetLayout());
    auto layout = createPipelineLayout(ctx, sets, sizeof(GBufferPush),
                                       VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT);
    if (!layout) return layout.status();
    pass->layout_ = std::move(*layout);
    auto vs = createShader(ctx, gbuffer_vert, sizeof(gbuffer_vert));
    // The texture path exists only for scenes with textures, the specular target only for the glTF BRDF.
    auto fs = specular ? (scene.textured()
                              ? createShader(ctx, gbuffer_textured_specular_frag, sizeof(gbuffer_textured_specular_frag))
                              : createShader(ctx, gbuffer_plain_specular_frag, sizeof(gbuffer_plain_specular_frag)))
                       : (scene.textured() ? createShader(ctx, gbuffer_textured_frag, sizeof(gbuffer_textured_frag))
                                           : createShader(ctx, gbuffer_plain_frag, sizeof(gbuffer_plain_frag)));
    if (!vs) return vs.status();
    if (!fs) return fs.status();
    GraphicsPipelineDesc pd;
    pd.vertex = vs->get();
    pd.fragment = fs->get();
    pd.vertexInput.stride = kVertexStride;
    pd.vertexInput.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0},
                                 {1, 0, VK_FORMAT_R32G32B32_SFLOAT, 3 * sizeof(float)},
                                 {2, 0, VK_FORMAT_R32G32_SFLOAT, 6 * sizeof(float)}};
    pd.layout = pass->layout_.get();
    pd.renderPass = pass->renderPass_.get();
    pd.colorAttachments = uint32_t(targets);
    pd.depthTest = true;
    pd.depthCompare = VK_COMPARE_OP_GREATER;  // reversed Z
    auto pipeline = createGraphicsPipeline(ctx, pd);
    if (!pipeline) return pipeline.status();
    pass->pipeline_ = std::move(*pipeline);

    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2};
    VkDescriptorPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    poolInfo.maxSets = 1;
    poolInfo.poolSizeCount = 1;
    poolInfo.pPoolSizes = &size;
    VkDescriptorPool pool;
    IRAD_VK_TRY(vkCreateDescriptorPool(ctx.device(), &poolInfo, nullptr, &pool));
    pass->pool_ = OwnedDescriptorPool(ctx.device(), pool);
    VkDescriptorSetLayout sl = pass->setLayout_.get();
    VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    alloc.descriptorPool = pool;
    alloc.descriptorSetCount = 1;
    alloc.pSetLayouts = &sl;
    IRAD_VK_TRY(vkAllocateDescriptorSets(ctx.device(), &alloc, &pass->set_));
    VkDescriptorBufferInfo infos[2] = {{cameras, 0, camerasSize}, {scene.materials(), 0, scene.materialsSize()}};
    VkWriteDescriptorSet writes[2]{};
    for (int i = 0; i < 2; ++i) {
        writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        writes[i].dstSet = pass->set_;
        writes[i].dstBinding = uint32_t(i);
        writes[i].descriptorCount = 1;
        writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        writes[i].pBufferInfo = &infos[i];
    }
    vkUpdateDescriptorSets(ctx.device(), 2, writes, 0, nullptr);
    return pass;
}

void GBufferPass::record(VkCommandBuffer cmd, const GpuScene& scene, uint32_t camera) const {
    VkClearValue clears[6]{};  // all zero: no coverage, and reversed-Z depth clears to 0
    VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    begin.renderPass = renderPass_.get();
    begin.framebuffer = framebuffer_.get();
    begin.renderArea = {{0, 0}, {width_, height_}};
    begin.clearValueCount = uint32_t(targetCount_ + 1);
    begin.pClearValues = clears;
    vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
    VkViewport viewport{0, 0, float(width_), float(height_), 0, 1};
    VkRect2D scissor{{0, 0}, {width_, height_}};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_.get());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_.get(), 0, 1, &set_, 0, nullptr);
    for (const Draw& d : scene.draws()) {
        GBufferPush push{};
        push.model = d.model;
        for (int c = 0; c < 3; ++c) push.normalMatrix[c] = glm::vec4(d.normalMatrix[c], 0.0f);
        push.material = d.material;
        push.mirrored = d.mirrored ? 1u : 0u;
        push.camera = camera;
        vkCmdPushConstants(cmd, layout_.get(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                           sizeof(push), &push);
        if (scene.textured()) {
            VkDescriptorSet textures = scene.textureSet(d.material);
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_.get(), 1, 1, &textures, 0, nullptr);
        }
        VkDeviceSize offset = 0;
        vkCmdBindVertexBuffers(cmd, 0, 1, &d.vertices, &offset);
        vkCmdBindIndexBuffer(cmd, d.indices, 0, VK_INDEX_TYPE_UINT32);
        vkCmdDrawIndexed(cmd, d.indexCount, 1, 0, 0, 0);
    }
    vkCmdEndRenderPass(cmd);
}

}  // namespace irad
