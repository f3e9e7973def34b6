// Keller's quasi-random walk (conventions.md §2): N paths leave the lights; path i continues at
// reflection j while i < N_j; each level leaves one VPL per live path.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "irad/renderer.h"
#include "lights/light_sampler.h"
#include "lights/vpl.h"
#include "lights/vpl_schedule.h"
#include "scene/ray_scene.h"
#include "scene/scene_geometry.h"

namespace irad {

struct WalkSettings {
    uint64_t paths = 256;
    SamplerKind sampler = SamplerKind::Halton;
    uint64_t seed = 0;
    int maxBounces = -1;  // only VPLs of level j <= B - 1; -1: unlimited
    uint64_t maxVpls = 0;  // bound on the per-path VPLs; 0: defaultVplBudget(paths)
    unsigned threads = 0;  // 0: all cores
};

struct WalkResult {
    std::vector<Vpl> vpls;  // punctual lights first, then by level, then by path index
    WalkSchedule schedule;
    std::vector<uint64_t> vplsAtLevel;       // VPLs actually made per level (escapes end paths)
    std::vector<glm::dvec3> powerAtLevel;    // sum of the per-path VPLs' powers (at level 0 with an
                                             // environment its directional VPLs' irradiances too)
    uint64_t raysTraced = 0;
};

// A triangle as the walk's hits see it, in world space: its first corner and two edges, its
// unit face normal (either side; (0, 0, 1) when it has no area) and its edge margin
// (edgeMargin of lights/light_sampler.h). walkHitPoint and WalkSurfaces both derive it here, so
// their points agree.
struct WalkTriangle {
    glm::vec3 p0, e1, e2, normal;
    float margin = 0;
    bool hasArea = false;
};

inline WalkTriangle walkTriangle(const PreparedInstance& inst, const PreparedPrimitive& p, uint32_t i0, uint32_t i1,
                                 uint32_t i2, float sceneRadius) {
    WalkTriangle t;
    t.p0 = glm::vec3(inst.toWorld * glm::vec4(p.positions[i0], 1.0f));
    t.e1 = glm::mat3(inst.toWorld) * (p.positions[i1] - p.positions[i0]);
    t.e2 = glm::mat3(inst.toWorld) * (p.positions[i2] - p.positions[i0]);
    const glm::vec3 face = glm::cross(t.e1, t.e2);
    const float twiceArea = glm::length(face);
    const glm::vec3 e3 = t.e2 - t.e1;
    const float longest = std::sqrt(std::max({glm::dot(t.e1, t.e1), glm::dot(t.e2, t.e2), glm::dot(e3, e3)}));
    t.margin = edgeMargin(twiceArea, longest, sceneRadius);
    t.hasArea = twiceArea > 0;
    t.normal = t.hasArea ? face * (1.0f / twiceArea) : glm::vec3(0, 0, 1);
    return t;
}

// The surface point where a walk ray arriving along `direction` leaves its VPL and the next
// ray: the hit moved off its triangle's edges (edgeMargin of lights/light_sampler.h), so that
// the next ray does not start in a neighbouring wall's plane and the VPL's shadow map does not
// clip that wall away; its normals turned to the side the light arrives from, since both faces
// reflect (conventions.md §1). Every walk takes its hits through this or through WalkSurfaces, which
// reproduces it from per-triangle records.
SurfacePoint walkHitPoint(const SceneGeometry& geometry, const RayHit& hit, glm::vec3 direction);

WalkResult quasiRandomWalk(const SceneGeometry& geometry, const RayScene& rays, const LightSampler& lights,
                           const WalkSettings& settings);

}  // namespace irad
