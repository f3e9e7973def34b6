#include "environment/environment_light.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "environment/env_mapping.h"

namespace irad {
namespace {

constexpr double kPi = 3.14159265358979323846;

double luminance(glm::vec3 c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }
double channelMean(glm::vec3 c) { return (double(c.x) + c.y + c.z) / 3.0; }

bool isUniform(const EnvironmentMap& map) {
    for (size_t i = 3; i < map.rgb.size(); ++i)
        if (map.rgb[i] != map.rgb[i % 3]) return false;
    return true;
}

// The mean over texel (x, y) of the bilinear interpolant (without strength): in each axis the
// texel itself weighs 3/4 and each neighbour 1/8 (the integral of the hat functions over the
// texel), with the lookup's wrap in u and clamp in v. Sampling by this mean, rather than by the
// texel alone, leaves no zero-density texel where the interpolant is positive, so the estimator
// stays unbiased next to a lone bright texel.
glm::vec3 texelMean(const EnvironmentMap& map, uint32_t x, uint32_t y) {
    const uint32_t w = map.width, h = map.height;
    const uint32_t xs[3] = {(x + w - 1) % w, x, (x + 1) % w};
    const uint32_t ys[3] = {y ? y - 1 : 0, y, std::min(y + 1, h - 1)};
    const float k[3] = {0.125f, 0.75f, 0.125f};
    glm::vec3 sum(0);
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) sum += k[i] * k[j] * texel(map, xs[i], ys[j]);
    return sum;
}

}  // namespace

EnvironmentLight::EnvironmentLight(const EnvironmentMap& map) : map_(&map) {
    if (isUniform(map)) {
        radianceIntegral_ = 4.0 * kPi * channelMean(texel(map, 0, 0)) * map.strength;
        return;
    }
    std::vector<double> weights(size_t(map.width) * map.height);
    double integral = 0;
    for (uint32_t y = 0; y < map.height; ++y) {
        const double thetaTop = kPi * y / map.height, thetaBottom = kPi * (y + 1) / map.height;
        const double sinTheta = std::sin(kPi * (y + 0.5) / map.height);
        const double rowSolidAngle = 2.0 * kPi / map.width * (std::cos(thetaTop) - std::cos(thetaBottom));
        for (uint32_t x = 0; x < map.width; ++x) {
            const glm::vec3 mean = texelMean(map, x, y);
            weights[size_t(y) * map.width + x] = luminance(mean) * sinTheta;
            integral += channelMean(mean) * rowSolidAngle;
        }
    }
    radianceIntegral_ = integral * map.strength;
    table_.emplace(weights, map.width, map.height);
}

glm::vec3 EnvironmentLight::radiance(glm::vec3 direction) const {
    return bilinearRadiance(*map_, directionToUv(direction));
}

EnvironmentSample EnvironmentLight::sample(double u0, double u1) const {
    EnvironmentSample s;
    if (!table_) {
        // Uniform over the sphere: u from u0, cos(theta) = 1 - 2 u1.
        const double v = std::acos(std::clamp(1.0 - 2.0 * u1, -1.0, 1.0)) / kPi;
        s.direction = uvToDirection(glm::vec2(float(u0), float(v)));
        s.radiance = texel(*map_, 0, 0) * map_->strength;
        s.pdf = float(1.0 / (4.0 * kPi));
        return s;
    }
    double pdfUv = 0;
    glm::dvec2 uv = table_->sample(u0, u1, pdfUv);
    // The poles (v = 0 or 1, where Halton's first point lands) have sin(theta) = 0 and an
    // infinite density per solid angle; a point there is moved a hair inside, so that no path
    // is lost (losing path 0 would take 1/N of the light away).
    uv.y = std::clamp(uv.y, 1e-6, 1.0 - 1e-6);
    const double sinTheta = std::sin(kPi * uv.y);
    if (!(sinTheta > 0) || !(pdfUv > 0)) return s;
    s.direction = uvToDirection(glm::vec2(uv));
    s.radiance = bilinearRadiance(*map_, glm::vec2(uv));
    s.pdf = float(pdfUv / (2.0 * kPi * kPi * sinTheta));
    return s;
}

float EnvironmentLight::pdf(glm::vec3 direction) const {
    if (!table_) return float(1.0 / (4.0 * kPi));
    glm::dvec2 uv(directionToUv(direction));
    uv.y = std::clamp(uv.y, 1e-6, 1.0 - 1e-6);  // as sample() keeps off the poles
    return float(table_->pdf(uv) / (2.0 * kPi * kPi * std::sin(kPi * uv.y)));
}

}  // namespace irad
