// The pipeline end to end: scene -> walk (Embree, CPU) -> VPLs -> per-light data (compute) ->
// per pass: cube shadow maps, G-buffer through a jittered pixel centre, additive shading into
// RGBA32F -> compute resolve.
#include "irad/session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "lights/shadow_frame.h"
#include "render/clamp_range.h"
#include "render/gbuffer_pass.h"
#include "render/gpu_types.h"
#include "render/resolve_pass.h"
#include "render/shading_pass.h"
#include "render/shadow_pass.h"
#include "render/vpl_setup_pass.h"
#include "sampling/point_set.h"
#include "scene/brdf_model.h"
#include "scene/camera_setup.h"
#include "scene/environment_background.h"
#include "session/render_session_impl.h"
#include "walk/quasi_random_walk.h"
#include "walk/vpl_placement.h"

namespace irad {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Distinct sub-pixel jitters; passes beyond it reuse them cyclically.
constexpr uint32_t kMaxJitters = 4096;

// GPU ticks from one timestamp to a later one. A pass with no VPLs records no work between
// its top-of-pipe and bottom-of-pipe timestamps, and lavapipe may then write the second before
// the first: unsigned subtraction would turn that into 2^64 ticks (1.8e10 s).
uint64_t ticksBetween(uint64_t from, uint64_t to) { return to > from ? to - from : 0; }

std::string format(double v, int precision = 4) {
    std::ostringstream s;
    s.precision(precision);
    s << v;
    return s.str();
}

// Messages name the RenderSettings member; a front end translates them to its own options.
Status checkSettings(const RenderSettings& s, const VulkanContext& ctx) {
    uint32_t maxDim = ctx.properties().limits.maxImageDimension2D;
    if (s.width < 1 || s.width > maxDim)
        return Status::failure(ErrorCode::InvalidSettings, "RenderSettings::width " + std::to_string(s.width) + " is outside 1.." +
                               std::to_string(maxDim));
    if (s.height < 1 || s.height > maxDim)
        return Status::failure(ErrorCode::InvalidSettings, "RenderSettings::height " + std::to_string(s.height) + " is outside 1.." +
                               std::to_string(maxDim));
    if (s.paths < 1) return Status::failure(ErrorCode::InvalidSettings, "RenderSettings::paths must be at least 1");
    uint32_t maxCube = ctx.properties().limits.maxImageDimensionCube;
    if (s.shadowResolution < 4 || s.shadowResolution > maxCube)
        return Status::failure(ErrorCode::InvalidSettings, "RenderSettings::shadowResolution " + std::to_string(s.shadowResolution) +
                               " is outside 4.." + std::to_string(maxCube));
    if (Status c = checkClamp(s.clamp); !c) return c;
    if (s.vplsPerBatch < 1) return Status::failure(ErrorCode::InvalidSettings, "RenderSettings::vplsPerBatch must be at least 1");
    if (s.interleave < 1 || s.interleave > 4)
        return Status::failure(ErrorCode::InvalidSettings, "RenderSettings::interleave " + std::to_string(s.interleave) + " is outside 1..4");
    return {};
}

// FNV-1a over every field of every VPL, in walk order: equal only for the same walk.
uint64_t hashVpls(const std::vector<Vpl>& vpls) {
    uint64_t h = 0xcbf29ce484222325ULL;
    auto mix = [&h](const void* data, size_t size) {
        const auto* b = static_cast<const unsigned char*>(data);
        for (size_t i = 0; i < size; ++i) h = (h ^ b[i]) * 0x100000001b3ULL;
    };
    for (const Vpl& v : vpls) {
        const float f[11] = {v.position.x, v.position.y, v.position.z, v.normal.x, v.normal.y, v.normal.z,
                             v.power.x,    v.power.y,    v.power.z,    v.cosInner, v.cosOuter};
        const uint32_t u[3] = {uint32_t(v.kind), v.level, v.doubleSided ? 1u : 0u};
        mix(f, sizeof f);
        mix(u, sizeof u);
    }
    const uint64_t n = vpls.size();
    mix(&n, sizeof n);
    return h;
}

// The clamp as the shader applies it, read back from the push constants, so that the log
// describes what is in effect even where float range has changed the setting.
std::string clampInEffect(const ShadingPush& push, float radius, float asked) {
    if (push.maxGeometryTerm > 0)
        return "G <= 1/(" + format(1.0 / (std::sqrt(double(push.maxGeometryTerm)) * radius)) + " R)^2";
    if (push.minDistance2 > 0)
        return "G = cos cos / max(d, " + format(std::sqrt(double(push.minDistance2)) / radius) + " R)^2";
    if (asked > 0)
        return "off (RenderSettings::clamp " + format(asked) + " is beyond float range at scene radius " +
               format(radius) + ")";
    return "off";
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
// 4096 keeps the error under the 1e-4 of the scale-invariance tests; the batch grows past --batch to get there.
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
// so that there are at least minPasses passes.
uint32_t batchSizeFor(const RenderSettings& s, const VulkanContext& ctx, size_t vplCount, uint32_t minPasses) {
    uint64_t byMemory = std::max<uint64_t>(1, (512ull << 20) / shadowSlotBytes(s.shadowResolution, s.shadowNormals));
    // A batch's cube array, and a framebuffer over as many of its cubes as one render pass holds.
    const VkPhysicalDeviceLimits& limits = ctx.properties().limits;
    uint64_t byLayers = std::max<uint32_t>(1, std::min(limits.maxImageArrayLayers, limits.maxFramebufferLayers) / 6);
    uint64_t byUniforms = std::max<uint64_t>(1, limits.maxUniformBufferRange / sizeof(GpuVpl));
    while (byUniforms > 1 &&
           VkDeviceSize(passStrideFor(uint32_t(byUniforms), ctx)) * sizeof(GpuVpl) > limits.maxUniformBufferRange)
        --byUniforms;
    uint64_t byPasses = std::max<uint64_t>(1, (vplCount + minPasses - 1) / minPasses);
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
    if (const EnvironmentLight* env = geometry.environment())
        log.lines.push_back("environment: " + scene.environment.source + ", " + std::to_string(scene.environment.width) +
                            " x " + std::to_string(scene.environment.height) + ", strength " +
                            format(scene.environment.strength) + ", " +
                            (env->uniform() ? "uniform (no importance table)" : "importance-sampled by luminance x sin(theta)") +
                            "; " + format(100.0 * lights.environmentShare()) + " % of the paths by power");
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
        log.lines.push_back("walk: RenderSettings::maxBounces " + std::to_string(s.maxBounces) + " leaves out an estimated " +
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
    auto impl = walkAndCreate(ctx, scene, settings, progress, nullptr);
    if (!impl) return impl.status();
    return std::make_unique<RenderSession>(std::move(*impl));
}

Result<std::unique_ptr<RenderSession::Impl>> RenderSession::Impl::walkAndCreate(const VulkanContext& ctx,
                                                                                const Scene& scene,
                                                                                const RenderSettings& settings,
                                                                                const ProgressCallback& progress,
                                                                                const Shard* shard,
                                                                                uint64_t jitterOffset,
                                                                                uint32_t minPasses) {
    auto start = Clock::now();
    auto prepared = prepare(ctx, scene, settings);
    if (!prepared) return prepared.status();
    std::unique_ptr<Impl> impl = std::move(*prepared);
    Impl& m = *impl;
    LightSampler lights(*m.geometry);
    if (lights.empty())
        return Status::failure(ErrorCode::InvalidScene, scene.source + ": no light emits (every emitter has zero power or zero area)");

    // The walk.
    if (progress) progress("walk", 0.0);
    auto walkStart = Clock::now();
    auto rays = RayScene::build(*m.geometry);
    if (!rays) return Status::failure(ErrorCode::InvalidSettings, scene.source + ": " + rays.message());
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
    m.jitterOffset = jitterOffset;
    m.minPasses = minPasses;
    if (Status s = m.createPasses(walk.vpls, shard); !s) return s;
    if (shard) m.stats.vplCount = m.vplCount;
    m.stats.totalSeconds = secondsSince(start);
    return impl;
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

uint32_t RenderSession::Impl::passCountFor(const VulkanContext& ctx, const RenderSettings& settings, uint64_t vpls,
                                           uint32_t minPasses) {
    const uint32_t b = std::max<uint32_t>(1, batchSizeFor(settings, ctx, size_t(vpls), minPasses));
    return std::max<uint32_t>(minPasses, uint32_t((vpls + b - 1) / b));
}

Status RenderSession::Impl::createPasses(const std::vector<Vpl>& allVpls, const Shard* shardOfRender) {
    if (shardOfRender) {
        if (shardOfRender->count < 1 || shardOfRender->index >= shardOfRender->count)
            return Status::failure(ErrorCode::InvalidSettings, "shard " + std::to_string(shardOfRender->index) + "/" +
                                   std::to_string(shardOfRender->count) + " does not exist");
        shard = *shardOfRender;
        vplSetHash = hashVpls(allVpls);
    }
    totalVplCount = allVpls.size();
    // The whole render's passes, batch and order decide everything below; a shard takes a slice.
    batch = batchSizeFor(settings, *ctx, allVpls.size(), minPasses);
    totalPasses = passCountFor(*ctx, settings, allVpls.size(), minPasses);
    passStride = passStrideFor(batch, *ctx);
    // Passes run in van der Corput order (0, P/2, P/4, 3P/4, ...): the first k of them are spread
    // evenly over the passes, whose VPL counts and levels differ slightly, so a partial
    // accumulation stays an even sample of all VPLs.
    std::vector<uint32_t> renderOrder(totalPasses);
    for (uint32_t p = 0; p < totalPasses; ++p) renderOrder[p] = p;
    std::stable_sort(renderOrder.begin(), renderOrder.end(),
                     [](uint32_t a, uint32_t b) { return RadicalInverse(0, a) < RadicalInverse(0, b); });
    firstPass = uint32_t(uint64_t(totalPasses) * shard.index / shard.count);
    const uint32_t endPass = uint32_t(uint64_t(totalPasses) * (shard.index + 1) / shard.count);
    passes = endPass - firstPass;
    // The shard's passes in the whole render's order, each with the jitter of its step there.
    order.clear();
    cameraOf.clear();
    for (uint32_t step = 0; step < totalPasses; ++step)
        if (renderOrder[step] >= firstPass && renderOrder[step] < endPass) {
            order.push_back(renderOrder[step] - firstPass);
            cameraOf.push_back(step % kMaxJitters);
        }
    rendersLastPass = renderOrder.back() >= firstPass && renderOrder.back() < endPass;
    // VPL i is in pass i % P, slot i / P. The shard's list puts the VPL of its pass q, slot s at
    // q + s * passes, where the upload (VPL j in pass j % passes, slot j / passes) finds it in
    // the same slot: the pass's interleaving classes stay the whole render's. The list is dense,
    // since the passes holding one VPL more than the others are the first V mod P.
    std::vector<Vpl> sliced;
    if (shard.count > 1) {
        for (uint64_t s = 0;; ++s) {
            const size_t before = sliced.size();
            for (uint32_t q = 0; q < passes; ++q) {
                const uint64_t i = uint64_t(firstPass + q) + s * totalPasses;
                if (i < allVpls.size()) sliced.push_back(allVpls[i]);
            }
            if (sliced.size() == before) break;
        }
    }
    const std::vector<Vpl>& vpls = shard.count > 1 ? sliced : allVpls;
    vplCount = vpls.size();
    this->vpls = vpls;
    if (shardOfRender) {
        stats.log.lines.push_back("shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) +
                                  ": passes [" + std::to_string(firstPass) + ", " + std::to_string(endPass) +
                                  ") of " + std::to_string(totalPasses) + ", " + std::to_string(vplCount) + " of " +
                                  std::to_string(totalVplCount) + " VPLs");
        if (passes == 0) {
            stats.log.lines.push_back("warning: this render has " + std::to_string(totalPasses) +
                                      " passes, the unit a shard takes, so with " + std::to_string(shard.count) +
                                      " shards some have none: this part is empty (zero); at most " +
                                      std::to_string(totalPasses) + " shards do work");
            return {};  // nothing to draw: no GPU resources (renderPart writes the zero part)
        }
    }
    frame = shadowFrameFor(geometry->center(), geometry->radius());
    LightKinds kinds = lightKindsOf(allVpls);
    const VkDeviceSize passBytes = VkDeviceSize(passStride) * sizeof(GpuVpl);

    if (!gpuScene) {  // beginWithVpls may share one
        auto gpu = GpuScene::upload(*ctx, *geometry, settings.shadowLevelsOfDetail);
        if (!gpu) return gpu.status();
        gpuScene = std::move(*gpu);
    }
    auto setup = VplSetupPass::create(*ctx, vpls, passes, passStride, frame);
    if (!setup) return setup.status();
    vplSetup = std::move(*setup);
    auto cameras = GpuBuffer::create(*ctx, sizeof(CameraData) * std::min(totalPasses, kMaxJitters),
                                     VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    if (!cameras) return cameras.status();
    cameraBuffer = std::move(*cameras);
    writeCameras();
    auto sp = ShadowPass::create(*ctx, settings.shadowResolution, batch,
                                 shadowSlotsPerRenderPass(gpuScene->draws().size()), vplSetup->records(), passBytes,
                                 settings.shadowNormals);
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

    auto allocated = ctx->allocateCommandBuffer();
    if (!allocated) return allocated.status();
    cmd = *allocated;
    VkQueryPoolCreateInfo qpInfo{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qpInfo.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qpInfo.queryCount = 3 * kPassesPerSubmit;
    IRAD_VK_TRY(vkCreateQueryPool(ctx->device(), &qpInfo, nullptr, &queryPool));

    push.emissionWeight = 1.0f / float(totalPasses);
    push.invFar = frame.invFar;
    push.nearPlane = frame.nearPlane;
    const bool geometryClamp = settings.clamp > 0 && settings.clampKind == ClampKind::GeometryTerm;
    const bool distanceClamp = settings.clamp > 0 && settings.clampKind == ClampKind::Distance;
    // In double: (C R)^2 leaves float range long before its inverse does.
    const double minDistance = double(settings.clamp) * double(geometry->radius());
    push.maxGeometryTerm = geometryClamp ? float(1.0 / (minDistance * minDistance)) : 0.0f;
    push.minDistance2 = distanceClamp ? float(minDistance * minDistance) : 0.0f;
    if (!std::isfinite(push.minDistance2)) push.minDistance2 = 0;  // beyond float range: off, and the log says so
    push.mapRadius = geometry->radius();
    push.sceneCenter = glm::vec4(geometry->center(), 0);

    int faces = 0;
    for (const Vpl& v : vpls) faces += shadowFacesOf(v);
    stats.log.lines.push_back(
        "derived: shadow maps " + std::to_string(settings.shadowResolution) + "^2 per face, near " +
        format(frame.nearPlane) + ", far " + format(1.0f / frame.invFar) + " (from the scene radius); receivers raised 1 " +
        "texel along their normal against the blend of the 4 texels around them, no depth slack; clamp " + clampInEffect(push, geometry->radius(), settings.clamp));
    if (passes > kMaxPassesForAccuracy)
        stats.log.lines.push_back("warning: " + std::to_string(passes) + " passes sum into the float32 " +
                                  "accumulation (shadow-map memory or the device's layer limit keeps the batch at " +
                                  std::to_string(batch) + "): expect a relative rounding error of about " +
                                  format(double(passes) * 6e-9, 2) + "; a lower RenderSettings::shadowResolution allows larger batches");
    else if (batch > settings.vplsPerBatch)
        stats.log.lines.push_back("derived: " + std::to_string(batch) + " VPLs a pass instead of RenderSettings::vplsPerBatch " +
                                  std::to_string(settings.vplsPerBatch) + ", so that the float32 accumulation " +
                                  "sums at most " + std::to_string(kMaxPassesForAccuracy) + " passes");
    stats.log.lines.push_back(
        std::string("built: ") + std::to_string(passes) + " passes of up to " + std::to_string(batch) + " VPLs, " +
        std::to_string(faces) + " shadow faces; shading for" + (kinds.surface ? " surface VPLs (5-face cubes)" : "") +
        (kinds.punctual ? " point/spot lights (6-face cubes)" : "") +
        (kinds.directional ? " directional lights (orthographic maps)" : "") + (vpls.empty() ? " emission only" : "") +
        (gltfBrdf ? "; glTF BRDF at the receivers (specular target and shading variant"
                  : "; diffuse receivers (no specular pipeline") +
        (settings.brdf == BrdfModel::Auto ? std::string(", from the materials)") : std::string(", RenderSettings::brdf ") + brdfModelName(settings.brdf) + ")") +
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
    uint32_t n = std::min(totalPasses, kMaxJitters);
    for (uint32_t p = 0; p < n; ++p) {
        out[p].clipFromWorld = jitteredClipFromWorld(camera, settings.width, settings.height, jitterOfStep(p));
        out[p].position = glm::vec4(viewerPosition(camera, geometry->radius()), 1);
    }
}

glm::vec2 RenderSession::Impl::jitterOfStep(uint32_t step) const {
    // Halton (2, 3) points: the passes sample the pixel area evenly, so edges converge to the
    // box-filtered pixel average (conventions.md §1); pass 0 sits at the pixel centre.
    const uint64_t k = uint64_t(step % kMaxJitters) + 1 + jitterOffset;  // jitterOffset: 0 but for beginWithVpls and replicates
    return glm::vec2(float(RadicalInverse(0, k)) - 0.5f, float(RadicalInverse(1, k)) - 0.5f);
}

uint32_t RenderSession::Impl::vplsInPass(uint32_t pass) const {
    // VPL i is in pass i % passes.
    return pass < vplCount % passes ? uint32_t(vplCount / passes + 1) : uint32_t(vplCount / passes);
}

std::vector<ShadowView> RenderSession::Impl::shadowViewsOfPass(uint32_t pass) const {
    std::vector<ShadowView> views(vplsInPass(pass));
    for (size_t s = 0; s < views.size(); ++s)  // VPL i is in pass i % passes, slot i / passes
        views[s] = shadowViewOf(vpls[pass + s * passes], settings.shadowResolution, frame.sceneRadius);
    return views;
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
        ShadowWork work;
        shadow->record(target, *gpuScene, offset, vpls, frame, shadowViewsOfPass(pass), work);
        stats.shadowTriangles += work.triangles;
        stats.shadowTrianglesMaxVpl = std::max(stats.shadowTrianglesMaxVpl, work.maxTrianglesPerVpl);
        stats.shadowDraws += work.draws;
        if (timestamps) vkCmdWriteTimestamp(target, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queryPool, 3 * b + 1);
        gbuffer->record(target, *gpuScene, cameraOf[step]);
        push.vplCount = vpls;
        push.classOffset = firstPass + pass;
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
        if (Status s = ctx->recordAndSubmit(cmd,
                                            [&](VkCommandBuffer c) {
                                                vkCmdResetQueryPool(c, queryPool, 0, 3 * kPassesPerSubmit);
                                                recordPassRange(c, done, n, true);
                                            });
            !s)
            return s;
        std::vector<uint64_t> ts(3 * n);
        if (vkGetQueryPoolResults(ctx->device(), queryPool, 0, 3 * n, ts.size() * 8, ts.data(), 8,
                                  VK_QUERY_RESULT_64_BIT) == VK_SUCCESS) {
            for (uint32_t b = 0; b < n; ++b) {
                stats.shadowSeconds += double(ticksBetween(ts[3 * b], ts[3 * b + 1])) * tick;
                stats.shadingSeconds += double(ticksBetween(ts[3 * b + 1], ts[3 * b + 2])) * tick;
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
        return Status::failure(ErrorCode::Vulkan, "Vulkan validation reported " + std::to_string(ctx->validationErrors()) +
                               " error(s); first: " + ctx->firstValidationError());
    return {};
}

Result<Image> RenderSession::Impl::readback() {
    if (done == 0) return Status::failure(ErrorCode::InvalidSettings, "nothing rendered yet: call renderPasses first");
    auto start = Clock::now();
    if (Status s = ctx->recordAndSubmit(cmd,
                                        [&](VkCommandBuffer c) {
                                            resolve->record(c, float(passes) / float(done),
                                                            viewerPosition(camera, geometry->radius()),
                                                            pixelFootprintPerDistance(camera, settings.height,
                                                                                      geometry->radius()));
                                        });
        !s)
        return s;
    Image image = resolve->image();
    stats.resolveSeconds += secondsSince(start);
    stats.totalSeconds += secondsSince(start);
    if (Status s = checkValidation(); !s) return s;
    if (uint32_t bad = resolve->nonFiniteCount())
        return Status::failure(ErrorCode::InvalidSettings, scene.source + ": " + std::to_string(bad) +
                               " pixels came out non-finite (a numerical fault in the renderer; please report it)");
    if (const EnvironmentLight* env = geometry->environment()) {
        std::vector<glm::vec2> jitters;
        for (uint32_t step = 0; step < std::min(done, kMaxJitters); ++step) jitters.push_back(jitterOfStep(cameraOf[step]));
        addEnvironmentBackground(image, *env, camera, jitters);
    }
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
