// Sharded rendering: one render's VPLs split into K disjoint parts that separate processes (or
// machines) render, and whose sum is the render.
//
// The unit of a shard is the pass: a render of V VPLs draws P passes, VPL i in pass i mod P, and
// pass p samples the pixel through the sub-pixel jitter of the step at which it is rendered and
// adds 1/P of the directly seen emission (irad/session.h). Shard k of K runs the same
// deterministic walk as the whole render, keeps the passes [floor(k P / K), floor((k + 1) P / K))
// with their VPLs, their jitters, their interleaving classes and their share of the emission,
// and renders only those. The accumulations of the K parts therefore add up to the whole
// render's accumulation, term for term; only the order of the float additions differs. More
// shards than passes leave some shards empty (their part is zero).
//
// A part holds the unnormalised accumulation, before the resolve. With interleaved sampling the
// resolve's filter also reads the emission accumulated apart and the G-buffer of the render's
// last pass; the part that rendered that pass carries the G-buffer, every part its emission.
// Renderer::resolvePart runs the renderer's own resolve (shaders/resolve.comp) on a sum of parts.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "irad/image.h"
#include "irad/renderer.h"
#include "irad/result.h"

namespace irad {

struct Shard {
    uint32_t index = 0;  // k, 0 <= k < count
    uint32_t count = 1;  // K
};

// "k/K" with 0 <= k < K <= 1e6, e.g. "3/8"; the reason otherwise.
Result<Shard> parseShard(const std::string& text);

struct RenderPart {
    Shard shard;
    uint32_t width = 0, height = 0;
    uint32_t interleave = 1;  // RenderSettings::interleave of the render
    uint32_t passes = 0;      // P, the whole render's passes
    uint32_t firstPass = 0;   // this part's passes are [firstPass, firstPass + passCount)
    uint32_t passCount = 0;
    uint64_t vplCount = 0;       // this part's VPLs
    uint64_t totalVplCount = 0;  // the whole render's
    // A hash of the whole walk's VPLs (every part computes it from the same walk), so that parts
    // whose walks differed (another build, another machine's rounding) are not summed.
    uint64_t vplSetHash = 0;
    // The resolve filter's footprint: the camera position and a pixel's angular size.
    float cameraPosition[3] = {0, 0, 0};
    float pixelAngle = 0;
    // RGB: this part's VPL light, and without interleaving its passes' share of the directly seen
    // emission; A: their share of the coverage. Summed over the parts: the render's
    // accumulation, which the resolve turns into the image.
    Image accumulation;
    // Interleaving only (else empty): this part's share of the emission seen directly (RGB) and
    // of the coverage (A), which the resolve adds after its filter.
    Image emission;
    // Interleaving only, in the part that rendered the render's last pass (else empty): the
    // G-buffer of that pass that the resolve's filter reads: position + coverage, shading normal,
    // albedo, emission (RGBA each).
    std::vector<Image> gbuffer;
    // What identifies the render: every part of one render has the same entries, and merging
    // refuses parts whose entries differ. renderPart fills "version", "settings", "vpl-set",
    // "size", "passes" and "shards"; a caller adds what it knows (the CLI: the scene's content
    // hash). Stored in the part file as string attributes "irad.<key>".
    std::map<std::string, std::string> identity;
    // Informative entries, not compared (scene name, device, render seconds).
    std::map<std::string, std::string> info;
};

// The text that identifies a render's settings, one "key=value" per setting in a fixed order
// (floats with 9 significant digits, so that equal text means equal settings), e.g.
// "width=512 height=512 paths=256 sampler=halton ...".
std::string settingsText(const RenderSettings& settings);
// 16 hexadecimal digits of a 64-bit FNV-1a hash of the text.
std::string hashText(const std::string& text);
// irad's version (the CMake project version) and a hash of the engine's sources and shaders
// taken at build time, e.g. "0.1.0+3f2a...": parts from two builds are not merged.
std::string iradVersion();

// An OpenEXR file: channels R, G, B, A (the accumulation), emission.R ... emission.A and
// gbuffer.<target>.R ... when present, 32-bit float, ZIP; the part's numbers and identity as
// header attributes "irad.*", and a hash of every channel's data, which readPart checks.
// Written to a temporary name and renamed, so a file of that name is always a whole part.
Status writePart(const RenderPart& part, const std::string& path);
// Fails, naming the file, on anything that is not a whole irad part: not OpenEXR, truncated,
// no irad attributes, missing channels, data that does not match its hash.
Result<RenderPart> readPart(const std::string& path);
// The same checks of the header only (its numbers and identity; the images stay empty).
Result<RenderPart> readPartHeader(const std::string& path);

// The sum of a render's parts, part by part (a merge holds one part in memory at a time):
// add() checks each part against the first one added (the same render: identity, numbers,
// sizes; a shard not seen before) and adds it in double; result() checks that every shard of
// the render came and gives the sum, ready for Renderer::resolvePart. Every refusal is one line
// naming the file and what is wrong: another render (which identity entry differs, and how), a
// duplicated shard, a missing shard, counts that do not fit.
class PartSum {
public:
    PartSum();
    ~PartSum();
    PartSum(const PartSum&) = delete;
    PartSum& operator=(const PartSum&) = delete;

    Status add(const RenderPart& part, const std::string& path);
    Result<RenderPart> result() const;
    size_t partsAdded() const;

private:
    struct State;
    std::unique_ptr<State> state_;
};

}  // namespace irad
