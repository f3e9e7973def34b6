// A 2D piecewise-constant distribution over [0, 1)^2 (pbrt's Distribution2D, Pharr et al.,
// Physically Based Rendering, 13.6.7): the rows by their marginal weight, then the column within
// the row, each by inverting its cumulative sum. The inversion is continuous and monotonic in each
// coordinate, so a low-discrepancy point stays well distributed over the weights.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace irad {

class PiecewiseConstant2D {
public:
    PiecewiseConstant2D() = default;
    // weights: width * height values >= 0, row-major from the first row, with a positive sum.
    PiecewiseConstant2D(const std::vector<double>& weights, uint32_t width, uint32_t height);

    // The point (x, y) in [0, 1)^2 for the uniform numbers (u0, u1): u1 picks the row, u0 the
    // column. pdf: the density per unit area of [0, 1)^2.
    glm::dvec2 sample(double u0, double u1, double& pdf) const;
    double pdf(glm::dvec2 p) const;

private:
    uint32_t width_ = 0, height_ = 0;
    std::vector<double> rowCdf_;      // height + 1 values, 0 ... 1
    std::vector<double> columnCdf_;   // per row: width + 1 values, 0 ... 1
    std::vector<double> density_;     // per cell: weight / mean weight
};

}  // namespace irad
