// `irad bench` while it runs: the converged reference it traces first reports its progress
// with an estimate of the time left from its first second on, and a bench interrupted (Ctrl-C)
// exits 130 and leaves no output directory behind.
#include <gtest/gtest.h>

#include <string>
#include <sys/stat.h>

#include "test_support.h"

using irad::test::CommandResult;
using irad::test::contains;
using irad::test::iradBinary;
using irad::test::outputPath;
using irad::test::runCommand;

namespace {

bool exists(const std::string& path) {
    struct stat st;
    return stat(path.c_str(), &st) == 0;
}

TEST(CliBenchRun, AnInterruptedBenchLeavesNoDirectoryAndShowedItsProgress) {
    const std::string dir = outputPath("bench_interrupted");
    runCommand("rm -rf " + dir);
    // A reference of 16 x 16 pixels at 2 * 10^5 samples each takes minutes: SIGINT after 4 s
    // stops it while it traces.
    CommandResult r = runCommand("timeout --preserve-status -s INT 4 " + iradBinary() + " bench -o " + dir +
                                 " --no-cache --width 16 --height 16 --ref-spp 200000 --samplers halton");
    EXPECT_EQ(r.exitCode, 130) << r.output;
    EXPECT_FALSE(exists(dir)) << "the interrupted bench left " << dir;
    // Progress within its first seconds, with the time left.
    EXPECT_TRUE(contains(r.output, "reference: 0% (")) << r.output;
    EXPECT_TRUE(contains(r.output, " s left)")) << r.output;
}

}  // namespace
