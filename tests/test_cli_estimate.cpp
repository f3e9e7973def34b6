// irad render's error estimate and progressive mode on the command line: every render ends with
// `estimate: relRMSE_lit E`, stored in the EXR header too; --paths renders exactly what the
// library renders; without --paths the render stops at the target error or the time budget and
// says which.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "irad/image.h"
#include "irad/renderer.h"
#include "irad/scene.h"
#include "render_helpers.h"
#include "test_support.h"

using irad::test::CommandResult;
using irad::test::contains;
using irad::test::fileExists;
using irad::test::lastLine;
using irad::test::outputPath;
using irad::test::runIrad;

namespace {

// The value of the render's last line, "estimate: relRMSE_lit E"; -1 when it is not that line.
double printedEstimate(const std::string& output) {
    const std::string line = lastLine(output), prefix = "estimate: relRMSE_lit ";
    if (line.rfind(prefix, 0) != 0) return -1;
    return std::strtod(line.c_str() + prefix.size(), nullptr);
}

constexpr const char* kSmall = "--width 24 --height 24 --shadow-res 16";

TEST(CliEstimate, FixedRenderIsTheLibrarysImageAndEndsWithItsEstimate) {
    const std::string exr = outputPath("estimate_fixed.exr"), err = outputPath("estimate_fixed_error.png");
    std::remove(err.c_str());
    CommandResult r = runIrad(std::string("render ") + kSmall + " --paths 32 -o " + exr + " --error-image " + err);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const double e = printedEstimate(r.output);
    EXPECT_GT(e, 0) << r.output;
    EXPECT_TRUE(contains(r.output, "estimate: from 8 scrambled replicates of 4 paths")) << r.output;
    EXPECT_TRUE(fileExists(err));
    auto numbers = irad::readExrNumbers(exr);
    ASSERT_TRUE(numbers.ok()) << numbers.message();
    ASSERT_EQ(numbers->count("irad_estimate.relRMSE_lit"), 1u);
    EXPECT_NEAR(numbers->at("irad_estimate.relRMSE_lit"), e, 1e-5 * e);
    EXPECT_EQ(numbers->at("irad_estimate.replicates"), 8.0);
    // --paths N is the fixed-N render of old: the library's image bit for bit.
    irad::RenderSettings s;
    s.width = s.height = 24;
    s.shadowResolution = 16;
    s.paths = 32;
    irad::Image library = irad::test::renderOrFail(irad::cornellBox(), s);
    auto written = irad::readExr(exr);
    ASSERT_TRUE(written.ok()) << written.message();
    EXPECT_EQ(written->rgba, library.rgba);
}

TEST(CliEstimate, ProgressiveStopsAtTheTargetError) {
    const std::string exr = outputPath("estimate_target.exr");
    CommandResult r = runIrad(std::string("render ") + kSmall + " --replicate-paths 8 --target-error 10 -o " + exr);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    // A target any estimate meets: the render stops at the fewest replicates it allows.
    EXPECT_TRUE(contains(r.output, "progressive: reached the target error (--target-error 10")) << r.output;
    EXPECT_TRUE(contains(r.output, "after 8 replicates of 8 paths (64 paths")) << r.output;
    const double e = printedEstimate(r.output);
    EXPECT_GT(e, 0);
    EXPECT_LE(e, 10);
    auto numbers = irad::readExrNumbers(exr);
    ASSERT_TRUE(numbers.ok());
    EXPECT_NEAR(numbers->at("irad_estimate.relRMSE_lit"), e, 1e-5 * e);
}

TEST(CliEstimate, ProgressiveStopsAtTheTimeBudgetAndShowsTheRunningEstimate) {
    const std::string exr = outputPath("estimate_time.exr");
    CommandResult r = runIrad(std::string("render ") + kSmall + " --replicate-paths 4 --target-error 1e-6 --time 5 -o " + exr);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_TRUE(contains(r.output, "progressive: stopped by the time budget (--target-error 1e-06, --time 5 s)")) << r.output;
    EXPECT_TRUE(contains(r.output, ", estimate ")) << r.output;  // the progress line's running estimate
    EXPECT_GT(printedEstimate(r.output), 1e-6);
}

// The furnace (rho = 0.8): 32-path replicates make 16 levels and leave out 0.8^16 = 2.8 % of the
// light, more than a third of a 0.05 target, so the replicates grow to the 56 paths that make 19.
TEST(CliEstimate, ProgressiveReplicatesGrowWhereTheWalkWouldLeaveOutTooMuchLight) {
    const std::string exr = outputPath("estimate_truncation.exr");
    CommandResult r = runIrad("render builtin:furnace --width 8 --height 8 --shadow-res 8 --target-error 0.05 --time 1 -o " + exr);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_TRUE(contains(r.output, "replicates of 32 paths leave out roughly 0.028 of the light")) << r.output;
    EXPECT_TRUE(contains(r.output, "replicates of 56 paths instead")) << r.output;
    // Given, the replicate size is the user's.
    r = runIrad("render builtin:furnace --width 8 --height 8 --shadow-res 8 --target-error 0.05 --time 1 "
                "--replicate-paths 32 -o " + exr);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_FALSE(contains(r.output, "instead")) << r.output;
}

// The sealed rooms' camera 0 stands in the room no light reaches: a black image, estimate 0.
TEST(CliEstimate, ABlackImageEstimatesZero) {
    CommandResult r = runIrad("render builtin:sealed-rooms --width 8 --height 8 --shadow-res 8 --paths 8 -o " +
                              outputPath("estimate_black.exr"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(lastLine(r.output), "estimate: relRMSE_lit 0") << r.output;
}

TEST(CliEstimate, OptionsThatContradictAFixedNAreUsageErrors) {
    const std::string exr = outputPath("estimate_usage.exr");
    for (const char* bad : {"--paths 8 --time 5", "--paths 8 --target-error 0.1", "--time 0", "--time -1",
                            "--replicates 2", "--target-error 0", "--replicate-paths 0", "--error-image e.exr",
                            "--shard 0/2 --error-image e.png"}) {
        CommandResult r = runIrad(std::string("render ") + kSmall + " " + bad + " -o " + exr);
        EXPECT_EQ(r.exitCode, 2) << bad << "\n" << r.output;
        EXPECT_EQ(r.output.rfind("irad: ", 0), 0u) << bad << "\n" << r.output;
    }
}

}  // namespace
