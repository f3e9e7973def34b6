// A render made of independent replicates, each with its own error-free bookkeeping of what
// the others did not see: replicate k is a whole render (Keller's quasi-random walk of
// RenderSettings::paths paths and all its passes, through a RenderSession) whose points are
// scrambled with the k-th seed, so the replicates are independent, unbiased estimates of the
// same image (irad/estimate.h). Their mean is the image; their spread is its error estimate.
// A host adds replicates until the estimate or its time budget says stop (irad render does).
//
// Halton and Hammersley settings take scrambled Halton points for the replicates (the
// deterministic sets cannot be randomised by a seed); random stays random, with the k-th seed.
// Replicate k's passes take the sub-pixel jitters that follow the previous replicates' ones,
// so that the mean keeps converging at edges as replicates are added.
#pragma once

#include <cstdint>
#include <memory>

#include "irad/estimate.h"
#include "irad/renderer.h"

namespace irad {

class ReplicatedRender {
public:
    ~ReplicatedRender();
    ReplicatedRender(const ReplicatedRender&) = delete;
    ReplicatedRender& operator=(const ReplicatedRender&) = delete;

    // Renders one more replicate, whole, and adds it to the statistics.
    Status addReplicate(const ProgressCallback& progress = {});

    uint32_t replicates() const;
    const ReplicateStatistics& statistics() const;
    // The mean of the replicates so far (an error before the first).
    Result<Image> image() const;
    // estimateRelRmseLit of the replicates so far (an error before the second).
    Result<double> estimate() const;
    // Wall time of the last replicate, walk to readback.
    double lastReplicateSeconds() const;
    // Times and VPL and path counts summed over the replicates; the log is the first replicate's.
    const RenderStats& stats() const;
    // rho-bar of the scene, as the walk uses it (0 before the first replicate).
    double meanAlbedo() const;
    // Roughly the fraction of the light in the levels no replicate makes: Keller's schedule
    // stops at the last level with floor(rho-bar^j n) >= 1, so with L levels made the series
    // rho-bar^L, rho-bar^(L+1), ... is missing from every replicate, a bias that their spread
    // cannot show (0 before the first replicate).
    double truncatedLightFraction() const;
    // The fewest paths per replicate whose truncated fraction rho-bar^L is at most `fraction`.
    static uint32_t pathsForTruncation(double meanAlbedo, double fraction);
    // The settings replicate k renders with: the sampler made randomisable and the k-th seed.
    static RenderSettings replicateSettings(const RenderSettings& settings, uint32_t k);

    struct Impl;
    explicit ReplicatedRender(std::unique_ptr<Impl> impl);

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace irad
