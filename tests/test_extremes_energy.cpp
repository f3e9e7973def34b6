// Energy at the extremes: rho-bar -> 1 and rho-bar = 0 (the walk terminates, makes
// exactly the VPLs conventions.md §2 predicts, and the image carries the truncated Neumann series of the
// levels made), N = 1, and many VPLs (float32 accumulation).
//
// The closed scenes are furnaces: inside a closed enclosure of uniform albedo rho and emission
// Le the radiance is Le * sum_{k <= B} rho^k for B bounces, whatever the shape. Level j of the
// walk carries rho^(j+1) Le to the camera, so L levels give Le * (1 + rho + ... + rho^L).
#include <gtest/gtest.h>

#include <cmath>

#include "extreme_scenes.h"
#include "irad/scene.h"
#include "render_helpers.h"

using namespace irad;
using namespace irad::test;

namespace {

// conventions.md §2 transcribed, independently of lights/vpl_schedule.cpp: N_j = floor(rho^j N) with
// `Start` multiplied and never rounded, rho-bar clamped below 1 - 1e-4, and the series stopped
// before the level that would take it past the VPL budget (default 10 N).
struct Prediction {
    uint64_t vpls = 0;
    int levels = 0;
    bool budgetStopped = false;
};

Prediction predictSchedule(uint64_t n, double rho, uint64_t budget) {
    rho = std::min(rho, 1.0 - 1e-4);
    Prediction p;
    double start = double(n);
    for (uint64_t end = n; end > 0; end = uint64_t(start)) {
        if (p.vpls + end > budget) {
            p.budgetStopped = true;
            break;
        }
        p.vpls += end;
        p.levels++;
        start *= rho;
    }
    return p;
}

double truncatedSeries(double le, double rho, int levels) {
    double sum = 1.0, term = 1.0;
    for (int j = 0; j < levels; ++j) sum += (term *= rho);
    return le * sum;
}

bool logHas(const RenderStats& stats, const std::string& text) {
    for (const std::string& line : stats.log.lines)
        if (line.find(text) != std::string::npos) return true;
    return false;
}

RenderSettings tiny(uint32_t paths) {
    RenderSettings s;
    s.width = s.height = 8;
    s.paths = paths;
    s.shadowResolution = 16;
    return s;
}

// ---------------------------------------------------------------------------------------------
// rho -> 1. With albedo 1 the unbounded series would need N / (1 - rho-bar) = 10^4 N VPLs;
// the default budget (10 N) stops it after 10 levels and the log says so. Each level's VPLs
// sum to rho^(j+1) Le exactly in expectation; what the furnace leaves is the estimator's own
// error on a 16-segment sphere (interpolated normals on flat facets make the kernel vary by
// ~1 % over the sphere, averaged by >= 63 stratified samples per level; measured
// |error| <= 0.11 % for both albedos), so 0.5 %.

class NearlyWhiteFurnace : public ::testing::TestWithParam<float> {};

TEST_P(NearlyWhiteFurnace, TerminatesWithPredictedVplsAndTruncatedSeriesEnergy) {
    const float rho = GetParam();
    const uint32_t n = 64;
    RenderStats stats;
    Image image = renderOrFail(furnaceSphere(rho, 1.0f, 16), tiny(n), &stats);
    ASSERT_FALSE(image.rgba.empty());

    Prediction p = predictSchedule(n, rho, 10 * n);
    ASSERT_TRUE(p.budgetStopped);
    EXPECT_EQ(p.vpls, 64u + 9u * 63u);  // floor(0.9999^j 64) = 63 for j = 1 .. 157
    EXPECT_EQ(stats.vplCount, p.vpls) << "a closed sphere leaks no path, so every slot is a VPL";
    EXPECT_EQ(stats.levels, p.levels);
    EXPECT_LT(stats.walkSeconds, 1.0) << "the walk must stop at the budget, not run 41587 levels";
    // The energy left out is rho-bar^L of the series (rho-bar clamped to 1 - 1e-4).
    EXPECT_NEAR(stats.energyLeftOut, std::pow(std::min(double(rho), 1.0 - 1e-4), p.levels), 1e-9);
    EXPECT_TRUE(logHas(stats, "the VPL budget stopped the series at level 10")) << "the log must say where";
    EXPECT_TRUE(logHas(stats, "% of the VPL energy left out"));

    EXPECT_TRUE(allFinite(image));
    double expected = truncatedSeries(1.0, rho, stats.levels);
    EXPECT_NEAR(meanRadiance(image), expected, 0.005 * expected);
}

INSTANTIATE_TEST_SUITE_P(Albedo, NearlyWhiteFurnace, ::testing::Values(1.0f, 0.9999f),
                         [](const auto& info) { return info.param == 1.0f ? "One" : "PointNineNineNineNine"; });

// The same in a closed cube, whose corners are where paths used to escape: a path starting on
// an edge (Halton's point 0 and those the power-proportional pick rescales to 0) left in the
// plane of the neighbouring wall, and point 0's direction lies on the rim of the cosine
// disk, tangent to the emitter (4 of 255 paths a level were lost). The VPL count is exact
// now. Energy: the 1/d^2 kernel is singular along the cube's edges, where VPLs on one wall
// light receivers on the next; the unbiased estimator's error is dominated by those pairs
// (measured -0.8 % at N = 256), so 2 %.
TEST(NearlyWhiteBox, ClosedCubeLeaksNoPathAndKeepsTheSeriesEnergy) {
    const uint32_t n = 256;
    RenderSettings s = tiny(n);
    s.width = s.height = 16;
    RenderStats stats;
    Image image = renderOrFail(closedCube(1.0f, 1.0f), s, &stats);
    Prediction p = predictSchedule(n, 1.0, 10 * n);
    EXPECT_EQ(stats.vplCount, p.vpls);
    EXPECT_EQ(stats.levels, p.levels);
    EXPECT_TRUE(allFinite(image));
    double expected = truncatedSeries(1.0, 1.0, stats.levels);
    EXPECT_NEAR(meanRadiance(image), expected, 0.02 * expected);
}

// An explicit budget binds the same way; raising it lets the series run on. With one or two
// levels the furnace's per-level error is not averaged over ten levels (measured -0.8 % for
// level 0 alone at N = 64), so 2 %.
TEST(NearlyWhiteFurnaceBudget, ExplicitBudgetGivesThePredictedLevels) {
    for (uint64_t budget : {64ull, 100ull, 2000ull}) {
        RenderSettings s = tiny(64);
        s.maxVpls = budget;
        RenderStats stats;
        Image image = renderOrFail(furnaceSphere(1.0f, 1.0f, 16), s, &stats);
        Prediction p = predictSchedule(64, 1.0, budget);
        EXPECT_EQ(stats.vplCount, p.vpls) << "budget " << budget;
        EXPECT_EQ(stats.levels, p.levels) << "budget " << budget;
        double expected = truncatedSeries(1.0, 1.0, stats.levels);
        EXPECT_NEAR(meanRadiance(image), expected, 0.02 * expected) << "budget " << budget;
    }
}

// ---------------------------------------------------------------------------------------------
// rho = 0: the walk makes level 0 only (floor(0 * N) = 0), N VPLs, traces no ray, and the image
// is the directly seen emission, exactly (VPLs light receivers whose BRDF is 0).

TEST(BlackWalls, FurnaceShowsOnlyTheEmission) {
    RenderStats stats;
    Image image = renderOrFail(furnaceSphere(0.0f, 1.0f, 16), tiny(64), &stats);
    EXPECT_EQ(stats.vplCount, 64u);
    EXPECT_EQ(stats.levels, 1);
    EXPECT_EQ(stats.energyLeftOut, 0.0);
    EXPECT_TRUE(logHas(stats, "albedo 0"));
    ASSERT_TRUE(allFinite(image));
    // 16 passes of Le / 16: exact in float.
    for (size_t i = 0; i < image.rgba.size(); i += 4) ASSERT_NEAR(image.rgba[i], 1.0f, 1e-6f);
}

TEST(BlackWalls, BoxWithEmissivePatchIsBlackExceptThePatch) {
    // A black cube whose back wall emits; the camera sees the back wall and nothing else lit.
    Scene scene = closedCube(0.0f, 0.0f);
    scene.materials.push_back(diffuseMaterial(0.0f, 2.0f, "patch"));
    Primitive patch;
    addQuad(patch, {-0.5f, -0.5f, -0.999f}, {0.5f, -0.5f, -0.999f}, {0.5f, 0.5f, -0.999f}, {-0.5f, 0.5f, -0.999f});
    patch.material = 1;
    scene.meshes[0].primitives.push_back(patch);
    RenderSettings s = tiny(64);
    s.width = s.height = 16;
    RenderStats stats;
    Image image = renderOrFail(scene, s, &stats);
    EXPECT_EQ(stats.vplCount, 64u);
    EXPECT_EQ(stats.levels, 1);
    ASSERT_TRUE(allFinite(image));
    double lit = 0;
    for (size_t i = 0; i < image.rgba.size(); i += 4) {
        float v = image.rgba[i];
        ASSERT_TRUE(v == 0.0f || std::abs(v - 2.0f) < 1e-5f || (v > 0.0f && v < 2.0f)) << v;  // edges: partial
        lit += v;
    }
    EXPECT_GT(lit, 0.0);
}

// ---------------------------------------------------------------------------------------------
// N = 1: one path; a valid (noisy) image, finite and non-negative, with coverage.

TEST(OnePath, CornellBoxGivesAValidImage) {
    RenderStats stats;
    RenderSettings s = tiny(1);
    s.width = s.height = 16;
    Image image = renderOrFail(cornellBox(), s, &stats);
    ASSERT_FALSE(image.rgba.empty());
    EXPECT_EQ(stats.vplCount, 1u);  // floor(rho-bar * 1) = 0: level 0 only
    EXPECT_TRUE(allFinite(image));
    for (float v : image.rgba) EXPECT_GE(v, 0.0f);
    EXPECT_GT(meanRadiance(image), 0.0);
}

TEST(OnePath, FurnaceGivesAValidImage) {
    RenderStats stats;
    Image image = renderOrFail(furnaceSphere(0.5f, 1.0f, 16), tiny(1), &stats);
    EXPECT_EQ(stats.vplCount, 1u);
    EXPECT_TRUE(allFinite(image));
    // One VPL carries the whole level-0 energy: the mean is Le (1 + rho) up to how much one
    // kernel cos cos / d^2 varies over the facets (a few %).
    EXPECT_NEAR(meanRadiance(image), 1.5, 0.1);
}

// ---------------------------------------------------------------------------------------------
// Many VPLs: float32 accumulation. Under directional lights a floor receives from each light
// exactly rho / pi * (E / K) * cos(theta), whatever the position, so a render with K lights
// has no estimator error at all: what differs from rho / pi * E * cos(theta) is the float32
// summation over the passes (and the rounding of E / K, 6e-8 relative). K = 50 000 is
// 1 563 passes of 32; the 1e-4 is the tolerance. (Measured on lavapipe: 6.6e-6 at
// 20 000, 1.8e-5 at 200 000; tests/extremes/large_n.sh runs 10^6.)
TEST(ManyVpls, DirectionalFloorAccumulatesWithinOneInTenThousand) {
    const int lights = 50000;
    const float theta = 0.5f;
    Scene scene = directionalFloor(lights, 0.5f, 3.14159265f, theta);
    RenderSettings s = tiny(1);
    s.width = s.height = 4;
    s.maxBounces = 1;  // the floor alone: nothing to bounce off
    RenderStats stats;
    Image image = renderOrFail(scene, s, &stats);
    ASSERT_EQ(stats.vplCount, uint64_t(lights));
    const double expected = 0.5 / 3.14159265358979 * 3.14159265358979 * std::cos(double(theta));
    for (size_t i = 0; i < image.rgba.size(); i += 4)
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(image.rgba[i + c] / expected, 1.0, 1e-4) << "pixel " << i / 4;
}

// Surface VPLs at scale: a closed cube with B = 1 has Le (1 + rho) on every pixel (the form
// factors from any receiver sum to 1 over a closed convex polyhedron). 32 768 level-0 VPLs,
// 1 024 passes. The camera sees the back wall's centre, >= 0.32 from its edges, so the kernel
// is smooth there and the quasi-Monte Carlo error is what remains: measured -1.3e-4 on the
// mean and 1e-3 on single pixels; 5e-4 and 3e-3.
TEST(ManyVpls, ClosedCubeOneBounceKeepsEnergyWithManySurfaceVpls) {
    RenderSettings s = tiny(32768);
    s.width = s.height = 4;
    s.maxBounces = 1;
    RenderStats stats;
    Image image = renderOrFail(closedCube(0.5f, 1.0f), s, &stats);
    ASSERT_EQ(stats.vplCount, 32768u);
    EXPECT_NEAR(meanRadiance(image) / 1.5, 1.0, 5e-4);
    for (size_t i = 0; i < image.rgba.size(); i += 4) EXPECT_NEAR(image.rgba[i] / 1.5, 1.0, 3e-3);
}

}  // namespace
