// irad's own error estimate, without a reference: randomised quasi-Monte Carlo. K renders
// whose VPL sets come from independently scrambled low-discrepancy points (each one an
// unbiased estimate of the same image) are replicates; their per-pixel spread gives the
// standard error of their mean (Owen 1997, "Scrambled net variance for integrals of smooth
// functions"; L'Ecuyer & Lemieux 2002, "Recent advances in randomized quasi-Monte Carlo
// methods"), and from it the relRMSE_lit that the mean has against the converged image.
//
// What the replicates cannot see is what they share: the clamp's and the shadow maps' bias and
// the interleave filter's, which are the same in every replicate (docs/error-estimate.md).
#pragma once

#include <cstdint>
#include <vector>

#include "irad/image.h"
#include "irad/result.h"

namespace irad {

// Per-pixel running mean and sum of squared deviations of the replicates' RGBA (Welford's
// update, which never subtracts two large sums, computed in double and stored in float: two
// float images, so that an 8192^2 render's statistics take 2 GiB, not 4).
class ReplicateStatistics {
public:
    // Fails when the replicate's size differs from the first one's.
    Status add(const Image& replicate);
    uint32_t count() const { return count_; }
    // The mean of the replicates (A: the mean coverage).
    Image mean() const;
    // sqrt(s^2 / K) per colour channel, s^2 the unbiased sample variance over the K replicates:
    // the standard error of mean(). A = 1. All zero with fewer than 2 replicates.
    Image standardError() const;

private:
    uint32_t width_ = 0, height_ = 0, count_ = 0;
    std::vector<float> mean_, squaredDeviations_;
};

// The estimated relRMSE_lit of the replicates' mean: compare's relRMSE_lit with the mean in
// the reference's place and the standard error in place of |image - reference|
// (relRmseLitOfStandardError, irad/compare.h). Fails with fewer than 2 replicates.
Result<double> estimateRelRmseLit(const ReplicateStatistics& statistics);

// The per-pixel estimate on compare's error-image ramp: e = mean over RGB of
// standard error / (mean + 0.1 mean-bar), as `irad compare --error-image` colours |x - r|.
Image estimatedErrorImage(const ReplicateStatistics& statistics);

}  // namespace irad
