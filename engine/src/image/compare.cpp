// Error figures of conventions.md §3. All sums are in double: a 512x512 image has 786k terms, and float
// sums of that many values lose the digits that separate two good renders.
#include "irad/compare.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "image/srgb.h"

namespace irad {
namespace {

constexpr int kColourChannels = 3;

std::string sizeText(const Image& image) {
    return std::to_string(image.width) + "x" + std::to_string(image.height);
}

size_t pixelCount(const Image& image) { return size_t(image.width) * image.height; }

bool storageMatchesSize(const Image& image) { return image.rgba.size() == pixelCount(image) * 4; }

struct PixelLocation {
    uint32_t x, y;
};

// Row-major first pixel with a NaN or infinite colour channel (A plays no part in the figures).
std::optional<PixelLocation> firstNonFinitePixel(const Image& image) {
    for (uint32_t y = 0; y < image.height; ++y)
        for (uint32_t x = 0; x < image.width; ++x) {
            const float* p = image.pixel(x, y);
            for (int c = 0; c < kColourChannels; ++c)
                if (!std::isfinite(p[c])) return PixelLocation{x, y};
        }
    return std::nullopt;
}

Status checkFinite(const Image& image, const char* role) {
    const std::optional<PixelLocation> bad = firstNonFinitePixel(image);
    if (!bad) return {};
    return Status::failure(ErrorCode::Numerical, std::string(role) + " has a non-finite value at pixel (" +
                           std::to_string(bad->x) + ", " + std::to_string(bad->y) + ")");
}

Status checkSameShape(const Image& image, const Image& reference) {
    if (image.width != reference.width || image.height != reference.height)
        return Status::failure(ErrorCode::InvalidSettings, "image is " + sizeText(image) + " but reference is " +
                               sizeText(reference));
    if (!storageMatchesSize(image) || !storageMatchesSize(reference))
        return Status::failure(ErrorCode::InvalidSettings, "pixel storage does not match the image size");
    if (pixelCount(image) == 0) return Status::failure(ErrorCode::InvalidSettings, "images are empty");
    return {};
}

Status checkComparable(const Image& image, const Image& reference) {
    if (Status s = checkSameShape(image, reference); !s) return s;
    if (Status s = checkFinite(image, "image"); !s) return s;
    return checkFinite(reference, "reference");
}

// r-bar: the mean over all pixels and colour channels.
double meanColour(const Image& image) {
    double sum = 0;
    for (size_t p = 0; p < pixelCount(image); ++p)
        for (int c = 0; c < kColourChannels; ++c) sum += image.rgba[p * 4 + c];
    return sum / double(pixelCount(image) * kColourChannels);
}

float largestChannel(const float* pixel) { return std::max({pixel[0], pixel[1], pixel[2]}); }

// 4x the 95th percentile of the per-pixel largest channel. The percentile is the nearest-rank
// one: the smallest value that at least 95% of the pixels do not exceed. Pixels brighter than
// this are directly seen emitters (conventions.md §3).
float litThreshold(const Image& reference) {
    std::vector<float> maxima(pixelCount(reference));
    for (size_t p = 0; p < maxima.size(); ++p) maxima[p] = largestChannel(&reference.rgba[p * 4]);
    const size_t rank = size_t(std::ceil(0.95 * double(maxima.size())));  // 1-based, >= 1
    std::nth_element(maxima.begin(), maxima.begin() + (rank - 1), maxima.end());
    return 4.0f * maxima[rank - 1];
}

// Sums over one set of pixels (the whole image or the lit set).
struct ErrorSums {
    size_t pixels = 0;
    double squaredError = 0;
    std::array<double, 3> image{}, reference{};

    void add(const float* x, const float* r) {
        ++pixels;
        for (int c = 0; c < kColourChannels; ++c) {
            const double d = double(x[c]) - r[c];
            squaredError += d * d;
            image[c] += x[c];
            reference[c] += r[c];
        }
    }
    // A pixel whose deviation from r is known rather than an image x: d = deviation.
    void addDeviation(const float* deviation, const float* r) {
        ++pixels;
        for (int c = 0; c < kColourChannels; ++c) {
            squaredError += double(deviation[c]) * deviation[c];
            image[c] += r[c];
            reference[c] += r[c];
        }
    }
    double referenceMean() const {
        return (reference[0] + reference[1] + reference[2]) / double(pixels * kColourChannels);
    }
    double rmse() const { return std::sqrt(squaredError / double(pixels * kColourChannels)); }
};

// a / b where b may be 0 (a lit set or channel without energy): 0 / 0 is `whenBothZero`, a
// nonzero a over 0 is infinite with a's sign.
double ratioOrLimit(double a, double b, double whenBothZero) {
    if (b > 0) return a / b;
    if (a == 0) return whenBothZero;
    return std::copysign(std::numeric_limits<double>::infinity(), a);
}

std::array<double, 3> channelRatios(const ErrorSums& sums) {
    std::array<double, 3> ratios{};
    for (int c = 0; c < kColourChannels; ++c)
        ratios[c] = ratioOrLimit(sums.image[c], sums.reference[c], 1.0);
    return ratios;
}

// (0.1 r-bar)^2, added to r^2 in relMSE's denominator so that dark pixels do not divide by ~0.
double relMseBias(double referenceMean) { return 0.01 * referenceMean * referenceMean; }

}  // namespace

namespace {

// Which pixels form the lit set: those whose reference max channel is at most `threshold`,
// less, with `emitterMargin`, every pixel next to (8-neighbourhood) one above it.
std::vector<uint8_t> litMask(const Image& reference, float threshold, bool emitterMargin) {
    const uint32_t w = reference.width, h = reference.height;
    std::vector<uint8_t> mask(size_t(w) * h);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) mask[size_t(y) * w + x] = largestChannel(reference.pixel(x, y)) <= threshold;
    if (!emitterMargin) return mask;
    std::vector<uint8_t> eroded = mask;
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x)
            for (uint32_t ny = y ? y - 1 : 0; ny <= std::min(y + 1, h - 1); ++ny)
                for (uint32_t nx = x ? x - 1 : 0; nx <= std::min(x + 1, w - 1); ++nx)
                    if (!mask[size_t(ny) * w + nx]) eroded[size_t(y) * w + x] = 0;
    return eroded;
}

Result<ErrorMetrics> compareOver(const Image& image, const Image& reference, bool emitterMargin) {
    if (Status s = checkComparable(image, reference); !s) return s;
    const double rbar = meanColour(reference);
    if (!(rbar > 0)) return Status::failure(ErrorCode::InvalidSettings, "reference has no energy");
    const std::vector<uint8_t> inLitSet = litMask(reference, litThreshold(reference), emitterMargin);
    const double bias = relMseBias(rbar);

    ErrorSums all, lit;
    double relMseSum = 0;
    ErrorMetrics m;
    for (uint32_t y = 0; y < image.height; ++y)
        for (uint32_t x = 0; x < image.width; ++x) {
            const float* xp = image.pixel(x, y);
            const float* rp = reference.pixel(x, y);
            all.add(xp, rp);
            if (inLitSet[size_t(y) * image.width + x]) lit.add(xp, rp);
            for (int c = 0; c < kColourChannels; ++c) {
                const double d = double(xp[c]) - rp[c];
                relMseSum += d * d / (double(rp[c]) * rp[c] + bias);
                if (std::abs(d) > m.maxAbsError) {
                    m.maxAbsError = std::abs(d);
                    m.maxX = x;
                    m.maxY = y;
                }
            }
        }

    m.relRmse = all.rmse() / rbar;
    m.relRmseLit = ratioOrLimit(lit.rmse(), lit.referenceMean(), 0.0);
    m.relMse = relMseSum / double(all.pixels * kColourChannels);
    m.meanRatio = channelRatios(all);
    m.meanRatioLit = channelRatios(lit);
    m.litFraction = double(lit.pixels) / double(all.pixels);
    return m;
}

}  // namespace

Result<ErrorMetrics> compareImages(const Image& image, const Image& reference) {
    return compareOver(image, reference, false);
}

Result<ErrorMetrics> compareVisibility(const Image& image, const Image& oracle) {
    return compareOver(image, oracle, true);
}

Result<double> relRmseLitOfStandardError(const Image& mean, const Image& standardError) {
    // A black mean (a camera in a room no light reaches) is not an error: with no spread either
    // the estimate is 0, as compareImages' relRmseLit is where the lit set has no energy.
    if (Status s = checkComparable(standardError, mean); !s) return s;
    const std::vector<uint8_t> inLitSet = litMask(mean, litThreshold(mean), false);
    ErrorSums lit;
    for (uint32_t y = 0; y < mean.height; ++y)
        for (uint32_t x = 0; x < mean.width; ++x)
            if (inLitSet[size_t(y) * mean.width + x]) lit.addDeviation(standardError.pixel(x, y), mean.pixel(x, y));
    return ratioOrLimit(lit.rmse(), lit.referenceMean(), 0.0);
}

namespace {

// The false-colour ramp: black -> blue -> green -> yellow -> white at e = 0, 1/4, 1/2, 3/4, 1.
// Stops are given in sRGB (as they look in the PNG) and interpolated in linear light, where
// luminance is linear along each segment; the stops' luminances rise (0, 0.08, 0.34, 0.67, 1),
// so brightness grows monotonically with the error.
constexpr int kRampStops = 5;
constexpr uint8_t kRampSrgb[kRampStops][3] = {
    {0, 0, 0}, {30, 60, 200}, {40, 180, 80}, {250, 210, 40}, {255, 255, 255}};

std::array<float, 3> rampColour(double e) {
    // NaN and anything >= 1 saturate, as the error is unbounded there.
    const double t = e < 1 ? std::max(e, 0.0) * (kRampStops - 1) : double(kRampStops - 1);
    const int lower = std::min(int(t), kRampStops - 2);
    const float f = float(t - lower);
    const float* decode = srgbDecodeTable();
    std::array<float, 3> colour{};
    for (int c = 0; c < 3; ++c)
        colour[c] = (1 - f) * decode[kRampSrgb[lower][c]] + f * decode[kRampSrgb[lower + 1][c]];
    return colour;
}

// Mean over the colour channels of |x - r| / (r + 0.1 r-bar).
double pixelError(const float* x, const float* r, double rbar) {
    double sum = 0;
    for (int c = 0; c < kColourChannels; ++c)
        sum += std::abs(double(x[c]) - r[c]) / (double(r[c]) + 0.1 * rbar);
    return sum / kColourChannels;
}

}  // namespace

Image errorImage(const Image& image, const Image& reference) {
    if (!checkSameShape(image, reference)) return Image();
    const double rbar = meanColour(reference);
    if (!(rbar > 0)) return Image();

    Image map(image.width, image.height);
    for (uint32_t y = 0; y < image.height; ++y)
        for (uint32_t x = 0; x < image.width; ++x) {
            const double e = pixelError(image.pixel(x, y), reference.pixel(x, y), rbar);
            const std::array<float, 3> colour = rampColour(e);
            float* out = map.pixel(x, y);
            out[0] = colour[0];
            out[1] = colour[1];
            out[2] = colour[2];
            out[3] = 1.0f;
        }
    return map;
}

}  // namespace irad
