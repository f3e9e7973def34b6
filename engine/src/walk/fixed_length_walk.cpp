#include "util/parallel.h"
#include "walk/fixed_length_walk.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include "sampling/point_set.h"
#include "walk/walk_step.h"

namespace irad {
namespace {

// Slots (level, path) filled by the threads, compacted in order: thread-count independent.
struct Slots {
    uint64_t paths = 0;
    std::vector<Vpl> vpls;
    std::vector<uint8_t> used;
    Vpl& at(int level, uint64_t path) { return vpls[size_t(level) * paths + path]; }
};

// Path i of the generation (sequence index first + i); the same steps as the quasi-random
// walk (Walk::startPaths, Walk::reflect), one path at a time, with every level holding all M.
uint64_t tracePath(uint64_t i, const FixedWalkSettings& s, const SceneGeometry& geometry, const RayScene& rays,
                   const LightSampler& lights, const PointSet& points, Slots& slots) {
    const uint64_t x = s.firstPath + i;
    const float m = float(s.paths);
    LightPositionSample onLight = lights.samplePosition(points.sample(x, 0), points.sample(x, 1));
    if (onLight.perPath && hasEnergy(onLight.vpl.power)) {
        onLight.vpl.power /= m;
        slots.at(0, i) = onLight.vpl;
        slots.used[i] = 1;
    }
    if (s.maxLevel < 1) return 0;
    PathStart start = lights.samplePath(points.sample(x, 0), points.sample(x, 1), points.sample(x, 2),
                                        points.sample(x, 3));
    if (!start.valid) return 0;
    const WalkRay first = firstRay(start, geometry.radius());
    glm::vec3 origin = first.origin, direction = first.direction;
    glm::vec3 beta = start.throughput;
    uint64_t traced = 0;
    for (int j = 1; j <= s.maxLevel; ++j) {
        RayHit hit = rays.intersect(origin, direction);
        ++traced;
        if (!hit.hit) break;
        const SurfacePoint sp = walkHitPoint(geometry, hit, direction);
        glm::vec3 rho = geometry.albedo(sp.material, sp.uv);
        if (!hasEnergy(rho)) break;
        Vpl vpl;
        vpl.kind = VplKind::Surface;
        vpl.level = uint32_t(j);
        vpl.position = sp.position;
        vpl.normal = sp.shadingNormal;
        vpl.power = beta * rho * (kInvPi / m);  // P = beta_j rho / pi / M
        slots.at(j, i) = vpl;
        slots.used[size_t(j) * slots.paths + i] = 1;
        if (j == s.maxLevel) break;  // the last level's direction is never traced
        beta *= rho;
        direction = cosineDirection(sp.shadingNormal, points.sample(x, uint32_t(2 * j + 2)),
                                    points.sample(x, uint32_t(2 * j + 3)));
        direction = aboveSurface(direction, sp.geometricNormal);
        origin = offsetRayOrigin(sp.position, sp.geometricNormal, direction, geometry.radius());
    }
    return traced;
}

bool sameTransform(const Mat4& a, const Mat4& b) { return a.m == b.m; }

}  // namespace

int fixedWalkMaxLevel(uint64_t paths, double meanAlbedo) {
    double rho = std::min(meanAlbedo, kMaxMeanAlbedo);
    if (paths <= 1 || !(rho > 0)) return 0;
    double levels = std::ceil(-std::log(double(paths)) / std::log(rho));
    // ceil of a value that is an integer up to rounding (rho^l = 1/N exactly) would add one.
    if (levels - 1 >= 0 && std::pow(rho, levels - 1) * double(paths) <= 1.0 + 1e-12) levels -= 1;
    return int(std::min<double>(levels, kMaxFixedLevel));
}

WalkResult fixedLengthWalk(const SceneGeometry& geometry, const RayScene& rays, const LightSampler& lights,
                           const FixedWalkSettings& settings) {
    WalkResult result;
    result.schedule.meanAlbedo = std::min(geometry.meanAlbedo(), kMaxMeanAlbedo);
    if (settings.maxLevel < 0 || settings.paths == 0 || lights.empty()) return result;
    const int levels = settings.maxLevel + 1;
    result.schedule.pathsAtLevel.assign(size_t(levels), settings.paths);
    result.schedule.levelsWanted = levels;
    result.schedule.energyLeftOut = std::pow(result.schedule.meanAlbedo, double(levels));

    for (const Vpl& v : lights.punctualVpls()) result.vpls.push_back(v);
    // Hammersley needs the point count; it is refused by DynamicWalk, and reads Halton here.
    std::unique_ptr<PointSet> points = makePointSet(settings.sampler, settings.paths, settings.seed);
    Slots slots;
    slots.paths = settings.paths;
    slots.vpls.resize(size_t(levels) * settings.paths);
    slots.used.assign(slots.vpls.size(), 0);
    const uint64_t chunk = 32;
    const unsigned threads = unsigned(std::min<uint64_t>(threadCount(settings.threads), (settings.paths + chunk - 1) / chunk));
    ChunkQueue paths(settings.paths, chunk);
    std::atomic<uint64_t> traced{0};
    runOnThreads(threads, [&](unsigned) {
        uint64_t local = 0;
        for (uint64_t begin, end; paths.take(begin, end);)
            for (uint64_t i = begin; i < end; ++i) local += tracePath(i, settings, geometry, rays, lights, *points, slots);
        traced += local;
    });
    result.raysTraced = traced;

    result.vplsAtLevel.assign(size_t(levels), 0);
    result.vplsAtLevel[0] = result.vpls.size();
    result.powerAtLevel.assign(size_t(levels), glm::dvec3(0));
    for (size_t k = 0; k < slots.vpls.size(); ++k) {
        if (!slots.used[k]) continue;
        const Vpl& v = slots.vpls[k];
        result.vplsAtLevel[v.level]++;
        result.powerAtLevel[v.level] += glm::dvec3(v.power);
        result.vpls.push_back(v);
    }
    return result;
}

Result<std::unique_ptr<DynamicWalk>> DynamicWalk::create(const Scene& scene, const DynamicWalkSettings& settings) {
    if (settings.pathsPerFrame < 1) return Status::failure(ErrorCode::InvalidSettings, "paths per frame must be at least 1");
    if (settings.sampler == SamplerKind::Hammersley)
        return Status::failure(ErrorCode::InvalidSettings, "the hammersley sampler is a point set, whose windows are not uniform; dynamic "
                               "rendering needs a sequence (halton, scrambled or random)");
    if (Status s = validateScene(scene); !s) return s;
    std::unique_ptr<DynamicWalk> walk(new DynamicWalk());
    walk->settings_ = settings;
    walk->scene_ = std::make_unique<Scene>(scene);
    walk->geometry_ = std::make_unique<SceneGeometry>(*walk->scene_);
    if (LightSampler(*walk->geometry_).empty())
        return Status::failure(ErrorCode::InvalidScene, scene.source + ": no light emits (every emitter has zero power or zero area)");
    auto rays = RayScene::build(*walk->geometry_, RayScene::Motion::Movable);
    if (!rays) return Status::failure(ErrorCode::InvalidScene, scene.source + ": " + rays.message());
    walk->rays_ = std::move(*rays);
    walk->meanAlbedo_ = std::min(walk->geometry_->meanAlbedo(), kMaxMeanAlbedo);
    const uint64_t m = settings.pathsPerFrame;
    uint32_t frames = settings.framesOfHistory;
    if (frames == 0) {
        // F = l_max(M F): the fixed point of a non-decreasing, bounded iteration from F = 1.
        frames = 1;
        for (int it = 0; it < 256; ++it) {
            uint32_t f = uint32_t(std::max(1, fixedWalkMaxLevel(m * frames, walk->meanAlbedo_)));
            if (f == frames) break;
            frames = f;
        }
    }
    walk->frames_ = frames;
    walk->maxLevel_ = fixedWalkMaxLevel(m * frames, walk->meanAlbedo_);
    return walk;
}

Status DynamicWalk::moveTo(Scene scene) {
    moved_.clear();
    const Scene& old = *scene_;
    if (scene.meshes.size() != old.meshes.size() || scene.instances.size() != old.instances.size() ||
        scene.materials.size() != old.materials.size() || scene.images.size() != old.images.size())
        return Status::failure(ErrorCode::InvalidScene, scene.source + ": the scene changed more than its transforms and lights (meshes, "
                               "instances or materials were added or removed)");
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        if (scene.instances[i].mesh != old.instances[i].mesh)
            return Status::failure(ErrorCode::InvalidScene, scene.source + ": instance " + std::to_string(i) + " changed its mesh");
        if (!sameTransform(scene.instances[i].transform, old.instances[i].transform)) moved_.push_back(int(i));
    }
    if (Status s = validateScene(scene); !s) return s;
    // The geometry is rebuilt from the new state (world-space emitters, bounds); Embree keeps
    // its mesh BVHs and only moves the instances that moved.
    auto next = std::make_unique<Scene>(std::move(scene));
    auto geometry = std::make_unique<SceneGeometry>(*next);
    if (Status s = rays_->updateInstanceTransforms(*geometry, moved_); !s) return s;
    scene_ = std::move(next);
    geometry_ = std::move(geometry);
    return {};
}

Status DynamicWalk::advance(Scene scene, double time) {
    auto start = std::chrono::steady_clock::now();
    if (Status s = moveTo(std::move(scene)); !s) return s;
    LightSampler lights(*geometry_);
    if (lights.empty())
        return Status::failure(ErrorCode::InvalidScene, scene_->source + ": at t = " + std::to_string(time) + " no light emits");
    FixedWalkSettings ws;
    ws.firstPath = next_ * settings_.pathsPerFrame;
    ws.paths = settings_.pathsPerFrame;
    ws.maxLevel = settings_.maxBounces >= 0 ? std::min(maxLevel_, settings_.maxBounces - 1) : maxLevel_;
    ws.sampler = settings_.sampler;
    ws.seed = settings_.seed;
    ws.threads = settings_.threads;
    WalkResult walk = fixedLengthWalk(*geometry_, *rays_, lights, ws);
    Generation g;
    g.frame = next_++;
    g.time = time;
    g.firstPath = ws.firstPath;
    g.vpls = std::move(walk.vpls);
    g.raysTraced = walk.raysTraced;
    g.walkSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    generations_.push_back(std::move(g));
    dropped_ = 0;
    while (generations_.size() > frames_) {
        dropped_ += generations_.front().vpls.size();
        generations_.pop_front();
    }
    return {};
}

void DynamicWalk::restartAt(uint64_t frame) {
    next_ = frame;
    generations_.clear();
    dropped_ = 0;
}

std::vector<double> DynamicWalk::weights() const {
    return std::vector<double>(generations_.size(), generations_.empty() ? 0.0 : 1.0 / double(generations_.size()));
}

}  // namespace irad
