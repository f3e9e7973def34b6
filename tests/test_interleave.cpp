// Interleaved sampling (RenderSettings::interleave, shade.frag and resolve.comp): each pixel of a
// T x T tile shades 1/T^2 of every pass's VPLs with weight T^2, and the resolve's filter gives it
// the other classes back from neighbours that show the same surface.
#include <gtest/gtest.h>

#include <cstdio>

#include "irad/compare.h"
#include "irad/renderer.h"
#include "irad/scene.h"
#include "render_helpers.h"

using namespace irad;
using test::meanRadiance;
using test::renderOrFail;

namespace {

RenderSettings cornell(uint32_t interleave) {
    RenderSettings s;
    s.width = s.height = 64;
    s.paths = 256;
    s.shadowResolution = 64;
    s.interleave = interleave;
    return s;
}

class InterleaveByTile : public ::testing::TestWithParam<uint32_t> {};

// Inside the closed furnace sphere every receiver sees the same radiance, so whichever classes
// the filter combines, each pixel's estimate is the full sum: the furnace's 1 % holds for every T.
TEST_P(InterleaveByTile, FurnaceKeepsItsEnergy) {
    RenderSettings s;
    s.width = s.height = 32;
    s.paths = 256;
    s.shadowResolution = 32;
    s.interleave = GetParam();
    Image image = renderOrFail(furnaceSphere(0.8f, 1.0f, 48), s);
    EXPECT_NEAR(meanRadiance(image), 5.0, 0.01 * 5.0);
}

// Each VPL lights 1/T^2 of the pixels with T^2 its weight, so the image mean stays the T = 1
// mean up to where the filter falls back at edges (a bias that shrinks with the edges' share of
// the pixels: at T = 3, +0.85 % at 64^2, +0.3 % at 128^2, +0.1 % at 512^2). Measured at 64^2,
// N = 256: lit mean ratios within 0.85 % for T = 2, 3, 4, relRMSE_lit 0.13 / 0.21 / 0.22 against
// the T = 1 image, whose own error against the converged reference is 0.29 at this size
// (`irad bench`, 64^2 row). Bounds: 1.5 % on the means; relRMSE_lit 0.2 (T = 2) and 0.3 (T = 3,
// 4). Without the filter the same renders measured 0.28 / 0.46 / 0.71 (so each bound catches
// it), and without the T^2 weight the mean is off by 1 - 1/T^2.
TEST_P(InterleaveByTile, CornellBoxKeepsTheImage) {
    Image plain = renderOrFail(cornellBox(), cornell(1));
    Image interleaved = renderOrFail(cornellBox(), cornell(GetParam()));
    auto m = compareImages(interleaved, plain);
    ASSERT_TRUE(m.ok()) << m.message();
    std::printf("T = %u: lit mean ratios %.4f %.4f %.4f, relRMSE_lit %.4f\n", GetParam(), m->meanRatioLit[0], m->meanRatioLit[1], m->meanRatioLit[2], m->relRmseLit);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m->meanRatioLit[c], 1.0, 0.015) << "channel " << c;
    EXPECT_LT(m->relRmseLit, GetParam() == 2 ? 0.2 : 0.3);
    // Coverage (alpha) is accumulated apart from the filtered light and stays exact.
    for (size_t i = 3; i < plain.rgba.size(); i += 4) ASSERT_NEAR(interleaved.rgba[i], plain.rgba[i], 1e-6) << i / 4;
}

INSTANTIATE_TEST_SUITE_P(Tiles, InterleaveByTile, ::testing::Values(2u, 3u, 4u),
                         [](const auto& info) { return "T" + std::to_string(info.param); });

TEST(Interleave, OneIsThePlainRenderBitForBit) {
    RenderSettings s = cornell(1);
    Image explicitOne = renderOrFail(cornellBox(), s);
    s = RenderSettings{};
    s.width = s.height = 64;
    s.paths = 256;
    s.shadowResolution = 64;
    Image byDefault = renderOrFail(cornellBox(), s);
    EXPECT_EQ(explicitOne.rgba, byDefault.rgba);
}

TEST(Interleave, TilesOutsideOneToFourAreAClearError) {
    for (uint32_t t : {0u, 5u}) {
        auto image = test::sharedRenderer().render(cornellBox(), cornell(t));
        ASSERT_FALSE(image.ok());
        EXPECT_NE(image.message().find("RenderSettings::interleave " + std::to_string(t) + " is outside 1..4"),
                  std::string::npos)
            << image.message();
    }
}

TEST(Interleave, TheLogSaysWhatWasBuilt) {
    RenderStats stats;
    renderOrFail(cornellBox(), cornell(2), &stats);
    bool found = false;
    for (const std::string& line : stats.log.lines) found |= line.find("interleaved sampling, 2x2 tiles") != std::string::npos;
    EXPECT_TRUE(found);
}

}  // namespace
