// irad render's error estimate and its progressive mode (irad/replicated_render.h): a fixed-N
// render is estimated by scrambled replicates rendered after it; without --paths the render is
// the mean of replicates, added until the estimate reaches --target-error or --time runs out.
#pragma once

#include <string>

#include "cli_args.h"
#include "irad/estimate.h"
#include "irad/image.h"
#include "irad/renderer.h"
#include "irad/scene.h"

namespace irad::cli {

struct EstimateReport {
    double relRmseLit = 0;
    uint32_t replicates = 0;
    uint32_t pathsPerReplicate = 0;
    double seconds = 0;  // the replicates' wall time
    Image errorImage;    // the per-pixel estimate on compare's ramp (--error-image)
};

// The estimate of the fixed-N render opt.settings describes: K = opt.replicates replicates of
// ceil(N / K) paths each, whose mean is an N-path estimate of the same image; their spread is
// its error. The image itself is left as it was rendered.
Result<EstimateReport> estimateFixedRender(Renderer& renderer, const Scene& scene, const RenderOptions& opt);

// The fewest replicates a progressive render stops at: the estimated error's own relative
// spread is about 1 / sqrt(2 (K - 1)) where one splotch dominates every pixel's error (the
// replicates' variance is then one chi-square of K - 1 degrees of freedom), 0.27 at K = 8,
// small enough that stopping at the first estimate under the target rarely stops on luck.
constexpr uint32_t kMinReplicates = 8;

// Why a progressive render stopped.
enum class StopReason { TargetError, TimeBudget };

struct ProgressiveResult {
    Image image;
    RenderStats stats;
    EstimateReport estimate;
    StopReason reason = StopReason::TimeBudget;
};

// Replicates of opt.replicatePaths paths, at least kMinReplicates of them, until the estimate is
// at most opt.targetError or the next replicate would end past opt.timeBudget seconds.
Result<ProgressiveResult> renderProgressive(Renderer& renderer, const Scene& scene, const RenderOptions& opt);

// "progressive: reached the target error (...): ..." or "... stopped by the time budget (...): ...", one line.
std::string describeStop(const ProgressiveResult& result, const RenderOptions& opt);

// The header numbers irad render stores with the image.
ExrNumbers estimateNumbers(const EstimateReport& estimate);

}  // namespace irad::cli
