// Keller's fixed-length quasi-random walk for dynamic scenes (conventions.md §2): every path makes
// exactly l_max = ceil(-log N / log rho-bar) reflections (levels 0 .. l_max) unless it escapes
// the scene, so paths are interchangeable units of work, and a frame can replace a slice of
// them. The paths of one frame form a *generation*: M paths that read the points
// [first, first + M) of the sequence and whose VPLs are normalised by 1/M, so that each
// generation alone is an estimate of the whole image; F generations superposed with weight 1/F
// are the N = M F path estimate.
//
// DynamicWalk keeps the last F generations: each frame moves the scene to its new state
// (Embree instance transforms, lights), traces one new generation in it and drops the oldest,
// so no VPL is more than F - 1 frames old; the default F = l_max keeps every path at most
// l_max frames old, Keller's choice.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "irad/renderer.h"
#include "lights/light_sampler.h"
#include "lights/vpl.h"
#include "scene/ray_scene.h"
#include "scene/scene_geometry.h"
#include "walk/quasi_random_walk.h"

namespace irad {

// Levels beyond this are never made (sequence dimensions 2 l + 3 stay well inside Halton's
// prime table); a clamped rho-bar near 1 would otherwise ask for tens of thousands.
inline constexpr int kMaxFixedLevel = 127;

// l_max = ceil(-log N / log rho-bar) for N paths: rho-bar^l_max <= 1/N, the energy left beyond
// level l_max is at most about one path's share. rho-bar is clamped as the walk clamps it;
// rho-bar <= 0 or N <= 1 gives 0 (direct light only); the result is at most kMaxFixedLevel.
int fixedWalkMaxLevel(uint64_t paths, double meanAlbedo);

struct FixedWalkSettings {
    uint64_t firstPath = 0;  // sequence index of the generation's first path
    uint64_t paths = 16;     // M: the generation's paths, and its VPLs' normaliser
    int maxLevel = 0;        // l_max: VPLs of levels 0 .. maxLevel are made
    SamplerKind sampler = SamplerKind::Halton;  // not Hammersley (a point set has no windows)
    uint64_t seed = 0;
    unsigned threads = 0;  // 0: all cores
};

// Path i (firstPath <= i < firstPath + paths) reads point x_i as the quasi-random walk does
// (conventions.md §2: dims 0, 1 the light position, 2k + 2, 2k + 3 the direction at bounce k) and leaves
//   level 0 (area light): P = Le / (M p(y0)); level j >= 1: P = beta_j rho(y_j) / (pi M),
// i.e. Keller's schedule with N_j = M at every level. The punctual lights' exact level-0 VPLs
// come first, as in quasiRandomWalk; schedule.pathsAtLevel is M for levels 0 .. maxLevel.
WalkResult fixedLengthWalk(const SceneGeometry& geometry, const RayScene& rays, const LightSampler& lights,
                           const FixedWalkSettings& settings);

struct DynamicWalkSettings {
    uint64_t pathsPerFrame = 16;    // M
    uint32_t framesOfHistory = 0;   // F; 0: l_max (computed with N = M F, see maxLevel())
    SamplerKind sampler = SamplerKind::Halton;
    uint64_t seed = 0;
    int maxBounces = -1;  // as RenderSettings::maxBounces: only levels <= B - 1
    unsigned threads = 0;
};

// One frame's paths and what they left.
struct Generation {
    uint64_t frame = 0;      // the frame that traced it (0, 1, ...)
    double time = 0;         // the scene time it was traced at
    uint64_t firstPath = 0;  // its paths are [firstPath, firstPath + M) of the sequence
    std::vector<Vpl> vpls;
    uint64_t raysTraced = 0;
    double walkSeconds = 0;
};

class DynamicWalk {
public:
    // `scene` is the first frame's state. l_max and F are fixed from it: rho-bar of that state,
    // N = M F. Fails on Hammersley, on M = 0, on a scene validateScene refuses, or when no
    // light emits.
    static Result<std::unique_ptr<DynamicWalk>> create(const Scene& scene, const DynamicWalkSettings& settings);

    // Moves to `scene` (the same meshes, materials and instances of the same meshes; only
    // transforms, lights and cameras may differ), updating only the Embree instances whose
    // transforms changed, then traces the next generation in it and drops the oldest beyond
    // F. The scene is taken by value: move it in to spare a copy.
    Status advance(Scene scene, double time);

    // Empties the history and makes the next advance() trace generation `frame`: the paths
    // [frame M, (frame + 1) M) of the sequence, as a walk advanced from frame 0 would.
    void restartAt(uint64_t frame);

    int maxLevel() const { return maxLevel_; }            // l_max
    uint32_t framesOfHistory() const { return frames_; }  // F
    uint64_t pathsPerFrame() const { return settings_.pathsPerFrame; }
    double meanAlbedo() const { return meanAlbedo_; }     // rho-bar the levels were chosen with
    uint64_t framesTraced() const { return next_; }
    // Oldest first; at most F.
    const std::deque<Generation>& generations() const { return generations_; }
    // The superposition weights of the kept generations, oldest first: 1/k each for k kept
    // (1/F once the history is full), summing to 1.
    std::vector<double> weights() const;
    // The current state (after the last advance()) and its geometry.
    const Scene& scene() const { return *scene_; }
    const SceneGeometry& geometry() const { return *geometry_; }
    // Instances whose transform the last advance() changed, and the VPLs it dropped.
    const std::vector<int>& movedInstances() const { return moved_; }
    uint64_t vplsDropped() const { return dropped_; }

private:
    DynamicWalk() = default;
    Status moveTo(Scene scene);

    DynamicWalkSettings settings_;
    int maxLevel_ = 0;
    uint32_t frames_ = 1;
    double meanAlbedo_ = 0;
    uint64_t next_ = 0;
    std::unique_ptr<Scene> scene_;  // the SceneGeometry points into it
    std::unique_ptr<SceneGeometry> geometry_;
    std::unique_ptr<RayScene> rays_;
    std::deque<Generation> generations_;
    std::vector<int> moved_;
    uint64_t dropped_ = 0;
};

}  // namespace irad
