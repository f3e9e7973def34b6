// Keller's quasi-random walk (SPEC §2): N paths leave the lights; path i continues at
// reflection j while i < N_j; each level leaves one VPL per live path.
#pragma once

#include <cstdint>
#include <vector>

#include "irad/renderer.h"
#include "lights/vpl.h"
#include "lights/vpl_schedule.h"
#include "scene/scene_geometry.h"
#include "walk/light_sampler.h"
#include "walk/ray_scene.h"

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
    std::vector<glm::dvec3> powerAtLevel;    // sum of the surface VPLs' powers
    uint64_t raysTraced = 0;
};

// The surface point where a walk ray arriving along `direction` leaves its VPL and the next
// ray: the hit moved off its triangle's edges (edgeMargin of walk/light_sampler.h), so that
// the next ray does not start in a neighbouring wall's plane and the VPL's shadow map does not
// clip that wall away; its normals turned to the side the light arrives from, since both faces
// reflect (SPEC §1). Every walk takes its hits through this or through WalkSurfaces, which
// reproduces it from per-triangle records.
SurfacePoint walkHitPoint(const SceneGeometry& geometry, const RayHit& hit, glm::vec3 direction);

WalkResult quasiRandomWalk(const SceneGeometry& geometry, const RayScene& rays, const LightSampler& lights,
                           const WalkSettings& settings);

}  // namespace irad
