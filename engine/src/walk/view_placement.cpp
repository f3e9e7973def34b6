#include "walk/view_placement.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "sampling/point_set.h"
#include "util/parallel.h"

namespace irad {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The gathering pmf's share by estimated image contribution (the rest is by flux); measured
// on the door scene, 0.2 and 0.8 both did worse than half and half.
constexpr double kSeenShare = 0.5;

// The partition of unity of step 4 at (y, side n): w_C = (M_C p_C)^2 / ((M_C p_C)^2 + (N p_L)^2),
// the power heuristic (Veach's beta = 2) on the two strategies' VPL densities. Sharper than the
// balance heuristic, so that the few, heavy light VPLs of a room lit through a door are left to
// the camera's sub-paths almost entirely.
double cameraWeight(double cameraPaths, double density, double lightPaths, double pilotDensity) {
    double pc = cameraPaths * density, pl = lightPaths * pilotDensity;
    return pc > 0 ? pc * pc / (pc * pc + pl * pl) : 0.0;
}

// w'_L(y, z) from its first factor (`balance`) and G(y, z): the second factor is the balance
// heuristic between the light VPLs at z (density d_L) and the sub-path's one cosine sample of
// density G / pi, so that near z the next vertex takes over and a connection never contributes
// the unbounded 1 / d^2.
double connectionWeight(double density, double balance, double g) {
    return density > 0 ? balance * density / (density + g / kPi) : 0.0;
}

// Camera sub-paths, k per visible point so that each is used equally often. None when the
// walk makes no reflected light (a single level).
uint64_t cameraPathCount(uint64_t wanted, size_t m, size_t levels) {
    return m > 0 && levels >= 2 ? (wanted + m - 1) / m * m : 0;
}

}  // namespace

PilotDensity::PilotDensity(const std::vector<Vpl>& vpls, uint64_t paths, float radius) : radius_(radius) {
    scale_ = 1.0 / (double(std::max<uint64_t>(1, paths)) * kPi * double(radius) * radius);
    for (const Vpl& v : vpls)
        if (v.kind == VplKind::Surface && v.level >= 1) {
            cells_[key(cellOf(v.position))].push_back(points_.size());
            points_.push_back({v.position, v.normal});
        }
}

double PilotDensity::at(glm::vec3 y, glm::vec3 n) const {
    glm::ivec3 c = cellOf(y);
    size_t count = 0;
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                auto it = cells_.find(key(c + glm::ivec3(dx, dy, dz)));
                if (it == cells_.end()) continue;
                for (size_t k : it->second) {
                    const auto& p = points_[k];
                    glm::vec3 d = p.first - y;
                    if (glm::dot(d, d) <= radius_ * radius_ && glm::dot(p.second, n) > 0.5f) ++count;
                }
            }
    return double(count) * scale_;
}

ViewPlacement::ViewPlacement(const SceneGeometry& geometry, const RayScene& rays, const std::vector<ViewPoint>& points,
                             const WalkResult& pilot, const WalkResult& candidates,
                             const ViewPlacementSettings& settings)
    : geometry_(geometry),
      rays_(rays),
      points_(points),
      candidates_(candidates),
      settings_(settings),
      radius_(geometry.radius()),
      levels_(candidates.schedule.pathsAtLevel.size()),
      n_(double(settings.lightPaths)),
      m_(points.size()),
      cameraPaths_(cameraPathCount(settings.cameraPaths, m_, levels_)),
      mc_(double(cameraPaths_)),
      stride_(std::max<size_t>(1, m_ / std::max<uint32_t>(1, settings.subPathVisiblePoints))),
      densityFloor_(settings.lightDensityFloor / std::max(1e-30, geometry.surfaceArea())),
      ng_(settings.gatherWalk ? double(settings.gatherPaths) : n_),
      gather_(std::max<uint32_t>(1, settings.gatherSamples)),
      pilotDensity_(pilot.vpls, settings.pilotPaths, 0.1f * radius_) {}

std::vector<Vpl> ViewPlacement::place(PlacementResult& r) const {
    const std::vector<CandidateView> lightViews = viewLightVpls(r.raysTraced);
    const LightCandidates light = weightLightVpls(lightViews);
    const GatherPmf pmf = gatherPmf(light.punctual, lightViews, r.raysTraced);
    const CameraCandidates camera = weightSubPaths(traceSubPaths(pmf, r.raysTraced));
    std::vector<Candidate> candidates;
    for (const Candidate& c : light.surface)
        if (hasEnergy(c.vpl.power)) candidates.push_back(c);
    r.lightCandidates = candidates.size();
    r.cameraCandidates = camera.candidates.size();
    candidates.insert(candidates.end(), camera.candidates.begin(), camera.candidates.end());
    Selection kept = resample(candidates, r.lightCandidates, light.punctual);
    report(light, camera, kept, r);
    return std::move(kept.vpls);
}

// The light strategy's density as the partitions see it: the pilot's, but never below a floor
// of lightDensityFloor / (the scene's area) per path. So w_C / (M_C p_C), the factor in a
// camera VPL's power, stays below 1 / (2 N floor) where few visible points reach y (a door's
// jamb, seen at a grazing angle), where it would otherwise be unbounded.
double ViewPlacement::lightDensity(glm::vec3 y, glm::vec3 n) const { return pilotDensity_.at(y, n) + densityFloor_; }

// The first factor of w'_L: step 4's power heuristic between the light VPLs at z and the camera
// sub-paths, so that where the sub-paths are dense and light VPLs rare (the far side of a door)
// the sub-path goes on bouncing rather than a handful of light VPLs carrying every sub-path.
double ViewPlacement::balance(double density, double subsetCameraDensity) const {
    double pc = mc_ * subsetCameraDensity;
    return density > 0 ? density * density / (density * density + pc * pc) : 0.0;
}

// Step 2: what the visible points see of each light VPL (s_i, for the resampling and the
// gathering pmf) and, for reflected light, the camera density p_C that step 4 weights it by.
std::vector<CandidateView> ViewPlacement::viewLightVpls(uint64_t& raysTraced) const {
    const std::vector<Vpl>& vpls = candidates_.vpls;
    std::vector<CandidateView> views(vpls.size());
    std::vector<uint64_t> traced(vpls.size(), 0);
    parallelFor(vpls.size(), 64, settings_.threads, [&](uint64_t i) {
        ViewQuery query;
        query.density = cameraPaths_ > 0 && vpls[i].kind == VplKind::Surface && vpls[i].level >= 1;
        query.stride = stride_;
        query.maxG = settings_.maxG;
        views[i] = viewOf(rays_, points_, vpls[i], query, radius_, traced[i]);
    });
    raysTraced += std::accumulate(traced.begin(), traced.end(), uint64_t(0));
    return views;
}

// Step 4 for the light VPLs: P_v w_L(y_v) on reflected light, the share the camera sub-paths do
// not cover; emission and punctual lights keep their power (no sub-path estimates them).
ViewPlacement::LightCandidates ViewPlacement::weightLightVpls(const std::vector<CandidateView>& views) const {
    LightCandidates out;
    const std::vector<Vpl>& vpls = candidates_.vpls;
    for (size_t i = 0; i < vpls.size(); ++i) {
        const Vpl& v = vpls[i];
        if (v.kind != VplKind::Surface) {
            out.punctual.push_back(v);
            continue;
        }
        Candidate c{v, views[i].received};
        if (v.level >= 1 && cameraPaths_ > 0) {
            double wl = 1.0 - cameraWeight(mc_, views[i].density, n_, lightDensity(v.position, v.normal));
            c.vpl.power *= float(wl);
            out.weightSum += wl;
            ++out.weighted;
        }
        out.surface.push_back(c);
    }
    return out;
}

// Step 3, a gathering walk of its own: each of its VPLs is seen from the subset of visible
// points only, which is all the MIS weights and the pmf need (cheap, as it has more VPLs).
std::vector<CandidateView> ViewPlacement::viewGatherVpls(uint64_t& raysTraced) const {
    const WalkResult& gw = *settings_.gatherWalk;
    std::vector<ViewPoint> subset;
    for (size_t i = 0; i < m_; i += stride_) subset.push_back(points_[i]);
    std::vector<CandidateView> views(gw.vpls.size());
    std::vector<uint64_t> traced(gw.vpls.size(), 0);
    parallelFor(gw.vpls.size(), 64, settings_.threads, [&](uint64_t i) {
        const Vpl& v = gw.vpls[i];
        if (v.kind != VplKind::Surface || v.level + 2 > levels_) return;
        ViewQuery query;
        query.density = v.level >= 1;
        query.stride = 1;
        query.maxG = settings_.maxG;
        views[i] = viewOf(rays_, subset, v, query, radius_, traced[i]);
    });
    raysTraced += std::accumulate(traced.begin(), traced.end(), uint64_t(0));
    return views;
}

// Step 3's pmf g over the light VPLs a sub-path vertex connects to (levels 0 .. L-2, punctual
// lights included; the candidates' own, or a gathering walk's): half by flux, half by estimated
// image contribution (VPLs that reach what the camera sees are likely to reach where light must
// arrive), each times its first MIS factor, so that every VPL a sub-path could use with a
// positive weight keeps a positive probability.
ViewPlacement::GatherPmf ViewPlacement::gatherPmf(const std::vector<Vpl>& punctual,
                                                  const std::vector<CandidateView>& lightViews,
                                                  uint64_t& raysTraced) const {
    const WalkResult& gw = settings_.gatherWalk ? *settings_.gatherWalk : candidates_;
    const std::vector<CandidateView> gatherViews =
        settings_.gatherWalk ? viewGatherVpls(raysTraced) : std::vector<CandidateView>();
    const std::vector<CandidateView>& views = settings_.gatherWalk ? gatherViews : lightViews;
    GatherPmf pmf;
    std::vector<double> flux, seen;
    double fluxSum = 0, seenSum = 0;
    auto consider = [&](const Vpl& v, const CandidateView* view) {
        if (v.level + 2 > levels_) return;
        GatherVpl gv{v, 0.0, 1.0};
        if (v.kind == VplKind::Surface && v.level >= 1) {
            gv.density = ng_ * lightDensity(v.position, v.normal);
            gv.balance = balance(gv.density, view->subsetDensity);
        }
        double f = fluxOf(v, radius_) * gv.balance;
        if (!(f > 0)) return;
        pmf.vpls.push_back(gv);
        flux.push_back(f);
        seen.push_back(view ? std::max(0.0, mean3(v.power * view->received)) * gv.balance : 0.0);
        fluxSum += f;
        seenSum += seen.back();
    };
    for (const Vpl& v : punctual) consider(v, nullptr);
    for (size_t i = 0; i < gw.vpls.size(); ++i)
        if (gw.vpls[i].kind == VplKind::Surface) consider(gw.vpls[i], &views[i]);
    double acc = 0;
    for (size_t k = 0; k < flux.size(); ++k) {
        acc += seenSum > 0 ? (1.0 - kSeenShare) * flux[k] / fluxSum + kSeenShare * seen[k] / seenSum : flux[k] / fluxSum;
        pmf.cdf.push_back(acc);
    }
    pmf.total = pmf.cdf.empty() ? 0.0 : pmf.cdf.back();
    return pmf;
}

// Step 3: M_C camera sub-paths, sub-path c from visible point c mod M, so that VPLs are placed
// where the camera needs them (Segovia et al.'s camera side). Each visible point's first
// directions are a Halton (2, 3) prefix, stratified over its hemisphere, under a random
// Cranley-Patterson rotation per point: so that each direction on its own has the cosine
// density that p_C, which its VPL's power divides by, assumes.
std::vector<ViewPlacement::SubPath> ViewPlacement::traceSubPaths(const GatherPmf& pmf, uint64_t& raysTraced) const {
    std::vector<SubPath> paths(cameraPaths_);
    std::vector<uint64_t> traced(cameraPaths_, 0);
    std::vector<std::array<double, 2>> rotation(m_);
    for (size_t k = 0; k < m_; ++k) {
        Pcg32 rng(mixSeed(settings_.seed, 0xd1ec), k);
        rotation[k] = {rng.nextDouble(), rng.nextDouble()};
    }
    parallelFor(cameraPaths_, 64, settings_.threads, [&](uint64_t c) {
        if (startSubPath(c, rotation[c % m_], paths[c], traced[c])) continueSubPath(c, pmf, paths[c], traced[c]);
    });
    raysTraced += std::accumulate(traced.begin(), traced.end(), uint64_t(0));
    return paths;
}

// x_m -> y_1, the vertex the camera VPL sits at, and what the visible points see of it: its
// exact density p_C (with y_1's geometric normal), which the VPL's power divides by, and the
// partition's. False when the sub-path makes no VPL.
bool ViewPlacement::startSubPath(uint64_t c, const std::array<double, 2>& rotation, SubPath& out,
                                 uint64_t& traced) const {
    const ViewPoint& x = points_[c % m_];
    const uint64_t k = c / m_;
    double u0 = RadicalInverse(0, k) + rotation[0], u1 = RadicalInverse(1, k) + rotation[1];
    u0 = std::min(u0 - std::floor(u0), kOneMinusEpsilon);
    u1 = std::min(u1 - std::floor(u1), kOneMinusEpsilon);
    glm::vec3 w = cosineDirection(x.shadingNormal, u0, u1);
    // Directions under the true surface are no sample (p_C leaves them out).
    if (glm::dot(x.geometricNormal, w) <= 0) return false;
    if (!hitFrom(x.position, x.geometricNormal, w, out.y, traced)) return false;
    Vpl probe;
    probe.kind = VplKind::Surface;
    probe.level = 1;
    probe.position = out.y.position;
    probe.normal = out.y.shadingNormal;
    ViewQuery query;
    query.density = true;
    query.trueNormal = &out.y.geometricNormal;
    query.stride = stride_;
    query.maxG = settings_.maxG;
    out.seen = viewOf(rays_, points_, probe, query, radius_, traced);
    // A first hit its own visible point does not see (an occlusion test that grazes an
    // edge) has no density to divide by: the sub-path is lost, and counted.
    if (!(out.seen.trueDensity > 0 && out.seen.density > 0)) {
        out.lost = true;
        return false;
    }
    return true;
}

// y_1 -> y_2 -> ...: the unbiased estimate of the radiance y_1 reflects,
//   L̂_r(y_1) = sum_k beta_k rho_k/pi Ê_k(y_k),  beta_1 = 1,
//   beta_{k+1} = beta_k rho_k w'_C(y_k, y_{k+1}) / s_k:
// the light reflected toward y_k is split at its source z: the w'_L share comes from the
// light VPLs gathered at y_k (levels <= L-1-k, so no path exceeds the walk's L-1 levels), the
// rest from the next vertex (cosine sampling: f cos / pdf = rho), with Russian roulette of
// survival s_k = min(1, max rho_k). Where light VPLs are dense and far, w'_C ~ 0 ends it.
// Beyond the first vertex the sub-path is Monte Carlo: PCG32 per sub-path for the gathering
// offsets, the roulette and the directions.
void ViewPlacement::continueSubPath(uint64_t c, const GatherPmf& pmf, SubPath& out, uint64_t& traced) const {
    Pcg32 rng(mixSeed(settings_.seed, 0x6a7e), c);
    SurfaceHit y = out.y;
    glm::vec3 beta(1.0f);
    for (uint32_t depth = 1;; ++depth) {
        out.reflected += beta * gatherAt(pmf, y, uint32_t(levels_) - 1 - depth, rng.nextDouble(), traced);
        ++out.vertices;
        if (depth + 1 > levels_ - 1) break;
        float survive = std::min(1.0f, std::max({y.albedo.x, y.albedo.y, y.albedo.z}));
        if (rng.nextDouble() >= survive) break;
        double a = rng.nextDouble(), b = rng.nextDouble();
        glm::vec3 wNext = cosineDirection(y.shadingNormal, a, b);
        if (glm::dot(y.geometricNormal, wNext) <= 0) break;
        SurfaceHit z;
        if (!hitFrom(y.position, y.geometricNormal, wNext, z, traced)) break;
        double wc = continuationWeight(y, z, wNext, traced);
        if (!(wc > 0)) break;
        beta *= y.albedo * float(wc / survive);
        y = z;
    }
    out.valid = hasEnergy(out.reflected);
}

// The w'_L share of the light reflected at y: rho/pi sum_k w'_L E_{v_k}(y) / (G g_{v_k}), G
// VPLs of level <= maxLevel drawn systematically from the pmf with one uniform offset (each
// VPL is expected exactly G g_v times, and the draws are stratified over the pmf). Emission
// and punctual lights have weight 1. Not clamped: the MIS weight bounds it.
glm::vec3 ViewPlacement::gatherAt(const GatherPmf& pmf, const SurfaceHit& y, uint32_t maxLevel, double u,
                                  uint64_t& traced) const {
    glm::vec3 e(0);
    if (pmf.vpls.empty()) return e;
    for (uint32_t j = 0; j < gather_; ++j) {
        double t = (double(j) + u) / double(gather_) * pmf.total;
        size_t k = size_t(std::upper_bound(pmf.cdf.begin(), pmf.cdf.end(), t) - pmf.cdf.begin());
        k = std::min(k, pmf.cdf.size() - 1);
        const GatherVpl& gv = pmf.vpls[k];
        const Vpl& v = gv.vpl;
        if (v.level > maxLevel) continue;
        double pick = (pmf.cdf[k] - (k ? pmf.cdf[k - 1] : 0.0)) / pmf.total;
        glm::vec3 irr = vplIrradiance(v, y.position, y.shadingNormal, 0.0f);
        if (!hasEnergy(irr)) continue;
        double weight = 1.0;
        if (v.kind == VplKind::Surface && v.level >= 1) {
            glm::vec3 d = v.position - y.position;
            float d2 = glm::dot(d, d);
            glm::vec3 w = d / std::sqrt(d2);
            double g = double(std::max(0.0f, glm::dot(y.shadingNormal, w))) *
                       std::max(0.0f, glm::dot(v.normal, -w)) / d2;
            weight = connectionWeight(gv.density, gv.balance, g);
            if (!(weight > 0)) continue;
        }
        ++traced;
        if (!unoccluded(rays_, y.position, y.geometricNormal, v, radius_)) continue;
        e += irr * float(weight / (double(gather_) * pick));
    }
    return y.albedo * kInvPi * e;
}

// w'_C(y, z) = 1 - w'_L(y, z) for the next vertex z, reached along w: the share of the light z
// reflects toward y that the sub-path carries on (the rest was gathered at y). p'_C is step 1's
// camera density over the subset of visible points: cheaper, and any fixed function will do.
double ViewPlacement::continuationWeight(const SurfaceHit& y, const SurfaceHit& z, glm::vec3 w,
                                         uint64_t& traced) const {
    glm::vec3 dz = z.position - y.position;
    float dz2 = glm::dot(dz, dz);
    double g = double(glm::dot(y.shadingNormal, w)) * std::max(0.0f, glm::dot(z.shadingNormal, -w)) / dz2;
    double density = ng_ * lightDensity(z.position, z.shadingNormal);
    double pc = subsetDensityAt(rays_, points_, stride_, z.position, z.shadingNormal, radius_, traced);
    return 1.0 - connectionWeight(density, balance(density, pc), g);
}

// The first hit along w from a surface point, its normals turned to the side w arrives on, kept
// off the triangle's edges as the walk's hits are. False where it misses or absorbs everything.
bool ViewPlacement::hitFrom(glm::vec3 p, glm::vec3 geometricNormal, glm::vec3 w, SurfaceHit& out,
                            uint64_t& traced) const {
    RayHit hit = rays_.intersect(offsetRayOrigin(p, geometricNormal, w, radius_), w);
    ++traced;
    if (!hit.hit) return false;
    keepOffEdges(hit.u, hit.v, float(kEdgeInset));
    SurfacePoint sp = geometry_.surfacePoint(hit.instance, hit.primitive, hit.triangle, hit.u, hit.v);
    if (glm::dot(sp.geometricNormal, w) > 0) {
        sp.geometricNormal = -sp.geometricNormal;
        sp.shadingNormal = -sp.shadingNormal;
    }
    out = {sp.position, sp.geometricNormal, sp.shadingNormal, geometry_.albedo(sp.material, sp.uv)};
    return hasEnergy(out.albedo);
}

// Step 4 for the camera candidates: the VPL at y_1 with P = w_C L̂_r / (M_C p_C), p_C the exact
// density y_1 was drawn with: an unbiased estimate of the w_C share of the light y_1 reflects,
// which the light VPLs' w_L leaves to it.
ViewPlacement::CameraCandidates ViewPlacement::weightSubPaths(const std::vector<SubPath>& paths) const {
    CameraCandidates out;
    for (const SubPath& p : paths) {
        out.lost += p.lost;
        if (!p.valid) continue;
        double wc = cameraWeight(mc_, p.seen.density, n_, lightDensity(p.y.position, p.y.shadingNormal));
        Candidate c;
        c.vpl.kind = VplKind::Surface;
        c.vpl.level = 1;  // stands for levels 1 .. L-1 at once; counted as 1
        c.vpl.position = p.y.position;
        c.vpl.normal = p.y.shadingNormal;
        c.vpl.power = p.reflected * float(wc / (mc_ * p.seen.trueDensity));
        c.received = p.seen.received;
        out.weightSum += wc;
        out.vertexSum += p.vertices;
        if (hasEnergy(c.vpl.power)) out.candidates.push_back(c);
    }
    return out;
}

// Step 5: K of the candidates by estimated image contribution, each kept with probability q_i
// and power P_i / q_i (Horvitz-Thompson), so that the expected image is unchanged and the GPU
// renders as many VPLs as light placement would. The punctual lights are kept as they are.
ViewPlacement::Selection ViewPlacement::resample(const std::vector<Candidate>& candidates, size_t lightCandidates,
                                                 const std::vector<Vpl>& punctual) const {
    std::vector<double> importance(candidates.size());
    for (size_t i = 0; i < candidates.size(); ++i)
        importance[i] = std::max(0.0, mean3(candidates[i].vpl.power * candidates[i].received));
    std::vector<double> q = inclusionProbabilities(importance, double(settings_.targetVpls), settings_.defensive);
    double u = Pcg32(mixSeed(settings_.seed, 0x5e1ec7)).nextDouble();
    Selection kept;
    kept.vpls = punctual;
    for (size_t i : systematicSelect(q, u)) {
        Vpl v = candidates[i].vpl;
        v.power /= float(q[i]);
        kept.vpls.push_back(v);
        kept.fromCamera += i >= lightCandidates;
    }
    return kept;
}

// What the placement did, for RenderLog: the sub-paths' length and losses, the MIS weights'
// means (how the light was split between the strategies) and what the resampling kept.
void ViewPlacement::report(const LightCandidates& light, const CameraCandidates& camera, const Selection& kept,
                           PlacementResult& r) const {
    const double camerasMade = double(std::max<uint64_t>(1, r.cameraCandidates));
    r.log.push_back("placement: view: " + std::to_string(m_) + " camera-visible points, " +
                    std::to_string(cameraPaths_) + " camera sub-paths (" + format(camera.vertexSum / camerasMade) +
                    " vertices on average, each connected to " + std::to_string(gather_) +
                    " light VPLs; " + std::to_string(camera.lost) + " lost to grazing occlusion tests), MIS against a " +
                    std::to_string(settings_.pilotPaths) + "-path pilot walk");
    r.log.push_back("placement: view: mean MIS weight " +
                    format(light.weighted ? light.weightSum / double(light.weighted) : 1.0) + " on reflected light VPLs, " +
                    format(camera.weightSum / camerasMade) + " on camera ones; resampled " +
                    std::to_string(r.lightCandidates) + " light + " + std::to_string(r.cameraCandidates) +
                    " camera candidates to " + std::to_string(kept.vpls.size() - light.punctual.size()) + " VPLs (" +
                    std::to_string(kept.fromCamera) + " from camera sub-paths) by estimated image contribution, " +
                    format(100 * settings_.defensive, 2) + " % of the selection spread evenly");
}

}  // namespace irad
