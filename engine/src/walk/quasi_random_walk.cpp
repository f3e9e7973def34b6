#include "walk/quasi_random_walk.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include "sampling/point_set.h"
#include "walk/walk_step.h"

namespace irad {
namespace {

// One VPL slot per (level, path), in the result's own VPL vector after the punctual lights:
// slots are filled independently by the threads and compacted in order afterwards, so the
// result does not depend on the thread count. Writing the slots where the result keeps them
// touches the memory once: a separate table and a growing result vector cost the walk ~20 %
// of its time in page faults (perf, Cornell box, 2^17 paths).
struct SlotTable {
    std::vector<uint64_t> levelOffset;  // index of level j's first slot in `slots`
    Vpl* slots = nullptr;
    std::vector<uint8_t> used;
};

SlotTable makeSlots(const WalkSchedule& schedule, std::vector<Vpl>& vpls) {
    SlotTable t;
    uint64_t offset = vpls.size();
    for (uint64_t n : schedule.pathsAtLevel) {
        t.levelOffset.push_back(offset);
        offset += n;
    }
    t.used.assign(offset, 0);
    vpls.resize(offset);
    t.slots = vpls.data();
    return t;
}

// Moves the used slots down over the unused ones, keeping their order, drops the rest, and
// counts the VPLs and sums the power of each level on the way (one pass over the slots).
void compactSlots(const SlotTable& table, uint64_t firstSlot, WalkResult& result) {
    std::vector<Vpl>& vpls = result.vpls;
    uint64_t kept = firstSlot;
    for (uint64_t s = firstSlot; s < vpls.size(); ++s) {
        if (!table.used[s]) continue;
        const Vpl& v = vpls[s];
        result.vplsAtLevel[v.level]++;
        result.powerAtLevel[v.level] += glm::dvec3(v.power);
        if (kept != s) vpls[kept] = v;
        ++kept;
    }
    vpls.resize(kept);
}

// Traces path i through the levels the schedule gives it. Returns the rays it traced.
uint64_t tracePath(uint64_t i, const SceneGeometry& geometry, const RayScene& rays, const LightSampler& lights,
                   const PointSet& points, const WalkSchedule& schedule, SlotTable& table) {
    const auto& nj = schedule.pathsAtLevel;
    const double n0 = double(nj[0]);
    // Level 0: the direct-light VPL on an area light (Hammersley takes its own point set here).
    std::array<double, 2> direct = points.directLightSample(i);
    LightPositionSample onLight = lights.samplePosition(direct[0], direct[1]);
    if (onLight.onArea && hasEnergy(onLight.vpl.power)) {
        onLight.vpl.power /= float(n0);
        table.slots[table.levelOffset[0] + i] = onLight.vpl;
        table.used[table.levelOffset[0] + i] = 1;
    }
    if (nj.size() < 2 || i >= nj[1]) return 0;

    PathStart start = lights.samplePath(points.sample(i, 0), points.sample(i, 1), points.sample(i, 2),
                                        points.sample(i, 3));
    if (!start.valid) return 0;
    const WalkRay first = firstRay(start, geometry.radius());
    glm::vec3 origin = first.origin, direction = first.direction;
    glm::vec3 beta = start.throughput;
    uint64_t traced = 0;
    for (size_t j = 1; j < nj.size() && i < nj[j]; ++j) {
        RayHit hit = rays.intersect(origin, direction);
        ++traced;
        if (!hit.hit) break;
        insetHitOffEdges(geometry, hit);
        SurfacePoint sp = geometry.surfacePoint(hit.instance, hit.primitive, hit.triangle, hit.u, hit.v);
        // Both faces reflect (SPEC §1); the normals turn to the side the light arrives from.
        if (glm::dot(sp.geometricNormal, direction) > 0) {
            sp.geometricNormal = -sp.geometricNormal;
            sp.shadingNormal = -sp.shadingNormal;
        }
        glm::vec3 rho = geometry.albedo(sp.material, sp.uv);
        if (!hasEnergy(rho)) break;
        Vpl vpl;
        vpl.kind = VplKind::Surface;
        vpl.level = uint32_t(j);
        vpl.position = sp.position;
        vpl.normal = sp.shadingNormal;
        vpl.power = beta * rho * (kInvPi / float(nj[j]));  // P = beta_j rho / pi / N_j
        table.slots[table.levelOffset[j] + i] = vpl;
        table.used[table.levelOffset[j] + i] = 1;

        beta *= rho;
        direction = cosineDirection(sp.shadingNormal, points.sample(i, uint32_t(2 * j + 2)),
                                    points.sample(i, uint32_t(2 * j + 3)));
        direction = aboveSurface(direction, sp.geometricNormal);
        origin = offsetRayOrigin(sp.position, sp.geometricNormal, direction, geometry.radius());
    }
    return traced;
}

}  // namespace

// Off the edges, so that the next ray does not start in a neighbouring wall's plane and the
// VPL's shadow map does not clip that wall away.
void insetHitOffEdges(const SceneGeometry& geometry, RayHit& hit) {
    glm::vec3 corners[3];
    geometry.worldTriangle(hit.instance, hit.primitive, hit.triangle, corners);
    insetBarycentrics(hit.u, hit.v, edgeMargin(corners[0], corners[1], corners[2], geometry.radius()));
}

WalkResult quasiRandomWalk(const SceneGeometry& geometry, const RayScene& rays, const LightSampler& lights,
                           const WalkSettings& settings) {
    WalkResult result;
    uint64_t budget = settings.maxVpls ? settings.maxVpls : defaultVplBudget(settings.paths);
    result.schedule = kellerSchedule(settings.paths, geometry.meanAlbedo(), settings.maxBounces, budget);
    const WalkSchedule& schedule = result.schedule;
    if (schedule.pathsAtLevel.empty() || lights.empty()) return result;

    // Punctual lights are exact: one level-0 VPL each.
    for (const Vpl& v : lights.punctualVpls()) result.vpls.push_back(v);

    std::unique_ptr<PointSet> points = makePointSet(settings.sampler, settings.paths, settings.seed);
    const uint64_t firstSlot = result.vpls.size();
    SlotTable table = makeSlots(schedule, result.vpls);
    unsigned threads = settings.threads ? settings.threads : std::max(1u, std::thread::hardware_concurrency());
    std::atomic<uint64_t> next{0}, traced{0};
    const uint64_t chunk = 256;
    auto worker = [&] {
        uint64_t local = 0;
        for (uint64_t begin; (begin = next.fetch_add(chunk)) < settings.paths;) {
            uint64_t end = std::min<uint64_t>(settings.paths, begin + chunk);
            for (uint64_t i = begin; i < end; ++i) local += tracePath(i, geometry, rays, lights, *points, schedule, table);
        }
        traced += local;
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool) t.join();
    result.raysTraced = traced;

    // Punctual VPLs count at level 0; their intensities stay out of the surface power sums.
    result.vplsAtLevel.assign(schedule.pathsAtLevel.size(), 0);
    result.vplsAtLevel[0] = firstSlot;
    result.powerAtLevel.assign(schedule.pathsAtLevel.size(), glm::dvec3(0));
    compactSlots(table, firstSlot, result);
    return result;
}

}  // namespace irad
