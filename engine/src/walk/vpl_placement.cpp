#include "util/parallel.h"
#include "walk/vpl_placement.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numeric>

#include "sampling/point_set.h"
#include "walk/placement_common.h"
#include "walk/view_placement.h"

namespace irad {
namespace {

constexpr std::array<const char*, 4> kPlacementNames = {"light", "view", "auto", "prune"};

// Auto's statistic: the share of the first-bounce flux (level-1 VPLs of the pilot) that lands
// on surfaces the camera sees (in the frustum, facing it, unoccluded).
double visibleFirstBounceFraction(const RayScene& rays, const CameraSetup& camera, const PlacementSettings& s,
                                  const std::vector<Vpl>& pilot, float radius, uint64_t& traced) {
    const float aspect = float(s.width) / float(s.height);
    double total = 0, seen = 0;
    for (const Vpl& v : pilot) {
        if (v.kind != VplKind::Surface || v.level != 1) continue;
        double flux = fluxOf(v, radius);
        total += flux;
        glm::vec3 dir;
        float distance;
        if (!pathToCamera(camera, v.position, aspect, dir, distance) || glm::dot(v.normal, dir) <= 0) continue;
        glm::vec3 from = offsetRayOrigin(v.position, v.normal, dir, radius);
        ++traced;
        if (!rays.occluded(from, dir, distanceToCamera(camera, from))) seen += flux;
    }
    return total > 0 ? seen / total : -1.0;
}

WalkResult pilotWalk(const SceneGeometry& geometry, const RayScene& rays, const LightSampler& lights,
                     const WalkSettings& walk, const PlacementSettings& s) {
    // Owen-scrambled Halton with a seed of its own: independent of the main walk's points
    // whenever those are random or scrambled, and a fixed point set when they are Halton's.
    WalkSettings ps = walk;
    ps.paths = s.pilotPaths;
    ps.sampler = SamplerKind::Scrambled;
    ps.seed = mixSeed(walk.seed, 0x9170);
    ps.maxVpls = 0;
    ps.threads = s.threads;
    return quasiRandomWalk(geometry, rays, lights, ps);
}

void recount(WalkResult& w) {
    size_t levels = std::max<size_t>(1, w.schedule.pathsAtLevel.size());
    w.vplsAtLevel.assign(levels, 0);
    w.powerAtLevel.assign(levels, glm::dvec3(0));
    for (const Vpl& v : w.vpls) {
        size_t j = std::min<size_t>(v.level, levels - 1);
        w.vplsAtLevel[j]++;
        if (v.kind == VplKind::Surface) w.powerAtLevel[j] += glm::dvec3(v.power);
    }
}

struct Timer {
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    double seconds() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
};

// --- prune ---------------------------------------------------------------------------------

void prune(const RayScene& rays, const std::vector<ViewPoint>& points, const PlacementSettings& s, float maxG,
           float radius, uint64_t seed, unsigned threads, PlacementResult& r) {
    std::vector<Vpl>& vpls = r.walk.vpls;
    std::vector<uint8_t> received(vpls.size(), 0);
    std::vector<uint64_t> traced(vpls.size(), 0);
    parallelFor(vpls.size(), 64, threads, [&](uint64_t i) {
        ViewQuery query;
        query.stopAtFirstReceiver = true;
        query.maxG = maxG;
        CandidateView cv = viewOf(rays, points, vpls[i], query, radius, traced[i]);
        received[i] = cv.anyReceiver;
    });
    r.raysTraced += std::accumulate(traced.begin(), traced.end(), uint64_t(0));
    std::vector<double> q(vpls.size());
    size_t unseen = 0;
    for (size_t i = 0; i < vpls.size(); ++i) {
        bool punctual = vpls[i].kind != VplKind::Surface;
        q[i] = received[i] || punctual ? 1.0 : s.pruneKeep;
        unseen += q[i] < 1.0;
    }
    // One uniform offset (randomness, where the estimator needs it): each unseen VPL is kept
    // with probability exactly q_prune, and the kept ones are spread evenly along the list.
    double u = Pcg32(mixSeed(seed, 0x5e1ec7)).nextDouble();
    std::vector<Vpl> kept;
    for (size_t i : systematicSelect(q, u)) {
        Vpl v = vpls[i];
        v.power /= float(q[i]);
        kept.push_back(v);
    }
    r.lightCandidates = vpls.size();
    r.log.push_back("placement: prune: " + std::to_string(unseen) + " of " + std::to_string(vpls.size()) +
                    " VPLs reach none of " + std::to_string(points.size()) +
                    " camera-visible points; each was kept with probability " + format(s.pruneKeep) +
                    " and power / " + format(s.pruneKeep) + ": " + std::to_string(kept.size()) + " VPLs kept");
    vpls = std::move(kept);
    recount(r.walk);
}

}  // namespace

const char* placementName(VplPlacement placement) {
    size_t k = size_t(placement);
    return k < kPlacementNames.size() ? kPlacementNames[k] : "unknown";
}

Result<VplPlacement> parsePlacement(const std::string& name) {
    for (size_t k = 0; k < kPlacementNames.size(); ++k)
        if (name == kPlacementNames[k]) return VplPlacement(k);
    return Status::failure(ErrorCode::InvalidSettings, "unknown VPL placement '" + name + "' (expected light, view, prune or auto)");
}

std::vector<double> inclusionProbabilities(const std::vector<double>& importance, double target, double defensive) {
    const size_t n = importance.size();
    std::vector<double> q(n, 1.0);
    if (n == 0 || target >= double(n)) return q;
    if (!(target > 0)) {
        std::fill(q.begin(), q.end(), 0.0);
        return q;
    }
    double sum = 0;
    for (double v : importance) sum += std::max(0.0, v);
    double a = sum > 0 ? std::clamp(defensive, 0.0, 1.0) : 1.0;
    std::vector<double> share(n);
    for (size_t i = 0; i < n; ++i)
        share[i] = (sum > 0 ? (1.0 - a) * std::max(0.0, importance[i]) / sum : 0.0) + a / double(n);
    // Water-filling: the t largest shares saturate at 1, the rest scale by lambda so that the
    // probabilities sum to the target.
    std::vector<size_t> order(n);
    std::iota(order.begin(), order.end(), size_t(0));
    std::sort(order.begin(), order.end(), [&](size_t x, size_t y) { return share[x] > share[y]; });
    double rest = 0;
    for (double v : share) rest += v;
    double lambda = 0;
    size_t t = 0;
    for (; t < n; ++t) {
        lambda = (target - double(t)) / rest;
        if (lambda * share[order[t]] <= 1.0) break;
        rest -= share[order[t]];
    }
    for (size_t k = 0; k < n; ++k) q[order[k]] = k < t ? 1.0 : std::min(1.0, lambda * share[order[k]]);
    return q;
}

std::vector<size_t> systematicSelect(const std::vector<double>& q, double u) {
    std::vector<size_t> kept;
    double before = 0;
    for (size_t i = 0; i < q.size(); ++i) {
        double after = before + q[i];
        // Points u + j in [before, after): ceil(after - u) - ceil(before - u) of them.
        if (std::ceil(after - u) - std::ceil(before - u) >= 1.0) kept.push_back(i);
        before = after;
    }
    return kept;
}

PlacementResult placeVpls(const SceneGeometry& geometry, const RayScene& rays, const LightSampler& lights,
                          const CameraSetup& camera, const RenderSettings& settings) {
    WalkSettings ws;
    ws.paths = settings.paths;
    ws.sampler = settings.sampler;
    ws.seed = settings.seed;
    ws.maxBounces = settings.maxBounces;
    ws.maxVpls = settings.maxVpls;
    PlacementSettings placement;
    placement.placement = settings.placement;
    placement.width = settings.width;
    placement.height = settings.height;
    placement.clamp = settings.clamp;
    return placeVpls(geometry, rays, lights, camera, ws, placement);
}

PlacementResult placeVpls(const SceneGeometry& geometry, const RayScene& rays, const LightSampler& lights,
                          const CameraSetup& camera, const WalkSettings& walk, const PlacementSettings& settings) {
    PlacementResult r;
    r.walk = quasiRandomWalk(geometry, rays, lights, walk);
    r.raysTraced = r.walk.raysTraced;
    if (settings.placement == VplPlacement::Light) {
        r.used = VplPlacement::Light;
        return r;
    }
    const uint64_t plainVpls = r.walk.vpls.size();
    Timer timer;
    const unsigned threads = threadCount(settings.threads);
    const float radius = geometry.radius();
    // The clamp the renderer applies; the contribution estimate always bounds G (a candidate a
    // visible point almost touches would otherwise take all the selection's probability).
    const float clamp = settings.clamp > 0 ? settings.clamp : 0.1f;
    const float maxG = 1.0f / ((clamp * radius) * (clamp * radius));
    std::vector<ViewPoint> points = traceVisiblePoints(geometry, rays, camera, settings);
    r.raysTraced += settings.visiblePoints;

    VplPlacement mode = settings.placement;
    WalkResult pilot;
    if (mode == VplPlacement::View || mode == VplPlacement::Auto) {
        pilot = pilotWalk(geometry, rays, lights, walk, settings);
        r.raysTraced += pilot.raysTraced;
    }
    if (mode == VplPlacement::Auto) {
        uint64_t traced = 0;
        r.visibleFluxFraction = visibleFirstBounceFraction(rays, camera, settings, pilot.vpls, radius, traced);
        r.raysTraced += traced;
        if (r.visibleFluxFraction < 0) {
            mode = VplPlacement::Light;
            r.log.push_back("placement: auto chose light: the light makes no first bounce here (no level-1 VPL in a " +
                            std::to_string(settings.pilotPaths) + "-path pilot walk), so there is nothing to place");
        } else {
            mode = r.visibleFluxFraction >= settings.autoThreshold ? VplPlacement::Light : VplPlacement::View;
            r.log.push_back(
                "placement: auto chose " + std::string(placementName(mode)) + ": " +
                format(100 * r.visibleFluxFraction) + " % of the light's first-bounce flux (" +
                std::to_string(settings.pilotPaths) + "-path pilot walk) lands on surfaces the camera sees, " +
                (mode == VplPlacement::Light ? "at least " : "below ") + format(100 * settings.autoThreshold) +
                " %" +
                (mode == VplPlacement::Light ? ": the light walk already puts its VPLs in view"
                                             : ": most light VPLs would fall out of view, so VPLs are placed from the camera"));
        }
    }
    r.used = mode;
    if (points.empty() && mode != VplPlacement::Light) {
        r.log.push_back(std::string("placement: ") + placementName(mode) +
                        ": the camera sees no geometry; the walk's VPLs are used as they are");
        return r;
    }
    if (mode == VplPlacement::Prune) prune(rays, points, settings, maxG, radius, walk.seed, threads, r);
    if (mode == VplPlacement::View) {
        // The light candidates: a walk of lightCandidateFactor N paths (the same sampler and
        // seed; by default N, the plain walk itself), resampled below to as many VPLs as the
        // plain walk made, unless targetVpls says otherwise: the GPU's work is light's.
        WalkSettings cw = walk;
        cw.paths = walk.paths * std::max<uint32_t>(1, settings.lightCandidateFactor);
        if (walk.maxVpls) cw.maxVpls = walk.maxVpls * std::max<uint32_t>(1, settings.lightCandidateFactor);
        if (cw.paths != walk.paths) {
            r.walk = quasiRandomWalk(geometry, rays, lights, cw);
            r.raysTraced += r.walk.raysTraced;
        }
        // The light VPLs the camera sub-paths connect to: a walk of gatherCandidateFactor
        // times as many paths again (cheap: they need no full view of the visible points).
        WalkResult gather;
        WalkSettings gs = cw;
        gs.paths = cw.paths * std::max<uint32_t>(1, settings.gatherCandidateFactor);
        if (cw.maxVpls) gs.maxVpls = cw.maxVpls * std::max<uint32_t>(1, settings.gatherCandidateFactor);
        if (gs.paths != cw.paths) {
            gather = quasiRandomWalk(geometry, rays, lights, gs);
            r.raysTraced += gather.raysTraced;
        }
        const uint64_t punctual = lights.punctualVpls().size();
        ViewPlacementSettings view;
        view.lightPaths = cw.paths;
        view.seed = cw.seed;
        view.cameraPaths = settings.cameraPaths ? settings.cameraPaths : 8 * walk.paths;
        view.targetVpls = settings.targetVpls ? settings.targetVpls : plainVpls > punctual ? plainVpls - punctual : 0;
        view.pilotPaths = settings.pilotPaths;
        view.gatherWalk = gs.paths != cw.paths ? &gather : nullptr;
        view.gatherPaths = gs.paths;
        view.gatherSamples = settings.gatherSamples;
        view.subPathVisiblePoints = settings.subPathVisiblePoints;
        view.lightDensityFloor = settings.lightDensityFloor;
        view.defensive = settings.defensive;
        view.maxG = maxG;
        view.threads = threads;
        std::vector<Vpl> placed = ViewPlacement(geometry, rays, points, pilot, r.walk, view).place(r);
        r.walk.vpls = std::move(placed);
        recount(r.walk);
    }
    r.walk.raysTraced = r.raysTraced;
    r.log.push_back(std::string("placement: ") + placementName(mode) + ": " + std::to_string(r.walk.vpls.size()) +
                    " VPLs to render, " + std::to_string(r.raysTraced) + " rays, " + format(timer.seconds()) +
                    " s beyond the walk");
    return r;
}

}  // namespace irad
