// The irad subcommands' options (conventions.md §4), declared on CLI11 (command_line.h).
// Parsing never exits: it fills the options or gives a one-line reason.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench.h"
#include "environment_option.h"

#include "irad/reference.h"
#include "irad/renderer.h"
#include "irad/shard.h"

namespace irad::cli {

struct RenderOptions {
    std::string scene;  // empty: the built-in Cornell box; "builtin:NAME" for other built-ins
    std::string output;  // without -o: named after the built-in scene (finishRender)
    std::string png;    // empty: none (with no arguments at all: cornell.png)
    float exposure = 0;
    bool validation = false;
    RenderSettings settings;
    // Without --paths (and --bench-csv, --shard, --oracle, --compensate, which render a fixed N)
    // the render is progressive: replicates of `replicatePaths` paths are added until irad's
    // estimate is at most targetError or the time budget is spent (render_estimate.h).
    bool progressive = true;
    double targetError = 0.1;  // --target-error E
    double timeBudget = 60;    // --time S, seconds
    // --replicate-paths n; not given, it is raised where the walk's truncation in replicates of
    // n paths would exceed a third of the target (render_estimate.h).
    uint32_t replicatePaths = 32;
    bool replicatePathsGiven = false;
    // --replicates K: the replicates that estimate a fixed-N render's error, ceil(N / K) paths each.
    uint32_t replicates = 8;
    std::string errorImage;  // --error-image FILE.png: the per-pixel estimate (empty: none)
    // --target-error E --bench-csv CSV: the cheapest setting of the bench CSV reaching
    // relRMSE_lit <= E replaces --paths, --sampler, --shadow-res, --clamp, --interleave and
    // --batch (which may then not be given), and renders that fixed N.
    std::string benchCsv;  // empty: no bench choice
    // --compensate SPP: add Kollig & Keller's compensation of the clamp, traced with SPP gather
    // paths per pixel (0: none).
    uint32_t compensateSpp = 0;
    // --oracle FILE: also write the same VPLs' image with ray-traced visibility (empty: none).
    std::string oracle;
    // --shard k/K: render only shard k of K into a part file for `irad merge` (irad/shard.h).
    std::optional<Shard> shard;
    EnvironmentOption environment;  // --environment FILE, --environment-strength S
};

struct ReferenceOptions {
    std::string scene;
    std::string output;
    bool validation = false;
    bool useCache = true;
    std::optional<double> time;  // --time: pose the scene at this time first (irad/animation.h)
    ReferenceSettings settings;
    EnvironmentOption environment;
};

struct CompareOptions {
    std::string image, reference, errorImage;
};

// Each declares a subcommand's options on `app`, bound to `out`, and returns the subcommand.
CLI::App* addRenderCommand(CLI::App& app, RenderOptions& out);
CLI::App* addReferenceCommand(CLI::App& app, ReferenceOptions& out);
CLI::App* addCompareCommand(CLI::App& app, CompareOptions& out);
CLI::App* addBenchCommand(CLI::App& app, BenchOptions& out);

// The options `irad render` and `irad animate` share, declared alike for both: image size,
// sampler, seed, bounces, clamp, shadow resolution, camera, batch and the environment.
void addSharedRenderOptions(CLI::App& command, RenderSettings& settings, EnvironmentOption& environment);

// After parsing: what the options given together mean, and the reason when they do not go
// together (else empty). `noArguments`: `irad render` alone, which also writes cornell.png.
std::string finishRender(const CLI::App& command, bool noArguments, RenderOptions& out);
std::string finishReference(const CLI::App& command, const ReferenceOptions& out);
std::string finishBench(const CLI::App& command, BenchOptions& out);

// "see irad render --help" (command "" : "see irad --help"), the line after a usage error.
std::string seeHelp(const std::string& command);

}  // namespace irad::cli
