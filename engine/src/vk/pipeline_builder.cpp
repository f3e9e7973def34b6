#include "vk/pipeline_builder.h"

#include <algorithm>

namespace irad {

Result<OwnedShader> createShader(const VulkanContext& ctx, const uint32_t* code, size_t bytes) {
    VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    info.codeSize = bytes;
    info.pCode = code;
    VkShaderModule module = VK_NULL_HANDLE;
    IRAD_VK_TRY(vkCreateShaderModule(ctx.device(), &info, nullptr, &module));
    return OwnedShader(ctx.device(), module);
}

Result<OwnedSampler> createNearestSampler(const VulkanContext& ctx) {
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = info.minFilter = VK_FILTER_NEAREST;
    info.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    info.addressModeU = info.addressModeV = info.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    VkSampler sampler = VK_NULL_HANDLE;
    IRAD_VK_TRY(vkCreateSampler(ctx.device(), &info, nullptr, &sampler));
    return OwnedSampler(ctx.device(), sampler);
}

Result<OwnedDescriptorSet> createDescriptorSet(const VulkanContext& ctx, VkDescriptorSetLayout layout,
                                               const std::vector<VkDescriptorPoolSize>& sizes) {
    VkDescriptorPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    poolInfo.maxSets = 1;
    poolInfo.poolSizeCount = uint32_t(sizes.size());
    poolInfo.pPoolSizes = sizes.data();
    VkDescriptorPool pool;
    IRAD_VK_TRY(vkCreateDescriptorPool(ctx.device(), &poolInfo, nullptr, &pool));
    OwnedDescriptorSet owned;
    owned.pool = OwnedDescriptorPool(ctx.device(), pool);
    VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    alloc.descriptorPool = pool;
    alloc.descriptorSetCount = 1;
    alloc.pSetLayouts = &layout;
    IRAD_VK_TRY(vkAllocateDescriptorSets(ctx.device(), &alloc, &owned.set));
    return owned;
}

static void writeDescriptors(const VulkanContext& ctx, VkDescriptorSet set, uint32_t binding, VkDescriptorType type,
                             const VkDescriptorBufferInfo* buffers, const VkDescriptorImageInfo* images, uint32_t count) {
    VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    write.dstSet = set;
    write.dstBinding = binding;
    write.descriptorCount = count;
    write.descriptorType = type;
    write.pBufferInfo = buffers;
    write.pImageInfo = images;
    vkUpdateDescriptorSets(ctx.device(), 1, &write, 0, nullptr);
}

void writeBufferDescriptors(const VulkanContext& ctx, VkDescriptorSet set, uint32_t binding, VkDescriptorType type,
                            const VkDescriptorBufferInfo* infos, uint32_t count) {
    writeDescriptors(ctx, set, binding, type, infos, nullptr, count);
}

void writeImageDescriptors(const VulkanContext& ctx, VkDescriptorSet set, uint32_t binding, VkDescriptorType type,
                           const VkDescriptorImageInfo* infos, uint32_t count) {
    writeDescriptors(ctx, set, binding, type, nullptr, infos, count);
}

Result<OwnedPipeline> createComputePipeline(const VulkanContext& ctx, const uint32_t* code, size_t bytes,
                                            VkPipelineLayout layout) {
    auto cs = createShader(ctx, code, bytes);
    if (!cs) return cs.status();
    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT,
                  cs->get(), "main", nullptr};
    info.layout = layout;
    VkPipeline pipeline;
    IRAD_VK_TRY(vkCreateComputePipelines(ctx.device(), VK_NULL_HANDLE, 1, &info, nullptr, &pipeline));
    return OwnedPipeline(ctx.device(), pipeline);
}

Result<OwnedSetLayout> createSetLayout(const VulkanContext& ctx, const std::vector<BindingDesc>& bindings) {
    std::vector<VkDescriptorSetLayoutBinding> b;
    for (const BindingDesc& d : bindings) b.push_back({d.binding, d.type, 1, d.stages, nullptr});
    VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    info.bindingCount = uint32_t(b.size());
    info.pBindings = b.data();
    VkDescriptorSetLayout layout = VK_NULL_HANDLE;
    IRAD_VK_TRY(vkCreateDescriptorSetLayout(ctx.device(), &info, nullptr, &layout));
    return OwnedSetLayout(ctx.device(), layout);
}

std::vector<VkDescriptorPoolSize> poolSizesOf(const std::vector<BindingDesc>& bindings) {
    std::vector<VkDescriptorPoolSize> sizes;
    for (const BindingDesc& d : bindings) {
        auto same = std::find_if(sizes.begin(), sizes.end(), [&](const VkDescriptorPoolSize& s) { return s.type == d.type; });
        if (same == sizes.end()) sizes.push_back({d.type, 1});
        else ++same->descriptorCount;
    }
    return sizes;
}

Result<OwnedPipelineLayout> createPipelineLayout(const VulkanContext& ctx, const std::vector<VkDescriptorSetLayout>& sets,
                                                 uint32_t pushConstantBytes, VkShaderStageFlags pushStages) {
    VkPushConstantRange range{pushStages, 0, pushConstantBytes};
    VkPipelineLayoutCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    info.setLayoutCount = uint32_t(sets.size());
    info.pSetLayouts = sets.data();
    info.pushConstantRangeCount = pushConstantBytes ? 1 : 0;
    info.pPushConstantRanges = &range;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    IRAD_VK_TRY(vkCreatePipelineLayout(ctx.device(), &info, nullptr, &layout));
    return OwnedPipelineLayout(ctx.device(), layout);
}

Result<OwnedPipeline> createGraphicsPipeline(const VulkanContext& ctx, const GraphicsPipelineDesc& d) {
    VkPipelineShaderStageCreateInfo stages[2]{};
    stages[0] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT,
                 d.vertex, "main", d.vertexSpecialization};
    stages[1] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT,
                 d.fragment, "main", d.fragmentSpecialization};
    VkVertexInputBindingDescription binding{0, d.vertexInput.stride, VK_VERTEX_INPUT_RATE_VERTEX};
    VkPipelineVertexInputStateCreateInfo vertexInput{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    if (d.vertexInput.stride) {
        vertexInput.vertexBindingDescriptionCount = 1;
        vertexInput.pVertexBindingDescriptions = &binding;
        vertexInput.vertexAttributeDescriptionCount = uint32_t(d.vertexInput.attributes.size());
        vertexInput.pVertexAttributeDescriptions = d.vertexInput.attributes.data();
    }
    VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    viewport.viewportCount = 1;
    viewport.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    raster.polygonMode = VK_POLYGON_MODE_FILL;
    raster.cullMode = VK_CULL_MODE_NONE;  // both faces reflect and occlude (conventions.md §1)
    raster.frontFace = d.frontFace;
    raster.depthClampEnable = d.depthClamp ? VK_TRUE : VK_FALSE;
    raster.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    depth.depthTestEnable = d.depthTest;
    depth.depthWriteEnable = d.depthTest;
    depth.depthCompareOp = d.depthCompare;
    std::vector<VkPipelineColorBlendAttachmentState> blends(d.colorAttachments);
    for (auto& b : blends) {
        b = {};
        b.colorWriteMask = 0xF;
        if (d.additiveBlend) {
            b.blendEnable = VK_TRUE;
            b.srcColorBlendFactor = b.dstColorBlendFactor = VK_BLEND_FACTOR_ONE;
            b.srcAlphaBlendFactor = b.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
            b.colorBlendOp = b.alphaBlendOp = VK_BLEND_OP_ADD;
        }
    }
    VkPipelineColorBlendStateCreateInfo blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    blend.attachmentCount = uint32_t(blends.size());
    blend.pAttachments = blends.data();
    VkDynamicState dynamics[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dynamic.dynamicStateCount = 2;
    dynamic.pDynamicStates = dynamics;

    VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    info.stageCount = d.fragment ? 2 : 1;  // depth-only pipelines have no fragment shader
    info.pStages = stages;
    info.pVertexInputState = &vertexInput;
    info.pInputAssemblyState = &assembly;
    info.pViewportState = &viewport;
    info.pRasterizationState = &raster;
    info.pMultisampleState = &multisample;
    info.pDepthStencilState = &depth;
    info.pColorBlendState = &blend;
    info.pDynamicState = &dynamic;
    info.layout = d.layout;
    info.renderPass = d.renderPass;
    VkPipeline pipeline = VK_NULL_HANDLE;
    IRAD_VK_TRY(vkCreateGraphicsPipelines(ctx.device(), VK_NULL_HANDLE, 1, &info, nullptr, &pipeline));
    return OwnedPipeline(ctx.device(), pipeline);
}

Result<OwnedRenderPass> createRenderPass(const VulkanContext& ctx, const std::vector<VkFormat>& colorFormats,
                                         VkFormat depthFormat, VkImageLayout finalColorLayout,
                                         VkImageLayout finalDepthLayout, bool loadColor) {
    std::vector<VkAttachmentDescription> attachments;
    std::vector<VkAttachmentReference> colorRefs;
    for (VkFormat f : colorFormats) {
        VkAttachmentDescription a{};
        a.format = f;
        a.samples = VK_SAMPLE_COUNT_1_BIT;
        a.loadOp = loadColor ? VK_ATTACHMENT_LOAD_OP_LOAD : VK_ATTACHMENT_LOAD_OP_CLEAR;
        a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        a.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
        a.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        a.initialLayout = loadColor ? finalColorLayout : VK_IMAGE_LAYOUT_UNDEFINED;
        a.finalLayout = finalColorLayout;
        colorRefs.push_back({uint32_t(attachments.size()), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL});
        attachments.push_back(a);
    }
    VkAttachmentReference depthRef{uint32_t(attachments.size()), VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
    if (depthFormat != VK_FORMAT_UNDEFINED) {
        VkAttachmentDescription a{};
        a.format = depthFormat;
        a.samples = VK_SAMPLE_COUNT_1_BIT;
        a.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        a.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
        a.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        a.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
        a.finalLayout = finalDepthLayout;
        attachments.push_back(a);
    }
    VkSubpassDescription subpass{};
    subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    subpass.colorAttachmentCount = uint32_t(colorRefs.size());
    subpass.pColorAttachments = colorRefs.data();
    subpass.pDepthStencilAttachment = depthFormat != VK_FORMAT_UNDEFINED ? &depthRef : nullptr;

    const VkPipelineStageFlags attachmentStages = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                                                  VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                                                  VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
    const VkAccessFlags attachmentAccess =
        VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT |
        VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
    VkSubpassDependency deps[2]{};
    deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
    deps[0].dstSubpass = 0;
    deps[0].srcStageMask = VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | attachmentStages;
    deps[0].srcAccessMask = VK_ACCESS_SHADER_READ_BIT | attachmentAccess;
    deps[0].dstStageMask = attachmentStages;
    deps[0].dstAccessMask = attachmentAccess;
    deps[1].srcSubpass = 0;
    deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
    deps[1].srcStageMask = attachmentStages;
    deps[1].srcAccessMask = attachmentAccess;
    deps[1].dstStageMask = VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | attachmentStages;
    deps[1].dstAccessMask = VK_ACCESS_SHADER_READ_BIT | attachmentAccess;

    VkRenderPassCreateInfo info{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    info.attachmentCount = uint32_t(attachments.size());
    info.pAttachments = attachments.data();
    info.subpassCount = 1;
    info.pSubpasses = &subpass;
    info.dependencyCount = 2;
    info.pDependencies = deps;
    VkRenderPass pass = VK_NULL_HANDLE;
    IRAD_VK_TRY(vkCreateRenderPass(ctx.device(), &info, nullptr, &pass));
    return OwnedRenderPass(ctx.device(), pass);
}

}  // namespace irad
