// The sample executable's contract (conventions.md §4): exit codes, one-line errors naming the file and
// the problem, no partial output on failure, --help everywhere.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "test_support.h"

using irad::test::CommandResult;
using irad::test::dataPath;
using irad::test::iradBinary;
using irad::test::outputPath;
using irad::test::runIrad;
using irad::test::fileExists;
using irad::test::lastLine;
using irad::test::runCommand;
using irad::test::kQuickRender;

namespace {

// A failure leaves exactly one line starting "irad: " and mentioning every fragment given.
void expectFailure(const std::string& args, std::initializer_list<const char*> fragments, int code = 1) {
    std::string out = outputPath("cli_should_not_exist.exr");
    std::remove(out.c_str());
    CommandResult r = runIrad(args + " -o " + out);
    EXPECT_EQ(r.exitCode, code) << args << "\n" << r.output;
    std::string line = r.exitCode == 2 ? r.output.substr(0, r.output.find('\n')) : lastLine(r.output);
    EXPECT_EQ(line.rfind("irad: ", 0), 0u) << r.output;
    for (const char* f : fragments) EXPECT_NE(line.find(f), std::string::npos) << "'" << f << "' not in: " << line;
    EXPECT_FALSE(fileExists(out)) << "a failed render left " << out;
}

TEST(Cli, RenderWritesExrAndPng) {
    std::string exr = outputPath("cli_cornell.exr"), png = outputPath("cli_cornell.png");
    std::remove(exr.c_str());
    std::remove(png.c_str());
    CommandResult r = runIrad(std::string("render ") + kQuickRender + " -o " + exr + " --png " + png);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_TRUE(fileExists(exr));
    EXPECT_TRUE(fileExists(png));
    // The log says what was derived and built, and the timing breakdown and VPL count.
    for (const char* s : {"derived: rho-bar", "built:", "time: load", "shadow maps", "shading", "VPLs:"})
        EXPECT_NE(r.output.find(s), std::string::npos) << s;
}

TEST(Cli, CompareOfAnImageWithItselfIsZero) {
    std::string exr = outputPath("cli_self.exr");
    ASSERT_EQ(runIrad(std::string("render ") + kQuickRender + " -o " + exr).exitCode, 0);
    CommandResult r = runIrad("compare " + exr + " " + exr);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(r.output.rfind("relRMSE 0\n", 0), 0u) << r.output;
    EXPECT_NE(r.output.find("relRMSE_lit 0"), std::string::npos);
    EXPECT_NE(r.output.find("relMSE 0"), std::string::npos);
}

TEST(Cli, EverySubcommandAnswersHelp) {
    for (const char* cmd : {"render --help", "reference --help", "compare --help", "--help"}) {
        CommandResult r = runIrad(cmd);
        EXPECT_EQ(r.exitCode, 0) << cmd;
        EXPECT_NE(r.output.find("usage: irad"), std::string::npos) << cmd;
    }
}

TEST(Cli, MissingFile) { expectFailure("render /nonexistent/scene.gltf", {"/nonexistent/scene.gltf", "no such file"}); }

TEST(Cli, MalformedGltfNamesTheFile) {
    expectFailure("render " + dataPath("gltf/malformed/invalid_json.gltf"), {"invalid_json.gltf"});
    expectFailure("render " + dataPath("gltf/malformed/accessor_past_buffer.gltf"), {"accessor_past_buffer.gltf"});
    expectFailure("render " + dataPath("gltf/malformed/bad_magic.glb"), {"bad_magic.glb"});
}

TEST(Cli, NanGeometryIsRejected) {
    expectFailure("render " + dataPath("gltf/malformed/nan_position.gltf"), {"nan_position.gltf", "non-finite"});
}

TEST(Cli, SceneWithoutLight) {
    expectFailure("render " + dataPath("gltf/malformed/no_light.gltf"), {"no_light.gltf", "no light"});
}

TEST(Cli, ImpossibleSettingsAreUsageErrors) {
    expectFailure(std::string("render ") + " --paths 0", {"--paths"}, 2);
    expectFailure(std::string("render ") + " --width 0", {"--width"}, 2);
    expectFailure(std::string("render ") + " --width -5", {"--width"}, 2);
    expectFailure(std::string("render ") + " --shadow-res abc", {"--shadow-res"}, 2);
    expectFailure(std::string("render ") + " --clamp -1", {"--clamp"}, 2);
    expectFailure(std::string("render ") + " --sampler sobol", {"sobol"}, 2);
    expectFailure(std::string("render ") + " --frobnicate", {"--frobnicate"}, 2);
}

TEST(Cli, NoVulkanDevice) {
    std::string out = outputPath("cli_nodevice.exr");
    std::remove(out.c_str());
    CommandResult r = runCommand("VK_ICD_FILENAMES=/nonexistent/icd.json VK_DRIVER_FILES=/nonexistent/icd.json " +
                                 iradBinary() + " render " + kQuickRender + " -o " + out);
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(lastLine(r.output).find("Vulkan"), std::string::npos) << r.output;
    EXPECT_FALSE(fileExists(out));
}

TEST(Cli, UnwritableOutputLeavesNothing) {
    CommandResult r = runIrad(std::string("render ") + kQuickRender + " -o /nonexistent/dir/out.exr");
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(lastLine(r.output).find("/nonexistent/dir/out.exr"), std::string::npos) << r.output;
}

}  // namespace
