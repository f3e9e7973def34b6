// The full-size extremes runs, too long for the default ctest (minutes on lavapipe): skipped
// unless IRAD_LONG_TESTS=1. tests/extremes/large_renders.sh runs them (and the 8192 x 8192
// render) and prints what they measure; the CI-sized versions are in test_extremes_energy.cpp.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>

#include "extreme_scenes.h"
#include "irad/scene.h"
#include "render_helpers.h"

using namespace irad;
using namespace irad::test;

namespace {

bool longTestsEnabled() {
    const char* v = std::getenv("IRAD_LONG_TESTS");
    return v && *v && std::string(v) != "0";
}

#define IRAD_LONG_TEST()                                                         \
    do {                                                                         \
        if (!longTestsEnabled()) GTEST_SKIP() << "set IRAD_LONG_TESTS=1 to run"; \
    } while (0)

double seconds(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

RenderSettings tiny(uint32_t paths) {
    RenderSettings s;
    s.width = s.height = 4;
    s.paths = paths;
    s.shadowResolution = 16;
    s.maxBounces = 1;
    return s;
}

// 10^6 directional lights over a floor: every VPL contributes exactly rho/pi E/K cos(theta) to
// every pixel, so the only error is float32 accumulation (see test_extremes_energy.cpp). The
// issue asks 1e-4.
TEST(LongRun, DirectionalFloorMillionVplsAccumulation) {
    IRAD_LONG_TEST();
    const int lights = 1000000;
    auto start = std::chrono::steady_clock::now();
    RenderStats stats;
    Image image = renderOrFail(directionalFloor(lights, 0.5f, 3.14159265f, 0.5f), tiny(1), &stats);
    const double expected = 0.5 * std::cos(0.5);
    double worst = 0;
    for (size_t i = 0; i < image.rgba.size(); i += 4)
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(image.rgba[i + c] / expected - 1.0));
    std::printf("MEASURED directional floor, %llu VPLs: max relative error %.3g, %.1f s\n",
                (unsigned long long)stats.vplCount, worst, seconds(start));
    EXPECT_LE(worst, 1e-4);
}

// The same with 256 VPLs a pass (--batch 256): 3 907 passes. (The default batch of 32 would be
// 31 250 passes, measured 2.0e-4; the renderer now raises the batch to 245 so that at most
// 4 096 passes are summed: measured 4.2e-5 above.)
TEST(LongRun, DirectionalFloorMillionVplsAccumulationBatch256) {
    IRAD_LONG_TEST();
    const int lights = 1000000;
    auto start = std::chrono::steady_clock::now();
    RenderSettings s = tiny(1);
    s.vplsPerBatch = 256;
    RenderStats stats;
    Image image = renderOrFail(directionalFloor(lights, 0.5f, 3.14159265f, 0.5f), s, &stats);
    const double expected = 0.5 * std::cos(0.5);
    double worst = 0;
    for (size_t i = 0; i < image.rgba.size(); i += 4)
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(image.rgba[i + c] / expected - 1.0));
    std::printf("MEASURED directional floor, %llu VPLs, 256 a pass: max relative error %.3g, %.1f s\n",
                (unsigned long long)stats.vplCount, worst, seconds(start));
    EXPECT_LE(worst, 1e-4);
}

// 10^6 surface VPLs (level 0 of a closed cube, B = 1): Le (1 + rho) on every pixel up to the
// quasi-Monte Carlo error (measured -9e-5 on the mean at 131 072) and float32 accumulation.
TEST(LongRun, ClosedCubeMillionSurfaceVpls) {
    IRAD_LONG_TEST();
    auto start = std::chrono::steady_clock::now();
    RenderStats stats;
    Image image = renderOrFail(closedCube(0.5f, 1.0f), tiny(1000000), &stats);
    double worst = 0;
    for (size_t i = 0; i < image.rgba.size(); i += 4) worst = std::max(worst, std::abs(image.rgba[i] / 1.5 - 1.0));
    std::printf("MEASURED closed cube, %llu surface VPLs: mean relative error %.3g, worst pixel %.3g, %.1f s\n",
                (unsigned long long)stats.vplCount, meanRadiance(image) / 1.5 - 1.0, worst, seconds(start));
    EXPECT_NEAR(meanRadiance(image) / 1.5, 1.0, 1e-3);
}

// 1.5 10^6 VPLs: 144 MB of VPL records, past lavapipe's maxStorageBufferRange (128 MiB), which
// a single binding of the records used to exceed (a validation error, and the render failed).
TEST(LongRun, VplRecordsPastTheStorageBufferRange) {
    IRAD_LONG_TEST();
    const int lights = 1500000;
    auto start = std::chrono::steady_clock::now();
    RenderStats stats;
    Image image = renderOrFail(directionalFloor(lights, 0.5f, 3.14159265f, 0.5f), tiny(1), &stats);
    ASSERT_FALSE(image.rgba.empty());
    const double expected = 0.5 * std::cos(0.5);
    std::printf("MEASURED directional floor, %llu VPLs (%.0f MB of records): relative error %.3g, %.1f s\n",
                (unsigned long long)stats.vplCount, stats.vplCount * 96 / 1e6, image.rgba[0] / expected - 1.0,
                seconds(start));
    EXPECT_NEAR(image.rgba[0] / expected, 1.0, 1e-3);
}

}  // namespace
