// The environment map as a light: its radiance toward any direction and the importance sampling
// of directions by luminance x sin(theta), the density that the equirectangular map's area
// element dOmega = 2 pi^2 sin(theta) du dv calls for (pbrt's infinite area light, Pharr et al.
// 12.6). A uniform map builds no table: its directions are uniform over the sphere.
#pragma once

#include <glm/glm.hpp>
#include <optional>

#include "environment/piecewise_constant_2d.h"
#include "irad/environment.h"

namespace irad {

struct EnvironmentSample {
    glm::vec3 direction{0};  // unit, toward the sky (the light arrives along -direction)
    glm::vec3 radiance{0};   // L(direction), strength included
    float pdf = 0;           // per unit solid angle; 0: no sample (the caller skips it)
};

class EnvironmentLight {
public:
    // `map` must have passed checkEnvironmentMap; it must outlive this light.
    explicit EnvironmentLight(const EnvironmentMap& map);

    glm::vec3 radiance(glm::vec3 direction) const;
    EnvironmentSample sample(double u0, double u1) const;
    float pdf(glm::vec3 direction) const;
    // The integral over the sphere of the channel mean of L (strength included): the flux
    // through a disk of area A facing every direction is A times this.
    double radianceIntegral() const { return radianceIntegral_; }
    bool uniform() const { return !table_.has_value(); }

private:
    const EnvironmentMap* map_;
    std::optional<PiecewiseConstant2D> table_;  // none for a uniform map
    double radianceIntegral_ = 0;
};

}  // namespace irad
