// The pipeline end to end: scene -> walk (Embree, CPU) -> VPLs -> per-light data (compute) ->
// per pass: cube shadow maps, G-buffer through a jittered pixel centre, additive shading into
// RGBA32F -> compute resolve.
#include "irad/session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "lights/shadow_frame.h"
#include "render/brdf_model.h"
#include "render/camera_setup.h"
#include "render/gbuffer_pass.h"
#include "render/render_session_impl.h"
#include "render/resolve_pass.h"
#include "render/shading_pass.h"
#include "render/shadow_pass.h"
#include "render/vpl_setup_pass.h"
#include "sampling/point_set.h"
#include "walk/quasi_random_walk.h"
#include "walk/vpl_placement.h"

namespace irad {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// At least this many passes, so that even a handful of VPLs (or none) sees that many jittered
// pixel samples: the jitter is what antialiases edges and directly seen emitters.
constexpr uint32_t kMinPasses = 16;
// Distinct sub-pixel jitters; passes beyond it reuse them cyclically.
constexpr uint32_t kMaxJitters = 4096;

std::string format(double v, int precision = 4) {
    std::ostringstream s;
    s.precision(precision);
    s << v;
    return s.str();
}

Status checkSettings(const RenderSettings& s, const VulkanContext& ctx) {
    uint32_t maxDim = ctx.properties().limits.maxImageDimension2D;
    if (s.width < 1 || s.height < 1 || s.width > maxDim || s.height > maxDim)
        return Status::failure("image size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                               " is outside 1.." + std::to_string(maxDim));
    if (s.paths < 1) return Status::failure("--paths must be at least 1");
    uint32_t maxCube = ctx.properties().limits.maxImageDimensionCube;
    if (s.shadowResolution < 4 || s.shadowResolution > maxCube)
        return Status::failure("--shadow-res " + std::to_string(s.shadowResolution) + " is outside 4.." +
                               std::to_string(maxCube));
    if (!(s.clamp >= 0) || !std::isfinite(s.clamp)) return Status::failure("--clamp must be a finite number >= 0");
    if (s.vplsPerBatch < 1) return Status::failure("VPLs per batch must be at least 1");
    if (s.interleave < 1 || s.interleave > 4)
        return Status::failure("--interleave " + std::to_string(s.interleave) + " is outside 1..4");
    return {};
}

LightKinds lightKindsOf(const std::vector<Vpl>& vpls) {
    LightKinds k;
    for (const Vpl& v : vpls) {
        k.surface |= v.kind == VplKind::Surface;
        k.punctual |= v.kind == VplKind::Point || v.kind == VplKind::Spot;
        k.directional |= v.kind == VplKind::Directional;
    }
    return k;
}

// Every pass adds its sum into the float32 accumulation image by blending, so each pixel is a
// sum of P terms rounded P times: the relative error grows like P * 2^-24 in the worst case and
// about sqrt(P) 2^-24 when roundings cancel. Measured on the 10^6-VPL directional floor
// (tests/test_extremes_long.cpp): 2.0e-4 at 31 250 passes, 3.5e-5 at 3 907. Keeping P at most
// 4096 keeps the error under the 1e-4 issue 4 asks for; the batch grows past --batch to get there.
constexpr uint64_t kMaxPassesForAccuracy = 4096;

// The dynamic-offset alignment of a pass's window of VPL records, which the shadow pass reads as
// a storage buffer and the shading pass as a uniform block.
VkDeviceSize recordWindowAlignment(const VulkanContext& ctx) {
    const VkPhysicalDeviceLimits& limits = ctx.properties().limits;
    return std::max<VkDeviceSize>({1, limits.minStorageBufferOffsetAlignment, limits.minUniformBufferOffsetAlignment});
}

// Records from one pass's start to the next: at least the batch, rounded so that the byte
// offset of every pass meets the alignment.
uint32_t passStrideFor(uint32_t batch, const VulkanContext& ctx) {
    const VkDeviceSize align = recordWindowAlignment(ctx);
    uint32_t stride = batch;
    while ((VkDeviceSize(stride) * sizeof(GpuVpl)) % align) ++stride;
    return stride;
}

// Shadow maps held at once: as many VPLs per pass as asked (more, when that would take more than
// kMaxPassesForAccuracy passes), within the device's layer limit, 512 MiB of depth and the
// uniform block the shading pass reads a pass's records from; fewer when there are few VPLs,
// so that there are at least kMinPasses passes.
uint32_t batchSizeFor(const RenderSettings& s, const VulkanContext& ctx, size_t vplCount) {
    uint64_t byMemory = std::max<uint64_t>(1, (512ull << 20) / shadowSlotBytes(s.shadowResolution));
    // A batch's cube array, and a framebuffer over as many of its cubes as one render pass holds.
    const VkPhysicalDeviceLimits& limits = ctx.properties().limits;
    uint64_t byLayers = std::max<uint32_t>(1, std::min(limits.maxImageArrayLayers, limits.maxFramebufferLayers) / 6);
    uint64_t byUniforms = std::max<uint64_t>(1, limits.maxUniformBufferRange / sizeof(GpuVpl));
    while (byUniforms > 1 &&
           VkDeviceSize(passStrideFor(uint32_t(byUniforms), ctx)) * sizeof(GpuVpl) > limits.maxUniformBufferRange)
        --byUniforms;
    uint64_t byPasses = std::max<uint64_t>(1, (vplCount + kMinPasses - 1) / kMinPasses);
    uint64_t byAccuracy = (vplCount + kMaxPassesForAccuracy - 1) / kMaxPassesForAccuracy;
    uint64_t wanted = std::max<uint64_t>(s.vplsPerBatch, byAccuracy);
    return uint32_t(std::min({wanted, byMemory, byLayers, byUniforms, byPasses}));
}

void describeWalk(const SceneGeometry& geometry, const LightSampler& lights, const WalkResult& walk,
                  const RenderSettings& s, RenderLog& log) {
    const Scene& scene = geometry.scene();
    log.lines.push_back("scene: " + scene.source + ": " + std::to_string(scene.instances.size()) + " instance(s) of " +
                        std::to_string(scene.meshes.size()) + " mesh(es), " + std::to_string(geometry.triangleCount()) +
                        " triangles, " + std::to_string(lights.triangleLightCount()) + " emitting triangles, " +
                        std::to_string(lights.punctualLightCount()) + " punctual lights");
    // With no diffuse albedo the walk leaves no VPL past the lights themselves; the glTF BRDF
    // still reflects the direct light specularly, the diffuse model shows only the emitters.
    if (geometry.meanAlbedo() <= 0)
        log.lines.push_back(std::string("warning: every surface has diffuse albedo 0 (metallic, black or glTF's "
                                        "default material, which is fully metallic): ") +
                            (usesGltfBrdf(geometry, s.brdf)
                                 ? "no indirect light; only the direct light's specular reflection and the "
                                   "emitters seen directly will show"
                                 : "only emitters seen directly will show"));
    log.lines.push_back("derived: rho-bar " + format(geometry.meanAlbedo()) + " (area-weighted mean albedo" +
                        (geometry.meanAlbedo() > kMaxMeanAlbedo ? ", clamped to " + format(kMaxMeanAlbedo, 6) : "") +
                        "), scene radius " + format(geometry.radius()));
    std::string levels;
    for (size_t j = 0; j < walk.schedule.pathsAtLevel.size(); ++j) {
        if (j == 8) {
            levels += " ...";
            break;
        }
        levels += (j ? ", " : "") + std::to_string(walk.schedule.pathsAtLevel[j]);
    }
    log.lines.push_back("walk: " + std::string(samplerName(s.sampler)) + " sampler, N = " + std::to_string(s.paths) +
                        ", " + std::to_string(walk.schedule.pathsAtLevel.size()) + " levels (N_j: " + levels + "), " +
                        std::to_string(walk.vpls.size()) + " VPLs, " + std::to_string(walk.raysTraced) + " rays");
    if (walk.schedule.limit == ScheduleLimit::VplBudget)
        log.lines.push_back("walk: the VPL budget stopped the series at level " +
                            std::to_string(walk.schedule.pathsAtLevel.size()) + " of " +
                            std::to_string(walk.schedule.levelsWanted) + "; estimated " +
                            format(100.0 * walk.schedule.energyLeftOut, 3) + " % of the VPL energy left out");
    if (walk.schedule.limit == ScheduleLimit::MaxBounces)
        log.lines.push_back("walk: --max-bounces " + std::to_string(s.maxBounces) + " leaves out an estimated " +
                            format(100.0 * walk.schedule.energyLeftOut, 3) + " % of the VPL energy");
}

}  // namespace

// What every session starts from: the settings and scene checked, the scene's geometry, the camera.
Result<std::unique_ptr<RenderSession::Impl>> RenderSession::Impl::prepare(const VulkanContext& ctx, const Scene& scene,
                                                                          const RenderSettings& settings) {
    if (Status s = checkSettings(settings, ctx); !s) return s;
    if (Status s = validateScene(scene); !s) return s;
    auto impl = std::make_unique<Impl>();
    Impl& m = *impl;
    m.ctx = &ctx;
    m.settings = settings;
    m.scene = scene;
    m.geometry = std::make_unique<SceneGeometry>(m.scene);
    auto camera = cameraFor(*m.geometry, settings.camera);
    if (!camera) return camera.status();
    m.camera = *camera;
    return impl;
}

Result<std::unique_ptr<RenderSession>> RenderSession::Impl::begin(const VulkanContext& ctx, const Scene& scene,
                                                                  const RenderSettings& settings,
                                                                  const ProgressCallback& progress) {
    auto start = Clock::now();
    auto prepared = prepare(ctx, scene, settings);
    if (!prepared) return prepared.status();
    std::unique_ptr<Impl> impl = std::move(*prepared);
    Impl& m = *impl;
    LightSampler lights(*m.geometry);
    if (lights.empty())
        return Status::failure(scene.source + ": no light emits (every emitter has zero power or zero area)");

    // The walk.
    if (progress) progress("walk", 0.0);
    auto walkStart = Clock::now();
    auto rays = RayScene::build(*m.geometry);
    if (!rays) return Status::failure(scene.source + ": " + rays.message());
    PlacementResult placed = placeVpls(*m.geometry, **rays, lights, m.camera, settings);
    WalkResult walk = std::move(placed.walk);
    m.stats.walkSeconds = secondsSince(walkStart);
    m.stats.vplCount = walk.vpls.size();
    m.stats.pathCount = settings.paths;
    m.stats.levels = int(walk.schedule.pathsAtLevel.size());
    m.stats.energyLeftOut = walk.schedule.energyLeftOut;
    describeWalk(*m.geometry, lights, walk, settings, m.stats.log);
    for (std::string& line : placed.log) m.stats.log.lines.push_back(std::move(line));
    m.stats.log.lines.push_back("camera: " + m.camera.description);
    if (Status s = m.createPasses(walk.vpls); !s) return s;
    m.stats.totalSeconds = secondsSince(start);
    return std::make_unique<RenderSession>(std::move(impl));
}

Result<std::unique_ptr<RenderSession>> RenderSession::Impl::beginWithVpls(const VulkanContext& ctx, const Scene& scene,
                                                                          const RenderSettings& settings,
                                                                          const std::vector<Vpl>& vpls,
                                                                          std::shared_ptr<GpuScene> gpuScene,
                                                                          uint64_t jitterOffset) {
    auto start = Clock::now();
    auto prepared = prepare(ctx, scene, settings);
    if (!prepared) return prepared.status();
    std::unique_ptr<Impl> impl = std::move(*prepared);
    Impl& m = *impl;
    m.gpuScene = std::move(gpuScene);
    m.jitterOffset = jitterOffset;
    m.stats.vplCount = vpls.size();
    m.stats.log.lines.push_back("vpls: " + std::to_string(vpls.size()) + " given by the caller (no walk)");
    m.stats.log.lines.push_back("camera: " + m.camera.description);
    if (Status s = m.createPasses(vpls); !s) return s;
    m.stats.totalSeconds = secondsSince(start);
    return std::make_unique<RenderSession>(std::move(impl));
}

Status RenderSession::Impl::createPasses(const std::vector<Vpl>& vpls) {
    vplCount = vpls.size();
    batch = batchSizeFor(settings, *ctx, vpls.size());
    passes = std::max<uint32_t>(kMinPasses, uint32_t((vpls.size() + batch - 1) / batch));
    passStride = passStrideFor(batch, *ctx);
    // Passes run in van der Corput order (0, P/2, P/4, 3P/4, ...): the first k of them are spread
    // evenly over the passes, whose VPL counts and levels differ slightly, so a partial
    // accumulation stays an even sample of all VPLs.
    order.resize(passes);
    for (uint32_t p = 0; p < passes; ++p) order[p] = p;
    std::stable_sort(order.begin(), order.end(),
                     [](uint32_t a, uint32_t b) { return RadicalInverse(0, a) < RadicalInverse(0, b); });
    frame = shadowFrameFor(geometry->center(), geometry->radius());
    LightKinds kinds = lightKindsOf(vpls);
    const VkDeviceSize passBytes = VkDeviceSize(passStride) * sizeof(GpuVpl);

    if (!gpuScene) {  // beginWithVpls may share one
        auto gpu = GpuScene::upload(*ctx, *geometry);
        if (!gpu) return gpu.status();
        gpuScene = std::move(*gpu);
    }
    auto setup = VplSetupPass::create(*ctx, vpls, passes, passStride);
    if (!setup) return setup.status();
    vplSetup = std::move(*setup);
    auto cameras = GpuBuffer::create(*ctx, sizeof(CameraData) * std::min(passes, kMaxJitters),
                                     VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    if (!cameras) return cameras.status();
    cameraBuffer = std::move(*cameras);
    writeCameras();
    auto sp = ShadowPass::create(*ctx, settings.shadowResolution, batch,
                                 shadowSlotsPerRenderPass(gpuScene->draws().size()), vplSetup->records(), passBytes);
    if (!sp) return sp.status();
    shadow = std::move(*sp);
    // The glTF BRDF's G-buffer target and shading variant exist only when the scene (or
    // RenderSettings::brdf) asks for them.
    const bool gltfBrdf = usesGltfBrdf(*geometry, settings.brdf);
    auto gp = GBufferPass::create(*ctx, *gpuScene, settings.width, settings.height, cameraBuffer.handle(),
                                  cameraBuffer.size(), gltfBrdf);
    if (!gp) return gp.status();
    gbuffer = std::move(*gp);
    auto sh = ShadingPass::create(*ctx, settings.width, settings.height, *gbuffer, *shadow, vplSetup->records(),
                                  passBytes, kinds, cameraBuffer.handle(), cameraBuffer.size(),
                                  settings.interleave);
    if (!sh) return sh.status();
    shading = std::move(*sh);
    auto rs = ResolvePass::create(*ctx, shading->accumulation(), shading->emission(), *gbuffer, settings.interleave);
    if (!rs) return rs.status();
    resolve = std::move(*rs);

    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = ctx->commandPool();
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    IRAD_VK_TRY(vkAllocateCommandBuffers(ctx->device(), &alloc, &cmd));
    VkQueryPoolCreateInfo qpInfo{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qpInfo.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qpInfo.queryCount = 3 * kPassesPerSubmit;
    IRAD_VK_TRY(vkCreateQueryPool(ctx->device(), &qpInfo, nullptr, &queryPool));

    push.emissionWeight = 1.0f / float(passes);
    push.texelAngle = 2.0f / float(settings.shadowResolution);
    push.invFar = frame.invFar;
    push.nearPlane = frame.nearPlane;
    const bool geometryClamp = settings.clamp > 0 && settings.clampKind == ClampKind::GeometryTerm;
    const bool distanceClamp = settings.clamp > 0 && settings.clampKind == ClampKind::Distance;
    push.maxGeometryTerm = geometryClamp ? 1.0f / std::pow(settings.clamp * geometry->radius(), 2.0f) : 0.0f;
    push.minDistance2 = distanceClamp ? std::pow(settings.clamp * geometry->radius(), 2.0f) : 0.0f;
    push.mapRadius = geometry->radius();
    push.sceneCenter = glm::vec4(geometry->center(), 0);

    int faces = 0;
    for (const Vpl& v : vpls) faces += shadowFacesOf(v);
    stats.log.lines.push_back(
        "derived: shadow maps " + std::to_string(settings.shadowResolution) + "^2 per face, near " +
        format(frame.nearPlane) + ", far " + format(1.0f / frame.invFar) + " (from the scene radius), bias 1.5 texel " +
        "normal offset + 1 texel depth; clamp " +
        (geometryClamp   ? "G <= 1/(" + format(settings.clamp) + " R)^2"
         : distanceClamp ? "G = cos cos / max(d, " + format(settings.clamp) + " R)^2"
                         : std::string("off")));
    if (passes > kMaxPassesForAccuracy)
        stats.log.lines.push_back("warning: " + std::to_string(passes) + " passes sum into the float32 " +
                                  "accumulation (shadow-map memory or the device's layer limit keeps the batch at " +
                                  std::to_string(batch) + "): expect a relative rounding error of about " +
                                  format(double(passes) * 6e-9, 2) + "; a lower --shadow-res allows larger batches");
    else if (batch > settings.vplsPerBatch)
        stats.log.lines.push_back("derived: " + std::to_string(batch) + " VPLs a pass instead of --batch " +
                                  std::to_string(settings.vplsPerBatch) + ", so that the float32 accumulation " +
                                  "sums at most " + std::to_string(kMaxPassesForAccuracy) + " passes");
    stats.log.lines.push_back(
        std::string("built: ") + std::to_string(passes) + " passes of up to " + std::to_string(batch) + " VPLs, " +
        std::to_string(faces) + " shadow faces; shading for" + (kinds.surface ? " surface VPLs (5-face cubes)" : "") +
        (kinds.punctual ? " point/spot lights (6-face cubes)" : "") +
        (kinds.directional ? " directional lights (orthographic maps)" : "") + (vpls.empty() ? " emission only" : "") +
        (gltfBrdf ? "; glTF BRDF at the receivers (specular target and shading variant"
                  : "; diffuse receivers (no specular pipeline") +
        (settings.brdf == BrdfModel::Auto ? std::string(", from the materials)") : std::string(", --brdf ") + brdfModelName(settings.brdf) + ")") +
        "; " +
        (gpuScene->textured() ? "texture path (" + std::to_string(scene.images.size()) + " images)"
                              : std::string("no texture path (the scene has no textures)")));
    if (settings.interleave > 1) {
        const uint32_t t = settings.interleave, window = t + 1 + t % 2;
        stats.log.lines.push_back("built: interleaved sampling, " + std::to_string(t) + "x" + std::to_string(t) +
                                  " tiles: each pixel shades 1/" + std::to_string(t * t) + " of a pass's VPLs (x" +
                                  std::to_string(t * t) + "); the resolve filters the classes back over " +
                                  std::to_string(window) + "x" + std::to_string(window) +
                                  " windows, stopped at edges of geometry, albedo and emission");
    }
    return {};
}

RenderSession::Impl::~Impl() {
    if (queryPool) vkDestroyQueryPool(ctx->device(), queryPool, nullptr);
    if (cmd) vkFreeCommandBuffers(ctx->device(), ctx->commandPool(), 1, &cmd);
}

void RenderSession::Impl::writeCameras() {
    auto* out = static_cast<CameraData*>(cameraBuffer.mapped());
    uint32_t n = std::min(passes, kMaxJitters);
    for (uint32_t p = 0; p < n; ++p) {
        // Halton (2, 3) points: the passes sample the pixel area evenly, so edges converge to the
        // box-filtered pixel average (SPEC §1); pass 0 sits at the pixel centre.
        const uint64_t k = uint64_t(p) + 1 + jitterOffset;  // jitterOffset: 0 but for beginWithVpls
        glm::vec2 jitter(float(RadicalInverse(0, k)) - 0.5f, float(RadicalInverse(1, k)) - 0.5f);
        out[p].clipFromWorld = jitteredClipFromWorld(camera, settings.width, settings.height, jitter);
        out[p].position = glm::vec4(camera.position, 1);
    }
}

uint32_t RenderSession::Impl::vplsInPass(uint32_t pass) const {
    // VPL i is in pass i % passes.
    return pass < vplCount % passes ? uint32_t(vplCount / passes + 1) : uint32_t(vplCount / passes);
}

void RenderSession::Impl::recordPassRange(VkCommandBuffer target, uint32_t first, uint32_t n, bool timestamps) {
    if (!setupRecorded) {
        vplSetup->record(target, geometry->center(), geometry->radius());
        shadow->recordInitialLayout(target);
    }
    setupRecorded = true;
    if (first == 0) shading->recordClear(target);
    for (uint32_t b = 0; b < n; ++b) {
        uint32_t step = first + b, pass = order[step];
        uint32_t offset = uint32_t(VkDeviceSize(pass) * passStride * sizeof(GpuVpl));
        uint32_t vpls = vplsInPass(pass);
        if (timestamps) vkCmdWriteTimestamp(target, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queryPool, 3 * b);
        shadow->record(target, *gpuScene, offset, vpls, frame);
        if (timestamps) vkCmdWriteTimestamp(target, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queryPool, 3 * b + 1);
        gbuffer->record(target, *gpuScene, step % kMaxJitters);
        push.vplCount = vpls;
        push.classOffset = pass;
        shading->record(target, push, offset);
        if (timestamps) vkCmdWriteTimestamp(target, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queryPool, 3 * b + 2);
    }
}

Status RenderSession::Impl::renderPasses(uint32_t count, const ProgressCallback& progress) {
    const uint32_t end = std::min(passes, done + count);
    const double tick = ctx->properties().limits.timestampPeriod * 1e-9;
    auto start = Clock::now();
    while (done < end) {
        uint32_t n = std::min(kPassesPerSubmit, end - done);
        VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        IRAD_VK_TRY(vkResetCommandBuffer(cmd, 0));
        IRAD_VK_TRY(vkBeginCommandBuffer(cmd, &begin));
        vkCmdResetQueryPool(cmd, queryPool, 0, 3 * kPassesPerSubmit);
        recordPassRange(cmd, done, n, true);
        IRAD_VK_TRY(vkEndCommandBuffer(cmd));
        if (Status s = ctx->submitAndWait(cmd); !s) return s;
        std::vector<uint64_t> ts(3 * n);
        if (vkGetQueryPoolResults(ctx->device(), queryPool, 0, 3 * n, ts.size() * 8, ts.data(), 8,
                                  VK_QUERY_RESULT_64_BIT) == VK_SUCCESS) {
            for (uint32_t b = 0; b < n; ++b) {
                stats.shadowSeconds += double(ts[3 * b + 1] - ts[3 * b]) * tick;
                stats.shadingSeconds += double(ts[3 * b + 2] - ts[3 * b + 1]) * tick;
            }
        }
        done += n;
        if (progress) progress("render", double(done) / passes);
    }
    stats.totalSeconds += secondsSince(start);
    return checkValidation();
}

uint32_t RenderSession::Impl::recordPasses(VkCommandBuffer hostCmd, uint32_t count) {
    uint32_t n = std::min(count, passes - done);
    recordPassRange(hostCmd, done, n, false);
    done += n;
    return n;
}

Status RenderSession::Impl::checkValidation() const {
    if (ctx->validationErrors() > 0)
        return Status::failure("Vulkan validation reported " + std::to_string(ctx->validationErrors()) +
                               " error(s); first: " + ctx->firstValidationError());
    return {};
}

Result<Image> RenderSession::Impl::readback() {
    if (done == 0) return Status::failure("nothing rendered yet: call renderPasses first");
    auto start = Clock::now();
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    IRAD_VK_TRY(vkResetCommandBuffer(cmd, 0));
    IRAD_VK_TRY(vkBeginCommandBuffer(cmd, &begin));
    resolve->record(cmd, float(passes) / float(done), camera.position,
                    2.0f * std::tan(0.5f * camera.yfov) / float(settings.height));
    IRAD_VK_TRY(vkEndCommandBuffer(cmd));
    if (Status s = ctx->submitAndWait(cmd); !s) return s;
    Image image = resolve->image();
    stats.resolveSeconds += secondsSince(start);
    stats.totalSeconds += secondsSince(start);
    if (Status s = checkValidation(); !s) return s;
    if (uint32_t bad = resolve->nonFiniteCount())
        return Status::failure(scene.source + ": " + std::to_string(bad) +
                               " pixels came out non-finite (a numerical fault in the renderer; please report it)");
    return image;
}

Status RenderSession::Impl::restart(const Camera* newCamera) {
    if (newCamera) {
        Scene& s = scene;
        if (s.cameras.empty()) s.cameras.push_back(*newCamera);
        else s.cameras[std::min<size_t>(size_t(std::max(settings.camera, 0)), s.cameras.size() - 1)] = *newCamera;
        if (settings.camera < 0 || size_t(settings.camera) >= s.cameras.size()) settings.camera = 0;
        auto c = cameraFor(*geometry, settings.camera);
        if (!c) return c.status();
        camera = *c;
        writeCameras();
    }
    done = 0;
    return {};
}

RenderSession::RenderSession(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RenderSession::~RenderSession() = default;
uint32_t RenderSession::passCount() const { return impl_->passes; }
uint32_t RenderSession::passesDone() const { return impl_->done; }
uint64_t RenderSession::vplCount() const { return impl_->vplCount; }
const RenderStats& RenderSession::stats() const { return impl_->stats; }
Status RenderSession::renderPasses(uint32_t passes, const ProgressCallback& progress) {
    return impl_->renderPasses(passes, progress);
}
Result<Image> RenderSession::readback() { return impl_->readback(); }
uint32_t RenderSession::recordPasses(VkCommandBuffer commandBuffer, uint32_t passes) {
    return impl_->recordPasses(commandBuffer, passes);
}

GpuAccumulation RenderSession::accumulation() const {
    const GpuImage& image = impl_->shading->accumulation();
    GpuAccumulation a;
    a.image = image.handle();
    a.view = image.view();
    a.layout = VK_IMAGE_LAYOUT_GENERAL;
    a.format = image.desc().format;
    a.width = image.desc().width;
    a.height = image.desc().height;
    a.scale = impl_->done ? float(impl_->passes) / float(impl_->done) : 0.0f;
    return a;
}
Status RenderSession::restart(const Camera* camera) { return impl_->restart(camera); }

Status RenderSession::renderVpls(uint64_t vpls) {
    uint32_t n = 0;
    uint64_t sum = 0;
    while (impl_->done + n < impl_->passes && sum < vpls) sum += impl_->vplsInPass(impl_->order[impl_->done + n++]);
    return impl_->renderPasses(std::max<uint32_t>(n, 1), {});
}

}  // namespace irad
