// What the paths of both walks (Keller's quasi-random walk, the fixed-length walk of dynamic
// scenes) share besides walkHitPoint (quasi_random_walk.h): the first ray off the light, and
// the two small helpers of their reflection steps. The steps themselves stay in each walk: the
// quasi-random walk takes a chunk of paths a level at a time, the fixed-length walk one path.
#pragma once

#include <algorithm>

#include "lights/light_sampler.h"
#include "scene/ray_scene.h"
#include "scene/scene_geometry.h"
#include "walk/quasi_random_walk.h"

namespace irad {

inline constexpr float kInvPi = 0.318309886183790671538f;

inline bool hasEnergy(glm::vec3 c) { return std::max({c.x, c.y, c.z}) > 0.0f; }

// A direction below the surface is mirrored about it: around an interpolated normal a cosine
// direction can point under the true surface, and ending the path there would lose ~1 % a bounce
// on a tessellated sphere (the furnace test measures this).
inline glm::vec3 aboveSurface(glm::vec3 direction, glm::vec3 geometricNormal) {
    float d = glm::dot(direction, geometricNormal);
    return d > 0 ? direction : glm::normalize(direction - 2.0f * d * geometricNormal + 1e-4f * geometricNormal);
}

struct WalkRay {
    glm::vec3 origin, direction;
};

// A path's first ray. Point 0 of every sequence is (0, 0), which the concentric map sends to
// the rim of the disk: a direction tangent to the emitter, whose rounded cosine may be negative;
// the ray would then be offset to the back of the emitter and leave a closed enclosure, hence
// aboveSurface on area lights.
inline WalkRay firstRay(const PathStart& start, float sceneRadius) {
    if (start.normal == glm::vec3(0)) return {start.position, start.direction};
    glm::vec3 direction = aboveSurface(start.direction, start.normal);
    return {offsetRayOrigin(start.position, start.normal, direction, sceneRadius), direction};
}

}  // namespace irad
