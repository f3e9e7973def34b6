// Environment maps on the CPU: the equirectangular mapping pinned axis by axis
// (docs/conventions.md, "Environment maps"), the loader's errors, and the importance sampling
// that the walk and the path tracer share.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <stb/stb_image_write.h>

#include "environment/env_mapping.h"
#include "environment/environment_light.h"
#include "irad/environment.h"
#include "irad/image.h"
#include "sampling/point_set.h"
#include "test_support.h"

using namespace irad;
using irad::test::outputPath;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A w x h map, every texel `value`.
EnvironmentMap constantMap(uint32_t w, uint32_t h, glm::vec3 value) {
    EnvironmentMap m;
    m.width = w;
    m.height = h;
    for (uint32_t i = 0; i < w * h; ++i) m.rgb.insert(m.rgb.end(), {value.x, value.y, value.z});
    return m;
}

void setTexel(EnvironmentMap& m, uint32_t x, uint32_t y, glm::vec3 v) {
    float* t = &m.rgb[(size_t(y) * m.width + x) * 3];
    t[0] = v.x;
    t[1] = v.y;
    t[2] = v.z;
}

Image imageOf(const EnvironmentMap& m) {
    Image image(m.width, m.height);
    for (size_t i = 0; i < size_t(m.width) * m.height; ++i) {
        for (int c = 0; c < 3; ++c) image.rgba[4 * i + c] = m.rgb[3 * i + c];
        image.rgba[4 * i + 3] = 1;
    }
    return image;
}

std::string writeMap(const EnvironmentMap& m, const std::string& name) {
    std::string path = outputPath(name);
    EXPECT_TRUE(writeExr(imageOf(m), path).ok());
    return path;
}

}  // namespace

// Each axis of the world lands where the convention puts it: -Z at the map's centre, +X three
// quarters across, -X a quarter across, +Z on the left/right seam, +Y on the top row, -Y on the
// bottom row.
TEST(EnvironmentMapping, PinsEachAxis) {
    auto uv = [](float x, float y, float z) { return directionToUv(glm::vec3(x, y, z)); };
    EXPECT_NEAR(uv(0, 0, -1).x, 0.5f, 1e-6f);
    EXPECT_NEAR(uv(0, 0, -1).y, 0.5f, 1e-6f);
    EXPECT_NEAR(uv(1, 0, 0).x, 0.75f, 1e-6f);
    EXPECT_NEAR(uv(1, 0, 0).y, 0.5f, 1e-6f);
    EXPECT_NEAR(uv(-1, 0, 0).x, 0.25f, 1e-6f);
    EXPECT_NEAR(std::fmod(uv(0, 0, 1).x, 1.0f), 0.0f, 1e-6f);
    EXPECT_NEAR(uv(0, 1, 0).y, 0.0f, 1e-6f);
    EXPECT_NEAR(uv(0, -1, 0).y, 1.0f, 1e-6f);
}

TEST(EnvironmentMapping, UvToDirectionInvertsDirectionToUv) {
    for (int i = 1; i < 200; ++i) {
        glm::vec2 uv(float(RadicalInverse(0, i)), 0.02f + 0.96f * float(RadicalInverse(1, i)));
        glm::vec2 back = directionToUv(uvToDirection(uv));
        EXPECT_NEAR(back.x, uv.x, 1e-5f) << i;
        EXPECT_NEAR(back.y, uv.y, 1e-5f) << i;
    }
}

// Texel (0, 0) is the top-left one: a map with one texel marked in each corner region shows the
// mark where its direction points, u to the right and v downward.
TEST(EnvironmentMapping, TexelZeroIsTopLeftAndULooksRight) {
    EnvironmentMap m = constantMap(8, 4, glm::vec3(0));
    setTexel(m, 0, 0, glm::vec3(1, 0, 0));   // top-left: up, toward u = 1/16 (near +Z, turning to -X)
    setTexel(m, 6, 3, glm::vec3(0, 1, 0));   // bottom row, three quarters across: down and +X
    glm::vec3 topLeft = uvToDirection(glm::vec2(0.5f / 8, 0.5f / 4));
    EXPECT_GT(topLeft.y, 0.5f);
    EXPECT_NEAR(bilinearRadiance(m, directionToUv(topLeft)).x, 1.0f, 1e-5f);
    glm::vec3 lowerRight = uvToDirection(glm::vec2(6.5f / 8, 3.5f / 4));
    EXPECT_LT(lowerRight.y, -0.5f);
    EXPECT_GT(lowerRight.x, 0.0f);
    EXPECT_NEAR(bilinearRadiance(m, directionToUv(lowerRight)).y, 1.0f, 1e-5f);
}

TEST(EnvironmentMapping, BilinearWrapsInUAndScalesByStrength) {
    EnvironmentMap m = constantMap(4, 2, glm::vec3(0));
    setTexel(m, 0, 0, glm::vec3(2, 2, 2));
    setTexel(m, 0, 1, glm::vec3(2, 2, 2));
    m.strength = 3;
    // The seam u = 0 lies halfway between texel 3's centre and texel 0's: half of texel 0.
    EXPECT_NEAR(bilinearRadiance(m, glm::vec2(0.0f, 0.5f)).x, 3.0f, 1e-5f);
    EXPECT_NEAR(bilinearRadiance(m, glm::vec2(1.0f, 0.5f)).x, 3.0f, 1e-5f);
    EXPECT_NEAR(bilinearRadiance(m, glm::vec2(0.125f, 0.5f)).x, 6.0f, 1e-5f);
}

TEST(EnvironmentLoad, ReadsAnExrAndWarnsWhenItIsNot2To1) {
    auto ok = loadEnvironmentMap(writeMap(constantMap(8, 4, glm::vec3(1, 2, 3)), "env_8x4.exr"));
    ASSERT_TRUE(ok.ok()) << ok.message();
    EXPECT_TRUE(ok->warnings.empty());
    EXPECT_EQ(ok->map.width, 8u);
    EXPECT_FLOAT_EQ(ok->map.rgb[2], 3.0f);
    auto square = loadEnvironmentMap(writeMap(constantMap(4, 4, glm::vec3(1)), "env_4x4.exr"));
    ASSERT_TRUE(square.ok()) << square.message();
    ASSERT_EQ(square->warnings.size(), 1u);
    EXPECT_NE(square->warnings[0].find("env_4x4.exr"), std::string::npos);
    EXPECT_NE(square->warnings[0].find("not 2:1"), std::string::npos);
}

// A whole Radiance file reads as the map it holds (RGBE keeps about 1 % precision).
TEST(EnvironmentLoad, ReadsAWholeRadianceHdrFile) {
    EnvironmentMap m = constantMap(64, 32, glm::vec3(0.25f, 1.0f, 4.0f));
    setTexel(m, 5, 7, glm::vec3(100, 50, 25));
    const std::string path = outputPath("env_whole.hdr");
    ASSERT_NE(stbi_write_hdr(path.c_str(), 64, 32, 3, m.rgb.data()), 0);
    auto r = loadEnvironmentMap(path);
    ASSERT_TRUE(r.ok()) << r.message();
    ASSERT_EQ(r->map.rgb.size(), m.rgb.size());
    for (size_t i = 0; i < m.rgb.size(); ++i) ASSERT_NEAR(r->map.rgb[i], m.rgb[i], 0.01 * m.rgb[i]) << i;
}

TEST(EnvironmentLoad, EachBadMapIsOneLineNamingTheFile) {
    EnvironmentMap nan = constantMap(8, 4, glm::vec3(1));
    setTexel(nan, 3, 2, glm::vec3(NAN, 0, 0));
    EnvironmentMap inf = constantMap(8, 4, glm::vec3(1));
    setTexel(inf, 1, 1, glm::vec3(0, INFINITY, 0));
    EnvironmentMap negative = constantMap(8, 4, glm::vec3(1));
    setTexel(negative, 0, 0, glm::vec3(-1, 0, 0));
    const std::string truncated = outputPath("env_truncated.exr");
    {
        std::string whole = writeMap(constantMap(64, 32, glm::vec3(0.5f)), "env_whole.exr");
        std::ifstream in(whole, std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        std::ofstream(truncated, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size() / 2));
    }
    const std::string hdrTruncated = outputPath("env_truncated.hdr");
    std::ofstream(hdrTruncated, std::ios::binary) << "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 8\n\x80\x80\x80";
    struct Case {
        std::string path, what;
    } cases[] = {
        {outputPath("env_missing.exr"), "no such file"},
        {truncated, ""},
        {hdrTruncated, "truncated"},
        {writeMap(nan, "env_nan.exr"), "texel (3, 2) is not finite"},
        {writeMap(inf, "env_inf.exr"), "texel (1, 1) is not finite"},
        {writeMap(negative, "env_negative.exr"), "texel (0, 0) is negative"},
        {writeMap(constantMap(8, 4, glm::vec3(0)), "env_black.exr"), "texel sum is zero"},
    };
    for (const Case& c : cases) {
        auto r = loadEnvironmentMap(c.path);
        ASSERT_FALSE(r.ok()) << c.path;
        EXPECT_EQ(r.message().rfind(c.path + ": ", 0), 0u) << r.message();
        EXPECT_NE(r.message().find(c.what), std::string::npos) << r.message();
        EXPECT_EQ(r.message().find('\n'), std::string::npos) << r.message();
    }
}

TEST(EnvironmentLight, UniformMapBuildsNoTableAndSamplesTheSphereUniformly) {
    EnvironmentMap m = constantMap(16, 8, glm::vec3(2));
    EnvironmentLight light(m);
    EXPECT_TRUE(light.uniform());
    EXPECT_NEAR(light.radianceIntegral(), 4.0 * kPi * 2.0, 1e-9);
    EXPECT_NEAR(light.pdf(glm::vec3(0, 1, 0)), 1.0 / (4.0 * kPi), 1e-7);
    // Uniform on the sphere: the mean of y is 0 and of y^2 is 1/3.
    double y1 = 0, y2 = 0;
    const int n = 4096;
    for (int i = 0; i < n; ++i) {
        EnvironmentSample s = light.sample(RadicalInverse(0, i), RadicalInverse(1, i));
        y1 += s.direction.y;
        y2 += s.direction.y * s.direction.y;
        ASSERT_NEAR(glm::length(s.direction), 1.0f, 1e-5f);
    }
    EXPECT_NEAR(y1 / n, 0.0, 2e-3);
    EXPECT_NEAR(y2 / n, 1.0 / 3.0, 2e-3);
}

// The importance sampling of a map with a hot spot: the density it reports is the density it
// samples with (the Monte Carlo estimate of the integral of L matches the integral the table
// was built from), sample() and pdf() agree, and the hot spot gets the share of the samples
// that its part of the power asks for.
TEST(EnvironmentLight, PeakedMapIsSampledByItsPower) {
    EnvironmentMap m = constantMap(64, 32, glm::vec3(0.1f));
    for (uint32_t y = 6; y < 8; ++y)
        for (uint32_t x = 40; x < 42; ++x) setTexel(m, x, y, glm::vec3(1000, 900, 800));
    EnvironmentLight light(m);
    EXPECT_FALSE(light.uniform());
    double estimate = 0, inSun = 0;
    const int n = 1 << 16;
    for (int i = 0; i < n; ++i) {
        EnvironmentSample s = light.sample(RadicalInverse(0, i), RadicalInverse(1, i));
        ASSERT_GT(s.pdf, 0.0f);
        EXPECT_NEAR(light.pdf(s.direction) / s.pdf, 1.0, 1e-3) << i;
        estimate += (double(s.radiance.x) + s.radiance.y + s.radiance.z) / 3.0 / s.pdf;
        glm::vec2 uv = directionToUv(s.direction);
        if (uv.x > 39.0f / 64 && uv.x < 43.0f / 64 && uv.y > 5.0f / 32 && uv.y < 9.0f / 32) inSun += 1;
    }
    // The table's integral uses each texel's bilinear mean; the estimate, the bilinear map itself:
    // equal up to the QMC error of 2^16 points.
    EXPECT_NEAR(estimate / n / light.radianceIntegral(), 1.0, 0.01);
    // The sun (4 texels near theta = 0.2 pi) holds about 94 % of the power, spread by the
    // bilinear footprint over the 4 x 4 texels counted here.
    EXPECT_GT(inSun / n, 0.9);
}

TEST(EnvironmentCheck, StrengthMustBeFiniteAndNonNegative) {
    EnvironmentMap m = constantMap(8, 4, glm::vec3(1));
    m.source = "sky.exr";
    m.strength = -1;
    EXPECT_NE(checkEnvironmentMap(m).message().find("sky.exr: strength"), std::string::npos);
    m.strength = 0;
    EXPECT_NE(checkEnvironmentMap(m).message().find("emits nothing"), std::string::npos);
    m.strength = 2;
    EXPECT_TRUE(checkEnvironmentMap(m).ok());
}
