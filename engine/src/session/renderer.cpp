// The renderer: a Vulkan context, and renders as sessions run to completion.
#include "irad/renderer.h"

#include <new>
#include <string>

#include "irad/dynamic.h"
#include "irad/host_device.h"
#include "irad/replicated_render.h"
#include "irad/session.h"
#include "irad/shard.h"
#include "session/dynamic_renderer_impl.h"
#include "session/render_part.h"
#include "session/render_session_impl.h"
#include "session/replicated_render_on.h"
#include "vk/vk_context.h"

namespace irad {

struct Renderer::Impl {
    std::unique_ptr<VulkanContext> ctx;
};

static std::unique_ptr<Renderer::Impl> implWith(std::unique_ptr<VulkanContext> ctx) {
    auto impl = std::make_unique<Renderer::Impl>();
    impl->ctx = std::move(ctx);
    return impl;
}

Result<std::unique_ptr<Renderer>> Renderer::create(const DeviceOptions& options) {
    auto ctx = VulkanContext::create(options);
    if (!ctx) return ctx.status();
    return std::unique_ptr<Renderer>(new Renderer(implWith(std::move(*ctx))));
}

Result<std::unique_ptr<Renderer>> Renderer::createOnHostDevice(const HostDevice& host) {
    auto ctx = VulkanContext::createOnHost(host);
    if (!ctx) return ctx.status();
    return std::unique_ptr<Renderer>(new Renderer(implWith(std::move(*ctx))));
}

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Renderer::~Renderer() = default;
const std::string& Renderer::deviceName() const { return impl_->ctx->deviceName(); }
uint64_t Renderer::validationErrors() const { return impl_->ctx->validationErrors(); }

Result<std::unique_ptr<RenderSession>> Renderer::beginSession(const Scene& scene, const RenderSettings& settings,
                                                              const ProgressCallback& progress) {
    // The walk's slot table and the VPL buffers grow with the path count; running out of memory
    // there is the user's setting, so it is an error naming it, not a crash.
    try {
        return RenderSession::Impl::begin(*impl_->ctx, scene, settings, progress);
    } catch (const std::bad_alloc&) {
        return Status::failure(ErrorCode::OutOfMemory, scene.source + ": not enough memory for " + std::to_string(settings.paths) +
                               " paths (lower RenderSettings::paths or RenderSettings::maxVpls)");
    }
}

Result<RenderPart> Renderer::renderPart(const Scene& scene, const RenderSettings& settings, Shard shard,
                                        RenderStats* stats, const ProgressCallback& progress) {
    try {
        return renderPartOn(*impl_->ctx, scene, settings, shard, stats, progress);
    } catch (const std::bad_alloc&) {
        return Status::failure(ErrorCode::OutOfMemory, scene.source + ": not enough memory for " + std::to_string(settings.paths) +
                               " paths (lower --paths or --max-vpls)");
    }
}

Result<Image> Renderer::resolvePart(const RenderPart& part) { return resolvePartOn(*impl_->ctx, part); }

Result<std::unique_ptr<ReplicatedRender>> Renderer::beginReplicated(const Scene& scene, const RenderSettings& settings) {
    return beginReplicatedOn(*impl_->ctx, scene, settings);
}

Result<std::unique_ptr<DynamicRenderer>> Renderer::beginDynamic(const Scene& scene, const DynamicSettings& settings) {
    return DynamicRenderer::Impl::create(*impl_->ctx, scene, settings);
}

Result<Image> Renderer::render(const Scene& scene, const RenderSettings& settings, RenderStats* stats,
                               const ProgressCallback& progress) {
    auto session = beginSession(scene, settings, progress);
    if (!session) return session.status();
    if (progress) progress("render", 0.0);
    if (Status s = (*session)->renderPasses((*session)->passCount(), progress); !s) return s;
    auto image = (*session)->readback();
    if (!image) return image.status();
    if (stats) *stats = (*session)->stats();
    return image;
}

}  // namespace irad
