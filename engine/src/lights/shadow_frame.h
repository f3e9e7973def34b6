// What every VPL's shadow map shares, derived from the scene's extent.
// A one-sided surface VPL renders 5 cube faces (its back face sees nothing it lights), point,
// spot and double-sided VPLs 6, a directional light one orthographic face (shaders/shadow.vert).
#pragma once

#include <glm/glm.hpp>

#include "lights/vpl.h"

namespace irad {

// The cube maps' near plane, relative to the scene radius.
inline constexpr float kShadowNear = 1e-5f;

struct ShadowFrame {
    float nearPlane = 0;  // cube faces clip closer geometry and store near / (major-axis distance)
    float invFar = 1;     // directional maps store 1 - distance * invFar, in [0, 1]
    glm::vec3 sceneCenter{0};
    float sceneRadius = 1;
};

// far spans the whole scene seen from anywhere inside it, and a directional map's 4 R depth
// range; near is kShadowNear of the scene radius (see shadow_frame.cpp).
ShadowFrame shadowFrameFor(glm::vec3 center, float radius);

// Cube faces the VPL's map renders (for the log and the benchmarks; the GPU culls the rest).
int shadowFacesOf(const Vpl& vpl);

}  // namespace irad
