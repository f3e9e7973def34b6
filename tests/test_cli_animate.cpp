// `irad animate`: the frames it writes, a static scene in animate mode against
// `irad render` with the same number of paths, and its errors; `irad reference --time`.
#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <string>
#include <sys/stat.h>

#include "irad/compare.h"
#include "irad/image.h"
#include "render_helpers.h"
#include "test_support.h"

using irad::test::CommandResult;
using irad::test::filesIn;
using irad::test::freshDirectory;
using irad::test::outputPath;
using irad::test::readOrFail;
using irad::test::runCommand;
using irad::test::runIrad;

namespace {

double relRmseLit(const std::string& image, const std::string& reference) {
    auto e = irad::compareImages(readOrFail(image), readOrFail(reference));
    EXPECT_TRUE(e.ok()) << e.message();
    return e.ok() ? e->relRmseLit : 1e9;
}

const char* kTiny = "--width 32 --height 32 --shadow-res 16 --paths-per-frame 8";

}  // namespace

TEST(CliAnimate, TinySequenceWritesExactlyTheFramesAsked) {
    const std::string dir = freshDirectory("animate_tiny");
    CommandResult r = runIrad(std::string("animate builtin:animated-cornell-box ") + kTiny + " --frames 4 -o " + dir +
                           "/f_%04d.exr --png " + dir + "/f_%04d.png");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(filesIn(dir), (std::set<std::string>{"f_0000.exr", "f_0001.exr", "f_0002.exr", "f_0003.exr",
                                                    "f_0000.png", "f_0001.png", "f_0002.png", "f_0003.png"}));
    for (int k = 0; k < 4; ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "/f_%04d.exr", k);
        irad::Image image = readOrFail(dir + name);
        EXPECT_EQ(image.width, 32u);
        EXPECT_EQ(image.height, 32u);
        EXPECT_TRUE(irad::test::allFinite(image)) << name;
        EXPECT_GT(irad::test::meanRadiance(image), 0.0) << name;
    }
    // One line per frame with its time and counts, the light and the block moving from frame 1
    // on, and the summary.
    for (const char* s : {"frame 0/4 t 0.0000 s", "frame 3/4 t 0.1250 s", "VPLs replaced", "dropped",
                          "in history", "instances moved 0;", "instances moved 2;", "s left", "summary: 4 frames",
                          "mean VPLs replaced per frame", "l_max", "M 8 paths per frame"})
        EXPECT_NE(r.output.find(s), std::string::npos) << "'" << s << "' not in:\n" << r.output;
}

// The numbered frames start at --start and step by 1/--fps; %d without padding works too.
TEST(CliAnimate, StartAndFpsSetTheFrameTimes) {
    const std::string dir = freshDirectory("animate_times");
    CommandResult r = runIrad(std::string("animate builtin:animated-cornell-box ") + kTiny +
                           " --frames 2 --start 2 --fps 4 --history 2 -o " + dir + "/t%d.exr");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(filesIn(dir), (std::set<std::string>{"t0.exr", "t1.exr"}));
    EXPECT_NE(r.output.find("frame 0/2 t 2.0000 s"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("frame 1/2 t 2.2500 s"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("H 2 frames of history"), std::string::npos) << r.output;
}

// A static scene in animate mode: after H frames the image is the fixed-length estimate with
// N = M H paths, which estimates what `irad render --paths N` estimates. Both are measured
// against a 4096-path render; at 64x64 their error is VPL noise plus edge aliasing (the render
// has 16 jittered passes, the superposed frames 8 x 16 others). Measured (halton, M = 16,
// H = 8, N = 128): relRMSE_lit 0.15 for frame 7 of animate, 0.31 for the render, 0.36 between
// the two (sqrt(0.15^2 + 0.31^2) = 0.35: independent errors, nothing systematic), frame 7's lit
// mean within 0.8 % of the converged one, frame 0 (one generation alone) 0.42. With four
// scrambled seeds: 0.18..0.21, 0.34..0.55 and 0.41..0.46. Bounds: frame 7 below 0.25 and no
// more than the render's own error, the two within 0.55 of each other, lit means within 3 %,
// frame 0 more than twice frame 7's error.
TEST(CliAnimate, StaticSceneConvergesToTheRenderWithTheSamePaths) {
    const std::string dir = freshDirectory("animate_static");
    const std::string size = " --width 64 --height 64 --shadow-res 64";
    CommandResult a = runIrad("animate builtin:cornell-box" + size + " --paths-per-frame 16 --history 8 --frames 8 -o " +
                              dir + "/d_%d.exr");
    ASSERT_EQ(a.exitCode, 0) << a.output;
    EXPECT_NE(a.output.find("has no animation"), std::string::npos) << a.output;
    CommandResult r = runIrad("render builtin:cornell-box" + size + " --paths 128 -o " + dir + "/render.exr");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    CommandResult c = runIrad("render builtin:cornell-box" + size + " --paths 4096 -o " + dir + "/converged.exr");
    ASSERT_EQ(c.exitCode, 0) << c.output;
    const std::string last = dir + "/d_7.exr", converged = dir + "/converged.exr";
    const double animateError = relRmseLit(last, converged);
    const double renderError = relRmseLit(dir + "/render.exr", converged);
    EXPECT_LT(animateError, 0.25);
    EXPECT_LE(animateError, renderError);
    EXPECT_LT(relRmseLit(last, dir + "/render.exr"), 0.55);
    EXPECT_GT(relRmseLit(dir + "/d_0.exr", converged), 2.0 * animateError) << "frame 0 is one generation alone";
    auto e = irad::compareImages(readOrFail(last), readOrFail(converged));
    ASSERT_TRUE(e.ok());
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(e->meanRatioLit[size_t(ch)], 1.0, 0.03) << "channel " << ch;
}

// --frame-range a:b renders frames a .. b-1 only, each as the whole run shows it: frame k's image
// is the mean of frames k-H+1 .. k, each of which depends only on its frame number (its
// generation of paths, its jitters, its scene time), so starting H-1 frames before a is enough.
// The animated box moves in every frame, so a range that skipped that warm-up, or took another
// generation of paths or other jitters, would differ at once. The same frames are the same
// float operations: the values are equal up to a few float roundings (measured: equal).
TEST(CliAnimate, FrameRangeShowsWhatTheWholeRunShows) {
    const std::string dir = freshDirectory("animate_range");
    const std::string args = std::string("animate builtin:animated-cornell-box ") + kTiny + " --frames 9 --history 3";
    CommandResult full = runIrad(args + " -o " + dir + "/full_%d.exr");
    ASSERT_EQ(full.exitCode, 0) << full.output;
    CommandResult range = runIrad(args + " --frame-range 5:8 -o " + dir + "/range_%d.exr");
    ASSERT_EQ(range.exitCode, 0) << range.output;
    CommandResult head = runIrad(args + " --frame-range 0:2 -o " + dir + "/head_%d.exr");
    ASSERT_EQ(head.exitCode, 0) << head.output;
    std::set<std::string> expected;
    for (int k = 0; k < 9; ++k) expected.insert("full_" + std::to_string(k) + ".exr");
    for (int k : {5, 6, 7}) expected.insert("range_" + std::to_string(k) + ".exr");
    for (int k : {0, 1}) expected.insert("head_" + std::to_string(k) + ".exr");
    EXPECT_EQ(filesIn(dir), expected);
    EXPECT_NE(range.output.find("frames 3 .. 4 are rendered to fill the history"), std::string::npos) << range.output;
    EXPECT_NE(range.output.find("summary: 3 frames"), std::string::npos) << range.output;
    auto same = [&](const std::string& a, const std::string& b) {
        auto m = irad::compareImages(readOrFail(dir + "/" + a), readOrFail(dir + "/" + b));
        EXPECT_TRUE(m.ok());
        return m.ok() ? m->relRmse : 1e9;
    };
    for (int k : {5, 6, 7})
        EXPECT_LE(same("range_" + std::to_string(k) + ".exr", "full_" + std::to_string(k) + ".exr"), 1e-6) << k;
    for (int k : {0, 1})
        EXPECT_LE(same("head_" + std::to_string(k) + ".exr", "full_" + std::to_string(k) + ".exr"), 1e-6) << k;
    // Consecutive frames do differ (the test would see a range that showed the wrong frame).
    EXPECT_GT(same("full_6.exr", "full_5.exr"), 1e-2);
}

namespace {

// A usage error (2) prints "irad: <reason>" first, then the usage; any other failure (1) ends
// with its one line. Either way no frame is written.
void expectFailure(const std::string& args, std::initializer_list<const char*> fragments, int code,
                   const std::string& pattern = "") {
    const std::string dir = freshDirectory("animate_errors");
    const std::string output = pattern.empty() ? dir + "/e_%04d.exr" : pattern;
    CommandResult r = runIrad("animate " + args + " -o " + output);
    EXPECT_EQ(r.exitCode, code) << args << "\n" << r.output;
    std::string text = r.output;
    while (!text.empty() && text.back() == '\n') text.pop_back();
    const std::string line = code == 2 ? text.substr(0, text.find('\n')) : text.substr(text.rfind('\n') + 1);
    EXPECT_EQ(line.rfind("irad: ", 0), 0u) << r.output;
    for (const char* f : fragments) EXPECT_NE(line.find(f), std::string::npos) << "'" << f << "' not in: " << line;
    if (code == 2) {  // one line, then where the usage is, not the usage itself
        EXPECT_NE(r.output.find("see irad animate --help"), std::string::npos) << r.output;
        EXPECT_EQ(r.output.find("usage: irad animate"), std::string::npos) << r.output;
    }
    EXPECT_TRUE(filesIn(dir).empty()) << args;
}

}  // namespace

TEST(CliAnimate, BadValuesAreClearErrors) {
    const std::string dir = outputPath("animate_errors");
    expectFailure("", {"output pattern", "e.exr", "no frame number conversion"}, 2, dir + "/e.exr");
    expectFailure("", {"more than one"}, 2, dir + "/e_%d_%d.exr");
    expectFailure("--png " + dir + "/p_%s.png", {"--png", "p_%s.png"}, 2);
    expectFailure("--frames 0", {"--frames", "'0'"}, 2);
    expectFailure("--frames -3", {"--frames", "'-3'"}, 2);
    expectFailure("--fps 0", {"--fps", "> 0", "'0'"}, 2);
    expectFailure("--fps -24", {"--fps", "'-24'"}, 2);
    expectFailure("--fps nan", {"--fps"}, 2);
    expectFailure("--start -1", {"--start", ">= 0"}, 2);
    expectFailure("--paths-per-frame 0", {"--paths-per-frame"}, 2);
    expectFailure("--paths-per-frame -16", {"--paths-per-frame"}, 2);
    expectFailure("--history -1", {"--history"}, 2);
    expectFailure("--width -32", {"--width"}, 2);
    expectFailure("--shadow-res 3", {"--shadow-res"}, 2);
    expectFailure("--clamp -1", {"--clamp"}, 2);
    expectFailure("--sampler hammersley", {"hammersley", "sequence"}, 2);
    expectFailure("--sampler sobol", {"sobol"}, 2);
    expectFailure("--paths 16", {"not expected: --paths"}, 2);
    expectFailure("--frame-range 4:4", {"--frame-range", "'4:4'"}, 2);
    expectFailure("--frame-range 5:2", {"--frame-range", "'5:2'"}, 2);
    expectFailure("--frame-range 3", {"--frame-range", "'3'"}, 2);
    expectFailure("--frame-range -1:3", {"--frame-range"}, 2);
    expectFailure("--frames 10 --frame-range 8:11", {"--frame-range 8:11", "--frames 10"}, 2);
    CommandResult noValue = runIrad("animate -o " + dir + "/e_%d.exr --frames");
    EXPECT_EQ(noValue.exitCode, 2);
    EXPECT_EQ(noValue.output.rfind("irad: --frames: 1 required F missing\n", 0), 0u) << noValue.output;
    expectFailure("builtin:cornell-box builtin:furnace", {"not expected: builtin:furnace"}, 2);
    CommandResult noOutput = runIrad("animate builtin:cornell-box");
    EXPECT_EQ(noOutput.exitCode, 2);
    EXPECT_NE(noOutput.output.find("animate needs -o"), std::string::npos) << noOutput.output;
    // Failures past parsing: exit 1, one line naming what failed.
    expectFailure("/nonexistent/scene.gltf", {"/nonexistent/scene.gltf"}, 1);
    expectFailure("builtin:no-such-scene", {"builtin:no-such-scene", "builtin:animated-cornell-box"}, 1);
    expectFailure(std::string(kTiny) + " --frames 2", {"/nonexistent-dir/f_0000.exr"}, 1,
                  "/nonexistent-dir/f_%04d.exr");
    expectFailure(std::string(kTiny) + " --camera 3", {"camera 3"}, 1);
}

TEST(CliAnimate, AnswersHelp) {
    for (const char* args : {"animate --help", "animate -h", "--help"}) {
        CommandResult r = runIrad(args);
        EXPECT_EQ(r.exitCode, 0) << args;
        EXPECT_NE(r.output.find("animate"), std::string::npos) << args;
    }
}

// `irad reference --time T` poses the scene first: at t = 2 s the block and the light of the
// animated box have moved, at t = 0 it is the static Cornell box exactly.
TEST(CliAnimate, ReferencePosesTheSceneAtTime) {
    const std::string dir = freshDirectory("animate_reference");
    const std::string common = " --width 16 --height 16 --spp 4 --no-cache -o " + dir;
    ASSERT_EQ(runIrad("reference builtin:cornell-box" + common + "/still.exr").exitCode, 0);
    CommandResult at0 = runIrad("reference builtin:animated-cornell-box --time 0" + common + "/t0.exr");
    ASSERT_EQ(at0.exitCode, 0) << at0.output;
    ASSERT_EQ(runIrad("reference builtin:animated-cornell-box --time 2" + common + "/t2.exr").exitCode, 0);
    // The same seed traces the same paths; posing composes the instance transforms in float,
    // which moves hits by rounding only (measured relRMSE 8e-8; 2.7 at t = 2, where the light seen
    // directly has moved).
    EXPECT_LT(irad::compareImages(readOrFail(dir + "/t0.exr"), readOrFail(dir + "/still.exr"))->relRmse, 1e-4);
    EXPECT_GT(irad::compareImages(readOrFail(dir + "/t2.exr"), readOrFail(dir + "/still.exr"))->relRmse, 0.05);
    CommandResult bad = runIrad("reference builtin:animated-cornell-box --time soon -o " + dir + "/bad.exr");
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_NE(bad.output.find("--time expects a number"), std::string::npos) << bad.output;
}
