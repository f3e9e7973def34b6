#include "test_support.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>
#include <sys/wait.h>

namespace irad::test {

static std::string envOr(const char* name, const char* fallback) {
    const char* v = std::getenv(name);
    return v ? v : fallback;
}

std::string dataPath(const std::string& relative) {
    return envOr("IRAD_TEST_DATA", IRAD_TEST_DATA_DIR) + "/" + relative;
}

std::string outputPath(const std::string& relative) {
    return envOr("IRAD_TEST_OUTPUT", IRAD_TEST_OUTPUT_DIR) + "/" + relative;
}

std::string iradBinary() { return envOr("IRAD_BIN", IRAD_BIN_PATH); }

CommandResult runCommand(const std::string& commandLine) {
    CommandResult result;
    FILE* pipe = popen((commandLine + " 2>&1").c_str(), "r");
    if (!pipe) return result;
    std::array<char, 4096> buffer;
    size_t n;
    while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
    int status = pclose(pipe);
    result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

CommandResult runIrad(const std::string& args) { return runCommand(iradBinary() + " " + args); }

bool fileExists(const std::string& path) {
    struct stat st;
    return stat(path.c_str(), &st) == 0;
}

std::string lastLine(const std::string& text) {
    std::string t = text;
    while (!t.empty() && t.back() == '\n') t.pop_back();
    size_t nl = t.rfind('\n');
    return nl == std::string::npos ? t : t.substr(nl + 1);
}

std::string freshDirectory(const std::string& name) {
    const std::string dir = outputPath(name);
    mkdir(dir.c_str(), 0755);
    if (DIR* d = opendir(dir.c_str())) {
        while (dirent* e = readdir(d))
            if (e->d_name[0] != '.') {
                const std::string path = dir + "/" + e->d_name;
                if (std::remove(path.c_str()) != 0) rmdir(path.c_str());
            }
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

Image readOrFail(const std::string& path) {
    auto image = readExr(path);
    EXPECT_TRUE(image.ok()) << image.message();
    return image.ok() ? *image : Image();
}

}  // namespace irad::test
