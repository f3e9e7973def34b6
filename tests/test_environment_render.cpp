// Environment lighting end to end (walk, shadow maps, shading, background), against closed forms
// and against the path tracer, with the validation layer on (render_helpers.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "environment_scenes.h"
#include "irad/compare.h"
#include "irad/reference.h"
#include "render_helpers.h"

using namespace irad;
using irad::test::renderOrFail;

namespace {

constexpr double kPi = 3.14159265358979323846;

RenderSettings skySettings(uint32_t size, uint32_t paths) {
    RenderSettings s;
    s.width = s.height = size;
    s.paths = paths;
    s.shadowResolution = 128;
    return s;
}

Image referenceOrFail(const Scene& scene, uint32_t size, uint32_t spp) {
    ReferenceSettings s;
    s.width = s.height = size;
    s.samplesPerPixel = spp;
    s.seed = 3;
    auto image = renderReference(scene, s);
    EXPECT_TRUE(image.ok()) << image.message();
    return image.ok() ? *image : Image();
}

double mean3(const float* p) { return (double(p[0]) + p[1] + p[2]) / 3.0; }

}  // namespace

// A convex object receives the whole sky above each of its points and nothing from itself, so
// under a uniform sky L a diffuse surface of albedo rho has radiance rho L everywhere (the
// irradiance is pi L). A pixel that the object covers only partly mixes it with the sky the
// camera sees: alpha rho L + (1 - alpha) L.
//
// The tolerance: each pixel is the estimate (1/N) sum_i 4 rho L cos+(n, omega_i) V of the
// uniform directions omega_i (p = 1/4pi). For independent directions its relative variance is
// (E[(4 cos+)^2] - 1) / N = (8/3 - 1) / N = 5 / (3 N): 4 standard deviations at N = 2048 are
// 11.4 %. Halton's directions integrate the smooth cosine lobe much better than that; the
// bound kept is 4 sigma of Monte Carlo, which a wrong density (a factor of 2 anywhere) or a
// missing 1/N still exceeds. The mean over the covered pixels is held to 1 %: averaging the
// pixels averages the normals, over which the error of the shared directions cancels.
TEST(EnvironmentClosedForm, ConvexDiffuseObjectUnderUniformSkyHasRadianceRhoL) {
    const float rho = 0.6f, sky = 1.5f;
    Scene scene = test::sphereSeenFromOutside(rho);
    scene.environment = test::uniformSky(sky);
    const uint32_t paths = 2048;
    Image image = renderOrFail(scene, skySettings(32, paths));
    const double sigma = std::sqrt(5.0 / (3.0 * paths));
    double coveredSum = 0, coveredCount = 0, worst = 0;
    size_t background = 0;
    for (uint32_t y = 0; y < image.height; ++y)
        for (uint32_t x = 0; x < image.width; ++x) {
            const float* p = image.pixel(x, y);
            const double alpha = p[3];
            const double expected = alpha * rho * sky + (1 - alpha) * sky;
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(p[c], expected, 4 * sigma * expected) << x << " " << y;
            worst = std::max(worst, std::abs(mean3(p) / expected - 1));
            if (alpha > 0.9999) {  // 1 as a sum of 1/passes
                coveredSum += mean3(p);
                coveredCount += 1;
            }
            if (alpha == 0) {
                ++background;
                for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(p[c], sky) << "the camera sees the sky at " << x << " " << y;
            }
        }
    ASSERT_GT(coveredCount, 100);
    ASSERT_GT(background, 100u);
    EXPECT_NEAR(coveredSum / coveredCount / (rho * sky), 1.0, 0.01);
    std::printf("convex sphere: covered mean / (rho L) = %.4f, worst pixel %.4f (4 sigma %.4f)\n",
                coveredSum / coveredCount / (rho * sky), worst, 4 * sigma);
}

// The path tracer obeys the same closed form, through both of its strategies (environment and
// BSDF sampling with MIS): the mean over covered pixels of 64 spp at 24^2 (~25 000 samples) is
// within 1 %, about 6 standard deviations of the per-sample relative spread (< 1).
TEST(EnvironmentClosedForm, ReferenceGivesRhoLOnAConvexObjectToo) {
    const float rho = 0.6f, sky = 1.5f;
    Scene scene = test::sphereSeenFromOutside(rho);
    scene.environment = test::uniformSky(sky);
    Image image = referenceOrFail(scene, 24, 64);
    double sum = 0, count = 0;
    for (uint32_t y = 0; y < image.height; ++y)
        for (uint32_t x = 0; x < image.width; ++x) {
            const float* p = image.pixel(x, y);
            if (p[3] > 0.9999) {
                sum += mean3(p);
                count += 1;
            }
            if (p[3] == 0)
                for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(p[c], sky) << x << " " << y;
        }
    ASSERT_GT(count, 50);
    EXPECT_NEAR(sum / count / (rho * sky), 1.0, 0.01);
}

// None of the sky gets into a closed sphere. Lit by a sky with a sun and nothing inside, the
// inside is black: every level of the walk and every directional VPL leaves it alone. The bound
// 1e-5 is ~1e-6 of the inside's radiance had the sun's irradiance (~8) got in, and far above the
// float rounding of the shadow tests' grazing texels (~2e-7 measured).
TEST(EnvironmentClosedForm, NoneOfTheSkyGetsIntoAClosedSphere) {
    Scene scene = furnaceSphere(0.8f, 0.0f, 24);
    scene.environment = test::peakedSky();
    RenderSettings s = skySettings(24, 1024);
    s.shadowResolution = 32;
    Image image = renderOrFail(scene, s);
    float brightest = 0;
    for (size_t i = 0; i < image.rgba.size(); i += 4)
        brightest = std::max({brightest, image.rgba[i], image.rgba[i + 1], image.rgba[i + 2]});
    EXPECT_LT(brightest, 1e-5f);
}

// With its emitting inside, the closed furnace keeps Le / (1 - rho) = 5 under the sky. The sky
// takes its share of the paths by power (under a uniform sky L = Le the same flux as the
// inside: pi R^2 4 pi L against pi 4 pi R^2 Le), so 2048 paths leave the inside the 1024 of a
// furnace render whose Halton estimate is within 0.2 % of 5; the split of each level's
// prefix of paths between the two emitters adds at most one path per level in 2 (N_j odd),
// 0.8 / N per level over ~34 levels: 1.3 % at N = 2048 in the worst case, 0.7 % when half the
// levels have odd N_j. The tolerance is 1.5 %.
TEST(EnvironmentClosedForm, ClosedFurnaceKeepsItsRadianceUnderASky) {
    Scene scene = furnaceSphere(0.8f, 1.0f, 24);  // any closed shape: 24 segments draw faster
    scene.environment = test::uniformSky(1.0f);
    RenderSettings s = skySettings(24, 2048);
    s.shadowResolution = 32;
    Image image = renderOrFail(scene, s);
    const double mean = test::meanRadiance(image);
    EXPECT_NEAR(mean, 5.0, 0.015 * 5.0);
    std::printf("furnace under a sky: mean %.4f (5 expected)\n", mean);
}

// irad against its own path tracer on the open-top Cornell box: the lit means agree within 3 %.
// What separates them is irad's noise at N paths (the mean over ~1500 lit pixels of a
// 2048-path render is within about 1 %: the default Cornell render's lit mean ratio at N = 256
// is within 4 %, and its error falls like 1/sqrt(N)), the reference's own (512 spp over the
// same pixels: ~0.2 %) and the clamp's loss (0.7 % of the lit energy at the default clamp in
// the closed box), together well inside 3 %.
class EnvironmentAgainstReference : public ::testing::TestWithParam<bool> {};

TEST_P(EnvironmentAgainstReference, LitMeansWithinThreePercent) {
    const bool peaked = GetParam();
    Scene scene = test::openTopCornellBox();
    scene.environment = peaked ? test::peakedSky() : test::uniformSky(1.0f);
    const uint32_t size = 40;
    Image image = renderOrFail(scene, skySettings(size, 2048));
    Image reference = referenceOrFail(scene, size, 512);
    auto m = compareImages(image, reference);
    ASSERT_TRUE(m.ok()) << m.message();
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m->meanRatioLit[c], 1.0, 0.03) << "channel " << c;
    std::printf("%s sky: relRMSE_lit %.4f, lit mean ratio %.4f %.4f %.4f\n", peaked ? "peaked" : "uniform",
                m->relRmseLit, m->meanRatioLit[0], m->meanRatioLit[1], m->meanRatioLit[2]);
}

INSTANTIATE_TEST_SUITE_P(Skies, EnvironmentAgainstReference, ::testing::Values(false, true),
                         [](const auto& info) { return std::string(info.param ? "PeakedSky" : "UniformSky"); });

// Turning the map by 90 degrees about +Y lights the scene as turning the scene (camera
// included) by -90 degrees under the original map does: the two images show the same thing and
// differ by the estimator's noise only (the walk's directions are drawn from different tables).
// The bound on that noise is measured, not guessed: two renders of one set-up with differently
// scrambled points differ by it, and the turned pair may differ by at most 1.5 times as much. A
// map turned the wrong way moves the sun to the other side of the box, far beyond it.
TEST(EnvironmentRotation, TurningTheMapEqualsTurningTheSceneBack) {
    const float quarter = float(kPi / 2);
    Scene turnedMap = test::openTopCornellBox();
    turnedMap.environment = test::turnedQuarterAboutY(test::peakedSky());
    Scene turnedScene = test::turnedAboutY(test::openTopCornellBox(), -quarter);
    turnedScene.environment = test::peakedSky();
    RenderSettings s = skySettings(32, 1024);
    s.sampler = SamplerKind::Scrambled;
    s.seed = 1;
    Image a = renderOrFail(turnedMap, s);
    Image b = renderOrFail(turnedScene, s);
    s.seed = 2;
    Image a2 = renderOrFail(turnedMap, s);
    auto pair = compareImages(a, b), noise = compareImages(a, a2);
    ASSERT_TRUE(pair.ok() && noise.ok());
    EXPECT_LT(pair->relRmseLit, 1.5 * noise->relRmseLit);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(pair->meanRatioLit[c], 1.0, 0.03);
    // The map turned the other way is told apart.
    Scene wrongWay = test::turnedAboutY(test::openTopCornellBox(), quarter);
    wrongWay.environment = test::peakedSky();
    s.seed = 1;
    auto wrong = compareImages(renderOrFail(wrongWay, s), a);
    ASSERT_TRUE(wrong.ok());
    EXPECT_GT(wrong->relRmseLit, 3 * noise->relRmseLit);
    std::printf("rotation: turned pair relRMSE_lit %.4f, seed-to-seed %.4f, wrong way %.4f\n", pair->relRmseLit,
                noise->relRmseLit, wrong->relRmseLit);
}

// Where no geometry is hit the camera sees the map, in irad and in the reference alike, with
// alpha 0: a sky that varies over the image, seen past the sphere from below.
TEST(EnvironmentBackground, RendererAndReferenceShowTheSameSky) {
    Scene scene = test::sphereSeenFromOutside(0.5f);
    scene.environment = test::smoothSky();
    scene.cameras[0].cameraToWorld = test::toMat4(glm::rotate(glm::mat4(1.0f), 0.9f, glm::vec3(1, 0, 0)) *
                                                  glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 4)));
    Image image = renderOrFail(scene, skySettings(24, 64));
    Image reference = referenceOrFail(scene, 24, 256);
    size_t compared = 0;
    for (uint32_t y = 0; y < image.height; ++y)
        for (uint32_t x = 0; x < image.width; ++x) {
            const float *p = image.pixel(x, y), *r = reference.pixel(x, y);
            if (p[3] != 0 || r[3] != 0) continue;
            ++compared;
            // Both average the sky over the pixel (irad over its passes' jitters, the reference
            // over 256 random positions), so they differ by less than the sky changes across one
            // pixel: the smooth sky's slopes are at most pi per unit of u and of v; a pixel spans
            // 45 deg / 24 = 1.9 deg, du <= 1.9 deg / (360 deg sin theta) = 0.019 with sin theta
            // >= 0.28 (the view reaches 74 deg above the horizon) and dv = 1.9 / 180 = 0.0104:
            // pi (du + dv) = 0.09.
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(p[c], r[c], 0.09) << x << " " << y;
        }
    EXPECT_GT(compared, 100u);
}

