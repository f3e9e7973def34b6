// What every VPL's shadow map shares, derived from the scene's extent, and the record the walk's
// VPLs are uploaded as (the GPU derives each map's frame from it: shaders/vpl_setup.comp).
// A one-sided surface VPL renders 5 cube faces (its back face sees nothing it lights), point,
// spot and double-sided VPLs 6, a directional light one orthographic face (shaders/shadow.vert).
#pragma once

#include <glm/glm.hpp>

#include "lights/vpl.h"
#include "render/gpu_types.h"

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

// A one-sided surface VPL is uploaded lifted off its surface by twice the near plane: its own
// surface then lies below every one of its cube faces' near planes instead of edge-on through
// the eye, so the maps can draw what is nearer than near at the nearest depth (depth clamp)
// rather than clip it, and a wall closer to the VPL than near still occludes. 2 near is
// 2e-5 of the scene radius: the VPL's light moves by that much.
VplInput toGpuInput(const Vpl& vpl, const ShadowFrame& frame);

// Cube faces the VPL's map renders (for the log and the benchmarks; the GPU culls the rest).
int shadowFacesOf(const Vpl& vpl);

}  // namespace irad
