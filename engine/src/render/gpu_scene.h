// The scene on the GPU: one vertex and index buffer per mesh primitive, shared by all its
// instances (conventions.md §1), a draw list of (instance, primitive), the material table and, only when
// some material is textured, its textures with one descriptor set per material.
// Owns all of it; the VulkanContext must outlive it.
#pragma once

#include <vector>

#include "render/shadow_lod.h"
#include "scene/scene_geometry.h"
#include "vk/pipeline_builder.h"
#include "vk/vk_memory.h"

namespace irad {

struct Draw {
    VkBuffer vertices = VK_NULL_HANDLE, indices = VK_NULL_HANDLE;
    uint32_t indexCount = 0;
    glm::mat4 model{1.0f};
    glm::mat3 normalMatrix{1.0f};
    uint32_t material = 0;
    bool mirrored = false;
    // Large primitives' shadow-only levels (render/shadow_lod.h), drawn from shadowIndices;
    // null for the others, whose shadow maps draw `indices` exactly.
    const ShadowMesh* shadow = nullptr;
    VkBuffer shadowIndices = VK_NULL_HANDLE;
};

// Vertex layout: position (3), normal (3), uv (2) floats.
inline constexpr uint32_t kVertexStride = 8 * sizeof(float);

class GpuScene {
public:
    // shadowLevels: build large primitives' shadow-only levels (render/shadow_lod.h).
    static Result<std::unique_ptr<GpuScene>> upload(const VulkanContext& ctx, const SceneGeometry& geometry,
                                                    bool shadowLevels = true);
    GpuScene(const GpuScene&) = delete;
    GpuScene& operator=(const GpuScene&) = delete;

    const std::vector<Draw>& draws() const { return draws_; }
    // Takes the instance transforms `geometry` gives now (the scene it was uploaded from, moved:
    // same meshes, same instances); the draws' matrices are push constants, so nothing on the
    // GPU changes until the next recorded pass.
    Status updateTransforms(const SceneGeometry& geometry);
    VkBuffer materials() const { return materials_.handle(); }
    VkDeviceSize materialsSize() const { return materials_.size(); }
    bool textured() const { return textured_; }
    VkDescriptorSetLayout textureSetLayout() const { return textureSetLayout_.get(); }
    VkDescriptorSet textureSet(uint32_t material) const { return textureSets_[material]; }

private:
    GpuScene() = default;
    Status uploadMeshes(const VulkanContext& ctx, const SceneGeometry& geometry, bool shadowLevels);
    // The shadow levels of a large primitive and their index buffer.
    Result<std::pair<const ShadowMesh*, VkBuffer>> uploadShadowMesh(const VulkanContext& ctx,
                                                                    const PreparedPrimitive& p);
    Status uploadMaterials(const VulkanContext& ctx, const SceneGeometry& geometry);
    Status uploadTextures(const VulkanContext& ctx, const SceneGeometry& geometry);
    Result<VkImageView> textureView(const VulkanContext& ctx, const Scene& scene, int image, bool srgb);
    VkSampler samplerFor(const VulkanContext& ctx, const TextureRef& ref);

    std::vector<GpuBuffer> buffers_;
    std::vector<std::unique_ptr<ShadowMesh>> shadowMeshes_;  // the draws point at them
    std::vector<Draw> draws_;
    GpuBuffer materials_;
    bool textured_ = false;
    std::vector<GpuImage> images_;
    std::vector<std::pair<int, bool>> imageKeys_;  // (scene image, sRGB) per entry of images_
    std::vector<OwnedSampler> samplers_;
    std::vector<TextureRef> samplerKeys_;
    OwnedSetLayout textureSetLayout_;
    OwnedDescriptorPool texturePool_;
    std::vector<VkDescriptorSet> textureSets_;
};

}  // namespace irad
