// The files the command line writes: each output must carry the extension of what is written
// into it, no two may be one file, every one is checked to be creatable before any work (and
// nothing is written when one is not), a default output is named after its scene, and an
// output given as a symbolic link is written through.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include "irad/image.h"
#include "test_support.h"

using irad::test::CommandResult;
using irad::test::contains;
using irad::test::fileExists;
using irad::test::filesIn;
using irad::test::freshDirectory;
using irad::test::iradBinary;
using irad::test::kQuickRender;
using irad::test::outputPath;
using irad::test::runCommand;
using irad::test::runIrad;

namespace {

bool isSymlink(const std::string& path) {
    struct stat st;
    return lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode);
}

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string readText(const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A usage error: exit 2, a first line "irad: ..." naming every fragment, then the pointer to
// the command's help.
void expectUsageError(const CommandResult& r, std::initializer_list<const char*> fragments) {
    EXPECT_EQ(r.exitCode, 2) << r.output;
    const std::string line = r.output.substr(0, r.output.find('\n'));
    EXPECT_EQ(line.rfind("irad: ", 0), 0u) << r.output;
    for (const char* f : fragments) EXPECT_TRUE(contains(line, f)) << "'" << f << "' not in: " << line;
}

TEST(CliOutputs, TwoOutputsThatAreOneFileAreRefused) {
    const std::string dir = freshDirectory("outputs_same");
    // The preview named like the HDR image.
    CommandResult same = runIrad(std::string("render ") + kQuickRender + " -o " + dir + "/same.exr --png " + dir +
                                 "/same.exr");
    expectUsageError(same, {"--png"});
    // After resolving: a link, a detour through "..", a hard link.
    symlink("image.exr", (dir + "/preview.png").c_str());
    expectUsageError(runIrad(std::string("render ") + kQuickRender + " -o " + dir + "/image.exr --png " + dir +
                             "/preview.png"),
                     {"-o", "--png", "same file", "image.exr"});
    mkdir((dir + "/sub").c_str(), 0755);
    writeText(dir + "/old.exr", "old");
    link((dir + "/old.exr").c_str(), (dir + "/hard.png").c_str());
    expectUsageError(runIrad(std::string("render ") + kQuickRender + " -o " + dir + "/sub/../old.exr --png " + dir +
                             "/hard.png"),
                     {"same file"});
    // Nothing was written, and the old file is untouched.
    EXPECT_EQ(filesIn(dir), (std::set<std::string>{"hard.png", "old.exr", "preview.png", "sub"}));
    EXPECT_EQ(readText(dir + "/old.exr"), "old");
}

TEST(CliOutputs, AnimatePatternsThatMeetAtAFrameAreRefused) {
    const std::string dir = freshDirectory("outputs_animate_same");
    const std::string tiny = " --frames 12 --width 16 --height 16 --shadow-res 16 --paths-per-frame 4";
    expectUsageError(runIrad("animate" + tiny + " -o " + dir + "/f_%d.exr --png " + dir + "/f_%d.exr"), {"--png"});
    // The preview of frame 11 is, through a link, the image of frame 11.
    symlink("f_11.exr", (dir + "/p_11.png").c_str());
    expectUsageError(runIrad("animate" + tiny + " -o " + dir + "/f_%d.exr --png " + dir + "/p_%02d.png"),
                     {"frame 11", "same file"});
    EXPECT_EQ(filesIn(dir), (std::set<std::string>{"p_11.png"}));
}

TEST(CliOutputs, EachOutputMustCarryItsFormatsExtension) {
    const std::string dir = freshDirectory("outputs_extension");
    const std::string render = std::string("render ") + kQuickRender;
    expectUsageError(runIrad(render + " -o " + dir + "/out.png"), {"out.png", ".exr", "--png"});
    expectUsageError(runIrad(render + " -o " + dir + "/out.jpg"), {"out.jpg", ".exr"});
    expectUsageError(runIrad(render + " -o " + dir + "/out"), {"no extension", ".exr"});
    expectUsageError(runIrad(render + " -o " + dir + "/out.exr --png " + dir + "/preview.jpg"), {"preview.jpg", ".png"});
    expectUsageError(runIrad("reference --width 8 --height 8 --spp 1 --no-cache -o " + dir + "/ref.png"),
                     {"ref.png", ".exr"});
    expectUsageError(runIrad("animate --frames 1 --width 8 --height 8 -o " + dir + "/f_%d.png"), {".exr"});
    EXPECT_TRUE(filesIn(dir).empty());
    // The extension is matched without regard to case.
    CommandResult upper = runIrad(render + " -o " + dir + "/OUT.EXR");
    EXPECT_EQ(upper.exitCode, 0) << upper.output;
    EXPECT_TRUE(irad::readExr(dir + "/OUT.EXR").ok());
    // compare's error image is a PNG, and it may not overwrite an input.
    expectUsageError(runIrad("compare " + dir + "/OUT.EXR " + dir + "/OUT.EXR --error-image " + dir + "/err.exr"),
                     {".png"});
    symlink("OUT.EXR", (dir + "/err.png").c_str());
    expectUsageError(runIrad("compare " + dir + "/OUT.EXR " + dir + "/OUT.EXR --error-image " + dir + "/err.png"),
                     {"--error-image", "input"});
    EXPECT_TRUE(irad::readExr(dir + "/OUT.EXR").ok());
}

// A failure before any work: one line, no log of a render, nothing written.
void expectEarlyFailure(const CommandResult& r, std::initializer_list<const char*> fragments) {
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << "more than one line:\n" << r.output;
    EXPECT_EQ(r.output.rfind("irad: ", 0), 0u) << r.output;
    for (const char* f : fragments) EXPECT_TRUE(contains(r.output, f)) << "'" << f << "' not in: " << r.output;
}

TEST(CliOutputs, AnOutputThatCannotBeWrittenFailsBeforeAnyWork) {
    const std::string dir = freshDirectory("outputs_unwritable");
    writeText(dir + "/plain", "a file, not a directory");
    mkdir((dir + "/taken.exr").c_str(), 0755);
    const std::string render = std::string("render ") + kQuickRender;
    expectEarlyFailure(runIrad(render + " -o /nonexistent/dir/x.exr"), {"/nonexistent/dir/x.exr", "does not exist"});
    expectEarlyFailure(runIrad(render + " -o " + dir + "/plain/x.exr"), {"plain/x.exr", "not a directory"});
    expectEarlyFailure(runIrad(render + " -o " + dir + "/taken.exr"), {"taken.exr", "is a directory"});
    // A bad preview path used to fail after the EXR was written.
    expectEarlyFailure(runIrad(render + " -o " + dir + "/good.exr --png /nonexistent/dir/p.png"),
                       {"/nonexistent/dir/p.png"});
    expectEarlyFailure(runIrad("reference --width 8 --height 8 --spp 1 --no-cache -o /nonexistent/dir/r.exr"),
                       {"/nonexistent/dir/r.exr"});
    expectEarlyFailure(runIrad("animate --frames 2 --width 8 --height 8 -o " + dir + "/f_%d.exr --png " + dir +
                               "/plain/p_%d.png"),
                       {"plain/p_0.png"});
    expectEarlyFailure(runIrad("bench --width 8 --height 8 -o " + dir + "/plain/bench"), {"plain"});
    EXPECT_EQ(filesIn(dir), (std::set<std::string>{"plain", "taken.exr"}));
}

TEST(CliOutputs, TheDefaultOutputIsNamedAfterTheScene) {
    const std::string dir = freshDirectory("outputs_default_name");
    CommandResult r = runCommand("cd " + dir + " && " + iradBinary() + " render builtin:furnace " + kQuickRender);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(filesIn(dir), (std::set<std::string>{"furnace.exr"}));
    EXPECT_TRUE(contains(r.output, "wrote furnace.exr")) << r.output;
    // The Cornell box, the default scene, keeps the name the README gives it.
    r = runCommand("cd " + dir + " && " + iradBinary() + " render builtin:cornell-box " + kQuickRender);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(filesIn(dir), (std::set<std::string>{"cornell.exr", "furnace.exr"}));
}

TEST(CliOutputs, AnOutputGivenAsASymbolicLinkIsWrittenThrough) {
    const std::string dir = freshDirectory("outputs_symlink");
    runCommand("rm -rf " + dir + "/renders");
    mkdir((dir + "/renders").c_str(), 0755);
    writeText(dir + "/renders/latest.exr", "old");
    symlink("renders/latest.exr", (dir + "/latest.exr").c_str());
    symlink("renders/missing.png", (dir + "/preview.png").c_str());  // dangling: created through
    CommandResult r = runIrad(std::string("render ") + kQuickRender + " -o " + dir + "/latest.exr --png " + dir +
                              "/preview.png");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_TRUE(isSymlink(dir + "/latest.exr"));
    EXPECT_TRUE(isSymlink(dir + "/preview.png"));
    auto image = irad::readExr(dir + "/renders/latest.exr");
    ASSERT_TRUE(image.ok()) << image.message();
    EXPECT_EQ(image->width, 24u);
    EXPECT_TRUE(fileExists(dir + "/renders/missing.png"));
    // No temporary file is left beside either.
    EXPECT_EQ(filesIn(dir + "/renders"), (std::set<std::string>{"latest.exr", "missing.png"}));
}

}  // namespace
