#include "render_estimate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "irad/replicated_render.h"
#include "progress_bar.h"

namespace irad::cli {
namespace {

double secondsSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

EstimateReport reportOf(const ReplicatedRender& replicated, double relRmseLit, double seconds) {
    EstimateReport r;
    r.relRmseLit = relRmseLit;
    r.replicates = replicated.replicates();
    r.seconds = seconds;
    r.errorImage = estimatedErrorImage(replicated.statistics());
    return r;
}

// The share of the way to the target: the variance of a mean of K replicates falls like 1/K,
// so the replicates still needed are K ((E / target)^2 - 1).
double fractionTowardTarget(double estimate, double target) {
    if (!(estimate > 0)) return 1.0;
    return std::min(1.0, (target / estimate) * (target / estimate));
}

}  // namespace

Result<EstimateReport> estimateFixedRender(Renderer& renderer, const Scene& scene, const RenderOptions& opt) {
    auto start = std::chrono::steady_clock::now();
    RenderSettings s = opt.settings;
    const uint32_t k = opt.replicates;
    s.paths = (opt.settings.paths + k - 1) / k;
    auto replicated = renderer.beginReplicated(scene, s);
    if (!replicated) return replicated.status();
    ProgressBar bar;
    for (uint32_t i = 0; i < k; ++i) {
        if (Status st = (*replicated)->addReplicate(); !st) return st;
        bar.update("estimate", double(i + 1) / k);
    }
    bar.finish();
    auto e = (*replicated)->estimate();
    if (!e) return e.status();
    EstimateReport r = reportOf(**replicated, *e, secondsSince(start));
    r.pathsPerReplicate = s.paths;
    return r;
}

// The replicates' first: with the default replicate size, larger replicates when the levels the
// walk of n paths leaves out (a bias no replicate's spread shows) would hold more than a third of
// the target error.
Result<std::unique_ptr<ReplicatedRender>> beginReplicates(Renderer& renderer, const Scene& scene,
                                                          const RenderOptions& opt, RenderSettings& s) {
    s.paths = opt.replicatePaths;
    auto replicated = renderer.beginReplicated(scene, s);
    if (!replicated) return replicated.status();
    if (Status st = (*replicated)->addReplicate(); !st) return st;
    const double allowed = opt.targetError / 3;
    const double truncated = (*replicated)->truncatedLightFraction();
    if (opt.replicatePathsGiven || truncated <= allowed) return replicated;
    const uint32_t paths = ReplicatedRender::pathsForTruncation((*replicated)->meanAlbedo(), allowed);
    if (paths <= s.paths) return replicated;
    std::fprintf(stderr,
                 "progressive: replicates of %u paths leave out roughly %.2g of the light (rho-bar %.3g), more than a "
                 "third of --target-error %g; replicates of %u paths instead\n",
                 s.paths, truncated, (*replicated)->meanAlbedo(), opt.targetError, paths);
    s.paths = paths;
    replicated = renderer.beginReplicated(scene, s);
    if (!replicated) return replicated.status();
    if (Status st = (*replicated)->addReplicate(); !st) return st;
    return replicated;
}

Result<ProgressiveResult> renderProgressive(Renderer& renderer, const Scene& scene, const RenderOptions& opt) {
    auto start = std::chrono::steady_clock::now();
    RenderSettings s = opt.settings;
    auto replicated = beginReplicates(renderer, scene, opt, s);
    if (!replicated) return replicated.status();
    ReplicatedRender& r = **replicated;
    ProgressBar bar;
    ProgressiveResult result;
    double estimate = 0;
    char phase[96];
    for (bool first = true;; first = false) {
        if (!first)
            if (Status st = r.addReplicate(); !st) return st;
        const double elapsed = secondsSince(start);
        if (r.replicates() >= 2) {
            auto e = r.estimate();
            if (!e) return e.status();
            estimate = *e;
        }
        if (r.replicates() >= kMinReplicates && estimate <= opt.targetError) {
            result.reason = StopReason::TargetError;
            break;
        }
        // Stop before a replicate that would end past the budget, judged by the last one's time.
        if (elapsed + r.lastReplicateSeconds() > opt.timeBudget && r.replicates() >= 2) {
            result.reason = StopReason::TimeBudget;
            break;
        }
        std::snprintf(phase, sizeof phase, "replicate %u, estimate %.3g", r.replicates(), estimate);
        const double toward = r.replicates() >= 2 ? fractionTowardTarget(estimate, opt.targetError) : 0.0;
        bar.update(phase, std::max(toward, elapsed / opt.timeBudget));
    }
    bar.finish();
    auto image = r.image();
    if (!image) return image.status();
    result.image = std::move(*image);
    result.stats = r.stats();
    result.estimate = reportOf(r, estimate, secondsSince(start));
    result.estimate.pathsPerReplicate = s.paths;
    return result;
}

std::string describeStop(const ProgressiveResult& result, const RenderOptions& opt) {
    char buf[512];
    const EstimateReport& e = result.estimate;
    const char* why = result.reason == StopReason::TargetError ? "reached the target error" : "stopped by the time budget";
    std::snprintf(buf, sizeof buf,
                  "progressive: %s (--target-error %g, --time %g s): estimate relRMSE_lit %.4g after %u replicates "
                  "of %u paths (%llu paths, %llu VPLs) in %.2f s",
                  why, opt.targetError, opt.timeBudget, e.relRmseLit, e.replicates, e.pathsPerReplicate,
                  static_cast<unsigned long long>(result.stats.pathCount),
                  static_cast<unsigned long long>(result.stats.vplCount), e.seconds);
    std::string line = buf;
    // Below the fewest replicates the target may stop at, the estimate's own spread is large:
    // a chi-square of K - 1 degrees of freedom where one splotch dominates.
    if (e.replicates < kMinReplicates)
        line += "; with only " + std::to_string(e.replicates) + " replicates the estimate itself is uncertain by about " +
                std::to_string(int(100.0 / std::sqrt(2.0 * (e.replicates - 1)) + 0.5)) +
                " % (raise --time or lower the cost of a replicate)";
    return line;
}

ExrNumbers estimateNumbers(const EstimateReport& estimate) {
    return {{"irad_estimate.relRMSE_lit", estimate.relRmseLit},
            {"irad_estimate.replicates", double(estimate.replicates)},
            {"irad_estimate.pathsPerReplicate", double(estimate.pathsPerReplicate)}};
}

}  // namespace irad::cli
