// The files the command line writes: each output must carry the extension of what is written
// into it, no two may be one file, every one is checked to be creatable before any work (and
// nothing is written when one is not), a default output is named after its scene, and an
// output given as a symbolic link is written through.
#include <gtest/gtest.h>

#include <cstdio>
#include <dirent.h>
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
using irad::test::iradBinary;
using irad::test::kQuickRender;
using irad::test::outputPath;
using irad::test::runCommand;
using irad::test::runIrad;

namespace {

// An empty directory under the test output for one test's files (links and files removed).
std::string freshDirectory(const std::string& name) {
    std::string dir = outputPath(name);
    mkdir(dir.c_str(), 0755);
    if (DIR* d = opendir(dir.c_str())) {
        while (dirent* e = readdir(d))
            if (e->d_name[0] != '.') unlink((dir + "/" + e->d_name).c_str());
        closedir(d);
    }
    return dir;
}

std::set<std::string> filesIn(const std::string& dir) {
    std::set<std::string> names;
    if (DIR* d = opendir(dir.c_str())) {
        while (dirent* e = readdir(d))
            if (e->d_name[0] != '.') names.insert(e->d_name);
        closedir(d);
    }
    return names;
}

bool isSymlink(const std::string& path) {
    struct stat st;
    return lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode);
}

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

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
