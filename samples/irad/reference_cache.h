// The cache of converged references (`irad reference`, `irad bench`): an EXR per content hash of
// (scene data, width, height, spp, max bounces, camera, seed, version of the reference code), in
// $IRAD_CACHE_DIR, else $XDG_CACHE_HOME/irad, else ~/.cache/irad.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "irad/image.h"
#include "irad/reference.h"
#include "irad/result.h"
#include "irad/scene.h"

namespace irad::cli {

// The cache directory (not created); empty when no variable gives one.
std::string cacheDirectory();
// Creates the directory and its parents; false (with errno) if that fails.
bool makeDirectories(const std::string& path);

uint64_t referenceKey(uint64_t sceneHash, const ReferenceSettings& settings);
std::string referenceCachePath(const std::string& sceneName, uint64_t sceneHash, const ReferenceSettings& settings);

// Where `irad bench` leaves a copy of its CSV for `irad render --target-error` (per scene content).
std::string benchCachePath(const std::string& sceneName, uint64_t sceneHash);

struct ReferenceImage {
    Image image;
    bool cacheHit = false;
    std::string cachePath;  // where it was found or stored; empty when not cached
    double seconds = 0;     // rendering (or reading) time
};

// Reads the cached reference or renders and stores it. `log` receives one line per event
// ("reference: cache hit <path>", "reference: cached <path>", a warning if the cache cannot be
// written); useCache = false renders and stores nothing.
Result<ReferenceImage> cachedReference(const Scene& scene, const std::string& sceneName,
                                       const ReferenceSettings& settings, bool useCache,
                                       const std::function<void(double)>& progress,
                                       const std::function<void(const std::string&)>& log);

}  // namespace irad::cli
