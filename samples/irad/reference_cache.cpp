#include "reference_cache.h"

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sys/stat.h>

#include "irad/reference.h"
#include "scene_source.h"

namespace irad::cli {

std::string cacheDirectory() {
    if (const char* d = std::getenv("IRAD_CACHE_DIR"); d && *d) return d;
    if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d) return std::string(d) + "/irad";
    if (const char* d = std::getenv("HOME"); d && *d) return std::string(d) + "/.cache/irad";
    return {};
}

bool makeDirectories(const std::string& path) {
    if (path.empty()) return false;
    for (size_t pos = 1;; ++pos) {
        pos = path.find('/', pos);
        std::string prefix = path.substr(0, pos);
        if (mkdir(prefix.c_str(), 0755) != 0 && errno != EEXIST) return false;
        if (pos == std::string::npos) break;
    }
    struct stat st;
    return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

uint64_t referenceKey(uint64_t sceneHash, const ReferenceSettings& s) {
    Hasher h;
    h.text("irad-reference-cache/1").text(referenceCodeVersion());
    h.u64(sceneHash).u64(s.width).u64(s.height).u64(s.samplesPerPixel).i64(s.maxDepth).i64(s.camera).u64(s.seed);
    h.i64(int64_t(s.brdf));
    return h.digest();
}

namespace {

// A readable file-name stem: "builtin:cornell-box" -> "cornell-box", "/a/b/room.glb" -> "room".
std::string stem(const std::string& sceneName) {
    std::string s = sceneName;
    if (s.rfind("builtin:", 0) == 0) s = s.substr(8);
    if (size_t slash = s.find_last_of('/'); slash != std::string::npos) s = s.substr(slash + 1);
    if (size_t dot = s.find_last_of('.'); dot != std::string::npos && dot > 0) s = s.substr(0, dot);
    for (char& c : s)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) c = '_';
    return s.empty() ? "scene" : s;
}

bool fileExists(const std::string& path) {
    struct stat st;
    return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

double secondsSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

std::string referenceCachePath(const std::string& sceneName, uint64_t sceneHash, const ReferenceSettings& s) {
    std::string dir = cacheDirectory();
    if (dir.empty()) return {};
    return dir + "/reference-" + stem(sceneName) + "-" + std::to_string(s.width) + "x" + std::to_string(s.height) +
           "-" + std::to_string(s.samplesPerPixel) + "spp-" + hex64(referenceKey(sceneHash, s)) + ".exr";
}

std::string benchCachePath(const std::string& sceneName, uint64_t sceneHash) {
    std::string dir = cacheDirectory();
    if (dir.empty()) return {};
    return dir + "/bench-" + stem(sceneName) + "-" + hex64(sceneHash) + ".csv";
}

Result<ReferenceImage> cachedReference(const Scene& scene, const std::string& sceneName,
                                       const ReferenceSettings& settings, bool useCache,
                                       const std::function<void(double)>& progress,
                                       const std::function<void(const std::string&)>& log) {
    ReferenceImage out;
    auto start = std::chrono::steady_clock::now();
    const uint64_t sceneHash = sceneContentHash(scene);
    std::string path = useCache ? referenceCachePath(sceneName, sceneHash, settings) : std::string();
    if (useCache && path.empty() && log) log("reference: no cache directory (set IRAD_CACHE_DIR or HOME)");
    if (!path.empty() && fileExists(path)) {
        auto cached = readExr(path);
        if (cached && cached->width == settings.width && cached->height == settings.height) {
            out.image = std::move(*cached);
            out.cacheHit = true;
            out.cachePath = path;
            out.seconds = secondsSince(start);
            if (log) log("reference: cache hit " + path);
            return out;
        }
        if (log) log("reference: ignoring unreadable cache entry " + path);
    }
    auto image = renderReference(scene, settings, progress);
    if (!image) return image.status();
    out.image = std::move(*image);
    out.seconds = secondsSince(start);
    if (path.empty()) return out;
    std::string dir = path.substr(0, path.find_last_of('/'));
    if (!makeDirectories(dir)) {
        if (log) log("reference: cannot create cache directory " + dir + ": " + std::strerror(errno));
        return out;
    }
    if (Status s = writeExr(out.image, path); !s) {
        if (log) log("reference: cannot cache: " + s.message());
        return out;
    }
    // What the key was made of, for a person looking into the cache.
    std::ofstream note(path.substr(0, path.size() - 4) + ".txt");
    note << "scene " << sceneName << "\nscene_hash " << hex64(sceneHash) << "\nwidth " << settings.width
         << "\nheight " << settings.height << "\nspp " << settings.samplesPerPixel << "\nmax_bounces "
         << settings.maxDepth << "\ncamera " << settings.camera << "\nseed " << settings.seed << "\nreference_code "
         << referenceCodeVersion() << "\nrender_seconds " << out.seconds << "\n";
    out.cachePath = path;
    if (log) log("reference: cached " + path);
    return out;
}

}  // namespace irad::cli
