// Scenes of real size: the shadow maps' work per VPL is bounded by what their texels can show,
// not by the scene's triangles, and their visibility error stays that of the exact meshes
// (render/shadow_lod.h, docs/large-scenes.md).
#include <gtest/gtest.h>

#include <cstdio>

#include "irad/compare.h"
#include "irad/scene.h"
#include "irad/session.h"
#include "irad/visibility_oracle.h"
#include "render_helpers.h"

namespace irad {
namespace {

uint64_t triangleCount(const Scene& scene) {
    uint64_t n = 0;
    for (const Instance& inst : scene.instances)
        for (const Primitive& p : scene.meshes[inst.mesh].primitives) n += p.indices.size() / 3;
    return n;
}

struct Measured {
    RenderStats stats;
    double visibilityError = 1e9;  // relRMSE_lit against the oracle
};

// A render of `scene` and the shadow maps' error against its visibility oracle.
Measured renderAndMeasure(const Scene& scene, const RenderSettings& settings) {
    Measured out;
    auto session = test::sharedRenderer().beginSession(scene, settings);
    EXPECT_TRUE(session.ok()) << session.message();
    if (!session.ok()) return out;
    EXPECT_TRUE((*session)->renderPasses((*session)->passCount()).ok());
    auto image = (*session)->readback();
    auto oracle = renderVisibilityOracle(**session);
    EXPECT_TRUE(image.ok() && oracle.ok());
    EXPECT_EQ(test::sharedRenderer().validationErrors(), 0u);
    out.stats = (*session)->stats();
    if (image.ok() && oracle.ok()) {
        auto m = compareVisibility(*image, *oracle);
        EXPECT_TRUE(m.ok()) << m.message();
        if (m.ok()) out.visibilityError = m->relRmseLit;
    }
    return out;
}

// A VPL's cube may be given this share of the scene's triangles (measured 0.058 at 48^2, N = 16).
constexpr double kMaxShareOfTriangles = 0.10;
// The levels may add this much to the exact meshes' visibility error (relRMSE_lit).
constexpr double kMaxAddedError = 0.005;

RenderSettings smallRender(uint32_t paths, bool levels) {
    RenderSettings s;
    s.width = s.height = 48;
    s.paths = paths;
    s.shadowLevelsOfDetail = levels;
    return s;
}

// On the 10^5-triangle sphere box, a VPL's cube is given a bounded share of the triangles
// (drawn exactly it gets every one of them, which the count confirms), and the visibility
// error stays within a hair of the exact meshes'.
TEST(LargeScenes, ShadowWorkPerVplIsBoundedAndTheErrorKept) {
    const Scene scene = cornellSpheres(cornellSpheresSegments(100000));
    const uint64_t triangles = triangleCount(scene);
    ASSERT_GT(triangles, 95000u);
    const Measured exact = renderAndMeasure(scene, smallRender(16, false));
    const Measured lod = renderAndMeasure(scene, smallRender(16, true));
    ASSERT_GT(exact.stats.vplCount, 0u);
    EXPECT_EQ(exact.stats.shadowTriangles, exact.stats.vplCount * triangles);
    EXPECT_EQ(lod.stats.vplCount, exact.stats.vplCount);
    const double perVpl = double(lod.stats.shadowTriangles) / double(lod.stats.vplCount);
    std::printf("exact: %llu triangles a VPL, visibility %.4f; levels: %.0f a VPL (most %llu), visibility %.4f\n",
                static_cast<unsigned long long>(triangles), exact.visibilityError, perVpl,
                static_cast<unsigned long long>(lod.stats.shadowTrianglesMaxVpl), lod.visibilityError);
    EXPECT_LE(perVpl, kMaxShareOfTriangles * double(triangles));
    EXPECT_LE(lod.visibilityError, exact.visibilityError + kMaxAddedError);
}

}  // namespace
}  // namespace irad
