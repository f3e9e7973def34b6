// Where the VPLs go: as Keller's walk leaves them (`light`), pruned of those no
// camera-visible point receives (`prune`), or placed where the camera needs them (`view`),
// after Segovia, Iehl, Mitanchey and Peroche, "Bidirectional Instant Radiosity" (EGSR 2006).
// `auto` decides between light and view from a cheap pre-pass: the share of the light's
// first-bounce flux (level-1 VPLs of a pilot walk) that lands on surfaces the camera sees; light
// at or above autoThreshold (20 %; the Cornell box has 64 %, the door scene 0.6 %), else view.
//
// Every mode keeps the estimator of conventions.md §2 unbiased: the image is the sum over VPLs of
//   f_x P V G(x, y),
// and each mode only changes which VPLs are summed and with what power, so that the expected
// sum stays the same. The derivation, as the code follows it (view: ViewPlacement,
// view_placement.h, a method per step):
//
// 1. Camera-visible points X = {x_m}, m < M: primary rays through Halton (2, 3) points of the
//    image, with the rasteriser's camera. They are fixed before anything else is drawn.
//
// 2. Candidates from light paths: the VPLs S_L of the plain quasi-random walk (N paths, L levels).
//    For any fixed function h, E[sum_{v in S_L, level j} h(y_v) P_v] = integral of h L_o^(j) dA,
//    L_o^(j) the radiance leaving y after j reflections on the way (level 0: the emission).
//
// 3. Candidates from camera sub-paths (view only): M_C = k M sub-paths, k per visible point;
//    sub-path c leaves x_m, m = c mod M, in a cosine-distributed direction and hits y_1. Given X,
//    y_1 has the mixture area density
//      p_C(y) = (1/M) sum_m V(x_m, y) cos_m / pi * cos_y / |x_m - y|^2
//    (x_m on the side of y's surface that faces it, directions above x_m's surface only), and
//    becomes the VPL  P_c = w_C(y_1) L̂_r(y_1) / (M_C p_C(y_1)),  L̂_r an unbiased estimate of the
//    radiance y_1 reflects (levels 1 .. L-1, as the walk's VPLs): at each vertex y_k, G light
//    VPLs are connected to (drawn systematically from a pmf g, half by flux, half by estimated
//    image contribution, weight 1 / (G g_v)), and the sub-path goes on in a cosine direction
//    (Russian roulette), the reflected light split between the two by a second partition of
//    unity w'_L(y_k, z) + w'_C(y_k, z) = 1 over the point z it comes from:
//      w'_L = d^2 / (d^2 + (M_C p'_C(z))^2) * d / (d + G(y_k, z) / pi),  d = N (p_pilot + floor),
//    so that where light VPLs are rare (the far side of a door) the sub-path keeps bouncing
//    rather than leaning on a handful of them, and near z (G large, the 1 / d^2 spike) the
//    cosine sample takes over: a connection contributes at most pi L(z). Emission (level 0) and
//    punctual lights are always connected. At depth k only levels <= L-1-k are connected to, so
//    no path is longer than the walk's.
//
// 4. Multiple importance for the image: reflected radiance (levels >= 1) is split between the
//    two strategies by a partition of unity w_L + w_C = 1 over (y, side), a fixed function of y
//    given X and a pilot walk independent of S_L (the power heuristic on their densities):
//      w_C(y) = (M_C p_C)^2 / ((M_C p_C)^2 + (N (p_pilot + floor))^2),  w_L = 1 - w_C,
//    p_pilot the pilot's count density of level >= 1 VPLs per light path (a kernel estimate),
//    floor = lightDensityFloor / (the scene's surface area), which bounds w_C / (M_C p_C).
//    Light VPLs of level >= 1 get P_v w_L(y_v); level 0 and punctual lights keep their power.
//    Then E[light part + camera part] = integral f V G (w_L + w_C) L_r dA = the walk's own
//    expectation, for any such w: wherever no camera sub-path can reach (p_C = 0), w_L = 1.
//
// 5. Resampling (view) and pruning: candidates i (with the powers of 4) are kept with inclusion
//    probabilities q_i and power P_i / q_i (Horvitz-Thompson): E[1{i kept} / q_i] = 1 for each i,
//    so the expected image is unchanged. q_i is decided by an estimate of i's contribution to the
//    image, s_i = sum_m f_{x_m} P_i V G (the same visible points): view takes
//      q_i = min(1, lambda ((1 - a) s_i / sum s + a / n)),   sum_i q_i = K,
//    (a the defensive share, so no candidate has q_i = 0), prune takes q_i = 1 where s_i > 0 and
//    q_i = q_prune where none of the M points receives it. The selection is systematic sampling
//    in candidate order with one uniform offset: each i is kept with probability exactly q_i, and
//    exactly K (view) are kept. K defaults to the plain walk's VPL count: view renders as many
//    VPLs as light, so the GPU's work is the same and the CPU's placement is the only extra.
//
// Quasi-random structure: the light walk is Keller's walk unchanged; the visible points are a
// Halton (2, 3) prefix over the image; each visible point's first sub-path directions are a
// Halton (2, 3) prefix. Randomness replaces it where the estimator needs an independent uniform
// variable: the Cranley-Patterson rotation of each visible point's directions, the sub-paths
// beyond their first vertex (directions, roulette, gathering offsets: PCG32 per sub-path, from
// the seed), the selection's offset, and the pilot walk (Owen-scrambled Halton with its own
// seed, so that the MIS weights do not depend on the VPLs they weight).
#pragma once

#include <string>
#include <vector>

#include "irad/renderer.h"
#include "scene/camera_setup.h"
#include "walk/quasi_random_walk.h"

namespace irad {

struct PlacementSettings {
    VplPlacement placement = VplPlacement::Light;
    uint32_t width = 512, height = 512;  // the image the visible points are spread over
    float clamp = 0.1f;                  // the renderer's relative clamp (the contribution estimate uses it)
    uint32_t visiblePoints = 256;        // M: camera-visible points (primary rays)
    uint64_t cameraPaths = 0;            // M_C: camera sub-paths; 0: 8 N, rounded up to a multiple of M
    uint64_t targetVpls = 0;             // K: VPLs view keeps; 0: as many as the plain walk of N paths makes
    // view's light candidates: a walk of this many times N paths (measured: 4 gained nothing at
    // equal K on the door scene, the resampling spends what the extra candidates bring)
    uint32_t lightCandidateFactor = 1;
    uint32_t gatherSamples = 32;         // G: light VPLs each camera sub-path vertex connects to
    // ... drawn from a walk of this many times the candidates' paths (measured: 4 gained nothing on
    // the door scene and doubled the Cornell box's run-to-run spread, hence 1)
    uint32_t gatherCandidateFactor = 1;
    uint32_t subPathVisiblePoints = 32;  // visible points the sub-paths' MIS weights look at
    double defensive = 0.1;              // a: the share of view's selection spread evenly
    double pruneKeep = 0.125;            // q_prune: probability of keeping a VPL no visible point receives
    uint64_t pilotPaths = 2048;          // light paths of the pre-pass (MIS density, auto's statistic)
    double lightDensityFloor = 0.05;     // the MIS weights' light density is at least this / area per path
    double autoThreshold = 0.2;          // auto: light when at least this share of first-bounce flux is in view
    unsigned threads = 0;                // 0: all cores
};

struct PlacementResult {
    WalkResult walk;  // vpls: what is rendered (the plain walk's result, unchanged, for light)
    VplPlacement used = VplPlacement::Light;  // never Auto
    std::vector<std::string> log;             // for RenderLog
    uint64_t lightCandidates = 0, cameraCandidates = 0;
    double visibleFluxFraction = -1;  // auto's statistic; -1 when not computed
    uint64_t raysTraced = 0;          // the walk's and placement's together
};

// Light returns exactly quasiRandomWalk(geometry, rays, lights, walk).
PlacementResult placeVpls(const SceneGeometry& geometry, const RayScene& rays, const LightSampler& lights,
                          const CameraSetup& camera, const WalkSettings& walk, const PlacementSettings& settings);
// The VPLs Renderer::render makes for `settings` (its walk and placement settings): the one call
// both the render session and the clamp compensation make, so that they see the same VPLs.
PlacementResult placeVpls(const SceneGeometry& geometry, const RayScene& rays, const LightSampler& lights,
                          const CameraSetup& camera, const RenderSettings& settings);

// The pieces of step 5, exposed for the tests.
// Inclusion probabilities q_i = min(1, lambda ((1 - defensive) s_i / sum s + defensive / n)) with
// sum q_i = target (all 1 when target >= n; uniform when every s_i is 0).
std::vector<double> inclusionProbabilities(const std::vector<double>& importance, double target, double defensive);
// Systematic sampling: i is kept iff some u + j (j integer) lies in [Q_{i-1}, Q_i), Q the running
// sum of q (each q_i <= 1). u in [0, 1). Returns the kept indices in order.
std::vector<size_t> systematicSelect(const std::vector<double>& q, double u);

}  // namespace irad
