// The bench's CSV: one row per measured point (`irad bench`), read back by
// `irad bench --from` and `irad render --target-error`.
//
// Columns (header row first; numbers in C locale; "" where a column does not apply):
//   kind             irad | pathtracer
//   factor           paths (the N series of a sampler), shadow-res, clamp, size, interleave (one factor varied
//                    around the base settings), base (a base point no series produced),
//                    pathtracer (the reference path tracer at increasing spp)
//   scene            scene name (builtin:cornell-box or the file given)
//   scene_hash       content hash of the scene (16 hex digits)
//   sampler          halton | hammersley | scrambled | random; "pathtracer" for the path tracer
//   paths            N (0 for the path tracer)
//   spp              samples per pixel of the path tracer (0 for irad)
//   width, height    image size
//   shadow_res       cube shadow-map face size (0 for the path tracer)
//   clamp            --clamp value (0: off)
//   max_bounces      -1: unlimited
//   seed             sampler seed (path tracer: its seed, never the reference's)
//   vpls, levels     VPLs made and VPL levels (0 for the path tracer)
//   walk_s, shadow_s, shading_s, resolve_s   RenderStats phases in seconds (0 for the path tracer)
//   total_s          wall time of the whole render (Renderer::render / renderReference), seconds
//   relRMSE, relRMSE_lit, relMSE, mean_ratio_{r,g,b}, mean_ratio_lit_{r,g,b}
//                    conventions.md §3 against the converged reference
//   relRMSE_lit_vs_base   one-factor rows only: relRMSE_lit of this image against the base
//                    settings' image at the same N (box-filtered down for size rows): the change
//                    this factor alone makes, free of the reference's noise
//   ref_spp          samples per pixel of the converged reference
//   interleave       --interleave tile side T (1: off; 1 when a CSV has no such column)
//   batch            --batch, VPLs a pass (the default, 32, when a CSV has no such column)
//   visibility_relRMSE_lit  the one-factor sweeps' base and shadow-res rows: relRMSE_lit of the
//                    image against the visibility oracle of its own VPLs (docs/visibility.md),
//                    the shadow maps' error alone beside relRMSE_lit's whole error
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "irad/renderer.h"
#include "irad/result.h"

namespace irad::cli {

struct BenchRow {
    std::string kind = "irad", factor = "paths", scene, sceneHash, sampler = "halton";
    uint64_t paths = 0, spp = 0;
    uint32_t width = 0, height = 0, shadowRes = 0;
    double clamp = 0;
    int maxBounces = -1;
    uint64_t seed = 0, vpls = 0;
    int levels = 0;
    double walkS = 0, shadowS = 0, shadingS = 0, resolveS = 0, totalS = 0;
    double relRmse = 0, relRmseLit = 0, relMse = 0;
    double meanRatio[3] = {0, 0, 0}, meanRatioLit[3] = {0, 0, 0};
    std::optional<double> relRmseLitVsBase;
    uint64_t refSpp = 0;
    uint32_t interleave = 1;
    uint32_t batch = RenderSettings{}.vplsPerBatch;
    // The shadow maps' error: relRMSE_lit against the visibility oracle of the same VPLs
    // (docs/visibility.md); measured on the one-factor sweeps' base and shadow-res rows.
    std::optional<double> visibilityRelRmseLit;
};

extern const char* kBenchCsvHeader;

std::string csvLine(const BenchRow& row);  // without the newline
Status writeBenchCsv(const std::vector<BenchRow>& rows, const std::string& path);
// Columns are found by name, in any order; extra columns are ignored. The message names the
// file, the line and the column of the first problem.
Result<std::vector<BenchRow>> readBenchCsv(const std::string& path);

struct TargetChoice {
    size_t index = 0;  // into the rows given (the CSV's data row is index + 1)
    bool found = false;
    size_t candidates = 0;  // irad rows considered
    std::optional<size_t> best;  // the lowest relRMSE_lit among them, when none meets the target
};

// The cheapest (smallest total_s; ties: lower relRMSE_lit, then earlier row) irad row with
// relRMSE_lit <= target among those of the given size and scene (empty scene: any).
TargetChoice cheapestMeeting(const std::vector<BenchRow>& rows, double target, uint32_t width, uint32_t height,
                             const std::string& scene = {});

// The largest image size among the irad rows (the bench's base size).
void largestSize(const std::vector<BenchRow>& rows, uint32_t& width, uint32_t& height);

// "halton N=1024 shadow-res 256 clamp 0 at 256x256" and the equivalent render options.
std::string describeSettings(const BenchRow& row);
std::string renderOptions(const BenchRow& row);

}  // namespace irad::cli
