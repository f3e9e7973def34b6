// A virtual point light: what the walk leaves on a surface (or a punctual light itself), with
// the power that conventions.md §2 defines: its contribution to a receiver x is
//   f_x * power * V(x, y) * max(0, cos theta_x) * max(0, cos theta_y) / |x - y|^2
// for a surface VPL (cos theta_y taken on both sides when doubleSided), and
//   f_x * power * falloff * V * max(0, cos theta_x) / |x - y|^2 for point and spot lights,
//   f_x * power * V * max(0, cos theta_x) for a directional light (power = irradiance E).
#pragma once

#include <cstdint>
#include <glm/glm.hpp>

namespace irad {

enum class VplKind : uint32_t { Surface = 0, Point = 1, Spot = 2, Directional = 3 };

struct Vpl {
    glm::vec3 position{0};
    glm::vec3 normal{0, 0, 1};  // surface: the side it emits to; spot/directional: light direction
    glm::vec3 power{0};
    VplKind kind = VplKind::Surface;
    uint32_t level = 0;         // reflections the light made before reaching it
    bool doubleSided = false;   // a level-0 VPL on a double-sided emitter
    float cosInner = 1, cosOuter = 0;  // spot cone
};

}  // namespace irad
