// Kollig & Keller's compensation of the clamp (irad::renderClampCompensation): with clamp 0
// nothing is traced and the render is unchanged; on the Cornell box the clamped render plus the
// compensation recovers the unclamped render's and the reference's mean, also in the corners
// where the clamp takes the most; both clamp kinds.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <vector>
#include <glm/glm.hpp>

#include "glossy_cornell_box.h"
#include "irad/compare.h"
#include "irad/reference.h"
#include "irad/renderer.h"
#include "irad/scene.h"
#include "irad/session.h"
#include "irad/visibility_oracle.h"
#include "scene/camera_setup.h"
#include "render_helpers.h"
#include "scene/scene_geometry.h"
#include "test_support.h"

namespace irad {
namespace {

using test::glossyCornellBox;

RenderSettings small(uint32_t size, uint32_t paths, float clamp) {
    RenderSettings s;
    s.width = s.height = size;
    s.paths = paths;
    s.shadowResolution = 128;
    s.clamp = clamp;
    return s;
}

double channelMean(const Image& image) { return test::meanRadiance(image); }

// The corners: squares of a tenth of the image's width around the back wall's four corners as
// the camera sees them (where the clamp takes the most). Mean over the channels.
double cornerMean(const Scene& scene, const Image& image) {
    SceneGeometry geometry(scene);
    auto camera = cameraFor(geometry, 0);
    if (!camera) return 0;
    glm::mat4 clip = jitteredClipFromWorld(*camera, image.width, image.height, glm::vec2(0));
    double sum = 0;
    size_t n = 0;
    const int h = std::max(1, int(0.05 * image.width));
    for (glm::vec3 c : {glm::vec3(0, 0, 0.5592f), glm::vec3(0.5496f, 0, 0.5592f), glm::vec3(0, 0.5488f, 0.5592f),
                        glm::vec3(0.556f, 0.5488f, 0.5592f)}) {
        glm::vec4 p = clip * glm::vec4(c, 1);
        int px = int((p.x / p.w * 0.5 + 0.5) * image.width), py = int((p.y / p.w * 0.5 + 0.5) * image.height);
        for (int y = std::max(0, py - h); y < std::min(int(image.height), py + h); ++y)
            for (int x = std::max(0, px - h); x < std::min(int(image.width), px + h); ++x) {
                const float* q = image.pixel(uint32_t(x), uint32_t(y));
                sum += double(q[0]) + q[1] + q[2];
                n += 3;
            }
    }
    return n ? sum / double(n) : 0.0;
}

TEST(ClampCompensation, ClampZeroTracesNothingAndLeavesTheRenderUnchanged) {
    RenderSettings s = small(32, 64, 0.0f);
    CompensationStats stats;
    auto compensation = renderClampCompensation(cornellBox(), s, {}, &stats);
    ASSERT_TRUE(compensation.ok()) << compensation.message();
    EXPECT_EQ(stats.gatherRays, 0u);
    EXPECT_EQ(stats.vplCount, 0u) << "clamp 0 must not even walk";
    for (float v : compensation->rgba) ASSERT_EQ(v, 0.0f);
    Image image = test::renderOrFail(cornellBox(), s);
    Image sum = image;
    ASSERT_TRUE(addCompensation(sum, *compensation).ok());
    EXPECT_EQ(sum.rgba, image.rgba);
}

TEST(ClampCompensation, SizesMustAgree) {
    Image a(4, 4), b(4, 2);
    EXPECT_FALSE(addCompensation(a, b).ok());
}

// The Cornell box at 32 x 32 with a strong clamp (0.3: d_min = 14 cm), N = 1024, against the
// reference (4096 spp). Measured (lavapipe), image mean (over pixels and channels) over the
// reference's: geometry clamp 0.978, + compensation 0.992; distance clamp 0.966,
// + compensation 0.994. Corner squares: geometry 0.862, + compensation 1.001; distance 0.777,
// + compensation 1.015. So: clamp + compensation within 1 % of the reference's mean (the clamp
// alone is not), and within 4 % in the corners, where the clamp alone loses 14 % or 22 %.
// (Without any clamp irad is itself ~1 % below the reference here and 3.8 % in the corners:
// its 1024 paths' VPLs rarely land close enough to a corner to show the singular part, which
// the compensation's gather paths sample directly; the reference at 4096 spp is good to ~0.5 %.)
TEST(ClampCompensation, RecoversTheReferenceMeanOnTheCornellBox) {
    Scene scene = cornellBox();
    ReferenceSettings r;
    r.width = r.height = 32;
    r.samplesPerPixel = 4096;
    auto reference = renderReference(scene, r);
    ASSERT_TRUE(reference.ok()) << reference.message();
    const double refMean = channelMean(*reference), refCorners = cornerMean(scene, *reference);
    for (ClampKind kind : {ClampKind::GeometryTerm, ClampKind::Distance}) {
        RenderSettings s = small(32, 1024, 0.3f);
        s.clampKind = kind;
        // The clamped estimator with ray-traced visibility (the oracle of the render's own VPLs):
        // the compensation traces its gather paths' VPL sums the same way, so what this holds to
        // 1 % is the compensation alone, not the shadow maps' bias (irad/visibility_oracle.h).
        auto session = test::sharedRenderer().beginSession(scene, s);
        ASSERT_TRUE(session.ok()) << session.message();
        auto oracle = renderVisibilityOracle(**session);
        ASSERT_TRUE(oracle.ok()) << oracle.message();
        Image clamped = *oracle;
        CompensationStats stats;
        auto compensation = renderClampCompensation(scene, s, {}, &stats);
        ASSERT_TRUE(compensation.ok()) << compensation.message();
        Image compensated = clamped;
        ASSERT_TRUE(addCompensation(compensated, *compensation).ok());
        double clampedRatio = channelMean(clamped) / refMean, compensatedRatio = channelMean(compensated) / refMean;
        double clampedCorners = cornerMean(scene, clamped) / refCorners;
        double compensatedCorners = cornerMean(scene, compensated) / refCorners;
        std::printf("%s clamp 0.3: mean %.4f, + compensation %.4f; corners %.4f, + compensation %.4f "
                    "(%.2f s, %llu gather rays, %llu within d_min, %llu shadow rays)\n",
                    clampKindName(kind), clampedRatio, compensatedRatio, clampedCorners, compensatedCorners,
                    stats.seconds, (unsigned long long)stats.gatherRays, (unsigned long long)stats.gatherHits,
                    (unsigned long long)stats.shadowRays);
        EXPECT_NEAR(compensatedRatio, 1.0, 0.01) << clampKindName(kind);
        EXPECT_LT(clampedRatio, 0.99) << clampKindName(kind) << ": the clamp took too little to tell";
        EXPECT_NEAR(compensatedCorners, 1.0, 0.04) << clampKindName(kind);
        EXPECT_LT(clampedCorners, 0.9) << clampKindName(kind);
        EXPECT_GT(stats.gatherHits, 0u);
    }
}

// The same VPLs unclamped and clamped + compensated estimate the same thing: the compensation
// adds back at least what the clamp took from this very render (it adds the expectation of the
// clamped-away part, which one render's few close VPLs under-sample), and is zero where the clamp
// bound never binds, far from every surface pair closer than d_min (the top of the light's halo
// aside, the middle of the back wall).
TEST(ClampCompensation, AddsBackWhatTheClampTook) {
    Scene scene = cornellBox();
    RenderSettings s = small(32, 256, 0.1f);
    Image unclamped = test::renderOrFail(scene, small(32, 256, 0.0f));
    Image clamped = test::renderOrFail(scene, s);
    auto compensation = renderClampCompensation(scene, s);
    ASSERT_TRUE(compensation.ok()) << compensation.message();
    double taken = channelMean(unclamped) - channelMean(clamped);
    double added = channelMean(*compensation);
    std::printf("clamp 0.1: the clamp took %.5f, the compensation adds %.5f (image mean %.5f)\n", taken, added,
                channelMean(unclamped));
    EXPECT_GT(taken, 0.0);
    EXPECT_GE(added, 0.8 * taken);
    EXPECT_LT(added, 0.02 * channelMean(unclamped));
    for (float v : compensation->rgba) ASSERT_TRUE(std::isfinite(v) && v >= 0.0f);
    const float* middle = compensation->pixel(16, 14);
    EXPECT_EQ(middle[0] + middle[1] + middle[2], 0.0f) << "the middle of the back wall is far from every other surface";
}

// The table (not run by default: minutes on lavapipe):
//   build/bin/test_clamp_compensation --gtest_also_run_disabled_tests --gtest_filter='*DISABLED_Table*'
// IRAD_TABLE_SIZE (64), IRAD_TABLE_PATHS (1024), IRAD_TABLE_SPP (4096) change the settings;
// IRAD_TABLE_OUT names a folder for the EXR/PNG images and <scene>_clamp_off_on_compensated.png
// (clamp off | G clamp 0.1 | G clamp 0.1 + compensation); IRAD_TABLE_SIDE_BY_SIDE_ONLY=1 renders
// just those three rows.
TEST(ClampCompensation, DISABLED_Table) {
    auto env = [](const char* name, double fallback) {
        const char* v = std::getenv(name);
        return v ? std::atof(v) : fallback;
    };
    const uint32_t size = uint32_t(env("IRAD_TABLE_SIZE", 64)), paths = uint32_t(env("IRAD_TABLE_PATHS", 1024));
    const uint32_t spp = uint32_t(env("IRAD_TABLE_SPP", 4096));
    const char* out = std::getenv("IRAD_TABLE_OUT");
    struct Row {
        const char* name;
        float clamp;
        ClampKind kind;
        bool compensate;
    };
    const Row rows[] = {{"clamp off", 0.0f, ClampKind::GeometryTerm, false},
                        {"G clamp 0.1", 0.1f, ClampKind::GeometryTerm, false},
                        {"G clamp 0.1 + comp", 0.1f, ClampKind::GeometryTerm, true},
                        {"distance clamp 0.1", 0.1f, ClampKind::Distance, false},
                        {"distance clamp 0.1 + comp", 0.1f, ClampKind::Distance, true},
                        {"G clamp 0.3", 0.3f, ClampKind::GeometryTerm, false},
                        {"G clamp 0.3 + comp", 0.3f, ClampKind::GeometryTerm, true}};
    for (int which = 0; which < 2; ++which) {
        Scene scene = which == 0 ? cornellBox() : glossyCornellBox();
        const std::string tag = which == 0 ? "cornell" : "glossy";
        ReferenceSettings r;
        r.width = r.height = size;
        r.samplesPerPixel = spp;
        auto t0 = std::chrono::steady_clock::now();
        auto reference = renderReference(scene, r);
        ASSERT_TRUE(reference.ok()) << reference.message();
        double refSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double refCorners = cornerMean(scene, *reference);
        std::printf("\n%s, %ux%u, N = %u, reference %u spp (%.1f s)\n", scene.source.c_str(), size, size, paths, spp,
                    refSeconds);
        std::printf("| setting | relRMSE | relRMSE_lit | mean ratio (R, G, B) | lit mean ratio (R, G, B) | corners | "
                    "render s | compensation s |\n|---|---|---|---|---|---|---|---|\n");
        if (out) writeExr(*reference, std::string(out) + "/" + tag + "_reference.exr");
        std::vector<Image> sideBySide;  // clamp off, G clamp 0.1, G clamp 0.1 + compensation
        for (const Row& row : rows) {
            RenderSettings s = small(size, paths, row.clamp);
            s.shadowResolution = 256;
            s.clampKind = row.kind;
            RenderStats stats;
            Image image = test::renderOrFail(scene, s, &stats);
            ASSERT_FALSE(image.rgba.empty());
            double compSeconds = 0;
            if (row.compensate) {
                CompensationStats cs;
                auto compensation = renderClampCompensation(scene, s, {}, &cs);
                ASSERT_TRUE(compensation.ok()) << compensation.message();
                ASSERT_TRUE(addCompensation(image, *compensation).ok());
                compSeconds = cs.seconds;
            }
            auto m = compareImages(image, *reference);
            ASSERT_TRUE(m.ok()) << m.message();
            std::printf("| %s | %.4f | %.4f | %.4f, %.4f, %.4f | %.4f, %.4f, %.4f | %.4f | %.2f | %s |\n", row.name,
                        m->relRmse, m->relRmseLit, m->meanRatio[0], m->meanRatio[1], m->meanRatio[2],
                        m->meanRatioLit[0], m->meanRatioLit[1], m->meanRatioLit[2],
                        cornerMean(scene, image) / refCorners, stats.totalSeconds,
                        row.compensate ? std::to_string(compSeconds).substr(0, 5).c_str() : "-");
            std::fflush(stdout);
            if (sideBySide.size() < 3) sideBySide.push_back(image);
            if (out) {
                std::string name = std::string(out) + "/" + tag + "_" + std::to_string(int(row.clamp * 10)) +
                                   (row.kind == ClampKind::Distance ? "d" : "g") + (row.compensate ? "_comp" : "");
                writeExr(image, name + ".exr");
                writePng(image, name + ".png");
            }
            if (std::getenv("IRAD_TABLE_SIDE_BY_SIDE_ONLY") && sideBySide.size() == 3) break;
        }
        if (out && sideBySide.size() == 3) {
            const uint32_t gap = std::max(2u, size / 64);
            Image strip(3 * size + 2 * gap, size);
            for (int k = 0; k < 3; ++k)
                for (uint32_t y = 0; y < size; ++y)
                    for (uint32_t x = 0; x < size; ++x)
                        std::copy(sideBySide[k].pixel(x, y), sideBySide[k].pixel(x, y) + 4,
                                  strip.pixel(k * (size + gap) + x, y));
            writePng(strip, std::string(out) + "/" + tag + "_clamp_off_on_compensated.png");
        }
    }
}

}  // namespace
}  // namespace irad
