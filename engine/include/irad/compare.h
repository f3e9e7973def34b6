// Error of an image against a reference, as conventions.md §3 defines the figures.
#pragma once

#include <array>
#include <cstdint>

#include "irad/image.h"
#include "irad/result.h"

namespace irad {

struct ErrorMetrics {
    double relRmse = 0;     // sqrt(mean (x - r)^2) / mean(r), all pixels and channels
    double relRmseLit = 0;  // the same over pixels whose reference max channel <= 4 * p95
    double relMse = 0;      // mean (x - r)^2 / (r^2 + (0.1 rbar)^2)
    std::array<double, 3> meanRatio{};     // x-bar / r-bar per channel, whole image
    std::array<double, 3> meanRatioLit{};  // the same over the relRMSE_lit pixels
    double litFraction = 0;  // fraction of pixels in the lit set
    double maxAbsError = 0;  // largest |x - r| over channels
    uint32_t maxX = 0, maxY = 0;
};

// Fails when sizes differ, either image holds a NaN or infinite RGB value, or the reference
// has no energy (mean <= 0). The 95th percentile is the nearest-rank one over the per-pixel
// largest reference channel. Where the lit set or a channel has no reference energy,
// relRmseLit is 0 if the error there is 0 and +infinity otherwise, and a mean ratio is 1 if
// the image's mean is 0 too and +-infinity otherwise.
Result<ErrorMetrics> compareImages(const Image& image, const Image& reference);

// The shadow maps' error: a render against its visibility oracle (irad/visibility_oracle.h).
// As compareImages, but the lit set also leaves out the pixels next to a directly seen
// emitter: where an emitter's edge crosses a pixel, the rasteriser's sub-pixel snapping (1/256
// pixel on lavapipe) and the oracle's exact rays can see it in a different number of passes,
// a difference that has nothing to do with visibility.
Result<ErrorMetrics> compareVisibility(const Image& image, const Image& oracle);

// The relRMSE_lit an estimate has when `standardError` is its per-pixel, per-channel RMS error
// and `mean` stands in for the reference: the lit set and the denominator are compareImages'
// taken from `mean`, and each pixel's squared error is standardError^2 (irad/estimate.h).
// Fails as compareImages does, except that a black mean is allowed (0 with no spread, else
// +infinity).
Result<double> relRmseLitOfStandardError(const Image& mean, const Image& standardError);

// False-colour map of e = mean over RGB of |x - r| / (r + 0.1 rbar) per pixel, A = 1, for
// writePng: black (e = 0) -> blue -> green -> yellow -> white (e >= 1, and NaN), brightness
// rising with e. Empty when the images cannot be compared (sizes differ, no reference energy).
Image errorImage(const Image& image, const Image& reference);

}  // namespace irad
