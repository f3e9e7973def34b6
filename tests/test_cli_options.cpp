// The render and reference options on the command line: --brdf,
// --clamp-kind, --compensate, --vpl-placement and builtin:door. The engine's side of each is
// tested in test_brdf/test_specular, test_clamp_compensation and test_placement; these check
// that the CLI passes them through, says what it did, and rejects bad values (conventions.md §4).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "irad/image.h"
#include "test_support.h"

using irad::test::CommandResult;
using irad::test::iradBinary;
using irad::test::outputPath;
using irad::test::runIrad;
using irad::test::runCommand;
using irad::test::contains;
using irad::test::kQuickRender;

namespace {

// Renders with `options` to a fresh file and reads it back.
irad::Image renderWith(const std::string& options, const std::string& name, std::string* log = nullptr) {
    std::string out = outputPath(name);
    std::remove(out.c_str());
    CommandResult r = runIrad("render " + options + " -o " + out);
    EXPECT_EQ(r.exitCode, 0) << options << "\n" << r.output;
    if (log) *log = r.output;
    auto image = irad::readExr(out);
    EXPECT_TRUE(image) << out;
    return image ? *image : irad::Image();
}

double meanRgb(const irad::Image& image) {
    double sum = 0;
    for (size_t i = 0; i < image.rgba.size(); i += 4) sum += image.rgba[i] + image.rgba[i + 1] + image.rgba[i + 2];
    return image.rgba.empty() ? 0 : sum / (3.0 * (image.rgba.size() / 4));
}

bool sameRgba(const irad::Image& a, const irad::Image& b) {
    return a.width == b.width && a.height == b.height && a.rgba == b.rgba;
}

TEST(CliOptions, BadChoicesAreUsageErrorsNamingTheValue) {
    for (const char* bad : {"--brdf phong", "--clamp-kind area", "--vpl-placement camera", "--compensate -1",
                            "--compensate many"}) {
        CommandResult r = runIrad(std::string("render ") + bad + " -o " + outputPath("cli_options_bad.exr"));
        EXPECT_EQ(r.exitCode, 2) << bad << "\n" << r.output;
        std::string value = std::string(bad).substr(std::string(bad).find(' ') + 1);
        EXPECT_TRUE(contains(r.output.substr(0, r.output.find('\n')), value)) << bad << "\n" << r.output;
    }
    CommandResult r = runIrad("reference --brdf shiny -o " + outputPath("cli_options_bad.exr"));
    EXPECT_EQ(r.exitCode, 2) << r.output;
    // The bench rows --target-error chooses from were measured with the defaults of these.
    for (const char* option : {"--clamp-kind distance", "--brdf gltf", "--vpl-placement view", "--compensate 4"}) {
        CommandResult t = runIrad(std::string("render --target-error 0.1 --bench-csv bench.csv ") + option + " -o " +
                               outputPath("cli_options_bad.exr"));
        EXPECT_EQ(t.exitCode, 2) << option << "\n" << t.output;
        std::string name = std::string(option).substr(0, std::string(option).find(' '));
        EXPECT_TRUE(contains(t.output, "measured with the default " + name)) << t.output;
    }
}

// light placement is the plain walk: bit for bit the default render. view and auto say in the
// log what they did (auto: which placement it chose, and from what fraction of the flux).
TEST(CliOptions, VplPlacementIsPassedThroughAndLogged) {
    irad::Image plain = renderWith(kQuickRender, "cli_options_plain.exr");
    irad::Image light = renderWith(std::string(kQuickRender) + " --vpl-placement light", "cli_options_light.exr");
    EXPECT_TRUE(sameRgba(plain, light));
    std::string log;
    irad::Image view = renderWith(std::string(kQuickRender) + " --vpl-placement view", "cli_options_view.exr", &log);
    EXPECT_TRUE(contains(log, "placement: view")) << log;
    EXPECT_FALSE(sameRgba(plain, view));
    renderWith(std::string(kQuickRender) + " builtin:door --vpl-placement auto", "cli_options_door_auto.exr", &log);
    EXPECT_TRUE(contains(log, "placement: auto chose view")) << log;
}

// The distance clamp is a different estimator (it also dims close grazing pairs) and says so.
// --clamp 0.3 (d_min = 14 cm in the 55 cm box) so that the tiny render has pairs closer than d_min.
TEST(CliOptions, ClampKindChangesTheClamp) {
    std::string log, options = std::string(kQuickRender) + " --clamp 0.3";
    irad::Image geometry = renderWith(options, "cli_options_clamp_g.exr");
    irad::Image distance = renderWith(options + " --clamp-kind distance", "cli_options_clamp_d.exr", &log);
    EXPECT_TRUE(contains(log, "G = cos cos / max(d,")) << log;
    EXPECT_FALSE(sameRgba(geometry, distance));
}

// --compensate adds a non-negative image (what the clamp removed) and leaves --clamp 0 alone,
// bit for bit; test_clamp_compensation checks that the sum recovers the reference's mean.
TEST(CliOptions, CompensationAddsWhatTheClampRemovedAndNothingWithoutClamp) {
    std::string log;
    irad::Image clamped = renderWith(kQuickRender, "cli_options_clamped.exr");
    irad::Image compensated = renderWith(std::string(kQuickRender) + " --compensate 4", "cli_options_comp.exr", &log);
    EXPECT_TRUE(contains(log, "compensation: 4 gather paths per pixel")) << log;
    ASSERT_EQ(clamped.rgba.size(), compensated.rgba.size());
    for (size_t i = 0; i < clamped.rgba.size(); ++i)
        ASSERT_GE(compensated.rgba[i], clamped.rgba[i] * (1 - 1e-6f)) << "value " << i;
    EXPECT_GT(meanRgb(compensated), meanRgb(clamped));
    irad::Image off = renderWith(std::string(kQuickRender) + " --clamp 0", "cli_options_off.exr");
    irad::Image offCompensated =
        renderWith(std::string(kQuickRender) + " --clamp 0 --compensate 4", "cli_options_off_comp.exr", &log);
    EXPECT_TRUE(sameRgba(off, offCompensated));
}

// The reference cache keys on the BRDF: a glTF-BRDF reference is not served for a diffuse one.
TEST(CliOptions, ReferenceCacheKeysOnTheBrdf) {
    std::string cache = outputPath("cli_options_cache");
    runCommand("rm -rf " + cache);
    std::string common = "IRAD_CACHE_DIR=" + cache + " " + iradBinary() +
                         " reference --width 8 --height 8 --spp 2 -o " + outputPath("cli_options_ref.exr");
    CommandResult first = runCommand(common + " --brdf diffuse");
    ASSERT_EQ(first.exitCode, 0) << first.output;
    CommandResult again = runCommand(common + " --brdf diffuse");
    EXPECT_TRUE(contains(again.output, "cache hit")) << again.output;
    CommandResult other = runCommand(common + " --brdf gltf");
    ASSERT_EQ(other.exitCode, 0) << other.output;
    EXPECT_FALSE(contains(other.output, "cache hit")) << other.output;
}

}  // namespace
