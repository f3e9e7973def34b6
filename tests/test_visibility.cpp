// Visibility: no light through zero-thickness walls, and the shadow maps' error measured against
// the visibility oracle (the same VPLs with ray-traced visibility, irad/visibility_oracle.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "irad/compare.h"
#include "irad/scene.h"
#include "irad/session.h"
#include "irad/visibility_oracle.h"
#include "render_helpers.h"
#include "scene/scene_geometry.h"
#include "test_support.h"
#include "lights/light_sampler.h"
#include "scene/ray_scene.h"
#include "walk/quasi_random_walk.h"

namespace irad {
namespace {

// Room A of builtin:sealed-rooms: x < 0.9, or x < 1.1 beyond the jog at z = 0.4.
bool inDarkRoom(glm::vec3 p) { return p.x < 0.9f || (p.x < 1.1f && p.z > 0.4f); }

float brightestChannel(const Image& image) {
    float m = 0;
    for (size_t i = 0; i < image.rgba.size(); i += 4) m = std::max({m, image.rgba[i], image.rgba[i + 1], image.rgba[i + 2]});
    return m;
}

// The walk's hits stay on the side of a wall they were found on: a hit next to the divider's
// foot on the floor quad that runs beneath it into the other room is not carried through it
// (shrinking the whole triangle about its centroid did that: 19 of 12 788 VPLs at N = 4096).
TEST(Visibility, WalkLeavesNoVplInTheDarkRoom) {
    Scene scene = sealedRooms();
    SceneGeometry geometry(scene);
    auto rays = RayScene::build(geometry);
    ASSERT_TRUE(rays.ok()) << rays.message();
    LightSampler lights(geometry);
    for (SamplerKind sampler : {SamplerKind::Halton, SamplerKind::Random}) {
        WalkSettings w;
        w.paths = 4096;
        w.sampler = sampler;
        WalkResult walk = quasiRandomWalk(geometry, **rays, lights, w);
        ASSERT_GT(walk.vpls.size(), 4096u);
        size_t dark = 0;
        for (const Vpl& v : walk.vpls) dark += inDarkRoom(v.position);
        EXPECT_EQ(dark, 0u) << samplerName(sampler) << ": VPLs in the room no light reaches";
    }
}

struct SealedCase {
    VplPlacement placement;
    uint32_t shadowResolution, interleave, paths;
    bool normals = true;  // RenderSettings::shadowNormals
};

// Every pixel of the dark room is black: the receivers next to the zero-thickness divider, its
// T-junctions with the floor, the ceiling and the walls, the corner lines of the jog and the
// 1 mm slab, at every shadow resolution (the texel footprint sets how close to a wall a
// receiver may lie; no slack means no distance at which light gets through).
TEST(Visibility, SealedRoomsDarkRoomIsBlack) {
    const Scene scene = sealedRooms();
    const SealedCase cases[] = {
        {VplPlacement::Light, 32, 1, 256},  {VplPlacement::Light, 256, 1, 256}, {VplPlacement::Light, 512, 1, 256},
        {VplPlacement::View, 64, 1, 256},   {VplPlacement::Prune, 128, 1, 256}, {VplPlacement::Auto, 256, 1, 256},
        {VplPlacement::Light, 64, 4, 256},  {VplPlacement::Light, 128, 1, 1024},
        {VplPlacement::Light, 64, 1, 256, false}, {VplPlacement::View, 256, 1, 256, false},
    };
    for (const SealedCase& c : cases) {
        RenderSettings s;
        s.width = s.height = 32;
        s.camera = 0;
        s.paths = c.paths;
        s.placement = c.placement;
        s.shadowResolution = c.shadowResolution;
        s.interleave = c.interleave;
        s.shadowNormals = c.normals;
        Image image = test::renderOrFail(scene, s);
        ASSERT_FALSE(image.rgba.empty());
        EXPECT_LE(brightestChannel(image), 1e-6f)
            << placementName(c.placement) << ", shadow-res " << c.shadowResolution << ", interleave " << c.interleave
            << ", N = " << c.paths << (c.normals ? "" : ", depth-only maps") << ": light in the dark room";
    }
    // The same walls seen from the lit room are lit: the scene is not simply dark.
    RenderSettings lit;
    lit.width = lit.height = 40;
    lit.camera = 1;
    EXPECT_GT(test::meanRadiance(test::renderOrFail(scene, lit)), 0.05);
}

// Within the G-buffer's depth precision of a T-junction the camera's rasteriser can keep a
// fragment of the floor or wall running on beneath the divider into the lit room; shade.frag
// moves every receiver 1e-4 R toward the viewer, back onto the side the camera sees. The
// configuration where that showed (N = 4096, 64 texels, 40 x 40: 16 pixels up to 1.1e-3 before
// the move) is black. (At 32 x 32 one pixel keeps 1.8e-4: docs/visibility.md, known limits.)
TEST(Visibility, SealedRoomsDarkRoomIsBlackAtTheCamerasTJunctions) {
    RenderSettings s;
    s.width = s.height = 40;
    s.camera = 0;
    s.paths = 4096;
    s.shadowResolution = 64;
    Image image = test::renderOrFail(sealedRooms(), s);
    ASSERT_FALSE(image.rgba.empty());
    EXPECT_LE(brightestChannel(image), 1e-6f);
}

// The render and the oracle of its own VPLs.
struct RenderAndOracle {
    Image image, oracle;
};

RenderAndOracle renderWithOracle(const Scene& scene, const RenderSettings& settings) {
    RenderAndOracle out;
    auto session = test::sharedRenderer().beginSession(scene, settings);
    EXPECT_TRUE(session.ok()) << session.message();
    if (!session.ok()) return out;
    EXPECT_TRUE((*session)->renderPasses((*session)->passCount()).ok());
    auto image = (*session)->readback();
    EXPECT_TRUE(image.ok()) << image.message();
    auto oracle = renderVisibilityOracle(**session);
    EXPECT_TRUE(oracle.ok()) << oracle.message();
    EXPECT_EQ(test::sharedRenderer().validationErrors(), 0u);
    if (image.ok() && oracle.ok()) {
        out.image = std::move(*image);
        out.oracle = std::move(*oracle);
    }
    return out;
}

double visibilityError(const Scene& scene, RenderSettings s, uint32_t shadowResolution) {
    s.shadowResolution = shadowResolution;
    RenderAndOracle r = renderWithOracle(scene, s);
    if (r.image.rgba.empty() || r.oracle.rgba.empty()) return 1e9;
    auto m = compareVisibility(r.image, r.oracle);
    EXPECT_TRUE(m.ok()) << m.message();
    std::printf("%s, shadow-res %u: visibility relRMSE_lit %.4f, lit mean ratio %.4f\n", scene.source.c_str(),
                shadowResolution, m->relRmseLit, m->meanRatioLit[1]);
    return m.ok() ? m->relRmseLit : 1e9;
}

// Nothing occludes inside a closed sphere: the oracle and the render see the same estimator
// with the same VPLs, passes and jitters, so they agree to the rasteriser's rounding. Goes red
// when the oracle replays the passes differently (their VPLs, jitter, clamp or emission).
TEST(Visibility, OracleIsTheRenderWhereNothingOccludes) {
    RenderSettings s;
    s.width = s.height = 32;
    s.paths = 64;
    s.clamp = 0.3f;  // a clamp that acts (the sphere's radius is 1)
    const double e = visibilityError(pointLightSphere(0.5f, 3.14159265f), s, 256);
    EXPECT_LE(e, 2e-3);
}

// The shadow maps' error on the Cornell box shrinks with the texel: halved or better from 256
// to 1024 (what is left is the blend's error at occluder edges, a texel footprint wide), and
// within 0.015 at 1024.
TEST(Visibility, CornellShadowErrorShrinksWithTheTexel) {
    RenderSettings s;
    s.width = s.height = 48;
    s.paths = 64;
    const Scene scene = cornellBox();
    const double at256 = visibilityError(scene, s, 256);
    const double at1024 = visibilityError(scene, s, 1024);
    EXPECT_LE(at1024, 0.5 * at256);
    EXPECT_LE(at1024, 0.015);
}

// At the default resolution the shadow maps' error is within the budget of 0.03 relRMSE_lit, on
// the Cornell box and on the sealed rooms' lit side (the zero-thickness divider, its
// T-junctions and corner lines seen from the room the light is in). The oracle shares the
// render's VPLs, passes and jitters, so the comparison carries no estimator noise: the figure
// is the maps' bias alone, and the budget is the bound itself. 128 x 128 pixels resolve the
// band along the box's concave edges. Depth-only maps (RenderSettings::shadowNormals false),
// whose corner-line test shadows every receiver near a concave edge, measure 0.035 on the box
// here, over the budget; with the normals the band is gone and the error is about half
// (measured 0.019), so they must at least take a third of it away.
TEST(Visibility, ShadowErrorAtTheDefaultResolutionIsWithinBudget) {
    RenderSettings s;
    s.width = s.height = 128;
    s.paths = 64;
    const double withNormals = visibilityError(cornellBox(), s, RenderSettings{}.shadowResolution);
    EXPECT_LE(withNormals, 0.03);
    RenderSettings depthOnly = s;
    depthOnly.shadowNormals = false;
    EXPECT_LE(withNormals, (2.0 / 3.0) * visibilityError(cornellBox(), depthOnly, RenderSettings{}.shadowResolution));
    s.camera = 1;
    EXPECT_LE(visibilityError(sealedRooms(), s, RenderSettings{}.shadowResolution), 0.03);
}

}  // namespace
}  // namespace irad

namespace irad {
namespace {

// `irad render --oracle` writes the oracle beside the render and prints the shadow maps' error.
TEST(Visibility, RenderWritesTheOracleAndItsError) {
    const std::string out = test::outputPath("oracle_render.exr"), oracle = test::outputPath("oracle.exr");
    std::remove(oracle.c_str());
    test::CommandResult r = test::runIrad("render builtin:sealed-rooms --camera 1 --width 24 --height 24 --paths 32 -o " +
                                          out + " --oracle " + oracle);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_TRUE(test::fileExists(oracle));
    EXPECT_TRUE(test::contains(r.output, "visibility: relRMSE_lit ")) << r.output;
}

}  // namespace
}  // namespace irad
