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

TEST(CliUsage, TheAnimateLogCallsTheHistoryLengthH) {
    CommandResult r = runIrad("animate --frames 1 --width 8 --height 8 --shadow-res 16 --paths-per-frame 4 -o " +
                              outputPath("usage_history_%d.exr"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_TRUE(contains(r.output, "N = M H = ")) << r.output;
    EXPECT_TRUE(contains(r.output, "(H = l_max")) << r.output;
    for (const char* f : {"M F", "F = l_max", "1/F"}) EXPECT_FALSE(contains(r.output, f)) << f << "\n" << r.output;
}

TEST(CliUsage, AnimateDescribesAStaticGltfByWhatItPlaces) {
    // Five nodes: two meshes, three cameras.
    CommandResult r = runIrad("animate " + dataPath("gltf/valid/emissive_quad_floor.gltf") +
                              " --frames 1 --width 8 --height 8 --shadow-res 16 --paths-per-frame 4 -o " +
                              outputPath("usage_static_%d.exr"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_FALSE(contains(r.output, "0 node(s)")) << r.output;
    EXPECT_TRUE(contains(r.output, "no animation; 2 instance(s) of 2 mesh(es), 0 punctual light(s), 3 camera(s)"))
        << r.output;
}

}  // namespace
