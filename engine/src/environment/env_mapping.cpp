#include "environment/env_mapping.h"

#include <algorithm>
#include <cmath>

namespace irad {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

glm::vec2 directionToUv(glm::vec3 d) {
    double u = 0.5 + std::atan2(double(d.x), -double(d.z)) / (2.0 * kPi);
    double v = std::acos(std::clamp(double(d.y), -1.0, 1.0)) / kPi;
    return glm::vec2(float(u), float(v));
}

glm::vec3 uvToDirection(glm::vec2 uv) {
    // phi = atan2(x, -z) = 2 pi (u - 0.5): x = sin theta sin phi, -z = sin theta cos phi.
    double phi = 2.0 * kPi * (double(uv.x) - 0.5), theta = kPi * double(uv.y);
    double s = std::sin(theta);
    return glm::vec3(float(s * std::sin(phi)), float(std::cos(theta)), float(-s * std::cos(phi)));
}

glm::vec3 texel(const EnvironmentMap& map, uint32_t x, uint32_t y) {
    const float* t = &map.rgb[(size_t(y) * map.width + x) * 3];
    return glm::vec3(t[0], t[1], t[2]);
}

glm::vec3 bilinearRadiance(const EnvironmentMap& map, glm::vec2 uv) {
    const double x = double(uv.x) * map.width - 0.5, y = double(uv.y) * map.height - 0.5;
    const double fx = std::floor(x), fy = std::floor(y);
    const float tx = float(x - fx), ty = float(y - fy);
    const int64_t w = map.width, h = map.height;
    auto wrapX = [w](int64_t i) { return uint32_t(((i % w) + w) % w); };
    auto clampY = [h](int64_t j) { return uint32_t(std::clamp<int64_t>(j, 0, h - 1)); };
    const uint32_t x0 = wrapX(int64_t(fx)), x1 = wrapX(int64_t(fx) + 1);
    const uint32_t y0 = clampY(int64_t(fy)), y1 = clampY(int64_t(fy) + 1);
    glm::vec3 top = glm::mix(texel(map, x0, y0), texel(map, x1, y0), tx);
    glm::vec3 bottom = glm::mix(texel(map, x0, y1), texel(map, x1, y1), tx);
    return glm::mix(top, bottom, ty) * map.strength;
}

}  // namespace irad
