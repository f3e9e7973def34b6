#include "image/write_target.h"

#include <filesystem>
#include <unistd.h>

namespace irad {

std::string writeTarget(const std::string& path) {
    namespace fs = std::filesystem;
    fs::path p(path);
    std::error_code ec;
    // The kernel's own limit on links followed in one lookup.
    for (int hop = 0; hop < 40 && fs::is_symlink(fs::symlink_status(p, ec)); ++hop) {
        fs::path target = fs::read_symlink(p, ec);
        if (ec) break;
        p = target.is_absolute() ? target : p.parent_path() / target;
    }
    return p.string();
}

std::string temporaryFor(const std::string& target) { return target + ".tmp-" + std::to_string(getpid()); }

}  // namespace irad
