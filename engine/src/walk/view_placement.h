// View placement (vpl_placement.h, steps 2 to 5 for `view`), after Segovia, Iehl, Mitanchey and
// Peroche, "Bidirectional Instant Radiosity" (EGSR 2006): the light walk's VPLs and VPLs at the
// first vertices of camera sub-paths, each weighted by its strategy's share of a partition of
// unity, resampled by estimated image contribution. Each private method of ViewPlacement is one
// step of vpl_placement.h's derivation; place() runs them in its order.
#pragma once

#include <array>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "walk/placement_common.h"
#include "walk/quasi_random_walk.h"
#include "walk/vpl_placement.h"

namespace irad {

// What view placement runs with: PlacementSettings' view fields, their defaults that depend on
// the walks resolved (placeVpls fills it), and the walks' own numbers.
struct ViewPlacementSettings {
    uint64_t lightPaths = 0;   // N: the candidate walk's paths
    uint64_t seed = 0;         // the candidate walk's; the placement's own random numbers derive from it
    uint64_t cameraPaths = 0;  // M_C asked for; rounded up to a multiple of M
    uint64_t targetVpls = 0;   // K: the VPLs kept besides the punctual lights
    uint64_t pilotPaths = 0;   // the pilot walk's paths (its density is per path)
    // The VPLs the sub-paths connect to, from a walk of gatherPaths paths; null: the candidates.
    const WalkResult* gatherWalk = nullptr;
    uint64_t gatherPaths = 0;
    uint32_t gatherSamples = 0;         // G: VPLs connected to at each sub-path vertex (at least 1)
    uint32_t subPathVisiblePoints = 0;  // visible points the sub-paths' MIS weights look at
    double lightDensityFloor = 0;       // the light density is at least this / area per path
    double defensive = 0;               // a: the share of the selection spread evenly
    float maxG = 0;                     // the contribution estimate's bound on cos cos / d^2
    unsigned threads = 1;
};

// Count density of a pilot walk's level >= 1 VPLs per light path and unit area, a kernel
// estimate over a hash grid: VPLs within `radius` whose normal is within 60 degrees.
class PilotDensity {
public:
    PilotDensity(const std::vector<Vpl>& vpls, uint64_t paths, float radius);
    double at(glm::vec3 y, glm::vec3 n) const;

private:
    glm::ivec3 cellOf(glm::vec3 p) const { return glm::ivec3(glm::floor(p / radius_)); }
    static uint64_t key(glm::ivec3 c) {
        return (uint64_t(uint32_t(c.x) & 0x1fffff) << 42) | (uint64_t(uint32_t(c.y) & 0x1fffff) << 21) |
               uint64_t(uint32_t(c.z) & 0x1fffff);
    }
    float radius_;
    double scale_;
    std::vector<std::pair<glm::vec3, glm::vec3>> points_;
    std::unordered_map<uint64_t, std::vector<size_t>> cells_;
};

class ViewPlacement {
public:
    // points: step 1's visible points; pilot: a walk independent of the candidates, so that the
    // MIS weights do not depend on the VPLs they weight; candidates: the light walk of
    // settings.lightPaths paths whose VPLs are step 2's candidates. All outlive the placement.
    ViewPlacement(const SceneGeometry& geometry, const RayScene& rays, const std::vector<ViewPoint>& points,
                  const WalkResult& pilot, const WalkResult& candidates, const ViewPlacementSettings& settings);

    // The VPLs to render instead of the candidates; adds the rays it traces, the candidate
    // counts and its log lines to r.
    std::vector<Vpl> place(PlacementResult& r) const;

private:
    // A point reached by a camera sub-path: y with the side of its surface the sub-path arrived on.
    struct SurfaceHit {
        glm::vec3 position, geometricNormal, shadingNormal, albedo;
    };
    struct Candidate {
        Vpl vpl;
        glm::vec3 received{0};  // sum over the visible points of f_x G V per unit power
    };
    struct LightCandidates {
        std::vector<Candidate> surface;  // the walk's surface VPLs, in its order
        std::vector<Vpl> punctual;       // punctual lights: exact, always kept
        double weightSum = 0;            // of w_L over the reflected light VPLs (for the log)
        size_t weighted = 0;
    };
    struct GatherVpl {
        Vpl vpl;
        double density = 0;  // d_L(z)
        double balance = 1;  // d_L^2 / (d_L^2 + (M_C p'_C)^2)
    };
    struct GatherPmf {
        std::vector<GatherVpl> vpls;
        std::vector<double> cdf;
        double total = 0;
    };
    struct SubPath {
        bool valid = false;
        SurfaceHit y;
        glm::vec3 reflected{0};  // L̂_r(y_1)
        CandidateView seen;
        uint32_t vertices = 0;
        bool lost = false;
    };
    struct CameraCandidates {
        std::vector<Candidate> candidates;  // those with energy
        double weightSum = 0;               // of w_C over the sub-paths that carry light (for the log)
        double vertexSum = 0;
        size_t lost = 0;
    };
    struct Selection {
        std::vector<Vpl> vpls;
        size_t fromCamera = 0;
    };

    // The densities both partitions of unity weigh the strategies by.
    double lightDensity(glm::vec3 y, glm::vec3 n) const;
    double balance(double density, double subsetCameraDensity) const;

    // Step 2: what the visible points see of the light candidates.
    std::vector<CandidateView> viewLightVpls(uint64_t& raysTraced) const;
    // Step 4, light side: w_L on the light candidates.
    LightCandidates weightLightVpls(const std::vector<CandidateView>& views) const;
    // Step 3: the light VPLs the sub-paths connect to and the pmf they are drawn from ...
    std::vector<CandidateView> viewGatherVpls(uint64_t& raysTraced) const;
    GatherPmf gatherPmf(const std::vector<Vpl>& punctual, const std::vector<CandidateView>& lightViews,
                        uint64_t& raysTraced) const;
    // ... the sub-paths: the first vertex, then the bounces that estimate what it reflects.
    std::vector<SubPath> traceSubPaths(const GatherPmf& pmf, uint64_t& raysTraced) const;
    bool startSubPath(uint64_t c, const std::array<double, 2>& rotation, SubPath& out, uint64_t& traced) const;
    void continueSubPath(uint64_t c, const GatherPmf& pmf, SubPath& out, uint64_t& traced) const;
    glm::vec3 gatherAt(const GatherPmf& pmf, const SurfaceHit& y, uint32_t maxLevel, double u, uint64_t& traced) const;
    double continuationWeight(const SurfaceHit& y, const SurfaceHit& z, glm::vec3 w, uint64_t& traced) const;
    bool hitFrom(glm::vec3 p, glm::vec3 geometricNormal, glm::vec3 w, SurfaceHit& out, uint64_t& traced) const;
    // Step 4, camera side: the camera candidates' power, w_C included.
    CameraCandidates weightSubPaths(const std::vector<SubPath>& paths) const;
    // Step 5: the resampling to K VPLs.
    Selection resample(const std::vector<Candidate>& candidates, size_t lightCandidates,
                       const std::vector<Vpl>& punctual) const;
    void report(const LightCandidates& light, const CameraCandidates& camera, const Selection& kept,
                PlacementResult& r) const;

    const SceneGeometry& geometry_;
    const RayScene& rays_;
    const std::vector<ViewPoint>& points_;
    const WalkResult& candidates_;
    const ViewPlacementSettings settings_;
    const float radius_;
    const size_t levels_;         // L: the candidate walk's levels
    const double n_;              // N
    const size_t m_;              // M: the visible points
    const uint64_t cameraPaths_;  // M_C
    const double mc_;
    const size_t stride_;         // the sub-paths' MIS weights look at every stride-th visible point
    const double densityFloor_;   // lightDensityFloor / (the scene's area)
    const double ng_;             // the paths of the walk whose VPLs the sub-paths connect to
    const uint32_t gather_;       // G
    const PilotDensity pilotDensity_;
};

}  // namespace irad
