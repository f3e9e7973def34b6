#include "util/parallel.h"
#include "walk/quasi_random_walk.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <new>
#include <optional>
#include <type_traits>

#include "sampling/point_set.h"
#include "walk/walk_step.h"
#include "walk/walk_surfaces.h"

namespace irad {
namespace {

// Paths are traced a chunk of kChunk consecutive indices at a time, level by level: the
// chunk's points come from PointSet::sampleRange (incremental for Halton), and the rays of a
// level go to Embree together, as packets.
constexpr uint64_t kChunk = 256;

// One VPL slot per (level, path), in the result's own VPL vector after the punctual lights:
// each chunk of paths writes its VPLs of a level in order from the first of its slots there,
// and the blocks are moved together in (level, chunk) order afterwards, so the result does not
// depend on the thread count. Writing the slots where the result keeps them touches the
// memory once: a separate table and a growing result vector cost the walk ~20 % of its time
// in page faults (perf, Cornell box, 2^17 paths). Counting and summing per chunk, and moving
// whole blocks, replaced a pass that tested and summed every slot (7 % of the walk's time at
// 2^17 paths, perf).
struct SlotTable {
    std::vector<uint64_t> levelOffset;  // index of level j's first slot in `slots`
    Vpl* slots = nullptr;
    size_t levels = 0;
    std::vector<uint32_t> filled;       // [chunk * levels + j]: the chunk's VPLs at level j
    std::vector<glm::dvec3> power;      // [chunk * levels + j]: the sum of their powers
};

SlotTable makeSlots(const WalkSchedule& schedule, uint64_t paths, std::vector<Vpl>& vpls) {
    SlotTable t;
    uint64_t offset = vpls.size();
    for (uint64_t n : schedule.pathsAtLevel) {
        t.levelOffset.push_back(offset);
        offset += n;
    }
    t.levels = schedule.pathsAtLevel.size();
    const uint64_t chunks = (paths + kChunk - 1) / kChunk;
    t.filled.assign(chunks * t.levels, 0);
    t.power.assign(chunks * t.levels, glm::dvec3(0));
    vpls.resize(offset);
    t.slots = vpls.data();
    return t;
}

// Moves each chunk's block of VPLs of each level down behind the previous ones, keeping their
// order, drops the unused slots, and adds up the counts and powers of each level.
void compactSlots(const SlotTable& table, uint64_t firstSlot, WalkResult& result) {
    std::vector<Vpl>& vpls = result.vpls;
    const size_t chunks = table.levels ? table.filled.size() / table.levels : 0;
    uint64_t kept = firstSlot;
    for (size_t j = 0; j < table.levels; ++j) {
        for (size_t c = 0; c < chunks; ++c) {
            const uint32_t n = table.filled[c * table.levels + j];
            const uint64_t from = table.levelOffset[j] + c * kChunk;  // >= kept: blocks only shrink
            if (n && from != kept) std::copy(vpls.begin() + int64_t(from), vpls.begin() + int64_t(from + n), vpls.begin() + int64_t(kept));
            kept += n;
            result.vplsAtLevel[j] += n;
            result.powerAtLevel[j] += table.power[c * table.levels + j];
        }
    }
    vpls.resize(kept);
}

// The chunk's paths still going at a level, in path order.
struct LivePaths {
    uint32_t count = 0;
    std::array<uint32_t, kChunk> path;  // index in the chunk
    std::array<glm::vec3, kChunk> origin, direction, beta;
};

struct Walk {
    const SceneGeometry& geometry;
    const RayScene& rays;
    const LightSampler& lights;
    const PointSet& points;
    const WalkSchedule& schedule;
    const WalkSurfaces* surfaces;  // null: hits through walkHitPoint
    SlotTable& table;

    // How many of the chunk's paths, from its first, reach level j (path i does while i < N_j).
    uint64_t pathsReaching(size_t j, uint64_t begin, uint64_t end) const {
        if (j >= schedule.pathsAtLevel.size()) return 0;
        return std::min(end, std::max(begin, schedule.pathsAtLevel[j])) - begin;
    }

    // The chunk's slots at `level`, from its first: the VPLs are written in place (building
    // them elsewhere and copying cost the walk ~10 % in stalled store forwarding, perf).
    Vpl* slotsAt(size_t level, uint64_t begin) const { return table.slots + table.levelOffset[level] + begin; }
    // What the chunk left at `level`: kept in locals while it runs, so that neighbouring
    // chunks on other threads do not write the same cache line VPL by VPL.
    void record(size_t level, uint64_t begin, uint32_t count, glm::dvec3 power) {
        table.filled[begin / kChunk * table.levels + level] = count;
        table.power[begin / kChunk * table.levels + level] = power;
    }

    // Level 0 of every path of the chunk (the direct-light VPL on an area light, or the
    // directional VPL of the environment's direction) and the first ray of those that go on.
    // Hammersley takes its own point set for level 0.
    void startPaths(uint64_t begin, uint64_t end, LivePaths& live) {
        const uint64_t n = end - begin, going = pathsReaching(1, begin, end);
        std::array<double, kChunk> u0, u1, u2, u3;
        points.sampleRange(begin, n, 0, u0.data());
        points.sampleRange(begin, n, 1, u1.data());
        points.sampleRange(begin, going, 2, u2.data());
        points.sampleRange(begin, going, 3, u3.data());
        const bool shared = points.directLightIsPathStart();
        const float invN0 = 1.0f / float(schedule.pathsAtLevel[0]);
        // Two loops, each short enough for the processor to overlap consecutive paths' chains
        // of square roots and multiplies (1.04x the walk's rays per second against one loop,
        // Cornell box). The light samples are constructed in place in uninitialised storage:
        // assigning each returned sample stalled on store forwarding (1.025x, perf).
        static_assert(std::is_trivially_destructible_v<LightSample>);
        alignas(LightSample) std::byte lightStorage[kChunk * sizeof(LightSample)];
        LightSample* light = std::launder(reinterpret_cast<LightSample*>(lightStorage));
        Vpl* const slots = slotsAt(0, begin);
        uint32_t made = 0;
        glm::dvec3 power(0);
        for (uint64_t k = 0; k < n; ++k) {
            const uint64_t i = begin + k;
            // Hammersley: level 0 from its own point; the light sample only for paths going on.
            if (shared || k < going) ::new (static_cast<void*>(light + k)) LightSample(lights.sampleLight(u0[k], u1[k]));
            LightPositionSample direct;
            if (!shared) {
                std::array<double, 2> d = points.directLightSample(i);
                direct = lights.samplePosition(d[0], d[1]);
            }
            const LightPositionSample& onLight = shared ? light[k].position : direct;
            if (onLight.perPath && hasEnergy(onLight.vpl.power)) {
                // Field by field: a copy of the whole VPL followed by a read of its power
                // stalled on store forwarding (perf).
                Vpl& vpl = slots[made++];
                vpl.position = onLight.vpl.position;
                vpl.normal = onLight.vpl.normal;
                vpl.power = onLight.vpl.power * invN0;
                power += glm::dvec3(vpl.power);
                vpl.kind = onLight.vpl.kind;  // surface, or directional from the environment
                vpl.level = 0;
                vpl.doubleSided = onLight.vpl.doubleSided;
            }
        }
        record(0, begin, made, power);
        live.count = 0;
        for (uint64_t k = 0; k < going; ++k) {
            PathStart start = lights.startPath(light[k], u2[k], u3[k]);
            if (!start.valid) continue;
            const WalkRay first = firstRay(start, geometry.radius());
            const uint32_t m = live.count++;
            live.path[m] = uint32_t(k);
            live.origin[m] = first.origin;
            live.direction[m] = first.direction;
            live.beta[m] = start.throughput;
        }
    }

    // Traces the live paths' level-j rays; each hit leaves a VPL and, where the path reaches
    // level j + 1, its next ray. Returns the rays traced.
    uint64_t reflect(size_t j, uint64_t begin, uint64_t end, LivePaths& live) {
        std::array<RayHit, kChunk> hits;
        rays.intersect(live.origin.data(), live.direction.data(), live.count, hits.data());
        const uint64_t going = pathsReaching(j + 1, begin, end);
        std::array<double, kChunk> u0, u1;
        points.sampleRange(begin, going, uint32_t(2 * j + 2), u0.data());
        points.sampleRange(begin, going, uint32_t(2 * j + 3), u1.data());
        const float nj = float(schedule.pathsAtLevel[j]);
        const uint32_t traced = live.count;
        Vpl* const slots = slotsAt(j, begin);
        uint32_t made = 0, kept = 0;
        glm::dvec3 power(0);
        for (uint32_t m = 0; m < traced; ++m) {  // kept <= m: the list is rewritten in place
            if (!hits[m].hit) continue;
            const uint32_t k = live.path[m];
            const SurfacePoint sp =
                surfaces ? surfaces->hitPoint(hits[m], live.direction[m]) : walkHitPoint(geometry, hits[m], live.direction[m]);
            const glm::vec3 rho = surfaces ? surfaces->albedo(sp) : geometry.albedo(sp.material, sp.uv);
            if (!hasEnergy(rho)) continue;
            Vpl& vpl = slots[made++];
            vpl.position = sp.position;
            vpl.normal = sp.shadingNormal;
            vpl.power = live.beta[m] * rho * (kInvPi / nj);  // P = beta_j rho / pi / N_j
            power += glm::dvec3(vpl.power);
            vpl.kind = VplKind::Surface;
            vpl.level = uint32_t(j);
            vpl.doubleSided = false;
            if (k >= going) continue;
            glm::vec3 direction = aboveSurface(cosineDirection(sp.shadingNormal, u0[k], u1[k]), sp.geometricNormal);
            live.path[kept] = k;
            live.beta[kept] = live.beta[m] * rho;
            live.direction[kept] = direction;
            live.origin[kept] = offsetRayOrigin(sp.position, sp.geometricNormal, direction, geometry.radius());
            ++kept;
        }
        record(j, begin, made, power);
        live.count = kept;
        return traced;
    }

    // Paths begin .. end - 1 through every level the schedule gives them. Returns the rays.
    uint64_t traceChunk(uint64_t begin, uint64_t end) {
        LivePaths live;
        startPaths(begin, end, live);
        uint64_t traced = 0;
        for (size_t j = 1; j < schedule.pathsAtLevel.size() && live.count > 0; ++j) traced += reflect(j, begin, end, live);
        return traced;
    }
};

}  // namespace

SurfacePoint walkHitPoint(const SceneGeometry& geometry, const RayHit& hit, glm::vec3 direction) {
    const PreparedInstance& inst = geometry.instances()[size_t(hit.instance)];
    const PreparedPrimitive& p = geometry.meshes()[size_t(inst.mesh)].primitives[size_t(hit.primitive)];
    const uint32_t i0 = p.indices[3 * hit.triangle], i1 = p.indices[3 * hit.triangle + 1],
                   i2 = p.indices[3 * hit.triangle + 2];
    const WalkTriangle t = walkTriangle(inst, p, i0, i1, i2, geometry.radius());
    float u = hit.u, v = hit.v;
    keepOffEdges(u, v, t.margin);
    const float w = 1.0f - u - v;
    SurfacePoint s;
    s.material = p.material;
    s.position = t.p0 + u * t.e1 + v * t.e2;
    s.geometricNormal = t.normal;
    glm::vec3 ns = inst.normalToWorld * (w * p.normals[i0] + u * p.normals[i1] + v * p.normals[i2]);
    const float len = glm::length(ns);
    s.shadingNormal = len > 0 ? ns * (1.0f / len) : s.geometricNormal;
    if (glm::dot(s.shadingNormal, s.geometricNormal) < 0) s.shadingNormal = -s.shadingNormal;
    if (glm::dot(s.geometricNormal, direction) > 0) {
        s.geometricNormal = -s.geometricNormal;
        s.shadingNormal = -s.shadingNormal;
    }
    if (!p.uvs.empty()) s.uv = w * p.uvs[i0] + u * p.uvs[i1] + v * p.uvs[i2];
    return s;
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
    SlotTable table = makeSlots(schedule, settings.paths, result.vpls);
    uint64_t expectedRays = 0;  // one per path and level past the first
    for (size_t j = 1; j < schedule.pathsAtLevel.size(); ++j) expectedRays += schedule.pathsAtLevel[j];
    const unsigned threads = threadCount(settings.threads);
    std::optional<WalkSurfaces> surfaces;  // built on this thread, saving time on all of them
    if (WalkSurfaces::pay(geometry, expectedRays / threads)) surfaces.emplace(geometry);
    ChunkQueue paths(settings.paths, kChunk);
    std::atomic<uint64_t> traced{0};
    runOnThreads(threads, [&](unsigned) {
        Walk walk{geometry, rays, lights, *points, schedule, surfaces ? &*surfaces : nullptr, table};
        uint64_t local = 0;
        for (uint64_t begin, end; paths.take(begin, end);) local += walk.traceChunk(begin, end);
        traced += local;
    });
    result.raysTraced = traced;

    // Punctual VPLs count at level 0; their intensities stay out of the surface power sums.
    result.vplsAtLevel.assign(schedule.pathsAtLevel.size(), 0);
    result.vplsAtLevel[0] = firstSlot;
    result.powerAtLevel.assign(schedule.pathsAtLevel.size(), glm::dvec3(0));
    compactSlots(table, firstSlot, result);
    return result;
}

}  // namespace irad
