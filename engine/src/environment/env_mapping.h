// The equirectangular mapping between world directions and map coordinates (docs/conventions.md,
// "Environment maps"): u = 0.5 + atan2(x, -z) / (2 pi), v = acos(y) / pi, (0, 0) at the map's
// top-left corner, so -Z looks at the centre of the map, +X three quarters of the way across and
// +Y at the top row.
#pragma once

#include <glm/glm.hpp>

#include "irad/environment.h"

namespace irad {

// (u, v) in [0, 1] x [0, 1] of the unit direction d.
glm::vec2 directionToUv(glm::vec3 d);
// The unit direction at (u, v); the inverse of directionToUv.
glm::vec3 uvToDirection(glm::vec2 uv);

// The texel (x, y), without strength.
glm::vec3 texel(const EnvironmentMap& map, uint32_t x, uint32_t y);
// Bilinear between texel centres ((i + 0.5) / width, (j + 0.5) / height), wrapping in u and
// clamping in v, times the map's strength.
glm::vec3 bilinearRadiance(const EnvironmentMap& map, glm::vec2 uv);

}  // namespace irad
