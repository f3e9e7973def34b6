// The quasi-random walk: Keller's schedule, the VPL count it implies, and the power each
// level carries.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "lights/light_sampler.h"
#include "lights/vpl_schedule.h"
#include "sampling/point_set.h"
#include "scene/ray_scene.h"
#include "scene/scene_geometry.h"
#include "walk/quasi_random_walk.h"
#include "walk/walk_step.h"

using namespace irad;

namespace {

// Keller's InstantRadiosity() loop from the paper, transcribed: it counts how many VPLs it
// renders at each reflection level.
std::vector<uint64_t> kellersLoop(int n, double rho) {
    std::vector<uint64_t> perLevel;
    double start = n;
    int end = n, reflections = 0;
    while (end > 0) {
        start *= rho;
        for (int i = int(start); i < end; ++i)
            for (int j = 0; j <= reflections; ++j) {
                if (perLevel.size() <= size_t(j)) perLevel.resize(size_t(j) + 1, 0);
                perLevel[size_t(j)]++;
            }
        reflections++;
        end = int(start);
    }
    return perLevel;
}

TEST(KellerSchedule, MatchesKellersLoop) {
    for (int n : {1, 2, 7, 64, 100, 1000, 4096})
        for (double rho : {0.0, 0.1, 0.5, 0.557, 0.8, 0.9, 0.99}) {
            WalkSchedule s = kellerSchedule(uint64_t(n), rho, -1, 0);
            EXPECT_EQ(s.pathsAtLevel, kellersLoop(n, rho)) << "N = " << n << ", rho = " << rho;
        }
}

TEST(KellerSchedule, RhoZeroGivesDirectLightOnly) {
    WalkSchedule s = kellerSchedule(500, 0.0, -1, 0);
    ASSERT_EQ(s.pathsAtLevel.size(), 1u);
    EXPECT_EQ(s.pathsAtLevel[0], 500u);
}

TEST(KellerSchedule, MaxBouncesKeepsLevelsBelowB) {
    EXPECT_EQ(kellerSchedule(100, 0.8, 0, 0).pathsAtLevel.size(), 0u);
    WalkSchedule s = kellerSchedule(100, 0.8, 2, 0);
    ASSERT_EQ(s.pathsAtLevel.size(), 2u);
    EXPECT_EQ(s.pathsAtLevel[1], 80u);
    EXPECT_EQ(s.limit, ScheduleLimit::MaxBounces);
    EXPECT_NEAR(s.energyLeftOut, 0.64, 1e-12);
}

TEST(KellerSchedule, BudgetStopsTheSeriesAtAWholeLevel) {
    // rho clamps to 1 - 1e-4: every level keeps almost all N paths, so the budget binds.
    WalkSchedule s = kellerSchedule(1000, 1.0, -1, defaultVplBudget(1000));
    EXPECT_EQ(s.limit, ScheduleLimit::VplBudget);
    EXPECT_LE(s.totalPaths(), 10000u);
    EXPECT_EQ(s.pathsAtLevel.size(), 10u);  // 1000 + 999 * 9 <= 10000 < + 999
    EXPECT_NEAR(s.energyLeftOut, std::pow(kMaxMeanAlbedo, 10.0), 1e-12);
}

TEST(KellerSchedule, DefaultBudgetDoesNotBindUpToRhoPointNine) {
    for (uint64_t n : {1u, 10u, 1000u, 100000u}) {
        WalkSchedule s = kellerSchedule(n, 0.9, -1, defaultVplBudget(n));
        EXPECT_EQ(s.limit, ScheduleLimit::None) << n;
        EXPECT_NEAR(double(s.totalPaths()), double(n) / (1 - 0.9), double(n) / (1 - 0.9) * 0.01 + 60);
    }
}

struct WalkFixture {
    Scene scene;
    SceneGeometry geometry;
    std::unique_ptr<RayScene> rays;
    LightSampler lights;
    explicit WalkFixture(Scene s) : scene(std::move(s)), geometry(scene), lights(geometry) {
        auto r = RayScene::build(geometry);
        EXPECT_TRUE(r.ok()) << r.message();
        rays = std::move(*r);
    }
};

// In a closed sphere every path hits a wall at every level, so level j carries exactly
// Le A rho^j (A the tessellated area): P = beta_j rho / pi / N_j, summed over N_j paths.
TEST(QuasiRandomWalk, ClosedSpherePowerPerLevelIsExact) {
    WalkFixture f(furnaceSphere(0.8f, 1.0f, 32));
    WalkSettings ws;
    ws.paths = 1000;
    WalkResult walk = quasiRandomWalk(f.geometry, *f.rays, f.lights, ws);
    const double area = f.geometry.surfaceArea();
    ASSERT_EQ(walk.vplsAtLevel.size(), walk.schedule.pathsAtLevel.size());
    for (size_t j = 0; j < walk.vplsAtLevel.size(); ++j) {
        EXPECT_EQ(walk.vplsAtLevel[j], walk.schedule.pathsAtLevel[j]) << "level " << j;
        double expected = area * std::pow(0.8, double(j));
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(walk.powerAtLevel[j][c], expected, 1e-4 * expected) << "level " << j;
    }
    EXPECT_EQ(walk.vpls.size(), walk.schedule.totalPaths());
}

// The Cornell box's level 0 holds the light's power, Le * A, exactly: every path starts on it.
TEST(QuasiRandomWalk, CornellDirectLevelCarriesTheLightsPower) {
    WalkFixture f(cornellBox());
    WalkSettings ws;
    ws.paths = 512;
    WalkResult walk = quasiRandomWalk(f.geometry, *f.rays, f.lights, ws);
    const double area = 0.130 * 0.105;
    const double le[3] = {17, 12, 4};
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(walk.powerAtLevel[0][c], le[c] * area, 1e-4 * le[c] * area);
    EXPECT_EQ(walk.vplsAtLevel[0], 512u);
    // The box is open at the front: some paths escape, so later levels hold at most N_j VPLs.
    for (size_t j = 1; j < walk.vplsAtLevel.size(); ++j) EXPECT_LE(walk.vplsAtLevel[j], walk.schedule.pathsAtLevel[j]);
}

// The walk's result depends only on the point set, not on how the paths are split over threads.
TEST(QuasiRandomWalk, DeterministicAcrossThreadCounts) {
    WalkFixture f(cornellBox());
    WalkSettings ws;
    ws.paths = 300;
    ws.sampler = SamplerKind::Scrambled;
    ws.threads = 1;
    WalkResult one = quasiRandomWalk(f.geometry, *f.rays, f.lights, ws);
    ws.threads = 2;
    WalkResult two = quasiRandomWalk(f.geometry, *f.rays, f.lights, ws);
    ASSERT_EQ(one.vpls.size(), two.vpls.size());
    for (size_t i = 0; i < one.vpls.size(); ++i) {
        EXPECT_EQ(one.vpls[i].position, two.vpls[i].position);
        EXPECT_EQ(one.vpls[i].power, two.vpls[i].power);
    }
}

// Keller's walk one path at a time, as the definition reads (conventions.md §2): the chunked, packet-traced
// walk must leave the same VPLs, level by level and path by path.
std::vector<Vpl> pathByPathWalk(const WalkFixture& f, const WalkSettings& ws, const WalkSchedule& schedule) {
    const auto& nj = schedule.pathsAtLevel;
    std::unique_ptr<PointSet> points = makePointSet(ws.sampler, ws.paths, ws.seed);
    std::vector<std::vector<Vpl>> levels(nj.size());
    for (uint64_t i = 0; i < ws.paths; ++i) {
        std::array<double, 2> direct = points->directLightSample(i);
        LightPositionSample onLight = f.lights.samplePosition(direct[0], direct[1]);
        if (onLight.perPath && hasEnergy(onLight.vpl.power)) {
            onLight.vpl.power /= float(nj[0]);
            levels[0].push_back(onLight.vpl);
        }
        if (nj.size() < 2 || i >= nj[1]) continue;
        PathStart start = f.lights.samplePath(points->sample(i, 0), points->sample(i, 1), points->sample(i, 2),
                                              points->sample(i, 3));
        if (!start.valid) continue;
        WalkRay ray = firstRay(start, f.geometry.radius());
        glm::vec3 beta = start.throughput;
        for (size_t j = 1; j < nj.size() && i < nj[j]; ++j) {
            RayHit hit = f.rays->intersect(ray.origin, ray.direction);
            if (!hit.hit) break;
            SurfacePoint sp = walkHitPoint(f.geometry, hit, ray.direction);
            glm::vec3 rho = f.geometry.albedo(sp.material, sp.uv);
            if (!hasEnergy(rho)) break;
            Vpl v;
            v.level = uint32_t(j);
            v.position = sp.position;
            v.normal = sp.shadingNormal;
            v.power = beta * rho * (kInvPi / float(nj[j]));
            levels[j].push_back(v);
            beta *= rho;
            ray.direction = aboveSurface(cosineDirection(sp.shadingNormal, points->sample(i, uint32_t(2 * j + 2)),
                                                         points->sample(i, uint32_t(2 * j + 3))),
                                         sp.geometricNormal);
            ray.origin = offsetRayOrigin(sp.position, sp.geometricNormal, ray.direction, f.geometry.radius());
        }
    }
    std::vector<Vpl> all;
    for (const auto& level : levels) all.insert(all.end(), level.begin(), level.end());
    return all;
}

// The same VPLs in the same order. Packets and single rays may round a hit's t and
// barycentrics differently, and hit records round the inset differently from walkHitPoint,
// hence the 1e-5 tolerance.
void expectSameVpls(const std::vector<Vpl>& got, const std::vector<Vpl>& expected, const std::string& label) {
    ASSERT_EQ(got.size(), expected.size()) << label;
    for (size_t k = 0; k < expected.size(); ++k) {
        const Vpl &a = got[k], &b = expected[k];
        ASSERT_EQ(a.level, b.level) << label << " VPL " << k;
        for (int c = 0; c < 3; ++c) {
            ASSERT_NEAR(a.position[c], b.position[c], 1e-5f) << label << " VPL " << k;
            ASSERT_NEAR(a.normal[c], b.normal[c], 1e-5f) << label << " VPL " << k;
            ASSERT_NEAR(a.power[c], b.power[c], 1e-5f * std::max(1.0f, std::abs(b.power[c]))) << label << " VPL " << k;
        }
    }
}

// Over several chunks of paths and every sampler (Hammersley's own level 0 included).
TEST(QuasiRandomWalk, ChunkedWalkLeavesThePathByPathVpls) {
    WalkFixture f(cornellBox());
    for (SamplerKind kind : {SamplerKind::Halton, SamplerKind::Hammersley, SamplerKind::Scrambled, SamplerKind::Random}) {
        WalkSettings ws;
        ws.paths = 700;  // three chunks, the last one partial
        ws.sampler = kind;
        ws.seed = 3;
        WalkResult walk = quasiRandomWalk(f.geometry, *f.rays, f.lights, ws);
        expectSameVpls(walk.vpls, pathByPathWalk(f, ws, walk.schedule), samplerName(kind));
    }
}

// The same where the scene has more triangles than the walk has rays: its hits then come from
// walkHitPoint, not from per-triangle records (WalkSurfaces::pay).
TEST(QuasiRandomWalk, ChunkedWalkWithoutHitRecordsLeavesThePathByPathVpls) {
    WalkFixture f(furnaceSphere(0.6f, 1.0f, 64));
    WalkSettings ws;
    ws.paths = 300;
    ws.threads = 1;
    WalkResult walk = quasiRandomWalk(f.geometry, *f.rays, f.lights, ws);
    ASSERT_LT(walk.raysTraced, f.geometry.triangleCount());
    expectSameVpls(walk.vpls, pathByPathWalk(f, ws, walk.schedule), "no records");
}

TEST(QuasiRandomWalk, PointLightGivesOneExactLevelZeroVpl) {
    WalkFixture f(pointLightSphere(0.5f, 2.0f, 32));
    WalkSettings ws;
    ws.paths = 256;
    WalkResult walk = quasiRandomWalk(f.geometry, *f.rays, f.lights, ws);
    ASSERT_GE(walk.vpls.size(), 1u);
    EXPECT_EQ(walk.vplsAtLevel[0], 1u);
    EXPECT_EQ(walk.vpls[0].kind, VplKind::Point);
    EXPECT_EQ(walk.vpls[0].power, glm::vec3(2.0f));
    // Level 1: the point light's flux 4 pi I reaches the wall, times rho / pi: 4 I rho in all.
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(walk.powerAtLevel[1][c], 4.0 * 2.0 * 0.5, 1e-4 * 4.0);
}

}  // namespace
