// Per-pixel statistics of independent replicates, and the error estimate they give
// (irad/estimate.h).
#include <cmath>
#include <string>

#include "irad/compare.h"
#include "irad/estimate.h"

namespace irad {

Status ReplicateStatistics::add(const Image& replicate) {
    const size_t values = size_t(replicate.width) * replicate.height * 4;
    if (replicate.rgba.size() != values || values == 0)
        return Status::failure(ErrorCode::InvalidSettings, "replicate statistics: the replicate's pixel storage does not match its size");
    if (count_ == 0) {
        width_ = replicate.width;
        height_ = replicate.height;
        mean_.assign(values, 0.0f);
        squaredDeviations_.assign(values, 0.0f);
    } else if (replicate.width != width_ || replicate.height != height_) {
        return Status::failure(ErrorCode::InvalidSettings, "replicate statistics: a replicate of " + std::to_string(replicate.width) + "x" +
                               std::to_string(replicate.height) + " among replicates of " + std::to_string(width_) +
                               "x" + std::to_string(height_));
    }
    ++count_;
    // Welford: the mean moves by delta / K, and the squared deviations grow by delta times the
    // deviation from the new mean, which keeps them non-negative and exact to rounding.
    const double inverseCount = 1.0 / double(count_);
    for (size_t i = 0; i < values; ++i) {
        const double x = replicate.rgba[i];
        const double delta = x - double(mean_[i]);
        const double mean = double(mean_[i]) + delta * inverseCount;
        mean_[i] = float(mean);
        squaredDeviations_[i] = float(double(squaredDeviations_[i]) + delta * (x - mean));
    }
    return {};
}

Image ReplicateStatistics::mean() const {
    Image image(width_, height_);
    image.rgba = mean_;
    return image;
}

Image ReplicateStatistics::standardError() const {
    Image image(width_, height_);
    if (count_ < 2) return image;
    // s^2 / K = sum of squared deviations / ((K - 1) K).
    const double scale = 1.0 / (double(count_ - 1) * double(count_));
    for (size_t p = 0; p < mean_.size() / 4; ++p) {
        for (int c = 0; c < 3; ++c)
            image.rgba[p * 4 + c] = float(std::sqrt(double(squaredDeviations_[p * 4 + c]) * scale));
        image.rgba[p * 4 + 3] = 1.0f;
    }
    return image;
}

Result<double> estimateRelRmseLit(const ReplicateStatistics& statistics) {
    if (statistics.count() < 2)
        return Status::failure(ErrorCode::InvalidSettings, "an error estimate needs at least 2 replicates, got " +
                               std::to_string(statistics.count()));
    return relRmseLitOfStandardError(statistics.mean(), statistics.standardError());
}

Image estimatedErrorImage(const ReplicateStatistics& statistics) {
    const Image mean = statistics.mean(), error = statistics.standardError();
    // errorImage colours |x - r| / (r + 0.1 r-bar): with x = mean + standard error it colours
    // exactly the standard error on the same ramp as irad compare's error image.
    Image shifted = mean;
    for (size_t i = 0; i < shifted.rgba.size(); ++i)
        if (i % 4 != 3) shifted.rgba[i] += error.rgba[i];
    return errorImage(shifted, mean);
}

}  // namespace irad
