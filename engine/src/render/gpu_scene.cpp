#include "render/gpu_scene.h"

#include <cmath>
#include <cstring>

#include "render/gpu_types.h"

namespace irad {

Result<std::unique_ptr<GpuScene>> GpuScene::upload(const VulkanContext& ctx, const SceneGeometry& geometry,
                                                   bool shadowLevels) {
    std::unique_ptr<GpuScene> scene(new GpuScene());
    if (Status s = scene->uploadMeshes(ctx, geometry, shadowLevels); !s) return s;
    if (Status s = scene->uploadMaterials(ctx, geometry); !s) return s;
    if (geometry.usesTextures())
        if (Status s = scene->uploadTextures(ctx, geometry); !s) return s;
    return scene;
}

// Vertex and index data live in host-visible memory: written once, read by every pass; this
// works on every device and costs nothing on lavapipe, where all memory is host memory.
Status GpuScene::uploadMeshes(const VulkanContext& ctx, const SceneGeometry& geometry, bool shadowLevels) {
    std::vector<std::vector<std::pair<VkBuffer, VkBuffer>>> meshBuffers;
    std::vector<std::vector<std::pair<const ShadowMesh*, VkBuffer>>> meshShadows;
    for (const PreparedMesh& mesh : geometry.meshes()) {
        meshBuffers.emplace_back();
        meshShadows.emplace_back();
        for (const PreparedPrimitive& p : mesh.primitives) {
            meshShadows.back().push_back({nullptr, VK_NULL_HANDLE});
            if (p.triangleCount() == 0) {
                meshBuffers.back().push_back({VK_NULL_HANDLE, VK_NULL_HANDLE});
                continue;
            }
            if (shadowLevels && p.triangleCount() >= kShadowLodMinTriangles) {
                auto lods = uploadShadowMesh(ctx, p);
                if (!lods) return lods.status();
                meshShadows.back().back() = *lods;
            }
            auto vb = GpuBuffer::create(ctx, p.positions.size() * kVertexStride, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, true);
            if (!vb) return vb.status();
            auto* v = static_cast<float*>(vb->mapped());
            for (size_t i = 0; i < p.positions.size(); ++i, v += 8) {
                glm::vec2 uv = p.uvs.empty() ? glm::vec2(0) : p.uvs[i];
                float vertex[8] = {p.positions[i].x, p.positions[i].y, p.positions[i].z, p.normals[i].x,
                                   p.normals[i].y,   p.normals[i].z,   uv.x,           uv.y};
                std::memcpy(v, vertex, sizeof(vertex));
            }
            auto ib = GpuBuffer::create(ctx, p.indices.size() * sizeof(uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT, true);
            if (!ib) return ib.status();
            std::memcpy(ib->mapped(), p.indices.data(), p.indices.size() * sizeof(uint32_t));
            meshBuffers.back().push_back({vb->handle(), ib->handle()});
            buffers_.push_back(std::move(*vb));
            buffers_.push_back(std::move(*ib));
        }
    }
    for (const PreparedInstance& inst : geometry.instances()) {
        const PreparedMesh& mesh = geometry.meshes()[inst.mesh];
        for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
            if (mesh.primitives[pi].triangleCount() == 0) continue;
            Draw d;
            d.vertices = meshBuffers[inst.mesh][pi].first;
            d.indices = meshBuffers[inst.mesh][pi].second;
            d.indexCount = uint32_t(mesh.primitives[pi].triangleCount() * 3);
            d.model = inst.toWorld;
            d.normalMatrix = inst.normalToWorld;
            d.material = uint32_t(mesh.primitives[pi].material);
            d.mirrored = inst.mirrored;
            d.shadow = meshShadows[inst.mesh][pi].first;
            d.shadowIndices = meshShadows[inst.mesh][pi].second;
            draws_.push_back(d);
        }
    }
    return {};
}

Result<std::pair<const ShadowMesh*, VkBuffer>> GpuScene::uploadShadowMesh(const VulkanContext& ctx,
                                                                         const PreparedPrimitive& p) {
    auto mesh = std::make_unique<ShadowMesh>(buildShadowMesh(p.positions, p.indices));
    auto ib = GpuBuffer::create(ctx, mesh->indices.size() * sizeof(uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT, true);
    if (!ib) return ib.status();
    std::memcpy(ib->mapped(), mesh->indices.data(), mesh->indices.size() * sizeof(uint32_t));
    std::pair<const ShadowMesh*, VkBuffer> out{mesh.get(), ib->handle()};
    buffers_.push_back(std::move(*ib));
    shadowMeshes_.push_back(std::move(mesh));
    return out;
}

Status GpuScene::updateTransforms(const SceneGeometry& geometry) {
    size_t k = 0;
    for (const PreparedInstance& inst : geometry.instances()) {
        if (inst.mesh < 0 || size_t(inst.mesh) >= geometry.meshes().size())
            return Status::failure(ErrorCode::Internal, "GPU scene: an instance's mesh is out of range");
        for (const PreparedPrimitive& p : geometry.meshes()[inst.mesh].primitives) {
            if (p.triangleCount() == 0) continue;
            if (k >= draws_.size() || draws_[k].indexCount != uint32_t(p.triangleCount() * 3))
                return Status::failure(ErrorCode::Internal, "GPU scene: the scene's instances are not the ones uploaded");
            draws_[k].model = inst.toWorld;
            draws_[k].normalMatrix = inst.normalToWorld;
            draws_[k].mirrored = inst.mirrored;
            ++k;
        }
    }
    if (k != draws_.size()) return Status::failure(ErrorCode::Internal, "GPU scene: the scene's instances are not the ones uploaded");
    return {};
}

Status GpuScene::uploadMaterials(const VulkanContext& ctx, const SceneGeometry& geometry) {
    const auto& materials = geometry.materials();
    auto buffer = GpuBuffer::create(ctx, materials.size() * sizeof(MaterialData), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    if (!buffer) return buffer.status();
    auto* out = static_cast<MaterialData*>(buffer->mapped());
    for (size_t i = 0; i < materials.size(); ++i) {
        const Material& m = materials[i];
        out[i].baseColor = glm::vec4(toGlm(m.baseColor), m.metallic);
        out[i].emissive = glm::vec4(toGlm(m.emissive) * m.emissiveStrength, m.doubleSided ? 1.0f : 0.0f);
        out[i].textures = glm::uvec4(m.baseColorTexture.present(), m.metallicRoughnessTexture.present(),
                                     m.emissiveTexture.present(), 0u);
        // NaN roughness reads as glTF's default 1 (brdfSurfaceAt does the same on the CPU).
        out[i].specular = glm::vec4(std::isnan(m.roughness) ? 1.0f : m.roughness, 0.0f, 0.0f, 0.0f);
    }
    materials_ = std::move(*buffer);
    return {};
}

static VkSamplerAddressMode addressMode(Wrap w) {
    switch (w) {
    case Wrap::ClampToEdge: return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    case Wrap::MirroredRepeat: return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
    case Wrap::Repeat:
    default: return VK_SAMPLER_ADDRESS_MODE_REPEAT;
    }
}

VkSampler GpuScene::samplerFor(const VulkanContext& ctx, const TextureRef& ref) {
    for (size_t i = 0; i < samplerKeys_.size(); ++i) {
        const TextureRef& k = samplerKeys_[i];
        if (k.wrapS == ref.wrapS && k.wrapT == ref.wrapT && k.filter == ref.filter) return samplers_[i].get();
    }
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    VkFilter filter = ref.filter == Filter::Nearest ? VK_FILTER_NEAREST : VK_FILTER_LINEAR;
    info.magFilter = info.minFilter = filter;
    info.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    info.addressModeU = addressMode(ref.wrapS);
    info.addressModeV = addressMode(ref.wrapT);
    info.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    VkSampler sampler = VK_NULL_HANDLE;
    if (vkCreateSampler(ctx.device(), &info, nullptr, &sampler) != VK_SUCCESS) return VK_NULL_HANDLE;
    samplers_.emplace_back(ctx.device(), sampler);
    samplerKeys_.push_back(ref);
    return sampler;
}

// Uploads a scene image once per encoding it is used with (sRGB for colour, UNORM for
// metallic-roughness); image -1 gives a 1x1 white texture for an absent slot.
Result<VkImageView> GpuScene::textureView(const VulkanContext& ctx, const Scene& scene, int image, bool srgb) {
    for (size_t i = 0; i < imageKeys_.size(); ++i)
        if (imageKeys_[i] == std::make_pair(image, srgb)) return images_[i].view();
    static const uint8_t white[4] = {255, 255, 255, 255};
    uint32_t w = image >= 0 ? scene.images[image].width : 1, h = image >= 0 ? scene.images[image].height : 1;
    const uint8_t* texels = image >= 0 ? scene.images[image].rgba.data() : white;
    ImageDesc desc;
    desc.format = srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM;
    desc.width = w;
    desc.height = h;
    desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    auto img = GpuImage::create(ctx, desc);
    if (!img) return img.status();
    auto staging = GpuBuffer::create(ctx, VkDeviceSize(w) * h * 4, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
    if (!staging) return staging.status();
    std::memcpy(staging->mapped(), texels, size_t(w) * h * 4);

    auto cmd = ctx.allocateCommandBuffer();
    if (!cmd) return cmd.status();
    Status submitted = ctx.recordAndSubmit(*cmd, [&](VkCommandBuffer c) {
        transitionImage(c, *img, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                        VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, 0, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {w, h, 1};
        vkCmdCopyBufferToImage(c, staging->handle(), img->handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
        transitionImage(c, *img, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                        VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT,
                        VK_ACCESS_SHADER_READ_BIT);
    });
    vkFreeCommandBuffers(ctx.device(), ctx.commandPool(), 1, &*cmd);
    if (!submitted) return submitted;
    VkImageView view = img->view();
    images_.push_back(std::move(*img));
    imageKeys_.push_back({image, srgb});
    return view;
}

Status GpuScene::uploadTextures(const VulkanContext& ctx, const SceneGeometry& geometry) {
    textured_ = true;
    auto layout = createSetLayout(ctx, {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT},
                                        {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT},
                                        {2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT}});
    if (!layout) return layout.status();
    textureSetLayout_ = std::move(*layout);
    const auto& materials = geometry.materials();
    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, uint32_t(3 * materials.size())};
    VkDescriptorPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    poolInfo.maxSets = uint32_t(materials.size());
    poolInfo.poolSizeCount = 1;
    poolInfo.pPoolSizes = &size;
    VkDescriptorPool pool;
    IRAD_VK_TRY(vkCreateDescriptorPool(ctx.device(), &poolInfo, nullptr, &pool));
    texturePool_ = OwnedDescriptorPool(ctx.device(), pool);
    std::vector<VkDescriptorSetLayout> layouts(materials.size(), textureSetLayout_.get());
    textureSets_.resize(materials.size());
    VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    alloc.descriptorPool = pool;
    alloc.descriptorSetCount = uint32_t(layouts.size());
    alloc.pSetLayouts = layouts.data();
    IRAD_VK_TRY(vkAllocateDescriptorSets(ctx.device(), &alloc, textureSets_.data()));

    const Scene& scene = geometry.scene();
    for (size_t m = 0; m < materials.size(); ++m) {
        const TextureRef* slots[3] = {&materials[m].baseColorTexture, &materials[m].metallicRoughnessTexture,
                                      &materials[m].emissiveTexture};
        const bool srgb[3] = {true, false, true};
        VkDescriptorImageInfo infos[3];
        for (int k = 0; k < 3; ++k) {
            auto view = textureView(ctx, scene, slots[k]->image, srgb[k]);
            if (!view) return view.status();
            VkSampler sampler = samplerFor(ctx, *slots[k]);
            if (!sampler) return Status::failure(ErrorCode::Vulkan, "Vulkan: vkCreateSampler failed");
            infos[k] = {sampler, *view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
        }
        VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        write.dstSet = textureSets_[m];
        write.dstBinding = 0;
        write.descriptorCount = 3;
        write.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        write.pImageInfo = infos;
        vkUpdateDescriptorSets(ctx.device(), 1, &write, 0, nullptr);
    }
    return {};
}

}  // namespace irad
