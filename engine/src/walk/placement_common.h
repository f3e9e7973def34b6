// What the placement modes share: the camera-visible points of step 1 (vpl_placement.h), what
// they see of a VPL (its contribution estimate s_i and the camera density p_C), and a few small
// helpers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lights/vpl.h"
#include "scene/camera_setup.h"
#include "scene/ray_scene.h"
#include "scene/scene_geometry.h"
#include "walk/vpl_placement.h"
#include "walk/walk_step.h"

namespace irad {

inline double mean3(glm::vec3 c) { return (double(c.x) + double(c.y) + double(c.z)) / 3.0; }

std::string format(double v, int precision = 3);

// Independent seeds per salt: SplitMix64 along the golden-ratio sequence from the seed.
uint64_t mixSeed(uint64_t seed, uint64_t salt);

// The flux a VPL stands for: auto's statistic, view's gathering pmf.
double fluxOf(const Vpl& v, float sceneRadius);

// A camera-visible point: the first hit of a primary ray, its normals turned to the camera.
struct ViewPoint {
    glm::vec3 position, geometricNormal, shadingNormal;
    glm::vec3 albedo;  // rho / pi: the receiver's Lambertian BRDF (conventions.md §1)
};

// Step 1: the first hits of s.visiblePoints primary rays through Halton (2, 3) points of the
// s.width x s.height image.
std::vector<ViewPoint> traceVisiblePoints(const SceneGeometry& geometry, const RayScene& rays,
                                          const CameraSetup& camera, const PlacementSettings& s);

// the contribution (conventions.md §2) of v at a receiver with shading normal n, after f_x and before
// visibility: the CPU twin of shade.frag's vplIrradiance. maxG: the clamp on cos cos / d^2.
glm::vec3 vplIrradiance(const Vpl& v, glm::vec3 x, glm::vec3 n, float maxG);

// Exact visibility between a receiver (position, geometric normal) and a VPL, both ends pushed
// off their surfaces as the path tracer does.
bool unoccluded(const RayScene& rays, glm::vec3 p, glm::vec3 ng, const Vpl& v, float radius);

// What the visible points see of one candidate: the sum over them of f_x G V per unit power
// (per channel), and the partition's camera density p_C at the candidate (surface candidates).
struct CandidateView {
    glm::vec3 received{0};     // sum_m f_{x_m} G V / power
    double density = 0;        // p_C with the VPL's normal (the partition's function)
    double trueDensity = 0;    // p_C with y's geometric normal (camera candidates)
    double subsetDensity = 0;  // p_C over every stride-th visible point only (sub-path MIS)
    bool anyReceiver = false;
};

// What viewOf computes beyond `received` and `anyReceiver`.
struct ViewQuery {
    bool density = false;                   // density (and trueDensity), for surface candidates only
    const glm::vec3* trueNormal = nullptr;  // y's geometric normal, for trueDensity; null: none
    size_t stride = 0;                      // subsetDensity over every stride-th point; 0: none
    bool stopAtFirstReceiver = false;       // only anyReceiver is wanted (prune)
    float maxG = 0;                         // the clamp on cos cos / d^2 in `received`
};

// The sums of CandidateView over `points` (every stride-th for subsetDensity); `traced` counts
// the occlusion rays.
CandidateView viewOf(const RayScene& rays, const std::vector<ViewPoint>& points, const Vpl& v, const ViewQuery& query,
                     float radius, uint64_t& traced);

// p_C at (y, n) over every stride-th visible point: CandidateView::subsetDensity alone.
double subsetDensityAt(const RayScene& rays, const std::vector<ViewPoint>& points, size_t stride, glm::vec3 y,
                       glm::vec3 n, float radius, uint64_t& traced);

}  // namespace irad
