// Independently scrambled replicates of a render, one RenderSession each (irad/replicated_render.h).
#include "irad/replicated_render.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <new>

#include "irad/session.h"
#include "lights/vpl_schedule.h"
#include "sampling/point_set.h"
#include "session/render_session_impl.h"
#include "session/replicated_render_on.h"

namespace irad {
namespace {

// A plain render takes at least 16 jittered passes so that its edges are antialiased on their
// own; a replicate's jitters continue the previous replicates' (see addReplicate), so the
// replicates together reach that count after a few of them, and each replicate of few VPLs
// draws 4 G-buffers instead of 16.
constexpr uint32_t kReplicateMinPasses = 4;

}  // namespace

struct ReplicatedRender::Impl {
    const VulkanContext* ctx = nullptr;
    Scene scene;
    RenderSettings settings;
    ReplicateStatistics statistics;
    RenderStats stats;
    uint64_t jittersUsed = 0;  // Halton jitter points taken by the replicates so far
    double lastSeconds = 0;
    double meanAlbedo = 0;
    int levels = 0;  // the first replicate's
};

RenderSettings ReplicatedRender::replicateSettings(const RenderSettings& settings, uint32_t k) {
    RenderSettings s = settings;
    // A seed scrambles Halton's digits (random-digit scrambling) or seeds PCG32; Halton and
    // Hammersley themselves have nothing to randomise.
    if (s.sampler != SamplerKind::Random) s.sampler = SamplerKind::Scrambled;
    // hashCombine is a bijection in k: distinct replicates never share a seed.
    s.seed = hashCombine(splitMix64(settings.seed), k);
    return s;
}

ReplicatedRender::ReplicatedRender(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ReplicatedRender::~ReplicatedRender() = default;

Status ReplicatedRender::addReplicate(const ProgressCallback& progress) {
    Impl& m = *impl_;
    auto start = std::chrono::steady_clock::now();
    const RenderSettings s = replicateSettings(m.settings, m.statistics.count());
    std::unique_ptr<RenderSession::Impl> session;
    try {
        auto made = RenderSession::Impl::walkAndCreate(*m.ctx, m.scene, s, progress, nullptr, m.jittersUsed,
                                                       kReplicateMinPasses);
        if (!made) return made.status();
        session = std::move(*made);
    } catch (const std::bad_alloc&) {
        return Status::failure(ErrorCode::OutOfMemory, m.scene.source + ": not enough memory for " + std::to_string(s.paths) +
                               " paths (lower RenderSettings::paths or RenderSettings::maxVpls)");
    }
    if (Status st = session->renderPasses(session->passes, progress); !st) return st;
    auto image = session->readback();
    if (!image) return image.status();
    if (Status st = m.statistics.add(*image); !st) return st;
    m.jittersUsed += session->passes;
    const RenderStats& r = session->stats;
    if (m.statistics.count() == 1) {
        m.stats.log = r.log;
        m.meanAlbedo = std::min(session->geometry->meanAlbedo(), kMaxMeanAlbedo);
        m.levels = r.levels;
    }
    m.stats.walkSeconds += r.walkSeconds;
    m.stats.shadowSeconds += r.shadowSeconds;
    m.stats.shadingSeconds += r.shadingSeconds;
    m.stats.resolveSeconds += r.resolveSeconds;
    m.stats.totalSeconds += r.totalSeconds;
    m.stats.vplCount += r.vplCount;
    m.stats.pathCount += r.pathCount;
    m.stats.levels = std::max(m.stats.levels, r.levels);
    m.stats.energyLeftOut = r.energyLeftOut;
    m.lastSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return {};
}

uint32_t ReplicatedRender::replicates() const { return impl_->statistics.count(); }
double ReplicatedRender::meanAlbedo() const { return impl_->meanAlbedo; }

double ReplicatedRender::truncatedLightFraction() const {
    if (impl_->statistics.count() == 0) return 0;
    return std::pow(impl_->meanAlbedo, double(impl_->levels));
}

uint32_t ReplicatedRender::pathsForTruncation(double meanAlbedo, double fraction) {
    if (!(meanAlbedo > 0) || !(fraction > 0) || fraction >= 1) return 1;
    const double rho = std::min(meanAlbedo, kMaxMeanAlbedo);
    // L levels are made while floor(rho^j n) >= 1, j = 0 .. L - 1, i.e. n >= rho^-(L-1); the
    // fraction left out, rho^L, is at most `fraction` from L = ceil(log fraction / log rho).
    const double levels = std::ceil(std::log(fraction) / std::log(rho));
    const double paths = std::ceil(std::pow(rho, -(levels - 1)) * (1 + 1e-9));
    return uint32_t(std::min(paths, 1e8));
}
const ReplicateStatistics& ReplicatedRender::statistics() const { return impl_->statistics; }
double ReplicatedRender::lastReplicateSeconds() const { return impl_->lastSeconds; }
const RenderStats& ReplicatedRender::stats() const { return impl_->stats; }

Result<Image> ReplicatedRender::image() const {
    if (impl_->statistics.count() == 0) return Status::failure(ErrorCode::InvalidSettings, "no replicate rendered yet: call addReplicate first");
    return impl_->statistics.mean();
}

Result<double> ReplicatedRender::estimate() const { return estimateRelRmseLit(impl_->statistics); }

Result<std::unique_ptr<ReplicatedRender>> beginReplicatedOn(const VulkanContext& ctx, const Scene& scene,
                                                            const RenderSettings& settings) {
    auto impl = std::make_unique<ReplicatedRender::Impl>();
    impl->ctx = &ctx;
    impl->scene = scene;
    impl->settings = settings;
    return std::make_unique<ReplicatedRender>(std::move(impl));
}

}  // namespace irad
