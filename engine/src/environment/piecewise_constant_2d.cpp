#include "environment/piecewise_constant_2d.h"

#include <algorithm>

namespace irad {
namespace {

// Index k with cdf[k] <= u < cdf[k + 1], skipping empty cells (cdf[k] == cdf[k + 1]).
uint32_t findCell(const double* cdf, uint32_t cells, double u) {
    const double* it = std::upper_bound(cdf, cdf + cells + 1, u);
    int64_t k = int64_t(it - cdf) - 1;
    return uint32_t(std::clamp<int64_t>(k, 0, int64_t(cells) - 1));
}

// u's position inside cell k of the cdf, in [0, 1).
double withinCell(const double* cdf, uint32_t k, double u) {
    const double width = cdf[k + 1] - cdf[k];
    return width > 0 ? std::clamp((u - cdf[k]) / width, 0.0, 0x1.fffffffffffffp-1) : 0.5;
}

}  // namespace

PiecewiseConstant2D::PiecewiseConstant2D(const std::vector<double>& weights, uint32_t width, uint32_t height)
    : width_(width), height_(height) {
    rowCdf_.assign(size_t(height) + 1, 0.0);
    columnCdf_.assign(size_t(height) * (width + 1), 0.0);
    density_.assign(size_t(width) * height, 0.0);
    double total = 0;
    for (uint32_t y = 0; y < height; ++y) {
        double* cdf = &columnCdf_[size_t(y) * (width + 1)];
        for (uint32_t x = 0; x < width; ++x) cdf[x + 1] = cdf[x] + weights[size_t(y) * width + x];
        const double rowSum = cdf[width];
        for (uint32_t x = 1; x <= width; ++x) cdf[x] = rowSum > 0 ? cdf[x] / rowSum : double(x) / width;
        total += rowSum;
        rowCdf_[y + 1] = total;
    }
    for (uint32_t y = 1; y <= height; ++y) rowCdf_[y] /= total;
    const double mean = total / (double(width) * height);
    for (size_t i = 0; i < density_.size(); ++i) density_[i] = weights[i] / mean;
}

glm::dvec2 PiecewiseConstant2D::sample(double u0, double u1, double& pdf) const {
    const uint32_t y = findCell(rowCdf_.data(), height_, u1);
    const double* cdf = &columnCdf_[size_t(y) * (width_ + 1)];
    const uint32_t x = findCell(cdf, width_, u0);
    pdf = density_[size_t(y) * width_ + x];
    return glm::dvec2((x + withinCell(cdf, x, u0)) / width_, (y + withinCell(rowCdf_.data(), y, u1)) / height_);
}

double PiecewiseConstant2D::pdf(glm::dvec2 p) const {
    const uint32_t x = uint32_t(std::clamp<int64_t>(int64_t(p.x * width_), 0, int64_t(width_) - 1));
    const uint32_t y = uint32_t(std::clamp<int64_t>(int64_t(p.y * height_), 0, int64_t(height_) - 1));
    return density_[size_t(y) * width_ + x];
}

}  // namespace irad
