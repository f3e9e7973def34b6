// The table of docs/error-estimate.md: irad render's estimate (K = 8 scrambled replicates of
// N / 8 paths) against the true relRMSE_lit of the fixed-N Halton render, on every built-in
// scene and the check-only Cornell box with a small light, N = 64 ... 8192. Not a CI test
// (minutes): tests/extremes/estimate_table.sh makes the references and runs it.
//
// The reference of a scene is the mean of two independent path-traced halves
// ($IRAD_ESTIMATE_REFS/<scene>_s1.exr, _s2.exr). Its own noise adds to every measured error, so
// the table also gives the true error less it: the mean of two halves has a variance a quarter
// of that of their difference, relRMSE_lit(s1, s2)^2 / 4, subtracted in quadrature. The furnace
// and the point light in a sphere have analytic references (radiance 5 and 1 everywhere).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "irad/compare.h"
#include "irad/image.h"
#include "irad/replicated_render.h"
#include "irad/scene.h"
#include "test_support.h"

namespace irad {
namespace {

struct TableScene {
    std::string name;  // file stem of its references
    Scene scene;
    int camera = 0;
    float analytic = 0;  // > 0: the radiance everywhere
};

Image constantLike(const Image& like, float value) {
    Image r = like;
    for (size_t i = 0; i < r.rgba.size(); ++i)
        if (i % 4 != 3) r.rgba[i] = value;
    return r;
}

Image meanOf(const Image& a, const Image& b) {
    Image m = a;
    for (size_t i = 0; i < m.rgba.size(); ++i) m.rgba[i] = 0.5f * (a.rgba[i] + b.rgba[i]);
    return m;
}

TEST(EstimateTable, DISABLED_Table) {
    const char* dirVar = std::getenv("IRAD_ESTIMATE_REFS");
    ASSERT_NE(dirVar, nullptr) << "set IRAD_ESTIMATE_REFS (tests/extremes/estimate_table.sh does)";
    const std::string dir = dirVar;
    const uint32_t size = std::getenv("IRAD_ESTIMATE_SIZE") ? uint32_t(std::atoi(std::getenv("IRAD_ESTIMATE_SIZE"))) : 128;
    const uint32_t maxPaths = std::getenv("IRAD_ESTIMATE_MAX_PATHS") ? uint32_t(std::atoi(std::getenv("IRAD_ESTIMATE_MAX_PATHS"))) : 8192;
    constexpr uint32_t kReplicates = 8;  // irad render's default for a fixed N
    auto small = loadGltf(test::dataPath("scenes/cornell_small_light.gltf"));
    ASSERT_TRUE(small.ok()) << small.message();
    std::vector<TableScene> scenes = {{"cornell-box", cornellBox()},
                                      {"cornell_small_light", *small},
                                      {"door", doorScene()},
                                      {"sealed-rooms_cam1", sealedRooms(), 1},
                                      {"furnace", furnaceSphere(0.8f, 1.0f), 0, 5.0f},
                                      {"point-light-sphere", pointLightSphere(0.5f, 3.14159265f), 0, 1.0f}};
    auto renderer = Renderer::create();  // no validation layer: this is a measurement, not a test of the API
    ASSERT_TRUE(renderer.ok()) << renderer.message();
    std::ofstream table(test::outputPath("estimate_table.md"), std::ios::app);
    table << "| scene | N | VPLs | true relRMSE_lit | less reference noise | estimate | true / estimate | "
             "corrected / estimate | replicates' mean: corrected / estimate | render s | estimate s |\n"
             "|---|---|---|---|---|---|---|---|---|---|---|\n";
    // IRAD_ESTIMATE_SCENES: a comma-separated subset of the names (default: all).
    const std::string only = std::getenv("IRAD_ESTIMATE_SCENES") ? std::getenv("IRAD_ESTIMATE_SCENES") : "";
    for (const TableScene& ts : scenes) {
        if (!only.empty() && ("," + only + ",").find("," + ts.name + ",") == std::string::npos) continue;
        RenderSettings base;
        base.width = base.height = size;
        base.camera = ts.camera;
        Image reference;
        double referenceNoise2 = 0;
        if (ts.analytic <= 0) {
            auto r1 = readExr(dir + "/" + ts.name + "_s1.exr"), r2 = readExr(dir + "/" + ts.name + "_s2.exr");
            if (!r1 || !r2) {
                std::printf("%s: no references, skipped\n", ts.name.c_str());
                continue;
            }
            reference = meanOf(*r1, *r2);
            auto halves = compareImages(*r1, *r2);
            ASSERT_TRUE(halves.ok()) << halves.message();
            referenceNoise2 = halves->relRmseLit * halves->relRmseLit / 4.0;
        }
        for (uint32_t paths : {64u, 256u, 1024u, 8192u}) {
            if (paths > maxPaths) break;
            RenderSettings s = base;
            s.paths = paths;
            RenderStats stats;
            auto image = (*renderer)->render(ts.scene, s, &stats);
            ASSERT_TRUE(image.ok()) << image.message();
            if (ts.analytic > 0) reference = constantLike(*image, ts.analytic);
            auto truth = compareImages(*image, reference);
            ASSERT_TRUE(truth.ok()) << truth.message();
            RenderSettings each = s;
            each.paths = (paths + kReplicates - 1) / kReplicates;
            auto rr = (*renderer)->beginReplicated(ts.scene, each);
            ASSERT_TRUE(rr.ok());
            for (uint32_t k = 0; k < kReplicates; ++k) ASSERT_TRUE((*rr)->addReplicate().ok());
            auto e = (*rr)->estimate();
            ASSERT_TRUE(e.ok()) << e.message();
            // The error the replicates estimate directly: their own mean's.
            auto meanTruth = compareImages(*(*rr)->image(), reference);
            ASSERT_TRUE(meanTruth.ok());
            const double t = truth->relRmseLit, tm = meanTruth->relRmseLit;
            const double corrected = std::sqrt(std::max(0.0, t * t - referenceNoise2));
            const double meanCorrected = std::sqrt(std::max(0.0, tm * tm - referenceNoise2));
            char row[512];
            std::snprintf(row, sizeof row, "| %s | %u | %llu | %.4f | %.4f | %.4f | %.2f | %.2f | %.2f | %.1f | %.1f |\n",
                          ts.name.c_str(), paths, static_cast<unsigned long long>(stats.vplCount), t, corrected, *e,
                          t / *e, corrected / *e, meanCorrected / *e, stats.totalSeconds, (*rr)->stats().totalSeconds);
            table << row << std::flush;
            std::printf("%s", row);
            std::fflush(stdout);
        }
    }
}

}  // namespace
}  // namespace irad
