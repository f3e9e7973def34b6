#include "gpu_floor.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>

#include <glm/gtc/packing.hpp>

#include "bench_shaders/floor_fullscreen.vert.spv.h"
#include "bench_shaders/floor_gbuffer.frag.spv.h"
#include "bench_shaders/floor_gbuffer.vert.spv.h"
#include "bench_shaders/floor_shade.comp.spv.h"
#include "bench_shaders/floor_shade.frag.spv.h"
#include "bench_shaders/floor_shadow.vert.spv.h"
#include "bench_shaders/floor_shadow_linear.frag.spv.h"

// The one Vulkan call the floor makes outside irad's loaded set (irad reads nothing back to the
// host this way): the loader's own export, called outside namespace irad.
extern "C" VKAPI_ATTR void VKAPI_CALL vkCmdCopyImageToBuffer(VkCommandBuffer, VkImage, VkImageLayout, VkBuffer,
                                                            uint32_t, const VkBufferImageCopy*);

namespace irad::bench {
namespace {

constexpr uint32_t kMaxReps = 256;
constexpr uint32_t kMaxLights = 64;  // floor_shade.frag's uniform blocks
// The floor's G-buffer: position, normal, albedo.
constexpr VkFormat kTargetFormats[3] = {VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_R16G16B16A16_SFLOAT,
                                        VK_FORMAT_R16G16B16A16_SFLOAT};
// The light pass's set is read by its fragment and compute formulations.
constexpr VkShaderStageFlags kLightStages = VK_SHADER_STAGE_FRAGMENT_BIT | VK_SHADER_STAGE_COMPUTE_BIT;

// irad's cube-face layout (shaders/shadow.vert): face f sees local r as (s.x r[a.x], s.y r[a.y])
// with major axis s.z r[a.z], so samplerCube lookups with the local direction land on it.
const int kFaceAxes[6][3] = {{2, 1, 0}, {2, 1, 0}, {0, 2, 1}, {0, 2, 1}, {0, 1, 2}, {0, 1, 2}};
const float kFaceSigns[6][3] = {{-1, -1, 1}, {1, -1, -1}, {1, 1, 1}, {1, -1, -1}, {1, -1, 1}, {-1, -1, -1}};

Result<GpuBuffer> upload(const VulkanContext& ctx, const void* data, size_t bytes, VkBufferUsageFlags usage) {
    auto b = GpuBuffer::create(ctx, std::max<size_t>(bytes, 16), usage, true);
    if (!b) return b.status();
    std::memcpy(b->mapped(), data, bytes);
    return std::move(*b);
}

Result<OwnedFramebuffer> makeFramebuffer(const VulkanContext& ctx, VkRenderPass rp, const std::vector<VkImageView>& views,
                                         uint32_t w, uint32_t h, uint32_t layers) {
    VkFramebufferCreateInfo fb{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fb.renderPass = rp;
    fb.attachmentCount = uint32_t(views.size());
    fb.pAttachments = views.data();
    fb.width = w;
    fb.height = h;
    fb.layers = layers;
    VkFramebuffer f = VK_NULL_HANDLE;
    IRAD_VK_TRY(vkCreateFramebuffer(ctx.device(), &fb, nullptr, &f));
    return OwnedFramebuffer(ctx.device(), f);
}

// A set layout of `bindings` and one set of it, in a pool of its own.
Status makeSet(const VulkanContext& ctx, const std::vector<BindingDesc>& bindings, OwnedSetLayout& layout,
               OwnedDescriptorSet& set) {
    auto l = createSetLayout(ctx, bindings);
    if (!l) return l.status();
    auto s = createDescriptorSet(ctx, l->get(), poolSizesOf(bindings));
    if (!s) return s.status();
    layout = std::move(*l);
    set = std::move(*s);
    return {};
}

void setViewport(VkCommandBuffer cmd, uint32_t w, uint32_t h) {
    VkViewport viewport{0, 0, float(w), float(h), 0, 1};
    VkRect2D scissor{{0, 0}, {w, h}};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
}

}  // namespace

void barrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkAccessFlags srcAccess, VkPipelineStageFlags dst,
             VkAccessFlags dstAccess);

double processCpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

GpuWork::~GpuWork() {
    VkDevice dev = ctx_.device();
    vkDeviceWaitIdle(dev);
    if (pool_) vkDestroyQueryPool(dev, pool_, nullptr);
    if (cmd_) vkFreeCommandBuffers(dev, ctx_.commandPool(), 1, &cmd_);
}

Status GpuWork::init() {
    auto cmd = ctx_.allocateCommandBuffer();
    if (!cmd) return cmd.status();
    cmd_ = *cmd;
    VkQueryPoolCreateInfo qp{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qp.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qp.queryCount = 2 * kMaxReps;
    IRAD_VK_TRY(vkCreateQueryPool(ctx_.device(), &qp, nullptr, &pool_));
    return {};
}

Status GpuWork::once(const std::function<void(VkCommandBuffer)>& record) { return ctx_.recordAndSubmit(cmd_, record); }

Result<GpuTiming> GpuWork::time(uint32_t reps, const std::function<void(VkCommandBuffer, uint32_t)>& record) {
    reps = std::min(std::max(reps, 1u), kMaxReps);
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    IRAD_VK_TRY(vkResetCommandBuffer(cmd_, 0));
    IRAD_VK_TRY(vkBeginCommandBuffer(cmd_, &begin));
    vkCmdResetQueryPool(cmd_, pool_, 0, 2 * reps);
    for (uint32_t r = 0; r < reps; ++r) {
        vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, pool_, 2 * r);
        record(cmd_, r);
        vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool_, 2 * r + 1);
    }
    IRAD_VK_TRY(vkEndCommandBuffer(cmd_));
    auto t0 = std::chrono::steady_clock::now();
    double c0 = processCpuSeconds();
    if (Status s = ctx_.submitAndWait(cmd_); !s) return s;
    GpuTiming t;
    t.cpuSeconds = processCpuSeconds() - c0;
    t.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::vector<uint64_t> ts(2 * reps);
    IRAD_VK_TRY(vkGetQueryPoolResults(ctx_.device(), pool_, 0, 2 * reps, ts.size() * 8, ts.data(), 8,
                                      VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    const double tick = double(ctx_.properties().limits.timestampPeriod) * 1e-9;
    for (uint32_t r = 0; r < reps; ++r) t.timestampSeconds += double(ts[2 * r + 1] - ts[2 * r]) * tick;
    return t;
}

// ---------------------------------------------------------------------------------------------
// Shadows

void FloorShadows::frameOf(glm::vec3 n, glm::vec3& t, glm::vec3& b) {
    // Duff et al. 2017's branchless orthonormal basis.
    float sign = std::copysign(1.0f, n.z);
    float a = -1.0f / (sign + n.z);
    float c = n.x * n.y * a;
    t = glm::vec3(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
    b = glm::vec3(c, sign + n.y * n.y * a, -n.y);
}

Result<std::unique_ptr<FloorShadows>> FloorShadows::create(const VulkanContext& ctx, const TriangleSoup& soup,
                                                           const std::vector<Vpl>& vpls, uint32_t resolution,
                                                           float nearPlane, float farPlane) {
    std::unique_ptr<FloorShadows> f(new FloorShadows(ctx));
    if (Status s = f->work_.init(); !s) return s;
    f->vpls_ = vpls;
    f->resolution_ = resolution;
    f->far_ = farPlane;
    f->near_ = nearPlane;
    const uint32_t cubes = uint32_t(vpls.size());
    VkDevice dev = ctx.device();

    auto v = upload(ctx, soup.positions.data(), soup.positions.size() * sizeof(glm::vec3),
                    VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    if (!v) return v.status();
    f->vertices_ = std::move(*v);
    auto i = upload(ctx, soup.indices.data(), soup.indices.size() * 4, VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    if (!i) return i.status();
    f->indices_ = std::move(*i);
    f->indexCount_ = uint32_t(soup.indices.size());

    // Per (cube, face): clip from world with reversed-Z hardware depth z / w = near / ma (ma: the
    // face's major-axis distance), float's relative precision at every distance; no far plane.
    std::vector<glm::mat4> faces(6 * cubes);
    std::vector<glm::vec4> centres(cubes);
    for (uint32_t c = 0; c < cubes; ++c) {
        glm::vec3 n = glm::normalize(vpls[c].normal), t, b;
        frameOf(n, t, b);
        glm::vec3 p = vpls[c].position;
        centres[c] = glm::vec4(p, 1.0f / farPlane);
        glm::vec4 local[3] = {glm::vec4(t, -glm::dot(t, p)), glm::vec4(b, -glm::dot(b, p)),
                              glm::vec4(n, -glm::dot(n, p))};  // rows: world (x, y, z, 1) -> local
        for (int face = 0; face < 6; ++face) {
            const int* a = kFaceAxes[face];
            const float* s = kFaceSigns[face];
            glm::vec4 rows[4];
            rows[0] = s[0] * local[a[0]];
            rows[1] = s[1] * local[a[1]];
            rows[3] = s[2] * local[a[2]];
            rows[2] = glm::vec4(0, 0, 0, nearPlane);
            glm::mat4 m;
            for (int r = 0; r < 4; ++r)
                for (int col = 0; col < 4; ++col) m[col][r] = rows[r][col];
            faces[6 * c + face] = m;
        }
    }
    auto fb = upload(ctx, faces.data(), faces.size() * sizeof(glm::mat4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    if (!fb) return fb.status();
    f->faces_ = std::move(*fb);
    auto cb = upload(ctx, centres.data(), centres.size() * sizeof(glm::vec4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    if (!cb) return cb.status();
    f->centres_ = std::move(*cb);

    ImageDesc desc;
    desc.format = VK_FORMAT_D32_SFLOAT;
    desc.width = desc.height = resolution;
    desc.layers = 6 * cubes;
    desc.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
    desc.cubeCompatible = true;
    desc.aspect = VK_IMAGE_ASPECT_DEPTH_BIT;
    auto depth = GpuImage::create(ctx, desc);
    if (!depth) return depth.status();
    f->depth_ = std::move(*depth);
    auto cube = f->depth_.addView(VK_IMAGE_VIEW_TYPE_CUBE_ARRAY);
    if (!cube) return cube.status();
    f->cubeView_ = *cube;

    auto rp = createRenderPass(ctx, {}, VK_FORMAT_D32_SFLOAT, VK_IMAGE_LAYOUT_UNDEFINED,
                               VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    if (!rp) return rp.status();
    f->renderPass_ = std::move(*rp);
    const VkRenderPass rph = f->renderPass_.get();
    auto layered = makeFramebuffer(ctx, rph, {f->depth_.view()}, resolution, resolution, 6 * cubes);
    if (!layered) return layered.status();
    f->layered_ = std::move(*layered);
    for (uint32_t c = 0; c < cubes; ++c) {
        VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        vi.image = f->depth_.handle();
        vi.viewType = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
        vi.format = VK_FORMAT_D32_SFLOAT;
        vi.subresourceRange = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, 6 * c, 6};
        VkImageView view;
        IRAD_VK_TRY(vkCreateImageView(dev, &vi, nullptr, &view));
        f->cubeLayers_.emplace_back(dev, view);
        auto one = makeFramebuffer(ctx, rph, {view}, resolution, resolution, 6);
        if (!one) return one.status();
        f->perCube_.push_back(std::move(*one));
    }

    const VkShaderStageFlags both = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    if (Status s = makeSet(ctx, {{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, both}, {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, both}},
                           f->setLayout_, f->set_);
        !s)
        return s;
    VkDescriptorBufferInfo infos[2] = {{f->faces_.handle(), 0, VK_WHOLE_SIZE}, {f->centres_.handle(), 0, VK_WHOLE_SIZE}};
    writeBufferDescriptors(ctx, f->set_.set, 0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, infos, 2);
    auto layout = createPipelineLayout(ctx, {f->setLayout_.get()}, 8, VK_SHADER_STAGE_VERTEX_BIT);
    if (!layout) return layout.status();
    f->layout_ = std::move(*layout);
    auto vs = createShader(ctx, floor_shadow_vert, sizeof(floor_shadow_vert));
    auto fs = createShader(ctx, floor_shadow_linear_frag, sizeof(floor_shadow_linear_frag));
    if (!vs) return vs.status();
    if (!fs) return fs.status();
    f->vs_ = std::move(*vs);
    f->linearFs_ = std::move(*fs);
    // Fill the maps once (reversed-Z hardware depth, what the light pass decodes).
    Variant fill;
    if (auto r = f->run(fill, cubes, 1); !r) return r.status();
    return f;
}

FloorShadows::~FloorShadows() { vkDeviceWaitIdle(work_.ctx().device()); }

Result<VkPipeline> FloorShadows::pipeline(const Variant& v) {
    int key = v.faces | (v.cullLast ? 16 : 0) | (v.linearDepth ? 32 : 0);
    for (auto& p : pipelines_)
        if (p.first == key) return p.second.get();
    struct {
        int32_t faces;
        VkBool32 cull;
    } spec{v.faces, v.cullLast ? VK_TRUE : VK_FALSE};
    VkSpecializationMapEntry entries[2] = {{0, 0, 4}, {1, 4, 4}};
    VkSpecializationInfo si{2, entries, sizeof(spec), &spec};
    GraphicsPipelineDesc d;
    d.vertex = vs_.get();
    d.fragment = v.linearDepth ? linearFs_.get() : VK_NULL_HANDLE;
    d.vertexSpecialization = &si;
    d.vertexInput = {sizeof(glm::vec3), {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0}}};
    d.layout = layout_.get();
    d.renderPass = renderPass_.get();
    d.depthTest = true;
    // irad's linear encoding keeps the nearest distance (LESS, cleared to 1); reversed Z the
    // largest near / ma (GREATER, cleared to 0).
    d.depthCompare = v.linearDepth ? VK_COMPARE_OP_LESS : VK_COMPARE_OP_GREATER;
    auto p = createGraphicsPipeline(work_.ctx(), d);
    if (!p) return p.status();
    pipelines_.emplace_back(key, std::move(*p));
    return pipelines_.back().second.get();
}

Result<GpuTiming> FloorShadows::run(const Variant& v, uint32_t cubes, uint32_t reps) {
    cubes = std::min(cubes, cubeCount());
    auto pipe = pipeline(v);
    if (!pipe) return pipe.status();
    VkPipeline pipeline = *pipe;
    auto pass = [&](VkCommandBuffer cmd, VkFramebuffer fb, uint32_t first, uint32_t count, uint32_t layerCube) {
        VkClearValue clear{};
        clear.depthStencil.depth = v.linearDepth ? 1.0f : 0.0f;
        VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
        begin.renderPass = renderPass_.get();
        begin.framebuffer = fb;
        begin.renderArea = {{0, 0}, {resolution_, resolution_}};
        begin.clearValueCount = 1;
        begin.pClearValues = &clear;
        vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
        setViewport(cmd, resolution_, resolution_);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_.get(), 0, 1, &set_.set, 0, nullptr);
        uint32_t push[2] = {first, layerCube};
        vkCmdPushConstants(cmd, layout_.get(), VK_SHADER_STAGE_VERTEX_BIT, 0, 8, push);
        VkDeviceSize offset = 0;
        VkBuffer vb = vertices_.handle();
        vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
        vkCmdBindIndexBuffer(cmd, indices_.handle(), 0, VK_INDEX_TYPE_UINT32);
        vkCmdDrawIndexed(cmd, indexCount_, uint32_t(v.faces) * count, 0, 0, 0);
        vkCmdEndRenderPass(cmd);
    };
    return work_.time(reps, [&](VkCommandBuffer cmd, uint32_t) {
        if (v.perCube)
            for (uint32_t c = 0; c < cubes; ++c) pass(cmd, perCube_[c].get(), c, 1, c);
        else
            pass(cmd, layered_.get(), 0, cubes, 0);
    });
}

// ---------------------------------------------------------------------------------------------
// Shading

Result<std::unique_ptr<FloorShading>> FloorShading::create(const VulkanContext& ctx, const TriangleSoup& soup,
                                                            const FloorShadows& shadows, const glm::mat4& clipFromWorld,
                                                            uint32_t width, uint32_t height) {
    std::unique_ptr<FloorShading> f(new FloorShading(ctx));
    if (Status s = f->work_.init(); !s) return s;
    f->width_ = width;
    f->height_ = height;
    f->clipFromWorld_ = clipFromWorld;
    if (Status s = f->uploadGeometry(ctx, soup); !s) return s;
    if (Status s = f->uploadLights(ctx, shadows); !s) return s;
    if (Status s = f->createTargets(ctx); !s) return s;
    if (Status s = f->createPasses(ctx); !s) return s;
    if (Status s = f->bindResources(ctx, shadows); !s) return s;
    if (Status s = f->createPipelines(ctx); !s) return s;
    if (Status s = f->clearAccumulation(); !s) return s;
    if (auto r = f->runGBuffer(1); !r) return r.status();
    return f;
}

// The soup as one interleaved vertex buffer (position, normal, albedo) and its indices.
Status FloorShading::uploadGeometry(const VulkanContext& ctx, const TriangleSoup& soup) {
    std::vector<float> interleaved;
    interleaved.reserve(soup.positions.size() * 9);
    for (size_t i = 0; i < soup.positions.size(); ++i)
        for (const glm::vec3* a : {&soup.positions[i], &soup.normals[i], &soup.albedo[i]})
            interleaved.insert(interleaved.end(), {a->x, a->y, a->z});
    auto v = upload(ctx, interleaved.data(), interleaved.size() * 4, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    if (!v) return v.status();
    vertices_ = std::move(*v);
    auto i = upload(ctx, soup.indices.data(), soup.indices.size() * 4, VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    if (!i) return i.status();
    indices_ = std::move(*i);
    indexCount_ = uint32_t(soup.indices.size());
    return {};
}

// The cubes' VPLs as the light pass's records, plain and packed in halves (LightFormulation::Half).
Status FloorShading::uploadLights(const VulkanContext& ctx, const FloorShadows& shadows) {
    struct Light {
        glm::vec4 position, normal, tangent, bitangent, power;
    };
    std::vector<Light> lights;
    for (uint32_t c = 0; c < shadows.cubeCount(); ++c) {
        const Vpl& vpl = shadows.vpls()[c];
        glm::vec3 n = glm::normalize(vpl.normal), t, b;
        FloorShadows::frameOf(n, t, b);
        lights.push_back({glm::vec4(vpl.position, 1.0f / shadows.farPlane()), glm::vec4(n, float(c)),
                          glm::vec4(t, shadows.nearPlane()), glm::vec4(b, 0), glm::vec4(vpl.power, 0)});
    }
    if (lights.size() > kMaxLights) return Status::failure("the floor's light pass holds at most 64 lights");
    lights_ = uint32_t(lights.size());
    nearPlane_ = shadows.nearPlane();
    invFar_ = 1.0f / shadows.farPlane();
    // Sized for the shaders' uniform blocks, which declare kMaxLights.
    lights.resize(kMaxLights, Light{});
    auto lb = upload(ctx, lights.data(), lights.size() * sizeof(Light),
                     VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    if (!lb) return lb.status();
    lightBuffer_ = std::move(*lb);
    // LightFormulation::Half: the frame and the power as 16-bit floats, two to a uint.
    struct PackedLight {
        glm::vec4 position;
        glm::uvec4 frame, rest;
    };
    std::vector<PackedLight> packed;
    for (const Light& l : lights) {
        auto half2 = [](float a, float b) { return glm::packHalf2x16(glm::vec2(a, b)); };
        packed.push_back({l.position,
                          {half2(l.normal.x, l.normal.y), half2(l.normal.z, l.normal.w),
                           half2(l.tangent.x, l.tangent.y), half2(l.tangent.z, l.bitangent.x)},
                          {half2(l.bitangent.y, l.bitangent.z), half2(l.power.x, l.power.y), half2(l.power.z, 0), 0}});
    }
    auto pb = upload(ctx, packed.data(), packed.size() * sizeof(PackedLight), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    if (!pb) return pb.status();
    packedLights_ = std::move(*pb);
    return {};
}

// The G-buffer's three targets and depth, and the RGBA32F accumulation.
Status FloorShading::createTargets(const VulkanContext& ctx) {
    const uint32_t width = width_, height = height_;
    for (int t = 0; t < 3; ++t) {
        ImageDesc d;
        d.format = kTargetFormats[t];
        d.width = width;
        d.height = height;
        d.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
        auto img = GpuImage::create(ctx, d);
        if (!img) return img.status();
        targets_[t] = std::move(*img);
    }
    ImageDesc dd;
    dd.format = VK_FORMAT_D32_SFLOAT;
    dd.width = width;
    dd.height = height;
    dd.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
    dd.aspect = VK_IMAGE_ASPECT_DEPTH_BIT;
    auto depth = GpuImage::create(ctx, dd);
    if (!depth) return depth.status();
    depth_ = std::move(*depth);
    ImageDesc ad;
    ad.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    ad.width = width;
    ad.height = height;
    ad.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
               VK_IMAGE_USAGE_STORAGE_BIT;
    auto acc = GpuImage::create(ctx, ad);
    if (!acc) return acc.status();
    accumulation_ = std::move(*acc);
    return {};
}

// The G-buffer's render pass and the light pass's, which loads the accumulation and adds to it.
Status FloorShading::createPasses(const VulkanContext& ctx) {
    const uint32_t width = width_, height = height_;
    std::vector<VkImageView> gviews;
    for (const GpuImage& t : targets_) gviews.push_back(t.view());
    gviews.push_back(depth_.view());
    auto grp = createRenderPass(ctx, {kTargetFormats, kTargetFormats + 3}, VK_FORMAT_D32_SFLOAT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                                VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL);
    if (!grp) return grp.status();
    gbufferPass_ = std::move(*grp);
    auto lrp = createRenderPass(ctx, {VK_FORMAT_R32G32B32A32_SFLOAT}, VK_FORMAT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL,
                                VK_IMAGE_LAYOUT_UNDEFINED, true);
    if (!lrp) return lrp.status();
    lightPass_ = std::move(*lrp);
    auto gfb = makeFramebuffer(ctx, gbufferPass_.get(), gviews, width, height, 1);
    if (!gfb) return gfb.status();
    gbufferFb_ = std::move(*gfb);
    auto lfb = makeFramebuffer(ctx, lightPass_.get(), {accumulation_.view()}, width, height, 1);
    if (!lfb) return lfb.status();
    lightFb_ = std::move(*lfb);
    return {};
}

// One descriptor set for the light pass's formulations: the G-buffer, the maps in both views,
// the lights as storage and uniform buffers, the accumulation as a storage image.
Status FloorShading::bindResources(const VulkanContext& ctx, const FloorShadows& shadows) {
    auto sampler = createNearestSampler(ctx);
    if (!sampler) return sampler.status();
    sampler_ = std::move(*sampler);
    const VkSampler smp = sampler_.get();

    if (Status s = makeSet(ctx,
                           {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kLightStages},
                            {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kLightStages},
                            {2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kLightStages},
                            {3, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kLightStages},
                            {4, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kLightStages},
                            {5, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kLightStages},
                            {6, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, kLightStages},
                            {7, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, kLightStages},
                            {8, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kLightStages}},
                           setLayout_, set_);
        !s)
        return s;
    const VkDescriptorSet set = set_.set;
    VkDescriptorImageInfo sampled[4];  // bindings 0-2: the G-buffer; 3: the cube-map array
    for (int t = 0; t < 3; ++t) sampled[t] = {smp, targets_[t].view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    sampled[3] = {smp, shadows.cubeArrayView(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    writeImageDescriptors(ctx, set, 0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, sampled, 4);
    VkDescriptorBufferInfo storageLights{lightBuffer_.handle(), 0, VK_WHOLE_SIZE};
    writeBufferDescriptors(ctx, set, 4, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &storageLights, 1);
    VkDescriptorImageInfo layers{smp, shadows.layerArrayView(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    writeImageDescriptors(ctx, set, 5, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &layers, 1);
    VkDescriptorBufferInfo uniformLights[2] = {{lightBuffer_.handle(), 0, VK_WHOLE_SIZE},
                                               {packedLights_.handle(), 0, VK_WHOLE_SIZE}};
    writeBufferDescriptors(ctx, set, 6, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, uniformLights, 2);
    VkDescriptorImageInfo accumulation{VK_NULL_HANDLE, accumulation_.view(), VK_IMAGE_LAYOUT_GENERAL};
    writeImageDescriptors(ctx, set, 8, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, &accumulation, 1);
    shadowResolution_ = shadows.resolution();
    return {};
}

// The G-buffer pipeline and the default light pipeline (lightPipeline builds the others on demand).
Status FloorShading::createPipelines(const VulkanContext& ctx) {
    auto gl = createPipelineLayout(ctx, {}, sizeof(glm::mat4), VK_SHADER_STAGE_VERTEX_BIT);
    if (!gl) return gl.status();
    gbufferLayout_ = std::move(*gl);
    auto ll = createPipelineLayout(ctx, {setLayout_.get()}, 20, kLightStages);
    if (!ll) return ll.status();
    lightLayout_ = std::move(*ll);

    auto gvs = createShader(ctx, floor_gbuffer_vert, sizeof(floor_gbuffer_vert));
    auto gfs = createShader(ctx, floor_gbuffer_frag, sizeof(floor_gbuffer_frag));
    auto fvs = createShader(ctx, floor_fullscreen_vert, sizeof(floor_fullscreen_vert));
    auto sfs = createShader(ctx, floor_shade_frag, sizeof(floor_shade_frag));
    for (auto* r : {&gvs, &gfs, &fvs, &sfs})
        if (!*r) return r->status();
    GraphicsPipelineDesc gd;
    gd.vertex = gvs->get();
    gd.fragment = gfs->get();
    gd.vertexInput = {9 * sizeof(float),
                      {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0},
                       {1, 0, VK_FORMAT_R32G32B32_SFLOAT, 12},
                       {2, 0, VK_FORMAT_R32G32B32_SFLOAT, 24}}};
    gd.layout = gbufferLayout_.get();
    gd.renderPass = gbufferPass_.get();
    gd.colorAttachments = 3;
    gd.depthTest = true;
    gd.depthCompare = VK_COMPARE_OP_GREATER;  // reversed Z, as irad's camera
    auto gp = createGraphicsPipeline(ctx, gd);
    if (!gp) return gp.status();
    gbufferPipeline_ = std::move(*gp);
    lightVs_ = std::move(*fvs);
    lightFs_ = std::move(*sfs);
    if (auto lp = lightPipeline({}, lights_); !lp) return lp.status();
    return {};
}

Status FloorShading::clearAccumulation() {
    // The accumulation starts cleared in GENERAL; the G-buffer is filled once.
    GpuImage& accImage = accumulation_;
    if (Status s = work_.once([&](VkCommandBuffer cmd) {
            transitionImage(cmd, accImage, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL,
                            VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, 0, VK_PIPELINE_STAGE_TRANSFER_BIT,
                            VK_ACCESS_TRANSFER_WRITE_BIT);
            VkClearColorValue zero{};
            VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
            vkCmdClearColorImage(cmd, accImage.handle(), VK_IMAGE_LAYOUT_GENERAL, &zero, 1, &range);
            transitionImage(cmd, accImage, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_GENERAL,
                            VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                            VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                            VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT);
        });
        !s)
        return s;
    return {};
}

FloorShading::~FloorShading() { vkDeviceWaitIdle(work_.ctx().device()); }

const char* formulationName(LightFormulation f) {
    switch (f) {
    case LightFormulation::Storage: return "storage";
    case LightFormulation::Uniform: return "uniform";
    case LightFormulation::Lean: return "lean";
    case LightFormulation::Unrolled: return "unrolled";
    case LightFormulation::Rejection: return "rejection";
    case LightFormulation::Half: return "half";
    case LightFormulation::Compute: return "compute";
    }
    return "?";
}

Result<VkPipeline> FloorShading::lightPipeline(LightVariant v, uint32_t lights) {
    const bool unrolled = v.formulation == LightFormulation::Unrolled;
    int key = v.lookup | (v.linear ? 4 : 0) | int(v.formulation) << 3 | int(unrolled ? lights : 0) << 6;
    for (auto& p : lightPipelines_)
        if (p.first == key) return p.second.get();
    const bool compute = v.formulation == LightFormulation::Compute;
    if (compute && (v.lookup != 0 || v.linear)) return Status::failure("the compute light pass has the default lookup only");
    struct {
        int32_t lookup;
        VkBool32 linear;
        int32_t formulation;
        uint32_t count;
    } spec{v.lookup, v.linear ? VK_TRUE : VK_FALSE, int32_t(v.formulation), lights};
    VkSpecializationMapEntry entries[4] = {{0, 0, 4}, {1, 4, 4}, {2, 8, 4}, {3, 12, 4}};
    VkSpecializationInfo si{4, entries, sizeof(spec), &spec};
    GraphicsPipelineDesc ld;
    ld.vertex = lightVs_.get();
    ld.fragment = lightFs_.get();
    ld.fragmentSpecialization = &si;
    ld.layout = lightLayout_.get();
    ld.renderPass = lightPass_.get();
    ld.colorAttachments = 1;
    ld.additiveBlend = true;
    auto pipeline = compute ? createComputePipeline(work_.ctx(), floor_shade_comp, sizeof(floor_shade_comp), lightLayout_.get())
                            : createGraphicsPipeline(work_.ctx(), ld);
    if (!pipeline) return pipeline.status();
    lightPipelines_.emplace_back(key, std::move(*pipeline));
    return lightPipelines_.back().second.get();
}

void FloorShading::recordLights(VkCommandBuffer cmd, VkPipeline pipeline, bool compute, uint32_t base,
                                uint32_t lights) const {
    struct {
        uint32_t base, count;
        int32_t resolution;
        float nearPlane, invFar;
    } push{base, lights, int32_t(shadowResolution_), nearPlane_, invFar_};
    if (compute) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, lightLayout_.get(), 0, 1, &set_.set, 0, nullptr);
        vkCmdPushConstants(cmd, lightLayout_.get(), kLightStages, 0, sizeof(push), &push);
        vkCmdDispatch(cmd, (width_ + 7) / 8, (height_ + 7) / 8, 1);
        // The next pass reads and writes the same pixels.
        barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
        return;
    }
    VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    begin.renderPass = lightPass_.get();
    begin.framebuffer = lightFb_.get();
    begin.renderArea = {{0, 0}, {width_, height_}};
    vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
    setViewport(cmd, width_, height_);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, lightLayout_.get(), 0, 1, &set_.set, 0, nullptr);
    vkCmdPushConstants(cmd, lightLayout_.get(), kLightStages, 0, sizeof(push), &push);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    vkCmdEndRenderPass(cmd);
}

Result<GpuTiming> FloorShading::runGBuffer(uint32_t reps) {
    return work_.time(reps, [&](VkCommandBuffer cmd, uint32_t) {
        VkClearValue clears[4]{};  // reversed-Z depth clears to 0
        VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
        begin.renderPass = gbufferPass_.get();
        begin.framebuffer = gbufferFb_.get();
        begin.renderArea = {{0, 0}, {width_, height_}};
        begin.clearValueCount = 4;
        begin.pClearValues = clears;
        vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
        setViewport(cmd, width_, height_);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, gbufferPipeline_.get());
        vkCmdPushConstants(cmd, gbufferLayout_.get(), VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(glm::mat4), &clipFromWorld_);
        VkDeviceSize offset = 0;
        VkBuffer vb = vertices_.handle();
        vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
        vkCmdBindIndexBuffer(cmd, indices_.handle(), 0, VK_INDEX_TYPE_UINT32);
        vkCmdDrawIndexed(cmd, indexCount_, 1, 0, 0, 0);
        vkCmdEndRenderPass(cmd);
    });
}

Result<GpuTiming> FloorShading::runLights(uint32_t lightsPerPass, uint32_t passes, uint32_t reps, LightVariant v) {
    lightsPerPass = std::min(lightsPerPass, lights_);
    auto pipe = lightPipeline(v, lightsPerPass);
    if (!pipe) return pipe.status();
    VkPipeline pipeline = *pipe;
    const bool compute = v.formulation == LightFormulation::Compute;
    return work_.time(reps, [&](VkCommandBuffer cmd, uint32_t) {
        for (uint32_t p = 0; p < passes; ++p)
            recordLights(cmd, pipeline, compute, (p * lightsPerPass) % std::max(1u, lights_ - lightsPerPass + 1),
                         lightsPerPass);
    });
}

void barrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkAccessFlags srcAccess, VkPipelineStageFlags dst,
             VkAccessFlags dstAccess) {
    VkMemoryBarrier b{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    b.srcAccessMask = srcAccess;
    b.dstAccessMask = dstAccess;
    vkCmdPipelineBarrier(cmd, src, dst, 0, 1, &b, 0, nullptr, 0, nullptr);
}

Result<std::vector<float>> FloorShading::renderAndRead(uint32_t lights, LightVariant v) {
    auto pipe = lightPipeline(v, lights);
    if (!pipe) return pipe.status();
    VkPipeline pipeline = *pipe;
    const VkDeviceSize bytes = VkDeviceSize(width_) * height_ * 16;
    auto buffer = GpuBuffer::create(work_.ctx(), bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
    if (!buffer) return buffer.status();
    const VkPipelineStageFlags writers =
        VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
    Status s = work_.once([&](VkCommandBuffer cmd) {
        barrier(cmd, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_ACCESS_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                VK_ACCESS_TRANSFER_WRITE_BIT);
        VkClearColorValue zero{};
        VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        vkCmdClearColorImage(cmd, accumulation_.handle(), VK_IMAGE_LAYOUT_GENERAL, &zero, 1, &range);
        barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, writers,
                VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_SHADER_READ_BIT |
                    VK_ACCESS_SHADER_WRITE_BIT);
        recordLights(cmd, pipeline, v.formulation == LightFormulation::Compute, 0, lights);
        barrier(cmd, writers, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_SHADER_WRITE_BIT,
                VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
        VkBufferImageCopy copy{};
        copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        copy.imageExtent = {width_, height_, 1};
        ::vkCmdCopyImageToBuffer(cmd, accumulation_.handle(), VK_IMAGE_LAYOUT_GENERAL, buffer->handle(), 1, &copy);
        barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                VK_ACCESS_HOST_READ_BIT);
    });
    if (!s) return s;
    const float* data = static_cast<const float*>(buffer->mapped());
    return std::vector<float>(data, data + bytes / 4);
}

Result<FloorShading::VisibilityCheck> FloorShading::checkVisibility(FloorShadows& shadows) {
    FloorShadows::Variant linearMaps;
    linearMaps.linearDepth = true;
    if (auto r = shadows.run(linearMaps, shadows.cubeCount(), 1); !r) return r.status();
    LightVariant irad;
    irad.linear = true;
    irad.formulation = LightFormulation::Storage;
    auto a = renderAndRead(lights_, irad);
    if (!a) return a.status();
    if (auto r = shadows.run({}, shadows.cubeCount(), 1); !r) return r.status();
    LightVariant plain;
    plain.formulation = LightFormulation::Storage;
    auto b = renderAndRead(lights_, plain);
    if (!b) return b.status();
    LightVariant fetch = plain;
    fetch.lookup = 1;
    auto c = renderAndRead(lights_, fetch);
    if (!c) return c.status();
    VisibilityCheck check;
    double sa = 0, sab = 0, sb = 0, sbc = 0;
    uint64_t covered = 0, diffAB = 0, diffBC = 0;
    for (size_t p = 0; p < a->size() / 4; ++p) {
        if ((*a)[4 * p + 3] == 0) continue;  // background
        ++covered;
        double la = 0, lb = 0, lc = 0;
        for (int ch = 0; ch < 3; ++ch) {
            la += (*a)[4 * p + ch];
            lb += (*b)[4 * p + ch];
            lc += (*c)[4 * p + ch];
        }
        sa += la;
        sb += lb;
        sab += std::abs(lb - la);
        sbc += std::abs(lc - lb);
        diffAB += std::abs(lb - la) > 0.01 * std::max(la, 1e-6);
        diffBC += std::abs(lc - lb) > 0.01 * std::max(lb, 1e-6);
    }
    check.relL1ReversedZ = sa > 0 ? sab / sa : 0;
    check.relL1Fetch = sb > 0 ? sbc / sb : 0;
    check.pixelsReversedZ = covered ? double(diffAB) / double(covered) : 0;
    check.pixelsFetch = covered ? double(diffBC) / double(covered) : 0;
    return check;
}

Result<std::vector<FloorShading::FormulationError>> FloorShading::checkFormulations(FloorShadows& shadows) {
    if (auto r = shadows.run({}, shadows.cubeCount(), 1); !r) return r.status();
    std::vector<std::vector<float>> images;
    for (LightFormulation f : kLightFormulations) {
        LightVariant v;
        v.formulation = f;
        auto image = renderAndRead(lights_, v);
        if (!image) return image.status();
        images.push_back(std::move(*image));
    }
    const std::vector<float>& ref = images[0];
    double mean = 0;
    size_t covered = 0;
    for (size_t p = 0; p < ref.size() / 4; ++p)
        if (ref[4 * p + 3] > 0) {
            ++covered;
            for (int c = 0; c < 3; ++c) mean += ref[4 * p + c];
        }
    mean /= std::max<double>(1, 3.0 * double(covered));
    std::vector<FormulationError> errors;
    for (const std::vector<float>& image : images) {
        double sum2 = 0, worst = 0;
        for (size_t p = 0; p < ref.size() / 4; ++p) {
            if (ref[4 * p + 3] <= 0) continue;
            for (int c = 0; c < 3; ++c) {
                double d = double(image[4 * p + c]) - ref[4 * p + c];
                sum2 += d * d;
                worst = std::max(worst, std::abs(d));
            }
        }
        FormulationError e;
        e.relRmse = mean > 0 ? std::sqrt(sum2 / std::max<double>(1, 3.0 * double(covered))) / mean : 0;
        e.maxRelative = mean > 0 ? worst / mean : 0;
        errors.push_back(e);
    }
    return errors;
}

}  // namespace irad::bench
