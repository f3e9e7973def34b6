#include "output_files.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <map>
#include <sys/stat.h>
#include <unistd.h>
#include <unordered_map>

namespace irad::cli {
namespace fs = std::filesystem;
namespace {

// Links to links are followed as the kernel does, up to its own limit of 40.
constexpr int kMaxLinkHops = 40;

fs::path followFinalLinks(fs::path p) {
    std::error_code ec;
    for (int hop = 0; hop < kMaxLinkHops && fs::is_symlink(fs::symlink_status(p, ec)); ++hop) {
        fs::path target = fs::read_symlink(p, ec);
        if (ec) break;
        p = target.is_absolute() ? target : p.parent_path() / target;
    }
    return p;
}

std::string lowercaseExtension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

std::string extensionError(const OutputFile& out) {
    if (out.extension.empty() || lowercaseExtension(out.path) == out.extension) return {};
    const std::string given = fs::path(out.path).extension().string();
    const std::string what = given.empty() ? "has no extension" : "ends in " + given;
    if (out.extension == ".exr")
        return out.option + " " + out.path + ": " + what + ", but " + out.option +
               " is written as OpenEXR (HDR radiance); give it a .exr name" +
               (lowercaseExtension(out.path) == ".png" ? " and use --png for an sRGB preview" : "");
    return out.option + " " + out.path + ": " + what + ", but " + out.option + " is written as PNG; give it a " +
           out.extension + " name";
}

// Why no file can be created in `directory` ("" when one can): tried with a file of its own.
std::string whyNoFileIn(const fs::path& directory) {
    struct stat st;
    if (stat(directory.c_str(), &st) != 0)
        return errno == ENOENT ? "the directory " + directory.string() + " does not exist"
                               : directory.string() + ": " + std::strerror(errno);
    if (!S_ISDIR(st.st_mode)) return directory.string() + " is not a directory";
    const fs::path probe = directory / (".irad-write-test-" + std::to_string(getpid()));
    int fd = open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
    if (fd < 0) {
        if (errno == EEXIST) return {};  // a leftover of this process id: the directory takes files
        return "cannot create files in " + directory.string() + ": " + std::strerror(errno);
    }
    close(fd);
    unlink(probe.c_str());
    return {};
}

}  // namespace

std::string resolvedOutput(const std::string& path) {
    std::error_code ec;
    fs::path p = fs::absolute(fs::path(path), ec);
    if (ec) p = fs::path(path);
    p = followFinalLinks(p);
    fs::path canonical = fs::weakly_canonical(p, ec);
    return (ec ? p.lexically_normal() : canonical).string();
}

std::string outputUsageError(const std::vector<OutputFile>& outputs) {
    for (const OutputFile& out : outputs)
        if (std::string e = extensionError(out); !e.empty()) return e;
    // Each directory resolved once: animate may name a million frames in one directory.
    std::map<std::string, std::string> resolvedDirectories;
    std::unordered_map<std::string, size_t> seen;
    for (size_t i = 0; i < outputs.size(); ++i) {
        fs::path p = fs::path(outputs[i].path);
        std::string resolved;
        struct stat st;
        if (lstat(p.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
            resolved = resolvedOutput(outputs[i].path);
        } else {
            const std::string dir = p.parent_path().string();
            auto it = resolvedDirectories.find(dir);
            if (it == resolvedDirectories.end())
                it = resolvedDirectories.emplace(dir, resolvedOutput(dir.empty() ? "." : dir)).first;
            resolved = (fs::path(it->second) / p.filename()).lexically_normal().string();
        }
        // A file that exists already is known by its inode, so that hard links meet too.
        std::string key = resolved;
        struct stat file;
        if (stat(resolved.c_str(), &file) == 0)
            key = "inode " + std::to_string(file.st_dev) + ":" + std::to_string(file.st_ino);
        auto [where, inserted] = seen.emplace(key, i);
        if (!inserted)
            return outputs[where->second].option + " and " + outputs[i].option + " name the same file (" + resolved +
                   "): one would overwrite the other";
    }
    return {};
}

std::string outputWriteError(const std::vector<OutputFile>& outputs) {
    std::map<std::string, std::string> checkedDirectories;  // directory -> why not (empty: fine)
    for (const OutputFile& out : outputs) {
        const fs::path target(resolvedOutput(out.path));
        std::error_code ec;
        if (fs::is_directory(target, ec)) return out.path + ": cannot be written: it is a directory";
        const std::string dir = target.parent_path().string();
        auto it = checkedDirectories.find(dir);
        if (it == checkedDirectories.end()) it = checkedDirectories.emplace(dir, whyNoFileIn(target.parent_path())).first;
        if (!it->second.empty()) return out.path + ": cannot be written: " + it->second;
    }
    return {};
}

std::string directoryWriteError(const std::string& directory) {
    fs::path p(resolvedOutput(directory));
    std::error_code ec;
    if (fs::exists(p, ec)) {
        if (!fs::is_directory(p, ec)) return directory + ": cannot be used as the output directory: it is not a directory";
        std::string why = whyNoFileIn(p);
        return why.empty() ? std::string() : directory + ": cannot be written: " + why;
    }
    // mkdir -p will create p: its nearest existing ancestor must take new entries.
    fs::path ancestor = p.parent_path();
    while (!ancestor.empty() && !fs::exists(ancestor, ec) && ancestor != ancestor.root_path())
        ancestor = ancestor.parent_path();
    if (!fs::is_directory(ancestor, ec)) return directory + ": cannot be created: " + ancestor.string() + " is not a directory";
    if (access(ancestor.c_str(), W_OK | X_OK) != 0)
        return directory + ": cannot be created: " + ancestor.string() + ": " + std::strerror(errno);
    return {};
}

}  // namespace irad::cli
