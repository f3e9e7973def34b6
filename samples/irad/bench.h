// `irad bench`: sweeps the settings that trade speed for accuracy, measures every point against
// the converged (cached) reference, and writes bench.csv, bench.png and summary.txt.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bench_csv.h"
#include "irad/renderer.h"

namespace irad::cli {

struct BenchOptions {
    std::string scene;  // empty: the built-in Cornell box
    std::string outDir = "bench";
    uint32_t width = 256, height = 256;
    bool sizeGiven = false;  // --width/--height given (picks the rows --target-error --from considers)
    std::vector<SamplerKind> samplers{SamplerKind::Halton, SamplerKind::Hammersley, SamplerKind::Scrambled,
                                      SamplerKind::Random};
    uint64_t minPaths = 4, maxPaths = 16384;  // the N series: minPaths, 2 minPaths, ... <= maxPaths
    double maxSeconds = 15;                    // points predicted to take longer are skipped
    uint32_t basePaths = RenderSettings{}.paths;  // N of the one-factor sweeps
    uint32_t floorPaths = 1024;                   // also run them at this N (0: no)
    std::vector<uint32_t> shadowResValues{32, 64, 128, 512, 1024};
    std::vector<float> clampValues{0.01f, 0.03f, 0.1f, 0.3f};  // 0 (off) is added to a non-empty list when the base clamps
    std::vector<uint32_t> sizeDivisors{2, 4};  // image sizes base/d
    std::vector<uint32_t> interleaveValues{2, 4};  // --interleave tile sides (the base's own is skipped)
    // The settings every series and sweep starts from: --shadow-res, --clamp, --interleave and
    // --batch set them (default: the renderer's); size, N and seed come from the fields above.
    RenderSettings base;
    uint32_t refSpp = 2048;
    int64_t ptMaxSpp = -1;  // path-tracer curve up to this spp; -1: refSpp / 4; 0: none
    int repeat = 1;         // render each point this many times, keep the fastest
    uint64_t seed = 0;
    bool validation = false;
    bool useCache = true;
    std::optional<double> targetError;
    std::string fromCsv;  // with targetError: no sweep, read this CSV
};

int runBench(const BenchOptions& options);

// Prints the cheapest row of `rows` reaching relRMSE_lit <= target at the given size (and the
// render options that reproduce it); returns 0, or 1 with a one-line reason when none does.
int reportTarget(const std::vector<BenchRow>& rows, double target, uint32_t width, uint32_t height,
                 const std::string& csvName);

// Least-squares slope of log y against log x over the points with x, y > 0.
struct Fit {
    double slope = 0, intercept = 0;
    size_t points = 0;
};
Fit fitLogLog(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace irad::cli
