// --environment FILE [--environment-strength S] on render, reference and animate: a scene with
// only a sky renders; a bad map is one line naming the file, a non-zero exit and no output; a
// map that is not 2:1 is a warning.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "irad/image.h"
#include "test_support.h"

using irad::Image;
using irad::test::CommandResult;
using irad::test::dataPath;
using irad::test::fileExists;
using irad::test::kQuickRender;
using irad::test::lastLine;
using irad::test::outputPath;
using irad::test::runIrad;

namespace {

// A w x h map of constant radiance `value` (the texel (x, y) `odd` instead when given).
std::string writeSky(const std::string& name, uint32_t w, uint32_t h, float value, float odd = -2) {
    Image image(w, h);
    for (size_t i = 0; i < image.rgba.size(); ++i) image.rgba[i] = (i % 4 == 3) ? 1.0f : value;
    if (odd != -2) image.rgba[4 * (w + 1)] = odd;
    const std::string path = outputPath(name);
    EXPECT_TRUE(irad::writeExr(image, path).ok());
    return path;
}

// A failure leaves one line "irad: FILE: what" (the last), exits 1 and writes nothing. animate's
// output is a pattern; its frame 0 is what must not appear.
void expectMapFailure(const std::string& command, const std::string& map, const char* what) {
    const bool animate = command.rfind("animate", 0) == 0;
    const std::string out = outputPath(animate ? "cli_env_nothing_%d.exr" : "cli_env_nothing.exr");
    const std::string written = outputPath(animate ? "cli_env_nothing_0.exr" : "cli_env_nothing.exr");
    std::remove(written.c_str());
    CommandResult r = runIrad(command + " --environment " + map + " -o " + out);
    EXPECT_EQ(r.exitCode, 1) << command << "\n" << r.output;
    const std::string line = lastLine(r.output);
    EXPECT_EQ(line.rfind("irad: " + map + ": ", 0), 0u) << r.output;
    EXPECT_NE(line.find(what), std::string::npos) << line;
    EXPECT_FALSE(fileExists(written)) << command;
}

}  // namespace

TEST(CliEnvironment, BadMapsFailWithOneLineNamingTheFile) {
    const std::string truncated = outputPath("cli_env_truncated.exr");
    {
        std::ifstream in(writeSky("cli_env_whole.exr", 64, 32, 1.0f), std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        std::ofstream(truncated, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size() / 2));
    }
    for (const char* command : {"render", "reference", "animate"}) {
        const std::string c = std::string(command) + " " + (std::string(command) == "animate" ? "--frames 1 " : "") +
                              "--width 8 --height 8";
        expectMapFailure(c, outputPath("cli_env_missing.exr"), "no such file");
        expectMapFailure(c, truncated, "");
        expectMapFailure(c, writeSky("cli_env_nan.exr", 8, 4, 1.0f, NAN), "is not finite");
        expectMapFailure(c, writeSky("cli_env_black.exr", 8, 4, 0.0f), "texel sum is zero");
        expectMapFailure(c, writeSky("cli_env_negative.exr", 8, 4, 1.0f, -1.0f), "is negative");
    }
}

TEST(CliEnvironment, ASceneLitOnlyByTheSkyRenders) {
    const std::string sky = writeSky("cli_env_sky.exr", 16, 8, 1.0f);
    const std::string scene = dataPath("gltf/malformed/no_light.gltf");
    // Without the sky the error names the remedy.
    CommandResult none = runIrad("render " + scene + " " + kQuickRender + " -o " + outputPath("cli_env_none.exr"));
    EXPECT_EQ(none.exitCode, 1);
    EXPECT_NE(lastLine(none.output).find("--environment FILE"), std::string::npos) << none.output;
    const std::string exr = outputPath("cli_env_lit.exr");
    std::remove(exr.c_str());
    CommandResult r = runIrad("render " + scene + " " + kQuickRender + " --environment " + sky +
                              " --environment-strength 2 -o " + exr);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    auto image = irad::readExr(exr);
    ASSERT_TRUE(image.ok());
    double sum = 0;
    for (size_t i = 0; i < image->rgba.size(); i += 4) sum += image->rgba[i];
    EXPECT_GT(sum, 0.0);
    const std::string ref = outputPath("cli_env_lit_ref.exr");
    CommandResult reference = runIrad("reference " + scene + " --width 8 --height 8 --spp 4 --no-cache --environment " +
                                      sky + " -o " + ref);
    EXPECT_EQ(reference.exitCode, 0) << reference.output;
    CommandResult animate = runIrad("animate " + scene + " --frames 2 --width 8 --height 8 --paths-per-frame 4 --environment " +
                                    sky + " -o " + outputPath("cli_env_frame_%d.exr"));
    EXPECT_EQ(animate.exitCode, 0) << animate.output;
}

TEST(CliEnvironment, AMapThatIsNotTwoToOneIsAWarning) {
    const std::string sky = writeSky("cli_env_square.exr", 8, 8, 1.0f);
    CommandResult r = runIrad(std::string("render ") + kQuickRender + " --environment " + sky + " -o " +
                              outputPath("cli_env_square_render.exr"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("irad: warning: " + sky + ": the map is 8 x 8, not 2:1"), std::string::npos) << r.output;
}

TEST(CliEnvironment, UsageErrors) {
    CommandResult r = runIrad(std::string("render ") + kQuickRender + " --environment-strength 2 -o " +
                              outputPath("cli_env_usage.exr"));
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.output.find("--environment-strength needs --environment FILE"), std::string::npos) << r.output;
    CommandResult negative = runIrad(std::string("render ") + kQuickRender + " --environment x.exr --environment-strength -1");
    EXPECT_EQ(negative.exitCode, 2);
    EXPECT_NE(negative.output.find("--environment-strength expects a number >= 0"), std::string::npos);
    CommandResult shard = runIrad(std::string("render ") + kQuickRender + " --environment x.exr --shard 0/2 -o " +
                                  outputPath("cli_env_part.exr"));
    EXPECT_EQ(shard.exitCode, 2);
    EXPECT_NE(shard.output.find("--shard cannot be combined with --environment"), std::string::npos) << shard.output;
    for (const char* command : {"render --help", "reference --help", "animate --help"}) {
        CommandResult help = runIrad(command);
        EXPECT_NE(help.output.find("--environment FILE"), std::string::npos) << command;
    }
}
