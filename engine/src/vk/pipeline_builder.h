// Small helpers to create shader modules, layouts and pipelines from embedded SPIR-V. Every
// object here is owned by the pass that asked for it (see VkOwned).
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "vk/vk_context.h"
#include "vk/vk_dispatch.h"

namespace irad {

// Owns one Vulkan handle destroyed by (*Destroy)(device, handle, nullptr), Destroy being the
// address of one of irad's loaded vkDestroy* pointers; movable only.
template <class Handle, auto* Destroy>
class VkOwned {
public:
    VkOwned() = default;
    VkOwned(VkDevice device, Handle handle) : device_(device), handle_(handle) {}
    VkOwned(VkOwned&& o) noexcept { *this = std::move(o); }
    VkOwned& operator=(VkOwned&& o) noexcept {
        std::swap(device_, o.device_);
        std::swap(handle_, o.handle_);
        return *this;
    }
    ~VkOwned() {
        if (handle_) (*Destroy)(device_, handle_, nullptr);
    }
    Handle get() const { return handle_; }

private:
    VkDevice device_ = VK_NULL_HANDLE;
    Handle handle_ = VK_NULL_HANDLE;
};

using OwnedShader = VkOwned<VkShaderModule, &vkDestroyShaderModule>;
using OwnedPipeline = VkOwned<VkPipeline, &vkDestroyPipeline>;
using OwnedPipelineLayout = VkOwned<VkPipelineLayout, &vkDestroyPipelineLayout>;
using OwnedSetLayout = VkOwned<VkDescriptorSetLayout, &vkDestroyDescriptorSetLayout>;
using OwnedDescriptorPool = VkOwned<VkDescriptorPool, &vkDestroyDescriptorPool>;
using OwnedRenderPass = VkOwned<VkRenderPass, &vkDestroyRenderPass>;
using OwnedFramebuffer = VkOwned<VkFramebuffer, &vkDestroyFramebuffer>;
using OwnedImageView = VkOwned<VkImageView, &vkDestroyImageView>;
using OwnedSampler = VkOwned<VkSampler, &vkDestroySampler>;

Result<OwnedShader> createShader(const VulkanContext& ctx, const uint32_t* code, size_t bytes);

// Nearest, clamp to edge: for reading depth maps (D32 has no linear filtering on lavapipe) and
// G-buffer texels as they are.
Result<OwnedSampler> createNearestSampler(const VulkanContext& ctx);

// One descriptor set in a pool of its own (irad's passes each bind one set for their lifetime).
struct OwnedDescriptorSet {
    OwnedDescriptorPool pool;
    VkDescriptorSet set = VK_NULL_HANDLE;
};
Result<OwnedDescriptorSet> createDescriptorSet(const VulkanContext& ctx, VkDescriptorSetLayout layout,
                                               const std::vector<VkDescriptorPoolSize>& sizes);
// Writes `count` consecutive buffer (or image) descriptors starting at `binding`.
void writeBufferDescriptors(const VulkanContext& ctx, VkDescriptorSet set, uint32_t binding, VkDescriptorType type,
                            const VkDescriptorBufferInfo* infos, uint32_t count);
void writeImageDescriptors(const VulkanContext& ctx, VkDescriptorSet set, uint32_t binding, VkDescriptorType type,
                           const VkDescriptorImageInfo* infos, uint32_t count);

Result<OwnedPipeline> createComputePipeline(const VulkanContext& ctx, const uint32_t* code, size_t bytes,
                                            VkPipelineLayout layout);

struct BindingDesc {
    uint32_t binding;
    VkDescriptorType type;
    VkShaderStageFlags stages;
};
Result<OwnedSetLayout> createSetLayout(const VulkanContext& ctx, const std::vector<BindingDesc>& bindings);
// The pool sizes one set of these bindings takes: a count per descriptor type, in the order the
// types first appear.
std::vector<VkDescriptorPoolSize> poolSizesOf(const std::vector<BindingDesc>& bindings);
Result<OwnedPipelineLayout> createPipelineLayout(const VulkanContext& ctx, const std::vector<VkDescriptorSetLayout>& sets,
                                                 uint32_t pushConstantBytes, VkShaderStageFlags pushStages);

struct VertexInput {
    uint32_t stride = 0;
    std::vector<VkVertexInputAttributeDescription> attributes;
};

struct GraphicsPipelineDesc {
    VkShaderModule vertex = VK_NULL_HANDLE, fragment = VK_NULL_HANDLE;  // fragment null: depth only
    const VkSpecializationInfo* fragmentSpecialization = nullptr;
    const VkSpecializationInfo* vertexSpecialization = nullptr;
    VertexInput vertexInput;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkRenderPass renderPass = VK_NULL_HANDLE;
    uint32_t colorAttachments = 0;
    bool additiveBlend = false;
    bool depthTest = false;
    VkCompareOp depthCompare = VK_COMPARE_OP_LESS;
    VkFrontFace frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    // Clamp depth to the viewport's range instead of clipping against the near and far planes
    // (VkPhysicalDeviceFeatures::depthClamp, which irad requires).
    bool depthClamp = false;
};
Result<OwnedPipeline> createGraphicsPipeline(const VulkanContext& ctx, const GraphicsPipelineDesc& desc);

// A render pass with `colorFormats` colour attachments and an optional depth attachment, all
// cleared on load and stored, ending in `finalColorLayout` / `finalDepthLayout`. Its external
// dependencies order it after earlier fragment-shader reads and colour/depth writes, and
// make its results visible to later fragment and compute shader reads.
Result<OwnedRenderPass> createRenderPass(const VulkanContext& ctx, const std::vector<VkFormat>& colorFormats,
                                         VkFormat depthFormat, VkImageLayout finalColorLayout,
                                         VkImageLayout finalDepthLayout, bool loadColor = false);

}  // namespace irad
