#include "cli_args.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <algorithm>
#include <functional>
#include <map>

#include "arg_parsing.h"

namespace irad::cli {

const char* kMainUsage =
    "usage: irad <command> [options]\n"
    "  render     instant radiosity render of a glTF scene (or the built-in Cornell box)\n"
    "  reference  converged CPU path-traced reference of the same scene\n"
    "  compare    error of an image against a reference (conventions.md §3)\n"
    "  bench      speed versus accuracy: sweep the settings, measure, plot, pick a target error\n"
    "  animate    frames of an animated scene over time (Keller's dynamic instant radiosity)\n"
    "  merge      sum the parts of a sharded render (render --shard k/K) into its image\n"
    "Run 'irad <command> --help' for a command's options. Options take their value as the next\n"
    "argument or attached (--width=64); '--' ends the options.\n";

const char* kRenderUsage =
    "usage: irad render [SCENE] -o OUT.exr [options]\n"
    "  Options take their value as the next argument or attached (--width=64); '--' ends the options.\n"
    "  SCENE               .gltf/.glb file, or builtin:cornell-box (default), builtin:furnace,\n"
    "                      builtin:point-light-sphere, builtin:door, builtin:animated-cornell-box,\n"
    "                      builtin:cornell-spheres-10k, -100k or -1m (9 spheres of that many\n"
    "                      triangles in all)\n"
    "  -o, --output FILE   OpenEXR output, RGBA float; must end in .exr (default: named after the built-in\n"
    "                      scene, cornell.exr for the Cornell box). A symbolic link is written through\n"
    "  --png FILE          sRGB preview beside it, a .png name (default cornell.png when run with no\n"
    "                      arguments). Every output is checked before any work: a bad or shared path is\n"
    "                      refused and nothing is written\n"
    "  --oracle FILE.exr   also write the visibility oracle: the same VPLs, clamp, BRDF and jitter with\n"
    "                      every shadow ray traced on the CPU (Embree) instead of looked up in a shadow\n"
    "                      map, and print the shadow maps' error against it (visibility: relRMSE_lit E)\n"
    "  --exposure E        preview exposure in stops (default 0)\n"
    "  --width W --height H  image size (default 512 x 512)\n"
    "  --paths N           render exactly N light paths (a fixed N); without it the render is\n"
    "                      progressive: scrambled replicates are added until irad's own error estimate\n"
    "                      reaches --target-error or --time runs out, whichever comes first\n"
    "  --target-error E    progressive: stop once the estimated relRMSE_lit is <= E (default 0.1)\n"
    "  --time S            progressive: stop before a replicate would end past S seconds (default 60)\n"
    "  --replicate-paths n progressive: light paths per replicate (default 32, raised where the\n"
    "                      levels its walk leaves out would hold more than E/3 of the light)\n"
    "  --replicates K      fixed N: the error estimate's replicates, ceil(N / K) paths each, rendered\n"
    "                      after the image (default 8, at least 4)\n"
    "  --error-image F.png the per-pixel error estimate on irad compare's error-image ramp\n"
    "  Every render ends with the line 'estimate: relRMSE_lit E' (on stdout), irad's estimate of its\n"
    "  relRMSE_lit against the converged image, from independently scrambled replicates; E is also\n"
    "  stored in the EXR header (irad_estimate.relRMSE_lit). It sees noise, not the bias that every\n"
    "  replicate shares (clamp, shadow-map resolution, interleave filter; docs/error-estimate.md)\n"
    "  --sampler S         halton | hammersley | scrambled | random (default halton)\n"
    "  --seed S            seed of the scrambled and random samplers (default 0)\n"
    "  --max-bounces B     reflections on the way to the camera; 0: emitters only (default: no limit)\n"
    "  --max-vpls M        VPL budget (default 10 N, which does not bind for rho-bar <= 0.9)\n"
    "  --clamp C           bound G <= 1/(C R)^2, R the scene radius, 0..2; 0: off (default 0.1)\n"
    "  --clamp-kind K      geometry: G <= 1/(C R)^2 (default) | distance: d >= C R in G (Mitsuba's)\n"
    "  --compensate SPP    add back what the clamp removed (Kollig & Keller 2004), traced on the CPU\n"
    "                      with SPP gather paths per pixel (default 0: off)\n"
    "  --brdf B            receivers' BRDF: auto (what the materials ask for; default) | diffuse |\n"
    "                      gltf (Lambert + GGX metallic-roughness); VPLs stay diffuse\n"
    "  --vpl-placement P   light (Keller's walk; default) | view (resampled from camera sub-paths,\n"
    "                      Segovia et al. 2006) | prune (drop VPLs no visible point receives) |\n"
    "                      auto (a pre-pass picks light or view; the log says why)\n"
    "  --shadow-res R      cube shadow-map face size (default 256)\n"
    "  --shadow-lod on|off large meshes' shadows simplified and in chunks, as far as each VPL's\n"
    "                      texels allow (default on); off draws every triangle into every map\n"
    "  --camera K          which glTF camera (default 0)\n"
    "  --interleave T      interleaved sampling over T x T pixel tiles, 1..4: each pixel shades 1/T^2\n"
    "                      of the VPLs, a geometry-aware filter restores the rest (default 1: off)\n"
    "  --batch K           VPLs shaded per pass (default 32; raised when it would take more than\n"
    "                      4096 passes, which float32 accumulation could not sum to 1e-4)\n"
    "  --bench-csv FILE    with --target-error E: render the cheapest setting of this 'irad bench' CSV\n"
    "                      measured at relRMSE_lit <= E (a fixed N): it sets --paths, --sampler,\n"
    "                      --shadow-res, --clamp, --interleave and --batch (do not give them); rows\n"
    "                      at this image size are used, else those of the CSV's largest size\n"
    "  --shard k/K         render only shard k (0 <= k < K) of K into -o PART.exr, for 'irad merge'\n"
    "                      (docs/cluster.md)\n"
    IRAD_ENVIRONMENT_USAGE
    "  --validation        enable the Vulkan validation layer (also IRAD_VALIDATION=1)\n";

const char* kReferenceUsage =
    "usage: irad reference [SCENE] -o OUT.exr [options]\n"
    "  --width W --height H  image size (default 512 x 512)\n"
    "  --spp S             samples per pixel (default 256)\n"
    "  --max-bounces B     at most B reflections (default: no limit)\n"
    "  --brdf B            camera-visible surface's BRDF: auto (default) | diffuse | gltf\n"
    "  --camera K --seed S --threads T\n"
    "  --time T            pose an animated scene at T seconds first (default: as loaded, the rest pose)\n"
    IRAD_ENVIRONMENT_USAGE
    "  --no-cache          neither read nor store the cache\n"
    "  The image is cached by a content hash of (scene data, size, spp, max bounces, BRDF, camera, seed,\n"
    "  reference code version) in $IRAD_CACHE_DIR, else $XDG_CACHE_HOME/irad, else ~/.cache/irad;\n"
    "  a later identical request copies the cached image ('reference: cache hit PATH').\n";

const char* kCompareUsage =
    "usage: irad compare IMAGE.exr REFERENCE.exr [--error-image ERR.png]\n"
    "  Prints, one per line (x the image, r the reference, over R, G and B; r-bar the mean of r):\n"
    "  relRMSE         sqrt(mean (x - r)^2) / r-bar over all pixels\n"
    "  relRMSE_lit     the same over the lit pixels: those whose largest reference channel is at most\n"
    "                  4x the reference's 95th percentile (directly seen emitters left out); the\n"
    "                  headline figure\n"
    "  relMSE          mean (x - r)^2 / (r^2 + (0.1 r-bar)^2): relative, robust to bright pixels\n"
    "  mean_ratio      x-bar / r-bar per channel, whole image; mean_ratio_lit: over the lit pixels\n"
    "                  (energy lost below 1, gained above)\n"
    "  lit_fraction    the share of pixels in the lit set\n"
    "  max_abs_error   the largest |x - r| over the channels, and its pixel (x y, from the top left)\n"
    "  --error-image ERR.png  a false-colour map (.png) of e = mean over RGB of |x - r| / (r + 0.1 r-bar):\n"
    "                  black e = 0, blue 0.25, green 0.5, yellow 0.75, white e >= 1 (and NaN),\n"
    "                  brighter where the error is larger\n";

const char* kBenchUsage =
    "usage: irad bench [SCENE] [-o DIR] [options]\n"
    "  Sweeps the settings that trade speed for accuracy and measures each point against the\n"
    "  converged reference (rendered once, then cached like 'irad reference'): the N series\n"
    "  (N, 2N, ...) of every sampler, the path tracer at 1, 2, 4, ... spp (seeds other than the\n"
    "  reference's), and one factor at a time around the base settings (shadow-map resolution,\n"
    "  clamp, interleaving, image size) at the base N and at --floor-paths. Writes DIR/bench.csv\n"
    "  (one row per point, columns documented in samples/irad/bench_csv.h), DIR/bench.png (relRMSE_lit\n"
    "  versus time, log-log, a curve per sampler and one for the path tracer) and DIR/summary.txt\n"
    "  (convergence slopes, crossings with the path tracer, bias floors), also printed.\n"
    "  -o, --output DIR      output directory (default bench)\n"
    "  --width W --height H  base image size (default 256 x 256)\n"
    "  --samplers LIST       comma-separated (default halton,hammersley,scrambled,random)\n"
    "  --min-paths N --max-paths N  the N series (default 4 .. 16384)\n"
    "  --max-seconds S       skip points predicted to take longer than S seconds each; a series stops\n"
    "                        there (default 15: the default sweep of the Cornell box takes minutes)\n"
    "  --base-paths N        N of the one-factor sweeps (default: the renderer's default N)\n"
    "  --floor-paths N       repeat them at this N, where bias shows above noise (default 1024; 0: no)\n"
    "  --shadow-res-values LIST  (default 32,64,128,512,1024; none: skip)\n"
    "  --clamp-values LIST   (default 0.01,0.03,0.1,0.3, less the base's; 0 (off) is added to the\n"
    "                        list when the base clamps; none: skip)\n"
    "  --interleave-values LIST  --interleave tile sides T, 1..4 (default 2,4; 'none': no sweep)\n"
    "  --shadow-res R --clamp C --interleave T --batch B\n"
    "                        the base settings that the series and sweeps start from (default: the\n"
    "                        renderer's defaults), e.g. the fast 512^2 settings of the README\n"
    "  --sizes LIST          divisors d of the base size, compared against the reference box-filtered\n"
    "                        down by d (default 2,4; none)\n"
    "  --ref-spp S           samples per pixel of the converged reference (default 2048)\n"
    "  --pt-max-spp S        path-tracer curve up to S spp (default ref-spp / 4; 0: none)\n"
    "  --repeat K            render every point K times and keep the fastest (default 1)\n"
    "  --seed S              seed of the scrambled and random samplers (default 0)\n"
    "  --no-cache            neither read nor store cached references and CSVs\n"
    "  --target-error E      then print the cheapest measured setting with relRMSE_lit <= E at the\n"
    "                        base size, and the 'irad render' options for it (exit 1 if none)\n"
    "  --from CSV            with --target-error: no sweep, choose from this CSV (rows at --width x\n"
    "                        --height if given, else at the CSV's largest size)\n"
    "  --validation          enable the Vulkan validation layer (also IRAD_VALIDATION=1)\n";

std::string seeHelp(const std::string& command) {
    return command.empty() ? "see irad --help" : "see irad " + command + " --help";
}

namespace {

// 0 .. kMaxClamp: beyond the scene's diameter a clamp distance clamps every pair of points.
bool parseClamp(const std::string& text, float& out) {
    float v;
    if (!parseFloat(text, v) || !(v >= 0 && v <= kMaxClamp)) return false;
    out = v;
    return true;
}

std::string clampOption(const std::string& value, float& target) {
    if (parseClamp(value, target)) return {};
    char range[64];
    std::snprintf(range, sizeof range, "0..%g", double(kMaxClamp));
    return std::string("--clamp expects a number in ") + range +
           " (C R, R the scene radius, beyond the scene's diameter 2 R would clamp every pair), got '" + value + "'";
}

// "builtin:furnace" -> furnace.exr; the Cornell box, irad's default scene, keeps cornell.exr.
std::string defaultOutputFor(const std::string& scene) {
    if (scene.empty() || scene == "builtin:cornell-box") return "cornell.exr";
    return scene.substr(std::string("builtin:").size()) + ".exr";
}

}  // namespace

// The settings that trade speed for accuracy beside the path count: `irad render` takes them,
// and `irad bench` as the base of its sweeps; parsed alike for both.
std::map<std::string, Handler> tradeOffOptions(RenderSettings& s) {
    return {
        {"--shadow-res", [&s](const std::string& v) { return integerOption("--shadow-res", 4, 16384, [&](long long x) { s.shadowResolution = uint32_t(x); }, v); }},
        {"--batch", [&s](const std::string& v) { return integerOption("--batch", 1, 4096, [&](long long x) { s.vplsPerBatch = uint32_t(x); }, v); }},
        {"--interleave", [&s](const std::string& v) { return integerOption("--interleave", 1, 4, [&](long long x) { s.interleave = uint32_t(x); }, v); }},
        {"--clamp", [&s](const std::string& v) { return clampOption(v, s.clamp); }},
    };
}

std::string parseRender(const std::vector<std::string>& args, RenderOptions& out, bool& help) {
    RenderSettings& s = out.settings;
    bool outputGiven = false;
    // Options --target-error sets itself, and options its bench rows were all measured without
    // (the defaults), so that a measured relRMSE_lit would not describe the render.
    std::vector<std::string> chosenByTarget, notMeasured;
    auto chosen = [&](const std::string& name, Handler h) {
        return Handler([&chosenByTarget, name, h](const std::string& v) {
            chosenByTarget.push_back(name);
            return h(v);
        });
    };
    auto unmeasured = [&](const char* name, Handler h) {
        return Handler([&notMeasured, name, h](const std::string& v) {
            notMeasured.push_back(name);
            return h(v);
        });
    };
    std::map<std::string, Handler> options{
        {"-o", [&](const std::string& v) { out.output = v; outputGiven = true; return std::string(); }},
        {"--output", [&](const std::string& v) { out.output = v; outputGiven = true; return std::string(); }},
        {"--png", [&](const std::string& v) { out.png = v; return std::string(); }},
        {"--shadow-lod", [&s](const std::string& v) {
             if (v != "on" && v != "off") return std::string("--shadow-lod expects on or off, got '") + v + "'";
             s.shadowLevelsOfDetail = v == "on";
             return std::string();
         }},
        {"--exposure", [&](const std::string& v) {
             return parseFloat(v, out.exposure) ? std::string() : "--exposure expects a number, got '" + v + "'";
         }},
        {"--width", [&](const std::string& v) { out.sizeGiven = true; return integerOption("--width", 1, 16384, [&](long long x) { s.width = uint32_t(x); }, v); }},
        {"--height", [&](const std::string& v) { out.sizeGiven = true; return integerOption("--height", 1, 16384, [&](long long x) { s.height = uint32_t(x); }, v); }},
        {"--paths", chosen("--paths", [&](const std::string& v) { return integerOption("--paths", 1, 100000000, [&](long long x) { s.paths = uint32_t(x); }, v); })},
        {"--seed", [&](const std::string& v) { return integerOption("--seed", 0, INT64_MAX, [&](long long x) { s.seed = uint64_t(x); }, v); }},
        {"--max-bounces", [&](const std::string& v) { return integerOption("--max-bounces", 0, 100000, [&](long long x) { s.maxBounces = int(x); }, v); }},
        {"--max-vpls", [&](const std::string& v) { return integerOption("--max-vpls", 1, 1000000000, [&](long long x) { s.maxVpls = uint64_t(x); }, v); }},
        {"--camera", [&](const std::string& v) { return integerOption("--camera", 0, 1000000, [&](long long x) { s.camera = int(x); }, v); }},
        {"--sampler", chosen("--sampler", choiceOption(parseSampler, s.sampler))},
        {"--clamp-kind", unmeasured("--clamp-kind", choiceOption(parseClampKind, s.clampKind))},
        {"--brdf", unmeasured("--brdf", choiceOption(parseBrdfModel, s.brdf))},
        {"--vpl-placement", unmeasured("--vpl-placement", choiceOption(parsePlacement, s.placement))},
        {"--compensate", unmeasured("--compensate", [&](const std::string& v) { return integerOption("--compensate", 0, 1 << 20, [&](long long x) { out.compensateSpp = uint32_t(x); }, v); })},
        {"--target-error", [&](const std::string& v) {
             float e;
             if (!parseFloat(v, e) || !(e > 0) || !std::isfinite(e))
                 return "--target-error expects a number > 0, got '" + v + "'";
             out.targetError = e;
             out.targetErrorGiven = true;
             return std::string();
         }},
        {"--time", [&](const std::string& v) {
             float t;
             if (!parseFloat(v, t) || !(t > 0) || !std::isfinite(t))
                 return "--time expects a number of seconds > 0, got '" + v + "'";
             out.timeBudget = t;
             out.timeGiven = true;
             return std::string();
         }},
        {"--replicate-paths", [&](const std::string& v) { return integerOption("--replicate-paths", 1, 100000000, [&](long long x) { out.replicatePaths = uint32_t(x); out.replicatePathsGiven = true; }, v); }},
        {"--replicates", [&](const std::string& v) { return integerOption("--replicates", 4, 4096, [&](long long x) { out.replicates = uint32_t(x); }, v); }},
        {"--error-image", [&](const std::string& v) { out.errorImage = v; return std::string(); }},
        {"--bench-csv", [&](const std::string& v) { out.benchCsv = v; return std::string(); }},
        {"--oracle", [&](const std::string& v) { out.oracle = v; return std::string(); }},
        {"--shard", [&](const std::string& v) {
             auto k = parseShard(v);
             if (!k) return k.message();
             out.shard = *k;
             return std::string();
         }},
    };
    for (auto& [name, handler] : tradeOffOptions(s)) options[name] = chosen(name, handler);
    addEnvironmentOptions(options, out.environment);
    std::map<std::string, std::function<void()>> flags{{"--validation", [&] { out.validation = true; }}};
    std::vector<std::string> positionals;
    if (std::string e = walkArgs(args, options, flags, positionals, help); !e.empty() || help) return e;
    if (positionals.size() > 1) return "render takes one scene, got '" + positionals[1] + "' too";
    if (!positionals.empty()) out.scene = positionals[0];
    if (args.empty()) out.png = "cornell.png";
    const bool benchChoice = !out.benchCsv.empty();
    if (benchChoice && !chosenByTarget.empty())
        return "--target-error chooses " + chosenByTarget.front() + " itself; give one or the other";
    if (benchChoice && !notMeasured.empty())
        return "--target-error uses settings 'irad bench' measured with the default " + notMeasured.front() +
               "; give one or the other";
    if (benchChoice && !out.targetErrorGiven) return "--bench-csv needs --target-error";
    const bool pathsGiven = std::find(chosenByTarget.begin(), chosenByTarget.end(), "--paths") != chosenByTarget.end();
    // A fixed N: given, chosen from a bench, or what a shard, the oracle or the compensation needs
    // (each replays or splits one walk).
    out.progressive = !pathsGiven && !benchChoice && !out.shard && out.oracle.empty() && out.compensateSpp == 0;
    if (!out.progressive && !benchChoice && out.targetErrorGiven)
        return std::string("--target-error stops a progressive render, which ") +
               (pathsGiven ? "--paths" : out.shard ? "--shard" : !out.oracle.empty() ? "--oracle" : "--compensate") +
               " (a fixed N) is not; give one or the other";
    if (!out.progressive && out.timeGiven)
        return std::string("--time bounds a progressive render, which ") +
               (pathsGiven ? "--paths" : benchChoice ? "--bench-csv" : out.shard ? "--shard" : !out.oracle.empty() ? "--oracle" : "--compensate") +
               " (a fixed N) is not; give one or the other";
    if (out.shard && !out.errorImage.empty()) return "--shard writes a part, which has no error estimate: drop --error-image";
    if (!outputGiven && !out.scene.empty() && out.scene.rfind("builtin:", 0) != 0)
        return "render needs -o OUT.exr when a scene file is given";
    if (out.shard && !outputGiven) return "--shard needs -o PART.exr (the part's file)";
    if (out.shard && !out.png.empty())
        return "--shard writes a part, not an image: give --png to 'irad merge' instead";
    if (out.shard && out.compensateSpp > 0)
        return "--shard cannot be combined with --compensate (the compensation is not split into parts)";
    if (out.shard && !out.environment.file.empty())
        return "--shard cannot be combined with --environment (the sky the camera sees is added to the whole "
               "image, not split into parts)";
    if (!outputGiven) out.output = defaultOutputFor(out.scene);
    return checkEnvironmentOption(out.environment);
}

std::string parseReference(const std::vector<std::string>& args, ReferenceOptions& out, bool& help) {
    ReferenceSettings& s = out.settings;
    std::map<std::string, Handler> options{
        {"-o", [&](const std::string& v) { out.output = v; return std::string(); }},
        {"--output", [&](const std::string& v) { out.output = v; return std::string(); }},
        {"--width", [&](const std::string& v) { return integerOption("--width", 1, 16384, [&](long long x) { s.width = uint32_t(x); }, v); }},
        {"--height", [&](const std::string& v) { return integerOption("--height", 1, 16384, [&](long long x) { s.height = uint32_t(x); }, v); }},
        {"--spp", [&](const std::string& v) { return integerOption("--spp", 1, 1 << 24, [&](long long x) { s.samplesPerPixel = uint32_t(x); }, v); }},
        {"--max-bounces", [&](const std::string& v) { return integerOption("--max-bounces", 0, 100000, [&](long long x) { s.maxDepth = int(x); }, v); }},
        {"--camera", [&](const std::string& v) { return integerOption("--camera", 0, 1000000, [&](long long x) { s.camera = int(x); }, v); }},
        {"--seed", [&](const std::string& v) { return integerOption("--seed", 0, INT64_MAX, [&](long long x) { s.seed = uint64_t(x); }, v); }},
        {"--threads", [&](const std::string& v) { return integerOption("--threads", 0, 1024, [&](long long x) { s.threads = unsigned(x); }, v); }},
        {"--brdf", choiceOption(parseBrdfModel, s.brdf)},
        {"--time", [&](const std::string& v) {
             float t;
             if (!parseFloat(v, t) || t < 0) return "--time expects a number of seconds >= 0, got '" + v + "'";
             out.time = t;
             return std::string();
         }},
    };
    addEnvironmentOptions(options, out.environment);
    std::map<std::string, std::function<void()>> flags{{"--no-cache", [&] { out.useCache = false; }}};
    std::vector<std::string> positionals;
    if (std::string e = walkArgs(args, options, flags, positionals, help); !e.empty() || help) return e;
    if (positionals.size() > 1) return "reference takes one scene, got '" + positionals[1] + "' too";
    if (!positionals.empty()) out.scene = positionals[0];
    if (out.output.empty()) return "reference needs -o OUT.exr";
    return checkEnvironmentOption(out.environment);
}

std::string parseCompare(const std::vector<std::string>& args, CompareOptions& out, bool& help) {
    std::map<std::string, Handler> options{
        {"--error-image", [&](const std::string& v) { out.errorImage = v; return std::string(); }}};
    std::vector<std::string> positionals;
    if (std::string e = walkArgs(args, options, {}, positionals, help); !e.empty() || help) return e;
    if (positionals.size() != 2) return "compare needs IMAGE.exr and REFERENCE.exr";
    out.image = positionals[0];
    out.reference = positionals[1];
    return {};
}

namespace {

// "a,b,c" (or "none": empty) with each item checked by `item`.
template <class T>
std::string listOption(const char* name, const std::string& value, std::vector<T>& out,
                       const std::function<bool(const std::string&, T&)>& item) {
    out.clear();
    if (value == "none") return {};
    size_t start = 0;
    while (true) {
        size_t comma = value.find(',', start);
        std::string part = value.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        T v;
        if (!item(part, v)) return std::string(name) + ": bad list item '" + part + "' in '" + value + "'";
        out.push_back(v);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return {};
}

}  // namespace

std::string parseBench(const std::vector<std::string>& args, BenchOptions& out, bool& help) {
    auto uintItem = [](long long lo, long long hi) {
        return std::function<bool(const std::string&, uint32_t&)>([lo, hi](const std::string& t, uint32_t& v) {
            long long x;
            if (!parseInteger(t, lo, hi, x)) return false;
            v = uint32_t(x);
            return true;
        });
    };
    std::function<bool(const std::string&, float&)> clampItem = parseClamp;
    std::function<bool(const std::string&, SamplerKind&)> samplerItem = [](const std::string& t, SamplerKind& v) {
        auto k = parseSampler(t);
        if (!k) return false;
        v = *k;
        return true;
    };
    std::map<std::string, Handler> options{
        {"-o", [&](const std::string& v) { out.outDir = v; return std::string(); }},
        {"--output", [&](const std::string& v) { out.outDir = v; return std::string(); }},
        {"--width", [&](const std::string& v) { out.sizeGiven = true; return integerOption("--width", 1, 16384, [&](long long x) { out.width = uint32_t(x); }, v); }},
        {"--height", [&](const std::string& v) { out.sizeGiven = true; return integerOption("--height", 1, 16384, [&](long long x) { out.height = uint32_t(x); }, v); }},
        {"--samplers", [&](const std::string& v) {
             std::string e = listOption("--samplers", v, out.samplers, samplerItem);
             if (e.empty() && out.samplers.empty()) return std::string("--samplers needs at least one sampler");
             return e;
         }},
        {"--min-paths", [&](const std::string& v) { return integerOption("--min-paths", 1, 100000000, [&](long long x) { out.minPaths = uint64_t(x); }, v); }},
        {"--max-paths", [&](const std::string& v) { return integerOption("--max-paths", 1, 100000000, [&](long long x) { out.maxPaths = uint64_t(x); }, v); }},
        {"--base-paths", [&](const std::string& v) { return integerOption("--base-paths", 1, 100000000, [&](long long x) { out.basePaths = uint32_t(x); }, v); }},
        {"--floor-paths", [&](const std::string& v) { return integerOption("--floor-paths", 0, 100000000, [&](long long x) { out.floorPaths = uint32_t(x); }, v); }},
        {"--max-seconds", [&](const std::string& v) {
             float x;
             if (!parseFloat(v, x) || x <= 0) return "--max-seconds expects a number > 0, got '" + v + "'";
             out.maxSeconds = x;
             return std::string();
         }},
        {"--shadow-res-values", [&](const std::string& v) { return listOption("--shadow-res-values", v, out.shadowResValues, uintItem(4, 16384)); }},
        {"--clamp-values", [&](const std::string& v) { return listOption("--clamp-values", v, out.clampValues, clampItem); }},
        {"--sizes", [&](const std::string& v) { return listOption("--sizes", v, out.sizeDivisors, uintItem(2, 4096)); }},
        {"--interleave-values", [&](const std::string& v) { return listOption("--interleave-values", v, out.interleaveValues, uintItem(1, 4)); }},
        {"--ref-spp", [&](const std::string& v) { return integerOption("--ref-spp", 1, 1 << 24, [&](long long x) { out.refSpp = uint32_t(x); }, v); }},
        {"--pt-max-spp", [&](const std::string& v) { return integerOption("--pt-max-spp", 0, 1 << 24, [&](long long x) { out.ptMaxSpp = x; }, v); }},
        {"--repeat", [&](const std::string& v) { return integerOption("--repeat", 1, 100, [&](long long x) { out.repeat = int(x); }, v); }},
        {"--seed", [&](const std::string& v) { return integerOption("--seed", 0, INT64_MAX, [&](long long x) { out.seed = uint64_t(x); }, v); }},
        {"--target-error", [&](const std::string& v) {
             float e;
             if (!parseFloat(v, e) || e <= 0) return "--target-error expects a number > 0, got '" + v + "'";
             out.targetError = e;
             return std::string();
         }},
        {"--from", [&](const std::string& v) { out.fromCsv = v; return std::string(); }},
    };
    options.merge(tradeOffOptions(out.base));
    std::map<std::string, std::function<void()>> flags{{"--validation", [&] { out.validation = true; }},
                                                        {"--no-cache", [&] { out.useCache = false; }}};
    std::vector<std::string> positionals;
    if (std::string e = walkArgs(args, options, flags, positionals, help); !e.empty() || help) return e;
    if (positionals.size() > 1) return "bench takes one scene, got '" + positionals[1] + "' too";
    if (!positionals.empty()) out.scene = positionals[0];
    if (out.minPaths > out.maxPaths) return "--min-paths must not exceed --max-paths";
    if (!out.fromCsv.empty() && !out.targetError) return "--from needs --target-error";
    if (!out.fromCsv.empty() && !out.scene.empty()) return "--from reads a CSV; it takes no scene";
    return {};
}

}  // namespace irad::cli
