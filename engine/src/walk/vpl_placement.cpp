#include "util/parallel.h"
#include "walk/vpl_placement.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "sampling/point_set.h"
#include "walk/placement_common.h"

namespace irad {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The gathering pmf's share by estimated image contribution (the rest is by flux); measured
// on the door scene, 0.2 and 0.8 both did worse than half and half.
constexpr double kSeenShare = 0.5;
constexpr std::array<const char*, 4> kPlacementNames = {"light", "view", "auto", "prune"};

// A point reached by a camera sub-path: y with the side of its surface the sub-path arrived on.
struct SurfaceHit {
    glm::vec3 position, geometricNormal, shadingNormal, albedo;
};

// Count density of a pilot walk's level >= 1 VPLs per light path and unit area, a kernel
// estimate over a hash grid: VPLs within `radius` whose normal is within 60 degrees.
class PilotDensity {
public:
    PilotDensity(const std::vector<Vpl>& vpls, uint64_t paths, float radius) : radius_(radius) {
        scale_ = 1.0 / (double(std::max<uint64_t>(1, paths)) * kPi * double(radius) * radius);
        for (const Vpl& v : vpls)
            if (v.kind == VplKind::Surface && v.level >= 1) {
                cells_[key(cellOf(v.position))].push_back(points_.size());
                points_.push_back({v.position, v.normal});
            }
    }
    double at(glm::vec3 y, glm::vec3 n) const {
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
    size_t size() const { return points_.size(); }
    float radius() const { return radius_; }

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

// --- view ----------------------------------------------------------------------------------

struct Candidate {
    Vpl vpl;
    glm::vec3 received{0};  // sum over the visible points of f_x G V per unit power
};

// The partition of unity of step 4 at (y, side n): w_C = (M_C p_C)^2 / ((M_C p_C)^2 + (N p_L)^2),
// the power heuristic (Veach's beta = 2) on the two strategies' VPL densities. Sharper than the
// balance heuristic, so that the few, heavy light VPLs of a room lit through a door are left to
// the camera's sub-paths almost entirely.
double cameraWeight(double cameraPaths, double density, double lightPaths, double pilotDensity) {
    double pc = cameraPaths * density, pl = lightPaths * pilotDensity;
    return pc > 0 ? pc * pc / (pc * pc + pl * pl) : 0.0;
}

void view(const SceneGeometry& geometry, const RayScene& rays, const WalkSettings& ws, const PlacementSettings& s,
          const std::vector<ViewPoint>& points, const WalkResult& pilot, const WalkResult* gatherWalk,
          uint64_t gatherPaths, float maxG, unsigned threads, PlacementResult& r) {
    const float radius = geometry.radius();
    const std::vector<Vpl>& walkVpls = r.walk.vpls;
    const size_t levels = r.walk.schedule.pathsAtLevel.size();
    const double n = double(ws.paths);
    const uint64_t seed = ws.seed;
    const size_t m = points.size();
    PilotDensity pilotDensity(pilot.vpls, s.pilotPaths, 0.1f * radius);

    // Camera sub-paths, k per visible point so that each is used equally often. None when the
    // walk makes no reflected light (a single level).
    uint64_t cameraPaths = 0;
    if (m > 0 && levels >= 2) {
        uint64_t wanted = s.cameraPaths;
        cameraPaths = (wanted + m - 1) / m * m;
    }
    const double mc = double(cameraPaths);
    const size_t stride = std::max<size_t>(1, m / std::max<uint32_t>(1, s.subPathVisiblePoints));
    // The light strategy's density as the partition sees it: the pilot's, but never below a
    // floor of lightDensityFloor / (the scene's area) per path. So w_C / (M_C p_C), the factor
    // in a camera VPL's power, stays below 1 / (2 N floor) where few visible points reach y (a
    // door's jamb, seen at a grazing angle), where it would otherwise be unbounded.
    const double densityFloor = s.lightDensityFloor / std::max(1e-30, geometry.surfaceArea());
    auto lightDensity = [&](glm::vec3 y, glm::vec3 ny) { return pilotDensity.at(y, ny) + densityFloor; };

    // Step 2: what the visible points see of each light VPL, and its camera density.
    std::vector<CandidateView> lightView(walkVpls.size());
    {
        std::vector<uint64_t> traced(walkVpls.size(), 0);
        parallelFor(walkVpls.size(), 64, threads, [&](uint64_t i) {
            ViewQuery query;
            query.density = cameraPaths > 0 && walkVpls[i].kind == VplKind::Surface && walkVpls[i].level >= 1;
            query.stride = stride;
            query.maxG = maxG;
            lightView[i] = viewOf(rays, points, walkVpls[i], query, radius, traced[i]);
        });
        r.raysTraced += std::accumulate(traced.begin(), traced.end(), uint64_t(0));
    }

    // Step 4 for the light VPLs: P_v w_L(y_v) on reflected light; emission and punctual lights
    // keep their power.
    std::vector<Candidate> light;  // surface VPLs, in the walk's order
    std::vector<Vpl> always;       // punctual lights: exact, always kept
    double lightWeightSum = 0;
    size_t lightWeighted = 0;
    for (size_t i = 0; i < walkVpls.size(); ++i) {
        const Vpl& v = walkVpls[i];
        if (v.kind != VplKind::Surface) {
            always.push_back(v);
            continue;
        }
        Candidate c{v, lightView[i].received};
        if (v.level >= 1 && cameraPaths > 0) {
            double wl = 1.0 - cameraWeight(mc, lightView[i].density, n, lightDensity(v.position, v.normal));
            c.vpl.power *= float(wl);
            lightWeightSum += wl;
            ++lightWeighted;
        }
        light.push_back(c);
    }

    // Step 3: the light VPLs the camera sub-paths connect to: levels 0 .. L-2, punctual lights
    // included. At a sub-path vertex y, the light reflected toward y by a surface point z is split
    // between connecting to the light VPLs at z and the sub-path's next vertex (cosine sampled)
    // by a second partition of unity, which may depend on y and z and need not be step 4's:
    //   w'_L(y, z) = d_L^2 / (d_L^2 + (M_C p'_C(z))^2) * d_L / (d_L + G(y, z) / pi),   w'_C = 1 - w'_L,
    // d_L(z) = N (p_pilot(z) + floor) the walk's VPLs per unit area, p'_C step 1's camera density
    // over a subset of the visible points (cheaper; any fixed function will do). The first factor
    // is step 4's power heuristic between the two strategies: where the camera's sub-paths are
    // dense and light VPLs rare (the far side of a door) the sub-path goes on bouncing, so that a
    // handful of light VPLs does not carry every sub-path. The second is the balance heuristic between those
    // VPLs and the one cosine sample of density G / pi: near z the next vertex takes over, and a
    // connection never contributes the unbounded 1 / d^2. Emission (level 0) and punctual lights
    // are always connected, weight 1.
    struct GatherVpl {
        Vpl vpl;
        double density = 0;  // d_L(z)
        double balance = 1;  // d_L^2 / (d_L^2 + (M_C p'_C)^2)
    };
    auto balanceOf = [&](double density, double subsetCameraDensity) {
        double pc = mc * subsetCameraDensity;
        return density > 0 ? density * density / (density * density + pc * pc) : 0.0;
    };
    auto connectionWeight = [](double density, double balance, double g) {
        return density > 0 ? balance * density / (density + g / kPi) : 0.0;
    };
    // The pmf: half by flux, half by estimated image contribution (VPLs that reach what the
    // camera sees are likely to reach where light must arrive), each times its first MIS factor;
    // every VPL that a sub-path could use with a positive weight keeps a positive probability.
    // The VPLs connected to are the candidate walk's, or those of a walk of gatherPaths (more)
    // paths: then each is seen from the subset of visible points only, which is all the MIS
    // weights and the pmf need.
    const WalkResult& gw = gatherWalk ? *gatherWalk : r.walk;
    const double ng = gatherWalk ? double(gatherPaths) : n;
    std::vector<CandidateView> gatherView;
    if (gatherWalk) {
        std::vector<ViewPoint> subset;
        for (size_t i = 0; i < m; i += stride) subset.push_back(points[i]);
        gatherView.resize(gw.vpls.size());
        std::vector<uint64_t> traced(gw.vpls.size(), 0);
        parallelFor(gw.vpls.size(), 64, threads, [&](uint64_t i) {
            const Vpl& v = gw.vpls[i];
            if (v.kind != VplKind::Surface || v.level + 2 > levels) return;
            ViewQuery query;
            query.density = v.level >= 1;
            query.stride = 1;
            query.maxG = maxG;
            gatherView[i] = viewOf(rays, subset, v, query, radius, traced[i]);
        });
        r.raysTraced += std::accumulate(traced.begin(), traced.end(), uint64_t(0));
    }
    std::vector<GatherVpl> gatherVpls;
    std::vector<double> gatherCdf;
    {
        std::vector<double> flux, seen;
        double fluxSum = 0, seenSum = 0;
        auto consider = [&](const Vpl& v, const CandidateView* view) {
            if (v.level + 2 > levels) return;
            GatherVpl gv{v, 0.0, 1.0};
            if (v.kind == VplKind::Surface && v.level >= 1) {
                gv.density = ng * lightDensity(v.position, v.normal);
                gv.balance = balanceOf(gv.density, view->subsetDensity);
            }
            double f = fluxOf(v, radius) * gv.balance;
            if (!(f > 0)) return;
            gatherVpls.push_back(gv);
            flux.push_back(f);
            seen.push_back(view ? std::max(0.0, mean3(v.power * view->received)) * gv.balance : 0.0);
            fluxSum += f;
            seenSum += seen.back();
        };
        for (const Vpl& v : always) consider(v, nullptr);
        for (size_t i = 0; i < gw.vpls.size(); ++i)
            if (gw.vpls[i].kind == VplKind::Surface) consider(gw.vpls[i], gatherWalk ? &gatherView[i] : &lightView[i]);
        double acc = 0;
        for (size_t k = 0; k < flux.size(); ++k) {
            acc += seenSum > 0 ? (1.0 - kSeenShare) * flux[k] / fluxSum + kSeenShare * seen[k] / seenSum : flux[k] / fluxSum;
            gatherCdf.push_back(acc);
        }
    }
    const uint32_t gather = std::max<uint32_t>(1, s.gatherSamples);
    const double gatherTotal = gatherCdf.empty() ? 0.0 : gatherCdf.back();

    // The w'_L share of the light reflected at y: rho/pi sum_k w'_L E_{v_k}(y) / (G g_{v_k}), G
    // VPLs of level <= maxLevel drawn systematically from the pmf with one uniform offset (each
    // VPL is expected exactly G g_v times). Not clamped: the MIS weight bounds it.
    auto gatherAt = [&](const SurfaceHit& y, uint32_t maxLevel, double u, uint64_t& traced) {
        glm::vec3 e(0);
        if (gatherVpls.empty()) return e;
        for (uint32_t j = 0; j < gather; ++j) {
            double t = (double(j) + u) / double(gather) * gatherTotal;
            size_t k = size_t(std::upper_bound(gatherCdf.begin(), gatherCdf.end(), t) - gatherCdf.begin());
            k = std::min(k, gatherCdf.size() - 1);
            const GatherVpl& gv = gatherVpls[k];
            const Vpl& v = gv.vpl;
            if (v.level > maxLevel) continue;
            double pick = (gatherCdf[k] - (k ? gatherCdf[k - 1] : 0.0)) / gatherTotal;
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
            if (!unoccluded(rays, y.position, y.geometricNormal, v, radius)) continue;
            e += irr * float(weight / (double(gather) * pick));
        }
        return y.albedo * kInvPi * e;
    };
    // The first hit along w from a surface point, its normals turned to the side w arrives on.
    auto hitFrom = [&](glm::vec3 p, glm::vec3 ng, glm::vec3 w, SurfaceHit& out, uint64_t& traced) {
        RayHit hit = rays.intersect(offsetRayOrigin(p, ng, w, radius), w);
        ++traced;
        if (!hit.hit) return false;
        keepOffEdges(hit.u, hit.v, float(kEdgeInset));
        SurfacePoint sp = geometry.surfacePoint(hit.instance, hit.primitive, hit.triangle, hit.u, hit.v);
        if (glm::dot(sp.geometricNormal, w) > 0) {
            sp.geometricNormal = -sp.geometricNormal;
            sp.shadingNormal = -sp.shadingNormal;
        }
        out = {sp.position, sp.geometricNormal, sp.shadingNormal, geometry.albedo(sp.material, sp.uv)};
        return hasEnergy(out.albedo);
    };
    auto probeAt = [](const SurfaceHit& y) {
        Vpl probe;
        probe.kind = VplKind::Surface;
        probe.level = 1;
        probe.position = y.position;
        probe.normal = y.shadingNormal;
        return probe;
    };

    // Camera sub-path c: x_m -> y_1 -> y_2 -> ... The VPL sits at y_1 and carries
    //   L̂_r(y_1) = sum_k beta_k rho_k/pi Ê_k(y_k),  beta_1 = 1,
    //   beta_{k+1} = beta_k rho_k w'_C(y_k, y_{k+1}) / s_k:
    // the light reflected toward y_k is split at its source z: the w'_L share comes from the
    // light VPLs gathered at y_k (levels <= L-1-k, so no path exceeds the walk's L-1 levels), the
    // rest from the next vertex (cosine sampling: f cos / pdf = rho), with Russian roulette of
    // survival s_k = min(1, max rho_k). Where light VPLs are dense and far, w'_C ~ 0 ends it.
    struct CameraCandidate {
        bool valid = false;
        SurfaceHit y;
        glm::vec3 reflected{0};  // L̂_r(y_1)
        CandidateView seen;
        uint32_t vertices = 0;
        bool lost = false;
    };
    std::vector<CameraCandidate> cams(cameraPaths);
    {
        std::vector<uint64_t> traced(cameraPaths, 0);
        // Per visible point, a Cranley-Patterson rotation of its Halton (2, 3) directions.
        std::vector<std::array<double, 2>> rotation(m);
        for (size_t k = 0; k < m; ++k) {
            Pcg32 rng(mixSeed(seed, 0xd1ec), k);
            rotation[k] = {rng.nextDouble(), rng.nextDouble()};
        }
        parallelFor(cameraPaths, 64, threads, [&](uint64_t c) {
            CameraCandidate& out = cams[c];
            const ViewPoint& x = points[c % m];
            const uint64_t k = c / m;
            double u0 = RadicalInverse(0, k) + rotation[c % m][0], u1 = RadicalInverse(1, k) + rotation[c % m][1];
            u0 = std::min(u0 - std::floor(u0), kOneMinusEpsilon);
            u1 = std::min(u1 - std::floor(u1), kOneMinusEpsilon);
            glm::vec3 w = cosineDirection(x.shadingNormal, u0, u1);
            // Directions under the true surface are no sample (p_C leaves them out).
            if (glm::dot(x.geometricNormal, w) <= 0) return;
            if (!hitFrom(x.position, x.geometricNormal, w, out.y, traced[c])) return;
            Vpl probe = probeAt(out.y);
            ViewQuery query;
            query.density = true;
            query.trueNormal = &out.y.geometricNormal;
            query.stride = stride;
            query.maxG = maxG;
            out.seen = viewOf(rays, points, probe, query, radius, traced[c]);
            // A first hit its own visible point does not see (an occlusion test that grazes an
            // edge) has no density to divide by: the sub-path is lost, and counted.
            if (!(out.seen.trueDensity > 0 && out.seen.density > 0)) {
                out.lost = true;
                return;
            }
            // Beyond the first vertex the sub-path is Monte Carlo: PCG32 per sub-path for the
            // gathering offsets, the roulette and the directions.
            Pcg32 rng(mixSeed(seed, 0x6a7e), c);
            SurfaceHit y = out.y;
            glm::vec3 beta(1.0f);
            for (uint32_t depth = 1;; ++depth) {
                out.reflected += beta * gatherAt(y, uint32_t(levels) - 1 - depth, rng.nextDouble(), traced[c]);
                ++out.vertices;
                if (depth + 1 > levels - 1) break;
                float survive = std::min(1.0f, std::max({y.albedo.x, y.albedo.y, y.albedo.z}));
                if (rng.nextDouble() >= survive) break;
                double a = rng.nextDouble(), b = rng.nextDouble();
                glm::vec3 wNext = cosineDirection(y.shadingNormal, a, b);
                if (glm::dot(y.geometricNormal, wNext) <= 0) break;
                SurfaceHit z;
                if (!hitFrom(y.position, y.geometricNormal, wNext, z, traced[c])) break;
                glm::vec3 dz = z.position - y.position;
                float dz2 = glm::dot(dz, dz);
                double g = double(glm::dot(y.shadingNormal, wNext)) * std::max(0.0f, glm::dot(z.shadingNormal, -wNext)) / dz2;
                double density = ng * lightDensity(z.position, z.shadingNormal);
                double pc = subsetDensityAt(rays, points, stride, z.position, z.shadingNormal, radius, traced[c]);
                double wc = 1.0 - connectionWeight(density, balanceOf(density, pc), g);
                if (!(wc > 0)) break;
                beta *= y.albedo * float(wc / survive);
                y = z;
            }
            out.valid = hasEnergy(out.reflected);
        });
        r.raysTraced += std::accumulate(traced.begin(), traced.end(), uint64_t(0));
    }

    // Step 4 for the camera candidates: P = w_C rho/pi L̂_r / (M_C p_C), p_C the exact density.
    std::vector<Candidate> candidates;
    for (Candidate& c : light)
        if (hasEnergy(c.vpl.power)) candidates.push_back(c);
    r.lightCandidates = candidates.size();
    double cameraWeightSum = 0, vertexSum = 0;
    size_t lost = 0;
    for (const CameraCandidate& cc : cams) {
        lost += cc.lost;
        if (!cc.valid) continue;
        double wc = cameraWeight(mc, cc.seen.density, n, lightDensity(cc.y.position, cc.y.shadingNormal));
        Candidate c;
        c.vpl.kind = VplKind::Surface;
        c.vpl.level = 1;  // stands for levels 1 .. L-1 at once; counted as 1
        c.vpl.position = cc.y.position;
        c.vpl.normal = cc.y.shadingNormal;
        c.vpl.power = cc.reflected * float(wc / (mc * cc.seen.trueDensity));
        c.received = cc.seen.received;
        cameraWeightSum += wc;
        vertexSum += cc.vertices;
        if (hasEnergy(c.vpl.power)) {
            candidates.push_back(c);
            ++r.cameraCandidates;
        }
    }

    // Step 5: resampling by estimated image contribution.
    std::vector<double> importance(candidates.size());
    for (size_t i = 0; i < candidates.size(); ++i)
        importance[i] = std::max(0.0, mean3(candidates[i].vpl.power * candidates[i].received));
    uint64_t target = s.targetVpls;
    std::vector<double> q = inclusionProbabilities(importance, double(target), s.defensive);
    double u = Pcg32(mixSeed(seed, 0x5e1ec7)).nextDouble();
    std::vector<Vpl> out = always;
    size_t fromCamera = 0;
    for (size_t i : systematicSelect(q, u)) {
        Vpl v = candidates[i].vpl;
        v.power /= float(q[i]);
        out.push_back(v);
        fromCamera += i >= r.lightCandidates;
    }
    const double camerasMade = double(std::max<uint64_t>(1, r.cameraCandidates));
    r.log.push_back("placement: view: " + std::to_string(m) + " camera-visible points, " +
                    std::to_string(cameraPaths) + " camera sub-paths (" + format(vertexSum / camerasMade) +
                    " vertices on average, each connected to " + std::to_string(gather) +
                    " light VPLs; " + std::to_string(lost) + " lost to grazing occlusion tests), MIS against a " +
                    std::to_string(s.pilotPaths) + "-path pilot walk");
    r.log.push_back("placement: view: mean MIS weight " +
                    format(lightWeighted ? lightWeightSum / double(lightWeighted) : 1.0) + " on reflected light VPLs, " +
                    format(cameraWeightSum / camerasMade) + " on camera ones; resampled " +
                    std::to_string(r.lightCandidates) + " light + " + std::to_string(r.cameraCandidates) +
                    " camera candidates to " + std::to_string(out.size() - always.size()) + " VPLs (" +
                    std::to_string(fromCamera) + " from camera sub-paths) by estimated image contribution, " +
                    format(100 * s.defensive, 2) + " % of the selection spread evenly");
    r.walk.vpls = std::move(out);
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
        PlacementSettings vs = settings;
        cw.paths = walk.paths * std::max<uint32_t>(1, settings.lightCandidateFactor);
        if (walk.maxVpls) cw.maxVpls = walk.maxVpls * std::max<uint32_t>(1, settings.lightCandidateFactor);
        const uint64_t punctual = lights.punctualVpls().size();
        if (!vs.targetVpls) vs.targetVpls = plainVpls > punctual ? plainVpls - punctual : 0;
        if (!vs.cameraPaths) vs.cameraPaths = 8 * walk.paths;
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
        view(geometry, rays, cw, vs, points, pilot, gs.paths != cw.paths ? &gather : nullptr, gs.paths, maxG, threads, r);
    }
    r.walk.raysTraced = r.raysTraced;
    r.log.push_back(std::string("placement: ") + placementName(mode) + ": " + std::to_string(r.walk.vpls.size()) +
                    " VPLs to render, " + std::to_string(r.raysTraced) + " rays, " + format(timer.seconds()) +
                    " s beyond the walk");
    return r;
}

}  // namespace irad
