// Paths and helpers shared by the tests; CTest sets the environment (tests/CMakeLists.txt).
#pragma once

#include <set>
#include <string>

#include "irad/image.h"

namespace irad::test {

std::string dataPath(const std::string& relative);    // under tests/
std::string outputPath(const std::string& relative);  // under the build's tests/output
std::string iradBinary();                              // build/bin/irad

struct CommandResult {
    int exitCode = -1;
    std::string output;  // stdout and stderr together
};
// Runs a shell command line, capturing its output.
CommandResult runCommand(const std::string& commandLine);
// Runs build/bin/irad with these arguments.
CommandResult runIrad(const std::string& args);

// A small, quick render of the built-in box: `irad render` options.
inline constexpr const char* kQuickRender = "--width 24 --height 24 --paths 16 --shadow-res 16";

bool fileExists(const std::string& path);
// An empty directory under the build's tests/output for one test's files: what an earlier run
// left there (files, links, empty folders) is removed.
std::string freshDirectory(const std::string& name);
// The names in a directory, "." and ".." and hidden files left out.
std::set<std::string> filesIn(const std::string& dir);
// The EXR at path; a failed read fails the test (and gives an empty image).
Image readOrFail(const std::string& path);
inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }
// The last line of a command's output, without its newline.
std::string lastLine(const std::string& text);

}  // namespace irad::test
