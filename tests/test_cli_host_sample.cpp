// The host sample is what host engines copy from: it answers --help without writing anything,
// refuses what it does not understand with one line, and names the Vulkan call that failed
// and its VkResult. (Its render itself is the HostSample test, with validation on.)
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include "test_support.h"

using irad::test::CommandResult;
using irad::test::contains;
using irad::test::fileExists;
using irad::test::filesIn;
using irad::test::outputPath;
using irad::test::runCommand;

namespace {

#ifdef IRAD_HOST_SAMPLE_PATH

// The sample as built, or IRAD_HOST_SAMPLE (as IRAD_BIN replaces irad).
std::string hostSample() {
    const char* v = std::getenv("IRAD_HOST_SAMPLE");
    return v ? v : IRAD_HOST_SAMPLE_PATH;
}

// Runs the sample in `dir`, so that whatever it writes lands there.
CommandResult runHostSample(const std::string& dir, const std::string& args, const std::string& env = "") {
    mkdir(dir.c_str(), 0755);
    return runCommand("cd " + dir + " && " + env + " " + hostSample() + " " + args);
}

TEST(CliHostSample, HelpPrintsTheUsageAndWritesNothing) {
    const std::string dir = outputPath("host_help");
    for (const std::string& f : filesIn(dir)) std::remove((dir + "/" + f).c_str());
    for (const char* arg : {"--help", "-h"}) {
        CommandResult r = runHostSample(dir, arg);
        EXPECT_EQ(r.exitCode, 0) << r.output;
        EXPECT_TRUE(contains(r.output, "usage: irad_host_sample [OUT.exr]")) << r.output;
    }
    EXPECT_TRUE(filesIn(dir).empty()) << "--help wrote " << *filesIn(dir).begin();
}

TEST(CliHostSample, WrongArgumentsAreOneLineUsageErrors) {
    const std::string dir = outputPath("host_usage");
    for (const std::string& f : filesIn(dir)) std::remove((dir + "/" + f).c_str());
    struct Case {
        const char* args;
        const char* reason;
    } cases[] = {{"--frobnicate", "unknown option '--frobnicate'"},
                 {"a.exr b.exr", "takes one output file"},
                 {"out.png", "give it a .exr name"}};
    for (const Case& c : cases) {
        CommandResult r = runHostSample(dir, c.args);
        EXPECT_EQ(r.exitCode, 2) << c.args << "\n" << r.output;
        EXPECT_EQ(r.output, "host: " + r.output.substr(6, r.output.find('\n') - 6) + "\nsee irad_host_sample --help\n");
        EXPECT_TRUE(contains(r.output, c.reason)) << r.output;
    }
    EXPECT_TRUE(filesIn(dir).empty());
}

TEST(CliHostSample, AFailedVulkanCallIsNamedWithItsResult) {
    const std::string dir = outputPath("host_no_driver");
    CommandResult r = runHostSample(dir, "out.exr",
                                    "VK_ICD_FILENAMES=/nonexistent/icd.json VK_DRIVER_FILES=/nonexistent/icd.json");
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_TRUE(contains(r.output, "host: vkCreateInstance failed: VK_ERROR_INCOMPATIBLE_DRIVER") ||
                contains(r.output, "host: vkEnumeratePhysicalDevices failed") || contains(r.output, "no Vulkan device"))
        << r.output;
    EXPECT_FALSE(fileExists(dir + "/out.exr"));
}

#else
TEST(CliHostSample, NotBuilt) { GTEST_SKIP() << "irad_host_sample is not part of this build"; }
#endif

}  // namespace
