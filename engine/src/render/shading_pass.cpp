#include "render/shading_pass.h"

#include "irad_shaders/fullscreen.vert.spv.h"
#include "irad_shaders/shade.frag.spv.h"
#include "render/gpu_types.h"

namespace irad {

Result<std::unique_ptr<ShadingPass>> ShadingPass::create(const VulkanContext& ctx, uint32_t width, uint32_t height,
                                                         const GBufferPass& gbuffer, const ShadowPass& shadows,
                                                         VkBuffer vpls, VkDeviceSize passBytes, LightKinds kinds,
                                                         VkBuffer cameras, VkDeviceSize camerasSize,
                                                         uint32_t interleave) {
    std::unique_ptr<ShadingPass> pass(new ShadingPass());
    pass->width_ = width;
    pass->height_ = height;
    ImageDesc desc;
    desc.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    desc.width = width;
    desc.height = height;
    desc.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    auto accumulation = GpuImage::create(ctx, desc);
    if (!accumulation) return accumulation.status();
    pass->accumulation_ = std::move(*accumulation);
    auto emission = GpuImage::create(ctx, desc);
    if (!emission) return emission.status();
    pass->emission_ = std::move(*emission);

    // Depth maps are compared by hand (D32 has no linear filtering on lavapipe), so nearest.
    auto nearest = createNearestSampler(ctx);
    if (!nearest) return nearest.status();
    pass->sampler_ = std::move(*nearest);
    VkSampler sampler = pass->sampler_.get();

    auto rp = createRenderPass(ctx, {desc.format, desc.format}, VK_FORMAT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL,
                               VK_IMAGE_LAYOUT_UNDEFINED, /*loadColor=*/true);
    if (!rp) return rp.status();
    pass->renderPass_ = std::move(*rp);
    VkImageView views[2] = {pass->accumulation_.view(), pass->emission_.view()};
    VkFramebufferCreateInfo fb{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fb.renderPass = pass->renderPass_.get();
    fb.attachmentCount = 2;
    fb.pAttachments = views;
    fb.width = width;
    fb.height = height;
    fb.layers = 1;
    VkFramebuffer framebuffer;
    IRAD_VK_TRY(vkCreateFramebuffer(ctx.device(), &fb, nullptr, &framebuffer));
    pass->framebuffer_ = OwnedFramebuffer(ctx.device(), framebuffer);

    std::vector<BindingDesc> bindings;
    for (uint32_t b = 0; b < 5; ++b)
        bindings.push_back({b, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT});
    bindings.push_back({6, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, VK_SHADER_STAGE_FRAGMENT_BIT});
    // The glTF BRDF's inputs; bound (to stand-ins) in the diffuse variant too, which never reads them.
    bindings.push_back({7, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT});
    bindings.push_back({8, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT});
    bindings.push_back({9, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT});
    auto setLayout = createSetLayout(ctx, bindings);
    if (!setLayout) return setLayout.status();
    pass->setLayout_ = std::move(*setLayout);
    auto layout = createPipelineLayout(ctx, {pass->setLayout_.get()}, sizeof(ShadingPush), VK_SHADER_STAGE_FRAGMENT_BIT);
    if (!layout) return layout.status();
    pass->layout_ = std::move(*layout);

    auto vs = createShader(ctx, fullscreen_vert, sizeof(fullscreen_vert));
    auto fs = createShader(ctx, shade_frag, sizeof(shade_frag));
    if (!vs) return vs.status();
    if (!fs) return fs.status();
    const bool specular = gbuffer.specular();
    // Then the size of the uniform block of the pass's VPL records, the interleave tile side, the
    // shadow maps' resolution and whether they hold normals.
    uint32_t constants[8] = {kinds.surface, kinds.punctual, kinds.directional, specular,
                             uint32_t(passBytes / sizeof(GpuVpl)), interleave, shadows.resolution(),
                             shadows.hasNormals()};
    VkSpecializationMapEntry entries[8] = {{0, 0, 4},  {1, 4, 4},  {2, 8, 4},  {3, 12, 4},
                                           {4, 16, 4}, {5, 20, 4}, {6, 24, 4}, {7, 28, 4}};
    VkSpecializationInfo specialization{8, entries, sizeof(constants), constants};
    GraphicsPipelineDesc pd;
    pd.vertex = vs->get();
    pd.fragment = fs->get();
    pd.fragmentSpecialization = &specialization;
    pd.layout = pass->layout_.get();
    pd.renderPass = pass->renderPass_.get();
    pd.colorAttachments = 2;
    pd.additiveBlend = true;
    auto pipeline = createGraphicsPipeline(ctx, pd);
    if (!pipeline) return pipeline.status();
    pass->pipeline_ = std::move(*pipeline);

    auto set = createDescriptorSet(ctx, pass->setLayout_.get(),
                                   {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 7},
                                    {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, 1},
                                    {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1}});
    if (!set) return set.status();
    pass->set_ = std::move(*set);
    const VkDescriptorSet ds = pass->set_.set;
    VkDescriptorImageInfo images[5];
    for (int i = 0; i < 4; ++i) images[i] = {sampler, gbuffer.target(i), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    images[4] = {sampler, shadows.layerArrayView(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkDescriptorBufferInfo buffer{vpls, 0, passBytes};
    VkDescriptorImageInfo specularImage{sampler, gbuffer.target(specular ? 4 : 2), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkDescriptorBufferInfo cameraBuffer{cameras, 0, camerasSize};
    writeImageDescriptors(ctx, ds, 0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, images, 5);
    writeBufferDescriptors(ctx, ds, 6, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, &buffer, 1);
    writeImageDescriptors(ctx, ds, 7, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &specularImage, 1);
    writeBufferDescriptors(ctx, ds, 8, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &cameraBuffer, 1);
    VkDescriptorImageInfo normals{sampler, shadows.normalArrayView(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    writeImageDescriptors(ctx, ds, 9, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &normals, 1);
    return pass;
}

void ShadingPass::recordClear(VkCommandBuffer cmd) const {
    for (const GpuImage* image : {&accumulation_, &emission_}) {
        transitionImage(cmd, *image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL,
                        VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                        VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
                        VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
        VkClearColorValue zero{};
        VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        vkCmdClearColorImage(cmd, image->handle(), VK_IMAGE_LAYOUT_GENERAL, &zero, 1, &range);
        transitionImage(cmd, *image, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_TRANSFER_BIT,
                        VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                        VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT);
    }
}

void ShadingPass::record(VkCommandBuffer cmd, const ShadingPush& push, uint32_t vplOffset) const {
    VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    begin.renderPass = renderPass_.get();
    begin.framebuffer = framebuffer_.get();
    begin.renderArea = {{0, 0}, {width_, height_}};
    vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
    VkViewport viewport{0, 0, float(width_), float(height_), 0, 1};
    VkRect2D scissor{{0, 0}, {width_, height_}};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_.get());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_.get(), 0, 1, &set_.set, 1, &vplOffset);
    vkCmdPushConstants(cmd, layout_.get(), VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push), &push);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    vkCmdEndRenderPass(cmd);
}

}  // namespace irad
