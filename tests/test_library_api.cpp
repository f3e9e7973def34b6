// The library API as a host engine meets it: reading a failed Result stops with its message
// instead of handing out garbage, failures carry an error code by kind, a scene built in code with default materials is lit (glTF's
// metallic default is the loader's business), errors name the setting that is wrong rather
// than a command-line flag, and a long reference reports its progress within rows.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "irad/compare.h"
#include "irad/dynamic.h"
#include "irad/reference.h"
#include "irad/renderer.h"
#include "irad/result.h"
#include "irad/scene.h"
#include "render_helpers.h"

namespace irad {
namespace {

Result<int> failedResult() { return Status::failure("boom: the reason"); }

TEST(ResultAccess, TheValueOfASuccessIsThere) {
    Result<std::string> r(std::string("image"));
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.value(), "image");
    EXPECT_EQ(*r, "image");
    EXPECT_EQ(r->size(), 5u);
}

TEST(ResultAccessDeathTest, ReadingAFailedResultStopsWithItsMessage) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    EXPECT_DEATH(
        {
            Result<int> r = failedResult();
            std::printf("%d\n", r.value());
        },
        "failed irad::Result was read; the failure was: boom: the reason");
    EXPECT_DEATH(
        {
            const Result<int> r = failedResult();
            std::printf("%d\n", *r);
        },
        "the failure was: boom");
    EXPECT_DEATH(
        {
            Result<std::string> r = Status::failure("no string");
            std::printf("%zu\n", r->size());
        },
        "the failure was: no string");
}

// A floor under a downward emitter, every material Material{} but the emitter's colour: the
// floor must show the light it receives.
Scene floorUnderALampInCode() {
    Scene scene;
    scene.source = "floor built in code";
    Material lamp;
    lamp.emissive = {4, 4, 4};
    scene.materials = {lamp};
    Primitive floor;  // material -1: Material{}
    floor.positions = {{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}};
    floor.indices = {0, 2, 1, 0, 3, 2};
    Primitive light;
    light.positions = {{-0.2f, 1, -0.2f}, {0.2f, 1, -0.2f}, {0.2f, 1, 0.2f}, {-0.2f, 1, 0.2f}};
    light.indices = {0, 1, 2, 0, 2, 3};
    light.material = 0;
    Mesh mesh;
    mesh.primitives = {floor, light};
    scene.meshes = {mesh};
    scene.instances = {Instance{}};
    Camera camera;  // at (0, 2.5, 2.5) looking at the origin
    const float c = 0.70710678f;
    camera.cameraToWorld.m = {1, 0, 0, 0, 0, c, -c, 0, 0, c, c, 0, 0, 2.5f, 2.5f, 1};
    camera.yfov = 0.9f;
    scene.cameras = {camera};
    return scene;
}

TEST(InCodeMaterials, TheDefaultMaterialIsDiffuse) {
    const Material m;
    EXPECT_EQ(m.metallic, 0.0f);
    EXPECT_EQ(m.roughness, 1.0f);
    RenderSettings s;
    s.width = s.height = 24;
    s.paths = 64;
    s.shadowResolution = 32;
    Image image = test::renderOrFail(floorUnderALampInCode(), s);
    ASSERT_FALSE(image.rgba.empty());
    // The floor: the covered pixels but the lamp's (Le = 4), lit by the lamp above them (about
    // rho/pi E = 0.2 under it, less toward the edges).
    double floor = 0;
    size_t floorPixels = 0;
    for (size_t i = 0; i < image.rgba.size(); i += 4)
        if (image.rgba[i + 3] > 0.99f && image.rgba[i] < 2.0f) {
            floor += image.rgba[i];
            ++floorPixels;
        }
    ASSERT_GT(floorPixels, 50u);
    EXPECT_GT(floor / double(floorPixels), 0.05) << "a floor of Material{} came out black";
}

// A host tells failures apart by their code: each kind it can meet carries its own, and a
// success carries none.
TEST(ErrorCodes, EachKindOfFailureCarriesItsCode) {
    EXPECT_EQ(Status().code(), ErrorCode::None);
    EXPECT_EQ(loadGltf("/nonexistent/scene.gltf").code(), ErrorCode::File);
    Scene dark = cornellBox();
    for (Material& m : dark.materials) m.emissive = {0, 0, 0};
    RenderSettings s;
    s.width = s.height = 8;
    s.paths = 4;
    s.shadowResolution = 16;
    auto unlit = test::sharedRenderer().render(dark, s);
    ASSERT_FALSE(unlit.ok());
    EXPECT_EQ(unlit.code(), ErrorCode::InvalidScene) << unlit.message();
    Image a(4, 4), b(8, 8);
    auto mismatch = compareImages(a, b);
    ASSERT_FALSE(mismatch.ok());
    EXPECT_EQ(mismatch.code(), ErrorCode::InvalidSettings) << mismatch.message();
    EXPECT_EQ(Status::failure("a host's own").code(), ErrorCode::Other);
    EXPECT_STREQ(errorCodeName(ErrorCode::File), "file");
}

// What RenderSettings check rejects, named as RenderSettings members, never as options.
TEST(SettingNames, RenderErrorsNameTheSetting) {
    struct Case {
        void (*set)(RenderSettings&);
        const char* named;
    } cases[] = {
        {[](RenderSettings& s) { s.interleave = 9; }, "RenderSettings::interleave 9 is outside 1..4"},
        {[](RenderSettings& s) { s.paths = 0; }, "RenderSettings::paths must be at least 1"},
        {[](RenderSettings& s) { s.shadowResolution = 2; }, "RenderSettings::shadowResolution 2 is outside 4.."},
        {[](RenderSettings& s) { s.clamp = 5; }, "RenderSettings::clamp 5 is outside 0..2"},
        {[](RenderSettings& s) { s.clamp = -1; }, "RenderSettings::clamp -1 is outside 0..2"},
        {[](RenderSettings& s) { s.vplsPerBatch = 0; }, "RenderSettings::vplsPerBatch must be at least 1"},
        {[](RenderSettings& s) { s.width = 0; }, "RenderSettings::width 0 is outside 1.."},
    };
    for (const Case& c : cases) {
        RenderSettings s;
        s.width = s.height = 8;
        s.paths = 4;
        s.shadowResolution = 16;
        c.set(s);
        auto image = test::sharedRenderer().render(cornellBox(), s);
        ASSERT_FALSE(image.ok()) << c.named;
        EXPECT_EQ(image.code(), ErrorCode::InvalidSettings) << image.message();
        EXPECT_NE(image.message().find(c.named), std::string::npos) << image.message();
        EXPECT_EQ(image.message().find("--"), std::string::npos) << image.message();
    }
}

TEST(SettingNames, DynamicAndCompensationErrorsNameTheSetting) {
    DynamicSettings d;
    d.pathsPerFrame = 0;
    auto dynamic = test::sharedRenderer().beginDynamic(cornellBox(), d);
    ASSERT_FALSE(dynamic.ok());
    EXPECT_NE(dynamic.message().find("DynamicSettings::pathsPerFrame"), std::string::npos) << dynamic.message();
    RenderSettings s;
    s.width = s.height = 8;
    s.clamp = 0.1f;
    CompensationSettings c;
    c.samplesPerPixel = 0;
    auto compensation = renderClampCompensation(cornellBox(), s, c);
    ASSERT_FALSE(compensation.ok());
    EXPECT_NE(compensation.message().find("CompensationSettings::samplesPerPixel"), std::string::npos)
        << compensation.message();
    s.clamp = 3;
    compensation = renderClampCompensation(cornellBox(), s, CompensationSettings{});
    ASSERT_FALSE(compensation.ok());
    EXPECT_NE(compensation.message().find("RenderSettings::clamp 3 is outside 0..2"), std::string::npos)
        << compensation.message();
}

TEST(SettingNames, TheLogNamesSettingsToo) {
    RenderSettings s;
    s.width = s.height = 16;
    s.paths = 16;
    s.shadowResolution = 16;
    s.maxBounces = 1;
    s.brdf = BrdfModel::Gltf;
    RenderStats stats;
    test::renderOrFail(cornellBox(), s, &stats);
    bool bounces = false;
    for (const std::string& line : stats.log.lines) {
        EXPECT_EQ(line.find(" --"), std::string::npos) << line;
        bounces |= line.find("walk: RenderSettings::maxBounces 1 leaves out") != std::string::npos;
    }
    EXPECT_TRUE(bounces);
}

// The clamp in the log is the one the shader applies.
TEST(SettingNames, TheLoggedClampIsTheOneInEffect) {
    RenderSettings s;
    s.width = s.height = 8;
    s.paths = 4;
    s.shadowResolution = 16;
    s.clamp = kMaxClamp;
    RenderStats stats;
    test::renderOrFail(cornellBox(), s, &stats);
    bool logged = false;
    for (const std::string& line : stats.log.lines) logged |= line.find("clamp G <= 1/(2 R)^2") != std::string::npos;
    EXPECT_TRUE(logged);
}

// A converged reference takes seconds a row: its progress must move within rows.
TEST(ReferenceProgress, IsReportedWithinARow) {
    ReferenceSettings s;
    s.width = 16;
    s.height = 1;
    s.samplesPerPixel = 4;
    s.threads = 1;
    std::vector<double> fractions;
    auto image = renderReference(cornellBox(), s, [&](double f) { fractions.push_back(f); });
    ASSERT_TRUE(image.ok()) << image.message();
    size_t before = 0;
    for (size_t i = 0; i < fractions.size(); ++i) {
        if (fractions[i] < 1.0) ++before;
        if (i > 0) {
            EXPECT_GE(fractions[i], fractions[i - 1]);
        }
    }
    EXPECT_GE(before, 15u) << "progress in a one-row image came only at its end";
    ASSERT_FALSE(fractions.empty());
    EXPECT_EQ(fractions.back(), 1.0);
}

}  // namespace
}  // namespace irad
