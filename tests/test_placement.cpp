// VPL placement (walk/vpl_placement.h): light placement is the plain walk, exactly;
// the resampling keeps every candidate with probability q_i and weight 1 / q_i, exactly; view
// and prune placement are unbiased: their VPLs' image mean matches the path tracer's.
//
// How the unbiasedness tests measure (and why 1 % is justified):
// - The statistic is the image-plane mean of the light that VPLs carry to the camera (no
//   emission seen directly), for a placement run with clamp 0 and exact visibility. It is
//   computed by tracing light from each VPL: S cosine-distributed rays per VPL, each hit x seen
//   by the camera adding rho(x) P (dA -> image-plane Jacobian). This estimator of a VPL set's
//   image mean has bounded variance, unlike evaluating the VPL sum at pixels, whose 1 / d^2
//   spikes (a VPL a millimetre from a wall the camera sees) have infinite variance; it has no
//   shadow-map bias either: the renderer's own approximations are not what is tested here.
// - The reference is renderReference's mean at 32 x 32 with many samples, stored below (it
//   takes minutes); the emission-only part (maxDepth 0) is subtracted. A quick live
//   renderReference checks that the stored value still describes the scene (within 5 of its
//   standard errors), so a change to the scenes or the path tracer cannot go unnoticed.
// - Runs differ in the seed (scrambled Halton walk, the placement's own random numbers). The
//   runs' spread gives the standard error of their mean; each test states its measured
//   spread, and the number of runs makes 1 % at least ~3 standard errors (see each test).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>

#include "irad/compare.h"
#include "irad/reference.h"
#include "irad/scene.h"
#include "scene/camera_setup.h"
#include "render_helpers.h"
#include "lights/light_sampler.h"
#include "sampling/point_set.h"
#include "scene/ray_scene.h"
#include "scene/scene_geometry.h"
#include "walk/quasi_random_walk.h"
#include "walk/vpl_placement.h"

using namespace irad;

namespace {

struct World {
    Scene scene;
    std::unique_ptr<SceneGeometry> geometry;
    std::unique_ptr<RayScene> rays;
    std::unique_ptr<LightSampler> lights;
    CameraSetup camera;
};

std::unique_ptr<World> makeWorld(Scene scene) {
    auto w = std::make_unique<World>();
    w->scene = std::move(scene);
    w->geometry = std::make_unique<SceneGeometry>(w->scene);
    auto rays = RayScene::build(*w->geometry);
    EXPECT_TRUE(rays.ok()) << rays.message();
    w->rays = std::move(*rays);
    w->lights = std::make_unique<LightSampler>(*w->geometry);
    auto camera = cameraFor(*w->geometry, 0);
    EXPECT_TRUE(camera.ok()) << camera.message();
    w->camera = *camera;
    return w;
}

bool sameVpl(const Vpl& a, const Vpl& b) {
    return a.position == b.position && a.normal == b.normal && a.power == b.power && a.kind == b.kind &&
           a.level == b.level && a.doubleSided == b.doubleSided && a.cosInner == b.cosInner &&
           a.cosOuter == b.cosOuter;
}

// The image-plane mean (per channel, averaged) of the light the surface VPLs send to the
// camera after one reflection at x, by tracing `samples` cosine rays from each VPL (see the
// file comment). The image is square, the camera the scene's.
double vplImageMean(const World& w, const std::vector<Vpl>& vpls, int samples, uint64_t seed) {
    const float radius = w.geometry->radius();
    const float tanHalf = std::tan(0.5f * w.camera.yfov);
    double total = 0;
    for (size_t i = 0; i < vpls.size(); ++i) {
        const Vpl& v = vpls[i];
        EXPECT_EQ(v.kind, VplKind::Surface);
        Pcg32 rng(seed, i);
        double sum = 0;
        for (int s = 0; s < samples; ++s) {
            glm::vec3 n = v.normal;
            float sides = 1;
            if (v.doubleSided) {
                sides = 2;
                if (rng.nextDouble() < 0.5) n = -n;
            }
            double u0 = (s + rng.nextDouble()) / samples, u1 = rng.nextDouble();
            glm::vec3 dir = cosineDirection(n, u0, u1);
            if (glm::dot(dir, n) <= 0) continue;
            RayHit hit = w.rays->intersect(offsetRayOrigin(v.position, n, dir, radius), dir);
            if (!hit.hit) continue;
            SurfacePoint x = w.geometry->surfacePoint(hit.instance, hit.primitive, hit.triangle, hit.u, hit.v);
            if (glm::dot(x.geometricNormal, dir) > 0) {
                x.geometricNormal = -x.geometricNormal;
                x.shadingNormal = -x.shadingNormal;
            }
            glm::vec3 toCamera = w.camera.position - x.position;
            float distance = glm::length(toCamera);
            glm::vec3 wc = toCamera / distance;
            float cosCamera = glm::dot(x.shadingNormal, wc);
            if (cosCamera <= 0 || glm::dot(x.geometricNormal, wc) <= 0) continue;  // x faces v and the camera
            glm::vec3 view = glm::vec3(w.camera.worldToView * glm::vec4(x.position, 1.0f));
            float depth = -view.z;
            if (depth <= 0 || std::abs(view.x) > depth * tanHalf || std::abs(view.y) > depth * tanHalf) continue;
            glm::vec3 from = offsetRayOrigin(x.position, x.geometricNormal, wc, radius);
            if (w.rays->occluded(from, wc, glm::length(w.camera.position - from))) continue;
            // c(x; v) / p_A(x) = rho P (the cosines and 1/d^2 cancel); the image-plane area of
            // dA_x is cos_x / d^2 / (4 tan^2 cos^3 theta) of the whole image.
            float cosTheta = depth / distance;
            glm::vec3 value = w.geometry->albedo(x.material, x.uv) * v.power *
                              (sides * cosCamera / (4 * tanHalf * tanHalf * cosTheta * cosTheta * cosTheta * distance * distance));
            sum += (double(value.x) + value.y + value.z) / 3.0;
        }
        total += sum / samples;
    }
    return total;
}

double imageMean(const Image& image) {
    double sum = 0;
    for (size_t i = 0; i < image.rgba.size(); i += 4) sum += double(image.rgba[i]) + image.rgba[i + 1] + image.rgba[i + 2];
    return sum / (3.0 * double(image.rgba.size() / 4));
}

// Both sides stop at kBounces reflections (the walk's --max-bounces, the path tracer's
// maxDepth): at N = 1024 the walk's own schedule would stop near 19 levels, and in the door
// scene, whose visible room is lit by light that has already bounced several times, the light
// beyond 18 reflections is 0.9 % of the image (measured: renderReference at maxDepth 18 against
// unbounded) -- a property of Keller's schedule (conventions.md §2), not of the placement.
constexpr int kBounces = 12;

struct StoredReference {
    double fullMean;      // renderReference 32 x 32, maxDepth kBounces, seed 0, `spp` samples per pixel
    double emissionMean;  // the same with maxDepth 0 (what the camera sees of the emitters)
    uint32_t spp;
    double relativeStandardError;  // of fullMean - emissionMean
};

// Measured once (renderReference, 32 x 32, maxDepth 12, seed 0; `spp` as stored; emission-only,
// maxDepth 0, at 16384 spp):
// recomputing them takes ~2 minutes on 2 cores. The standard errors come from the spread of
// independent 64-spp references (Cornell 0.44 %, door 1.05 % of the mean at 64 spp), scaled.
constexpr StoredReference kCornellReference{0.12115854, 0.06472981, 4096, 0.0012};
constexpr StoredReference kDoorReference{0.03462924, 0.0, 8192, 0.0009};

// The stored reference still describes the scene: a quick live renderReference agrees with it.
void checkStoredReference(const Scene& scene, const StoredReference& stored, double liveRelativeSd) {
    ReferenceSettings rs;
    rs.width = rs.height = 32;
    rs.samplesPerPixel = 32;
    rs.seed = 12345;
    rs.maxDepth = kBounces;
    auto live = renderReference(scene, rs);
    ASSERT_TRUE(live.ok()) << live.message();
    EXPECT_NEAR(imageMean(*live) / stored.fullMean, 1.0, 5 * liveRelativeSd)
        << "the stored reference mean no longer matches renderReference: recompute it";
}

struct RunStats {
    double mean = 0, sd = 0;
};

RunStats placementMeans(const World& w, VplPlacement placement, uint64_t paths, int runs,
                        const PlacementSettings& base, uint64_t* vplCount = nullptr) {
    std::vector<double> ratios;
    for (int k = 0; k < runs; ++k) {
        WalkSettings ws;
        ws.paths = paths;
        ws.maxBounces = kBounces;
        ws.sampler = SamplerKind::Scrambled;
        ws.seed = 1000 + uint64_t(k);
        PlacementSettings ps = base;
        ps.placement = placement;
        ps.width = ps.height = 32;
        ps.clamp = 0;
        PlacementResult r = placeVpls(*w.geometry, *w.rays, *w.lights, w.camera, ws, ps);
        if (vplCount) *vplCount = r.walk.vpls.size();
        ratios.push_back(vplImageMean(w, r.walk.vpls, 64, 77 + uint64_t(k)));
    }
    RunStats s;
    s.mean = std::accumulate(ratios.begin(), ratios.end(), 0.0) / runs;
    for (double r : ratios) s.sd += (r - s.mean) * (r - s.mean);
    s.sd = std::sqrt(s.sd / std::max(1, runs - 1));
    return s;
}

void expectUnbiased(const World& w, const StoredReference& ref, VplPlacement placement, uint64_t paths, int runs,
                    const PlacementSettings& base) {
    const double reflected = ref.fullMean - ref.emissionMean;
    uint64_t vpls = 0;
    RunStats s = placementMeans(w, placement, paths, runs, base, &vpls);
    double ratio = s.mean / reflected, se = s.sd / reflected / std::sqrt(double(runs));
    ::testing::Test::RecordProperty("mean_ratio", std::to_string(ratio));
    ::testing::Test::RecordProperty("standard_error", std::to_string(se));
    EXPECT_NEAR(ratio, 1.0, 0.01) << placementName(placement) << ": " << runs << " runs of " << vpls
                                  << " VPLs, standard error " << se << " (reference " << ref.relativeStandardError << ")";
    std::printf("%s on %s: mean ratio %.4f, standard error %.4f over %d runs of %llu VPLs\n", placementName(placement),
                w.scene.source.c_str(), ratio, se, runs, (unsigned long long)vpls);
}

// --- names ---------------------------------------------------------------------------------

TEST(Placement, NamesRoundTrip) {
    for (VplPlacement p : {VplPlacement::Light, VplPlacement::View, VplPlacement::Auto, VplPlacement::Prune}) {
        auto parsed = parsePlacement(placementName(p));
        ASSERT_TRUE(parsed.ok()) << parsed.message();
        EXPECT_EQ(*parsed, p);
    }
    auto bad = parsePlacement("camera");
    EXPECT_FALSE(bad.ok());
    EXPECT_NE(bad.message().find("light, view, prune or auto"), std::string::npos) << bad.message();
    EXPECT_EQ(RenderSettings{}.placement, VplPlacement::Light);
}

// --- light is the plain walk ---------------------------------------------------------------

TEST(Placement, LightIsThePlainWalkExactly) {
    for (Scene scene : {cornellBox(), doorScene()})
        for (SamplerKind sampler : {SamplerKind::Halton, SamplerKind::Random}) {
            auto w = makeWorld(scene);
            WalkSettings ws;
            ws.paths = 300;
            ws.sampler = sampler;
            ws.seed = 5;
            WalkResult plain = quasiRandomWalk(*w->geometry, *w->rays, *w->lights, ws);
            PlacementSettings ps;  // Light is the default
            PlacementResult placed = placeVpls(*w->geometry, *w->rays, *w->lights, w->camera, ws, ps);
            EXPECT_EQ(placed.used, VplPlacement::Light);
            EXPECT_TRUE(placed.log.empty());
            ASSERT_EQ(placed.walk.vpls.size(), plain.vpls.size());
            for (size_t i = 0; i < plain.vpls.size(); ++i) ASSERT_TRUE(sameVpl(placed.walk.vpls[i], plain.vpls[i])) << i;
            EXPECT_EQ(placed.walk.schedule.pathsAtLevel, plain.schedule.pathsAtLevel);
            EXPECT_EQ(placed.walk.vplsAtLevel, plain.vplsAtLevel);
            EXPECT_EQ(placed.walk.raysTraced, plain.raysTraced);
        }
}

TEST(Placement, LightRenderIsBitForBitTheDefaultRender) {
    RenderSettings s;
    s.width = s.height = 24;
    s.paths = 64;
    s.shadowResolution = 32;
    Image plain = test::renderOrFail(cornellBox(), s);
    s.placement = VplPlacement::Light;
    Image light = test::renderOrFail(cornellBox(), s);
    ASSERT_EQ(plain.rgba.size(), light.rgba.size());
    EXPECT_EQ(std::memcmp(plain.rgba.data(), light.rgba.data(), plain.rgba.size() * sizeof(float)), 0);
}

// --- the resampling weights, exactly -------------------------------------------------------

TEST(Placement, InclusionProbabilitiesSumToTheTarget) {
    // One candidate dominates (it saturates at 1), two have no estimated contribution (the
    // defensive share keeps them possible), the rest are proportional to their importance.
    const std::vector<double> importance = {100, 1, 2, 0, 3, 0, 4, 1};
    const double target = 4, defensive = 0.1;
    std::vector<double> q = inclusionProbabilities(importance, target, defensive);
    ASSERT_EQ(q.size(), importance.size());
    EXPECT_NEAR(std::accumulate(q.begin(), q.end(), 0.0), target, 1e-12);
    EXPECT_EQ(q[0], 1.0);
    double sum = std::accumulate(importance.begin(), importance.end(), 0.0);
    // The unsaturated ones share lambda: q_i / ((1 - a) s_i / sum s + a / n) is one constant.
    double lambda = q[1] / ((1 - defensive) * importance[1] / sum + defensive / 8);
    for (size_t i = 1; i < q.size(); ++i) {
        EXPECT_GT(q[i], 0.0) << i;
        EXPECT_LT(q[i], 1.0) << i;
        EXPECT_NEAR(q[i], lambda * ((1 - defensive) * importance[i] / sum + defensive / 8), 1e-12) << i;
    }
    // All kept when the target reaches the candidate count; uniform when nothing is estimated.
    for (double v : inclusionProbabilities(importance, 8, defensive)) EXPECT_EQ(v, 1.0);
    for (double v : inclusionProbabilities({0, 0, 0, 0}, 2, defensive)) EXPECT_NEAR(v, 0.5, 1e-15);
}

// Systematic selection keeps candidate i with probability exactly q_i: the selection is a step
// function of the offset u, so its expectation is an exact sum over the steps. Hence
// E[sum over kept of P_i / q_i] = sum of all P_i (the Horvitz-Thompson estimator of step 5 is
// unbiased), and exactly sum q_i candidates are kept for every u.
TEST(Placement, SystematicSelectionKeepsEachCandidateWithProbabilityQExactly) {
    const std::vector<double> importance = {100, 1, 2, 0, 3, 0, 4, 1, 7, 0.5, 2, 9};
    const std::vector<double> power = {0.5, 2, 1, 3, 0.25, 8, 1, 1, 0.1, 4, 2, 0.3};
    std::vector<double> q = inclusionProbabilities(importance, 5, 0.1);
    // The steps of u -> selection are at the fractional parts of the running sums.
    std::vector<double> breaks = {0.0, 1.0};
    double run = 0;
    for (double v : q) {
        run += v;
        breaks.push_back(run - std::floor(run));
    }
    std::sort(breaks.begin(), breaks.end());
    std::vector<double> expectedKept(q.size(), 0.0);
    double expectedSum = 0;
    for (size_t b = 0; b + 1 < breaks.size(); ++b) {
        double width = breaks[b + 1] - breaks[b];
        if (width <= 0) continue;
        double u = 0.5 * (breaks[b] + breaks[b + 1]);
        std::vector<size_t> kept = systematicSelect(q, u);
        EXPECT_EQ(kept.size(), 5u) << "u = " << u;
        for (size_t i : kept) {
            expectedKept[i] += width;
            expectedSum += width * power[i] / q[i];
        }
    }
    for (size_t i = 0; i < q.size(); ++i) EXPECT_NEAR(expectedKept[i], q[i], 1e-12) << i;
    EXPECT_NEAR(expectedSum, std::accumulate(power.begin(), power.end(), 0.0), 1e-9);
}

// --- unbiasedness --------------------------------------------------------------------------

// Cornell box, N = 1024, every candidate kept (K unbounded: the large VPL count, ~7700 VPLs;
// the resampling is checked exactly above). Measured spread: 0.6 % per run, so 6 runs give a
// standard error of 0.25 %; the stored reference's is 0.12 %: 1 % is 3.6 combined errors.
TEST(Placement, ViewMatchesThePathTracerOnTheCornellBox) {
    auto w = makeWorld(cornellBox());
    checkStoredReference(w->scene, kCornellReference, 0.0044 * std::sqrt(64.0 / 32.0));
    PlacementSettings ps;
    ps.targetVpls = uint64_t(1) << 40;
    expectUnbiased(*w, kCornellReference, VplPlacement::View, 1024, 6, ps);
}

// Door scene, N = 1024, every candidate kept (~9500 VPLs). Measured spread: 2 % per run (the
// light that crosses the door is carried by the few light VPLs in its view), so 32 runs give
// 0.36 %; with the reference's 0.09 %, 1 % is 2.7 combined errors.
TEST(Placement, ViewMatchesThePathTracerOnTheDoorScene) {
    auto w = makeWorld(doorScene());
    checkStoredReference(w->scene, kDoorReference, 0.0105 * std::sqrt(64.0 / 32.0));
    PlacementSettings ps;
    ps.targetVpls = uint64_t(1) << 40;
    expectUnbiased(*w, kDoorReference, VplPlacement::View, 1024, 32, ps);
}

// Pruning and its compensating weight. With one visible point, 15 % of the Cornell box's VPLs
// reach none and are kept with probability 1/8 and power x 8, yet they light the rest of the
// image: the mean stays. N = 4096, measured spread 0.9 % per run: 16 runs give 0.22 %.
TEST(Placement, PruneMatchesThePathTracerOnTheCornellBox) {
    auto w = makeWorld(cornellBox());
    PlacementSettings ps;
    ps.visiblePoints = 1;
    WalkSettings ws;
    ws.paths = 4096;
    ws.maxBounces = kBounces;
    PlacementSettings probe = ps;
    probe.placement = VplPlacement::Prune;
    probe.width = probe.height = 32;
    PlacementResult r = placeVpls(*w->geometry, *w->rays, *w->lights, w->camera, ws, probe);
    uint64_t plain = quasiRandomWalk(*w->geometry, *w->rays, *w->lights, ws).vpls.size();
    EXPECT_LT(double(r.walk.vpls.size()), 0.95 * double(plain)) << "the test needs VPLs that are pruned";
    expectUnbiased(*w, kCornellReference, VplPlacement::Prune, 4096, 16, ps);
}

// --- auto and the door scene ---------------------------------------------------------------

TEST(Placement, AutoPicksViewBehindTheDoorAndLightInTheCornellBox) {
    for (bool door : {true, false}) {
        auto w = makeWorld(door ? doorScene() : cornellBox());
        WalkSettings ws;
        ws.paths = 128;
        PlacementSettings ps;
        ps.placement = VplPlacement::Auto;
        ps.width = ps.height = 32;
        PlacementResult r = placeVpls(*w->geometry, *w->rays, *w->lights, w->camera, ws, ps);
        EXPECT_EQ(r.used, door ? VplPlacement::View : VplPlacement::Light);
        ASSERT_FALSE(r.log.empty());
        EXPECT_NE(r.log[0].find(door ? "auto chose view" : "auto chose light"), std::string::npos) << r.log[0];
        if (door) EXPECT_LT(r.visibleFluxFraction, 0.05);
        else EXPECT_GT(r.visibleFluxFraction, 0.4);
    }
}

TEST(DoorScene, TheCameraSeesNoLightAndAlmostNoFirstBounce) {
    Scene scene = doorScene();
    ASSERT_TRUE(validateScene(scene).ok());
    auto w = makeWorld(scene);
    // The emitters the camera sees: none.
    ReferenceSettings rs;
    rs.width = rs.height = 16;
    rs.samplesPerPixel = 4;
    rs.maxDepth = 0;
    auto emission = renderReference(scene, rs);
    ASSERT_TRUE(emission.ok());
    EXPECT_EQ(imageMean(*emission), 0.0);
    // The light walk leaves its first bounce in room B (x > 1.025) but for what enters the door.
    WalkSettings ws;
    ws.paths = 1024;
    WalkResult walk = quasiRandomWalk(*w->geometry, *w->rays, *w->lights, ws);
    double inA = 0, all = 0;
    for (const Vpl& v : walk.vpls)
        if (v.level == 1) {
            all += v.power.x;
            if (v.position.x < 0.975f) inA += v.power.x;
        }
    EXPECT_GT(all, 0.0);
    EXPECT_LT(inA / all, 0.05);
}

// The renderer takes the setting end to end (validation on): view renders the door scene, and
// the log says what the placement did.
TEST(Placement, ViewRendersTheDoorScene) {
    RenderSettings s;
    s.width = s.height = 24;
    s.paths = 128;
    s.shadowResolution = 32;
    s.placement = VplPlacement::View;
    RenderStats stats;
    Image image = test::renderOrFail(doorScene(), s, &stats);
    ASSERT_FALSE(image.rgba.empty());
    EXPECT_TRUE(test::allFinite(image));
    EXPECT_GT(test::meanRadiance(image), 0.0);
    bool logged = false;
    for (const std::string& line : stats.log.lines) logged |= line.find("placement: view:") != std::string::npos;
    EXPECT_TRUE(logged);
}

}  // namespace
