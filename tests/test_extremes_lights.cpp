// Lights at the extremes: emission 1e-6 and 1e6 (the image scales linearly), zero-area
// emitters and scenes without light (clear errors), a light shut in a closed box (a black
// image, by documented choice), lights behind the camera.
#include <gtest/gtest.h>

#include <cmath>

#include "extreme_scenes.h"
#include "irad/scene.h"
#include "render_helpers.h"

using namespace irad;
using namespace irad::test;

namespace {

RenderSettings small(uint32_t size, uint32_t paths, uint32_t shadowRes = 32) {
    RenderSettings s;
    s.width = s.height = size;
    s.paths = paths;
    s.shadowResolution = shadowRes;
    return s;
}

Scene cornellWithEmission(float factor) {
    Scene scene = cornellBox();
    Vec3& le = scene.materials[3].emissive;
    le = {le.x * factor, le.y * factor, le.z * factor};
    return scene;
}

// ---------------------------------------------------------------------------------------------
// Emission 1e-6 and 1e6 times the box's: light is linear, and the walk's choices do not depend
// on the emitted power's magnitude (one emitter; powers scale, the pick does not), so
// image / factor equals the image. Float32 keeps ~7 digits through every product and sum, and
// 1e6 * 17 W/m^2/sr is nowhere near float's range: relative difference <= 1e-5 (the issue's
// figure; measured below 1e-6). Pixels darker than 1e-3 of the mean are compared absolutely.
class ScaledEmission : public ::testing::TestWithParam<float> {};

TEST_P(ScaledEmission, ImageScalesLinearly) {
    const float factor = GetParam();
    RenderSettings s = small(32, 64);
    Image base = renderOrFail(cornellBox(), s);
    Image image = renderOrFail(cornellWithEmission(factor), s);
    ASSERT_EQ(image.rgba.size(), base.rgba.size());
    double mean = meanRadiance(base), worst = 0;
    for (size_t i = 0; i < base.rgba.size(); ++i) {
        if (i % 4 == 3) {
            EXPECT_EQ(image.rgba[i], base.rgba[i]);  // coverage does not scale
            continue;
        }
        double scaledBack = double(image.rgba[i]) / factor;
        double diff = std::abs(scaledBack - base.rgba[i]) / std::max<double>(base.rgba[i], 1e-3 * mean);
        worst = std::max(worst, diff);
    }
    EXPECT_LE(worst, 1e-5) << "factor " << factor;
    RecordProperty("worst_relative_difference", std::to_string(worst));
}

INSTANTIATE_TEST_SUITE_P(Factors, ScaledEmission, ::testing::Values(1e-6f, 1e6f),
                         [](const auto& info) { return info.param < 1 ? std::string("Dim") : std::string("Bright"); });

// ---------------------------------------------------------------------------------------------
// Clear errors.

TEST(LightErrors, ZeroAreaEmitterIsAClearError) {
    Scene scene = cornellBox();
    // Flatten the light quad to a line: all four vertices on one edge.
    Primitive& light = scene.meshes[0].primitives[3];
    for (Vec3& p : light.positions) p.z = light.positions[0].z;
    auto image = sharedRenderer().render(scene, small(8, 4, 16));
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.message(), "built-in Cornell box: every emissive surface has zero area");
}

TEST(LightErrors, ZeroScaleInstanceOfTheEmitterIsAClearError) {
    Scene scene = cornellBox();
    // Zero depth: the horizontal light collapses to a line (the back wall keeps its area).
    scene.instances[0].transform = toMat(glm::scale(glm::mat4(1), glm::vec3(1, 1, 0)));
    auto image = sharedRenderer().render(scene, small(8, 4, 16));
    ASSERT_FALSE(image.ok());
    EXPECT_NE(image.message().find("every emissive surface has zero area"), std::string::npos) << image.message();
}

TEST(LightErrors, SceneWithoutLightIsAClearError) {
    Scene scene = cornellBox();
    scene.materials[3].emissive = {0, 0, 0};
    auto image = sharedRenderer().render(scene, small(8, 4, 16));
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.message(), "built-in Cornell box: the scene has no light (no punctual light and no emissive "
                               "surface with non-zero area); an environment map (Scene::environment) can light it");
    // Lights of zero intensity are no light either.
    Light dark;
    dark.intensity = 0.0f;
    scene.lights.push_back(dark);
    auto again = sharedRenderer().render(scene, small(8, 4, 16));
    ASSERT_FALSE(again.ok());
    EXPECT_NE(again.message().find("the scene has no light"), std::string::npos) << again.message();
}

// ---------------------------------------------------------------------------------------------
// A point light inside a closed box (no opening) that floats in the Cornell box, whose own
// light is switched off. irad does not refuse such a scene (it cannot know the light is shut
// in without tracing it): the walk's paths all stay in the box, and the camera outside sees a
// black image. Inside, the walls receive ~900 W/m^2/sr; outside, a pixel may show at most
// 1e-3 (six orders below), and 99 % are exactly 0. What is allowed: where the box's edges
// meet, its inner faces tie in depth with the outer ones, and a jittered sample can see a
// sliver of the lit inside (measured <= 2.6e-4 on a handful of pixels). What is not: VPLs in
// the box's corners closer to the neighbouring wall than the shadow maps' near plane saw a
// hole in their maps and lit the room through the wall (measured up to 1.3 before the near
// plane was lowered to 1e-7 R). The box floats >= 8 cm clear of every surface, since
// receivers raised by the shadow test's normal offset (one texel footprint, ~1 cm at 32^2 per
// face) must not rise above the box's lid (5 mm above the short block its top showed
// 187 W/m^2/sr with the older, larger bias).
TEST(ShutInLight, ClosedBoxAroundTheLightGivesABlackImage) {
    Scene scene = cornellBox();
    scene.materials[3].emissive = {0, 0, 0};
    scene.materials.push_back(diffuseMaterial(0.7f, 0.0f, "crate"));
    Mesh crate;
    crate.name = "crate";
    crate.primitives.push_back(inwardCube());
    crate.primitives[0].material = int(scene.materials.size()) - 1;
    scene.meshes.push_back(crate);
    const glm::vec3 centre(0.13f, 0.3f, 0.42f);  // beside the tall block, away from the walls
    scene.instances.push_back({1, toMat(glm::translate(glm::mat4(1), centre) * glm::scale(glm::mat4(1), glm::vec3(0.05f))),
                               "crate"});
    Light light;
    light.intensity = 10.0f;
    light.position = toVec(centre);
    scene.lights.push_back(light);
    RenderStats stats;
    RenderSettings s = small(32, 256);
    s.vplsPerBatch = 1;  // more passes, more jitter positions: the harder case for the edges
    Image image = renderOrFail(scene, s, &stats);
    ASSERT_FALSE(image.rgba.empty());
    EXPECT_GT(stats.vplCount, 256u) << "the paths bounce inside the crate";
    size_t black = 0;
    for (size_t i = 0; i < image.rgba.size(); i += 4) {
        for (int c = 0; c < 3; ++c)
            EXPECT_LE(image.rgba[i + c], 1e-3f) << "pixel " << (i / 4) % image.width << "," << (i / 4) / image.width;
        black += image.rgba[i] == 0.0f && image.rgba[i + 1] == 0.0f && image.rgba[i + 2] == 0.0f;
    }
    EXPECT_GE(double(black), 0.99 * double(image.width * image.height));
}

// ---------------------------------------------------------------------------------------------
// Lights behind the camera.

// A point light behind the camera lights the floor it looks at: at the image centre the floor
// point lies straight below both, L = rho / pi * I * cos(theta) / d^2 (B = 1: the floor alone).
// The pixel averages L over its footprint (1/16 of the view at 16^2), where L varies by
// ~0.1 %; 1 %.
TEST(LightsBehindTheCamera, PointLightBehindTheCameraLightsTheView) {
    Scene scene = directionalFloor(1, 0.5f, 1.0f, 0.0f);
    scene.lights.clear();
    Light light;
    light.intensity = 2.0f;
    light.position = {0, 1.5f, 0};  // the camera is at y = 1, looking down
    scene.lights.push_back(light);
    RenderSettings s = small(16, 1, 32);
    s.maxBounces = 1;
    Image image = renderOrFail(scene, s);
    ASSERT_FALSE(image.rgba.empty());
    double centre = 0;
    for (uint32_t y : {7u, 8u})
        for (uint32_t x : {7u, 8u}) centre += image.pixel(x, y)[0] / 4.0;
    const double expected = 0.5 / 3.14159265358979 * 2.0 / (1.5 * 1.5);
    EXPECT_NEAR(centre / expected, 1.0, 0.01);
}

// An area light behind the camera, facing away from the scene (its front face points away):
// it emits nothing toward the scene and the camera does not see it: a black image.
TEST(LightsBehindTheCamera, EmitterFacingAwayGivesABlackImage) {
    Scene scene = directionalFloor(1, 0.5f, 1.0f, 0.0f);
    scene.lights.clear();
    scene.materials.push_back(diffuseMaterial(0.0f, 10.0f, "lamp"));
    Primitive lamp;
    // At y = 2, facing +y (away from the floor below and the camera at y = 1).
    addQuad(lamp, {-0.2f, 2, 0.2f}, {0.2f, 2, 0.2f}, {0.2f, 2, -0.2f}, {-0.2f, 2, -0.2f});
    lamp.material = 1;
    scene.meshes[0].primitives.push_back(lamp);
    RenderStats stats;
    Image image = renderOrFail(scene, small(16, 64, 16), &stats);
    ASSERT_FALSE(image.rgba.empty());
    EXPECT_EQ(stats.vplCount, 64u) << "paths leave upward and escape";
    for (size_t i = 0; i < image.rgba.size(); i += 4)
        for (int c = 0; c < 3; ++c) ASSERT_EQ(image.rgba[i + c], 0.0f);
}

// The Cornell box lit only by its area light turned upside down and hung behind the camera,
// facing the box: the room is lit, the emitter is out of view.
TEST(LightsBehindTheCamera, AreaLightBehindTheCameraLightsTheBox) {
    Scene scene = cornellBox();
    Primitive& light = scene.meshes[0].primitives[3];
    // Move the light to z = -1 m (the camera is at z = -0.8 m looking +z), facing +z.
    light.positions = {{0.213f, 0.2f, -1.0f}, {0.343f, 0.2f, -1.0f}, {0.343f, 0.33f, -1.0f}, {0.213f, 0.33f, -1.0f}};
    for (Vec3& n : light.normals) n = {0, 0, 1};
    light.indices = {0, 1, 2, 0, 2, 3};  // counter-clockwise seen from +z
    RenderStats stats;
    Image image = renderOrFail(scene, small(16, 64, 16), &stats);
    ASSERT_FALSE(image.rgba.empty());
    EXPECT_TRUE(allFinite(image));
    EXPECT_GT(meanRadiance(image), 0.0);
    float brightest = 0;
    for (size_t i = 0; i < image.rgba.size(); i += 4) brightest = std::max(brightest, image.rgba[i]);
    EXPECT_LT(brightest, 17.0f) << "the emitter must not be in view";
}

}  // namespace
