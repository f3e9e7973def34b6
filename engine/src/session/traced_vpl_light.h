// One VPL's light at a receiver, as shade.frag's vplIrradiance computes it, but with the
// visibility traced by an Embree shadow ray instead of looked up in the VPL's shadow map. The
// clamp compensation (its gather paths' VPL sums) and the visibility oracle (the renderer's
// own image with exact visibility) both sum it.
#pragma once

#include <glm/glm.hpp>

#include "lights/vpl.h"
#include "scene/ray_scene.h"
#include "session/clamp_compensation.h"

namespace irad {

// A receiver: normals on the side its light arrives from (the side the camera sees).
struct Receiver {
    glm::vec3 position, geometricNormal, shadingNormal;
};

struct TracedVplLight {
    glm::vec3 irradiance{0};  // power * G_b * V (G_b the clamped geometry term; cos for directional)
    glm::vec3 toLight{0};     // unit; 0 where the term is 0
    bool traced = false;      // a shadow ray was cast
};

// Whether `target` (with its surface normal when hasNormal) is unoccluded from x: both ends
// leave their surfaces, so neither occludes itself.
bool tracedVisible(const RayScene& rays, float sceneRadius, const Receiver& x, glm::vec3 target,
                   glm::vec3 targetNormal, bool hasNormal);

TracedVplLight tracedVplLight(const RayScene& rays, float sceneRadius, const ClampModel& clamp, const Vpl& v,
                              const Receiver& x);

}  // namespace irad
