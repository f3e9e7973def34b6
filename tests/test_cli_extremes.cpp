// Settings at the extremes through the command line: 1 x 1 and very wide images,
// shadow maps of 16 and 4096 texels, and absurd values, which must be clear errors (one line
// "irad: ...", exit 2 for usage errors, 1 for failures), never crashes, hangs or partial files.
// (8192 x 8192 is in tests/extremes/large_renders.sh: ~1 GiB per RGBA32F target on lavapipe.)
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "irad/image.h"
#include "test_support.h"

using irad::test::CommandResult;
using irad::test::iradBinary;
using irad::test::outputPath;
using irad::test::runIrad;
using irad::test::fileExists;
using irad::test::lastLine;
using irad::test::runCommand;

namespace {

// Renders the built-in box with `args` and reads the image back.
irad::Image renderOk(const std::string& name, const std::string& args) {
    std::string exr = outputPath(name + ".exr");
    std::remove(exr.c_str());
    CommandResult r = runIrad("render " + args + " -o " + exr);
    EXPECT_EQ(r.exitCode, 0) << args << "\n" << r.output;
    auto image = irad::readExr(exr);
    EXPECT_TRUE(image.ok()) << image.message();
    return image.ok() ? *image : irad::Image();
}

bool finiteAndLit(const irad::Image& image) {
    double sum = 0;
    for (float v : image.rgba) {
        if (!std::isfinite(v) || v < 0) return false;
        sum += v;
    }
    return sum > 0;
}

// A failure: exit code `code`, a last line "irad: ..." holding every fragment, no output file.
void expectFailure(const std::string& args, std::initializer_list<const char*> fragments, int code) {
    std::string out = outputPath("cli_extreme_should_not_exist.exr");
    std::remove(out.c_str());
    CommandResult r = runIrad(args + " -o " + out);
    EXPECT_EQ(r.exitCode, code) << args << "\n" << r.output;
    std::string line = code == 2 ? r.output.substr(0, r.output.find('\n')) : lastLine(r.output);
    EXPECT_EQ(line.rfind("irad: ", 0), 0u) << args << "\n" << r.output;
    for (const char* f : fragments) EXPECT_NE(line.find(f), std::string::npos) << "'" << f << "' not in: " << line;
    EXPECT_FALSE(fileExists(out)) << args << " left " << out;
}

TEST(CliExtremes, OneByOnePixel) {
    irad::Image image = renderOk("cli_1x1", "--width 1 --height 1 --paths 16 --shadow-res 16");
    ASSERT_EQ(image.width, 1u);
    ASSERT_EQ(image.height, 1u);
    EXPECT_TRUE(finiteAndLit(image));
    EXPECT_NEAR(image.rgba[3], 1.0f, 1e-6f);  // the box fills the view's centre
}

TEST(CliExtremes, OnePixelWideAndOnePixelHigh) {
    irad::Image tall = renderOk("cli_1x64", "--width 1 --height 64 --paths 16 --shadow-res 16");
    EXPECT_EQ(tall.width, 1u);
    EXPECT_TRUE(finiteAndLit(tall));
    irad::Image wide = renderOk("cli_64x1", "--width 64 --height 1 --paths 16 --shadow-res 16");
    EXPECT_EQ(wide.height, 1u);
    EXPECT_TRUE(finiteAndLit(wide));
}

// 8192 pixels wide (and high) in one row (column): the 8192 along each axis, within the
// test budget (measured ~0.3 s each on lavapipe, 2 vCPUs); the full 8192 x 8192 image is in
// tests/extremes/large_renders.sh.
TEST(CliExtremes, VeryWideAndVeryTallImages) {
    irad::Image wide = renderOk("cli_8192x16", "--width 8192 --height 16 --paths 16 --shadow-res 16");
    EXPECT_EQ(wide.width, 8192u);
    EXPECT_EQ(wide.height, 16u);
    EXPECT_TRUE(finiteAndLit(wide));
    irad::Image tall = renderOk("cli_16x8192", "--width 16 --height 8192 --paths 16 --shadow-res 16");
    EXPECT_EQ(tall.width, 16u);
    EXPECT_EQ(tall.height, 8192u);
    EXPECT_TRUE(finiteAndLit(tall));
}

TEST(CliExtremes, ShadowResolution16And4096) {
    irad::Image coarse = renderOk("cli_shadow16", "--width 32 --height 32 --paths 16 --shadow-res 16");
    EXPECT_TRUE(finiteAndLit(coarse));
    // 4096^2 x 6 faces x 4 bytes = 384 MiB per map: one VPL per batch within 512 MiB of depth.
    irad::Image fine = renderOk("cli_shadow4096", "--width 32 --height 32 --paths 1 --max-bounces 1 --shadow-res 4096");
    EXPECT_TRUE(finiteAndLit(fine));
}

TEST(CliExtremes, OnePath) {
    EXPECT_TRUE(finiteAndLit(renderOk("cli_n1", "--width 16 --height 16 --paths 1 --shadow-res 16")));
}

TEST(CliExtremes, ZeroNegativeAndNonNumericValuesAreUsageErrors) {
    expectFailure("render --paths 0", {"--paths"}, 2);
    expectFailure("render --paths -1", {"--paths"}, 2);
    expectFailure("render --paths 1e3", {"--paths"}, 2);
    expectFailure("render --paths 99999999999999999999999", {"--paths"}, 2);
    expectFailure("render --height 0", {"--height"}, 2);
    expectFailure("render --height -1", {"--height"}, 2);
    expectFailure("render --width 1.5", {"--width"}, 2);
    expectFailure("render --width 100000", {"--width"}, 2);
    expectFailure("render --shadow-res 0", {"--shadow-res"}, 2);
    expectFailure("render --shadow-res 3", {"--shadow-res"}, 2);
    expectFailure("render --shadow-res -16", {"--shadow-res"}, 2);
    expectFailure("render --max-bounces -2", {"--max-bounces"}, 2);
    expectFailure("render --max-vpls 0", {"--max-vpls"}, 2);
    expectFailure("render --max-vpls -5", {"--max-vpls"}, 2);
    expectFailure("render --seed -1", {"--seed"}, 2);
    expectFailure("render --batch 0", {"--batch"}, 2);
    expectFailure("render --camera -1", {"--camera"}, 2);
    expectFailure("render --clamp nan", {"--clamp"}, 2);
    expectFailure("render --clamp inf", {"--clamp"}, 2);
    expectFailure("render --clamp 1e39", {"--clamp"}, 2);
    expectFailure("render --clamp 2.5", {"--clamp", "0..2"}, 2);
    expectFailure("render --clamp 1e20", {"--clamp", "0..2"}, 2);
    expectFailure("render --exposure inf", {"--exposure"}, 2);
    expectFailure("render --width", {"--width"}, 2);  // a value is missing
    expectFailure("reference --spp 0", {"--spp"}, 2);
    expectFailure("reference --spp -3", {"--spp"}, 2);
}

// Values in range for the parser that the scene or the device refuse: exit 1, one line.
TEST(CliExtremes, ValuesTheSceneOrDeviceRefuseAreClearErrors) {
    expectFailure("render --width 16 --height 16 --paths 4 --shadow-res 16 --camera 3", {"camera 3"}, 1);
}

// Large but sane: the VPL budget binds instead of the walk running away, and the largest clamp
// (G <= 1 / (2 R)^2, nearly everything clamped) is still a finite image.
TEST(CliExtremes, AbsurdButLegalValuesStillRender) {
    irad::Image budget = renderOk("cli_budget", "--width 16 --height 16 --paths 16 --max-vpls 1 --shadow-res 16");
    EXPECT_TRUE(finiteAndLit(budget));
    irad::Image bounces = renderOk("cli_bounces", "--width 16 --height 16 --paths 16 --max-bounces 100000 --shadow-res 16");
    EXPECT_TRUE(finiteAndLit(bounces));
    irad::Image clamped = renderOk("cli_clamp", "--width 16 --height 16 --paths 16 --clamp 2 --shadow-res 16");
    EXPECT_TRUE(finiteAndLit(clamped));  // the directly seen light remains
}

// 10^8 paths ask the walk for ~2 10^8 VPL slots (~12 GB): with a 4 GB address-space limit the
// allocation fails, and render() must turn that into exit 1 with a one-line message.
TEST(CliExtremes, PathCountBeyondMemoryIsAClearError) {
    std::string out = outputPath("cli_extreme_memory.exr");
    std::remove(out.c_str());
    CommandResult r = runCommand("ulimit -v 4000000; " + iradBinary() +
                                 " render --width 16 --height 16 --paths 100000000 --shadow-res 16 -o " + out);
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_EQ(lastLine(r.output).rfind("irad: ", 0), 0u) << r.output;
    EXPECT_NE(lastLine(r.output).find("memory"), std::string::npos) << r.output;
    EXPECT_FALSE(fileExists(out));
}

}  // namespace
