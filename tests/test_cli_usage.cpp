// How the command line reads its options and what it reports: the --opt=value form and "--",
// a usage error as one line and a pointer to the help, a clamp bounded where it stops meaning
// anything with the log showing the clamp in effect, sane timings at one path, a render total
// that includes the compensation, compare's help, library messages in option terms, and the
// animate log's names for what it derived.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "irad/image.h"
#include "test_support.h"

using irad::test::CommandResult;
using irad::test::contains;
using irad::test::dataPath;
using irad::test::kQuickRender;
using irad::test::outputPath;
using irad::test::runIrad;

namespace {

// The number after `label` in `text` (e.g. "shadow maps " -> 0.011); NAN when it is not there.
double numberAfter(const std::string& text, const std::string& label) {
    size_t at = text.find(label);
    if (at == std::string::npos) return NAN;
    return std::strtod(text.c_str() + at + label.size(), nullptr);
}

TEST(CliUsage, OptionsTakeAttachedValuesAndDoubleDashEndsThem) {
    const std::string out = outputPath("usage_attached.exr");
    std::remove(out.c_str());
    CommandResult r = runIrad("render --width=8 --height=6 --paths=4 --shadow-res=16 --output=" + out);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    auto image = irad::readExr(out);
    ASSERT_TRUE(image.ok()) << image.message();
    EXPECT_EQ(image->width, 8u);
    EXPECT_EQ(image->height, 6u);
    // Attached values are checked as separate ones are.
    CommandResult bad = runIrad("render --width=0 -o " + out);
    EXPECT_EQ(bad.exitCode, 2) << bad.output;
    EXPECT_TRUE(contains(bad.output, "--width expects an integer in 1..16384, got '0'")) << bad.output;
    CommandResult flag = runIrad("render --validation=1 -o " + out);
    EXPECT_EQ(flag.exitCode, 2) << flag.output;
    EXPECT_TRUE(contains(flag.output, "validation was given a disallowed flag override")) << flag.output;
    // After "--" an argument that looks like an option is the scene.
    CommandResult scene = runIrad(std::string("render ") + kQuickRender + " -o " + out + " -- -scene.gltf");
    EXPECT_EQ(scene.exitCode, 1) << scene.output;
    EXPECT_TRUE(contains(scene.output, "irad: -scene.gltf")) << scene.output;
    // Animate hands its render options on; the attached form goes with them.
    CommandResult animate = runIrad("animate --frames 1 --width=8 --height=8 --shadow-res=16 --paths-per-frame=4 -o " +
                                    outputPath("usage_attached_%d.exr"));
    EXPECT_EQ(animate.exitCode, 0) << animate.output;
}

// A usage error is the reason and where the usage is: two lines, not the usage itself.
void expectShortUsageError(const std::string& args, const std::string& reason, const std::string& command) {
    CommandResult r = runIrad(args);
    EXPECT_EQ(r.exitCode, 2) << args << "\n" << r.output;
    EXPECT_EQ(r.output, "irad: " + reason + "\nsee irad " + (command.empty() ? "" : command + " ") + "--help\n")
        << args;
}

TEST(CliUsage, AUsageErrorIsOneLineAndAPointerToTheHelp) {
    expectShortUsageError("render --frobnicate", "The following argument was not expected: --frobnicate", "render");
    expectShortUsageError("reference --spp 0 -o x.exr", "--spp expects an integer in 1..16777216, got '0'", "reference");
    expectShortUsageError("compare a.exr", "REFERENCE is required", "compare");
    expectShortUsageError("bench --repeat 0", "--repeat expects an integer in 1..100, got '0'", "bench");
    expectShortUsageError("animate --frames 0 -o f_%d.exr", "--frames expects an integer in 1..1000000, got '0'",
                          "animate");
    expectShortUsageError("paint", "unknown command 'paint'", "");
}

TEST(CliUsage, AClampBeyondTheScenesDiameterIsRefused) {
    for (const char* c : {"2.01", "1e3", "1e19", "1e20", "1e38"}) {
        CommandResult r = runIrad(std::string("render ") + kQuickRender + " --clamp " + c + " -o " +
                                  outputPath("usage_clamp_refused.exr"));
        EXPECT_EQ(r.exitCode, 2) << c << "\n" << r.output;
        EXPECT_TRUE(contains(r.output, "--clamp expects a number in 0..2")) << r.output;
    }
    // Kept cheap should they be accepted: one tiny frame; a bench that only reads a CSV.
    CommandResult animate = runIrad("animate --frames 1 --width 8 --height 8 --shadow-res 16 --clamp 1e20 -o " +
                                    outputPath("usage_clamp_%d.exr"));
    EXPECT_EQ(animate.exitCode, 2) << animate.output;
    CommandResult bench = runIrad("bench --clamp-values 0.1,1e20 --target-error 1 --from /nonexistent/bench.csv");
    EXPECT_EQ(bench.exitCode, 2) << bench.output;
}

TEST(CliUsage, TheLogShowsTheClampInEffect) {
    const std::string out = outputPath("usage_clamp.exr");
    struct Case {
        const char* options;
        const char* logged;
    } cases[] = {{"--clamp 2", "clamp G <= 1/(2 R)^2"},
                 {"--clamp 0.25", "clamp G <= 1/(0.25 R)^2"},
                 {"--clamp 0.25 --clamp-kind distance", "clamp G = cos cos / max(d, 0.25 R)^2"},
                 {"--clamp 0", "clamp off"}};
    for (const Case& c : cases) {
        CommandResult r = runIrad(std::string("render ") + kQuickRender + " " + c.options + " -o " + out);
        ASSERT_EQ(r.exitCode, 0) << c.options << "\n" << r.output;
        EXPECT_TRUE(contains(r.output, c.logged)) << c.options << "\n" << r.output;
    }
}

// One path leaves passes without VPLs, whose GPU timestamps may come out of order.
TEST(CliUsage, OnePathGivesSaneTimings) {
    CommandResult r = runIrad("render --width 64 --height 64 --paths 1 --shadow-res 16 -o " +
                              outputPath("usage_one_path.exr"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const std::string timeLine = r.output.substr(r.output.find("time: load"));
    const double total = numberAfter(timeLine, "render total ");
    ASSERT_TRUE(total > 0 && total < 60) << r.output;
    for (const char* part : {"walk ", "shadow maps ", "shading ", "resolve+readback "}) {
        const double t = numberAfter(timeLine, part);
        EXPECT_TRUE(t >= 0 && t <= total) << part << t << "\n" << r.output;
    }
}

TEST(CliUsage, TheRenderTotalIncludesTheCompensation) {
    CommandResult r = runIrad(std::string("render ") + kQuickRender + " --clamp 0.3 --compensate 16 -o " +
                              outputPath("usage_compensation_total.exr"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const std::string timeLine = r.output.substr(r.output.find("time: load"));
    const double compensation = numberAfter(timeLine, "compensation ");
    const double total = numberAfter(timeLine, "render total ");
    ASSERT_TRUE(compensation > 0) << r.output;
    double parts = compensation;
    for (const char* part : {"walk ", "shadow maps ", "shading ", "resolve+readback "}) parts += numberAfter(timeLine, part);
    EXPECT_GE(total, parts - 2e-3) << r.output;  // the printed parts are rounded to 1 ms
}

TEST(CliUsage, CompareHelpDefinesItsMetricsAndTheErrorImageColours) {
    CommandResult r = runIrad("compare --help");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    for (const char* s : {"relRMSE ", "sqrt(mean (x - r)^2) / r-bar", "relRMSE_lit", "95th percentile", "relMSE",
                          "(r^2 + (0.1 r-bar)^2)", "mean_ratio", "lit_fraction", "max_abs_error", "|x - r| / (r + 0.1 r-bar)",
                          "black", "blue", "green", "yellow", "white"})
        EXPECT_TRUE(contains(r.output, s)) << "'" << s << "' not in:\n" << r.output;
}

// The library names RenderSettings members; what irad prints names its options.
TEST(CliUsage, LibraryMessagesAndLogLinesNameTheOptions) {
    // 10^8 paths ask the walk for ~12 GB; under a 4 GB address-space limit the library's
    // message names RenderSettings::paths and maxVpls, and irad says which options those are.
    CommandResult r = irad::test::runCommand("ulimit -v 4000000; " + irad::test::iradBinary() +
                                             " render --width 16 --height 16 --paths 100000000 --shadow-res 16 -o " +
                                             outputPath("usage_memory.exr"));
    ASSERT_EQ(r.exitCode, 1) << r.output;
    EXPECT_TRUE(contains(r.output, "(lower --paths or --max-vpls)")) << r.output;
    EXPECT_FALSE(contains(r.output, "Settings::")) << r.output;
    CommandResult log = runIrad(std::string("render ") + kQuickRender + " --max-bounces 1 --brdf gltf --batch 1 -o " +
                                outputPath("usage_log_terms.exr"));
    ASSERT_EQ(log.exitCode, 0) << log.output;
    EXPECT_TRUE(contains(log.output, "walk: --max-bounces 1 leaves out")) << log.output;
    EXPECT_TRUE(contains(log.output, "--brdf gltf)")) << log.output;
    EXPECT_FALSE(contains(log.output, "Settings::")) << log.output;
}

TEST(CliUsage, TheAnimateLogCallsTheHistoryLengthH) {
    CommandResult r = runIrad("animate --frames 1 --width 8 --height 8 --shadow-res 16 --paths-per-frame 4 -o " +
                              outputPath("usage_history_%d.exr"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_TRUE(contains(r.output, "N = M H = ")) << r.output;
    EXPECT_TRUE(contains(r.output, "(H = l_max")) << r.output;
    for (const char* f : {"M F", "F = l_max", "1/F"}) EXPECT_FALSE(contains(r.output, f)) << f << "\n" << r.output;
}

TEST(CliUsage, AnimateDescribesAStaticGltfByWhatItPlaces) {
    // Five nodes: two meshes and the cameras.
    CommandResult r = runIrad("animate " + dataPath("gltf/valid/emissive_quad_floor.gltf") +
                              " --frames 1 --width 8 --height 8 --shadow-res 16 --paths-per-frame 4 -o " +
                              outputPath("usage_static_%d.exr"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_FALSE(contains(r.output, "0 node(s)")) << r.output;
    EXPECT_TRUE(contains(r.output, "no animation; 2 instance(s) of 2 mesh(es), 0 punctual light(s), ")) << r.output;
}

}  // namespace
