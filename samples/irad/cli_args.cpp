#include "cli_args.h"

#include <cstdio>
#include <functional>

#include "command_line.h"

namespace irad::cli {

std::string seeHelp(const std::string& command) {
    return command.empty() ? "see irad --help" : "see irad " + command + " --help";
}

namespace {

constexpr const char* kValueForms =
    "Options take their value as the next argument or attached (--width=64); '--' ends the options.";

// "builtin:furnace" -> furnace.exr; the Cornell box, irad's default scene, keeps cornell.exr.
std::string defaultOutputFor(const std::string& scene) {
    if (scene.empty() || scene == "builtin:cornell-box") return "cornell.exr";
    return scene.substr(std::string("builtin:").size()) + ".exr";
}

void addValidation(CLI::App& command, bool& validation) {
    command.add_flag("--validation", validation, "enable the Vulkan validation layer (also IRAD_VALIDATION=1)")
        ->disable_flag_override();
}

// The shadow maps' size, the clamp and the batch: what render, animate and bench's base take alike.
void addShadowClampAndBatchOptions(CLI::App& command, RenderSettings& s) {
    command.add_option("--shadow-res", s.shadowResolution, "cube shadow-map face size")
        ->type_name("R")->check(integerIn(4, 16384))->capture_default_str();
    command.add_option("--clamp", s.clamp,
                       "bound G <= 1/(C R)^2, R the scene radius; 0: off; at most 2 (beyond the\n"
                       "scene's diameter 2 R every pair of points would be clamped)")
        ->type_name("C")->check(numberIn(0, kMaxClamp))->capture_default_str();
    command.add_option("--batch", s.vplsPerBatch,
                       "VPLs shaded per pass (raised when it would take more than 4096\n"
                       "passes, which float32 accumulation could not sum to 1e-4)")
        ->type_name("K")->check(integerIn(1, 4096))->capture_default_str();
}

void addInterleaveOption(CLI::App& command, RenderSettings& s) {
    command.add_option("--interleave", s.interleave,
                       "interleaved sampling over T x T pixel tiles: each pixel shades 1/T^2\n"
                       "of the VPLs, a geometry-aware filter restores the rest (1: off)")
        ->type_name("T")->check(integerIn(1, 4))->capture_default_str();
}

// A seed, the first index a counter starts at, ...: 0 .. 2^63 - 1.
CLI::Validator seedRange() { return integerIn(0, INT64_MAX); }

}  // namespace

void addSharedRenderOptions(CLI::App& command, RenderSettings& s, EnvironmentOption& environment) {
    command.add_option("--width", s.width, "image width")->type_name("W")->check(integerIn(1, 16384))->capture_default_str();
    command.add_option("--height", s.height, "image height")->type_name("H")->check(integerIn(1, 16384))->capture_default_str();
    addParsedOption(command, "--sampler", s.sampler, parseSampler,
                    "halton | hammersley | scrambled | random (default halton)")
        ->type_name("S");
    command.add_option("--seed", s.seed, "seed of the scrambled and random samplers")
        ->type_name("S")->check(seedRange())->capture_default_str();
    command.add_option("--max-bounces", s.maxBounces,
                       "reflections on the way to the camera; 0: emitters only (default: no limit)")
        ->type_name("B")->check(integerIn(0, 100000));
    command.add_option("--camera", s.camera, "which glTF camera")->type_name("K")->check(integerIn(0, 1000000))
        ->capture_default_str();
    addShadowClampAndBatchOptions(command, s);
    addEnvironmentOptions(command, environment);
}

CLI::App* addRenderCommand(CLI::App& app, RenderOptions& out) {
    RenderSettings& s = out.settings;
    CLI::App* c = addCommand(app, "render", "instant radiosity render of a glTF scene (or the built-in Cornell box)");
    c->add_option("SCENE", out.scene,
                  ".gltf/.glb file, or builtin:cornell-box (default), builtin:furnace,\n"
                  "builtin:point-light-sphere, builtin:door, builtin:animated-cornell-box,\n"
                  "builtin:cornell-spheres-10k, -100k or -1m (9 spheres of that many\n"
                  "triangles in all)")->type_name("");
    c->add_option("-o,--output", out.output,
                  "OpenEXR output, RGBA float; must end in .exr (default: named after the\n"
                  "built-in scene, cornell.exr for the Cornell box). A symbolic link is\n"
                  "written through")
        ->type_name("FILE");
    c->add_option("--png", out.png,
                  "sRGB preview beside it, a .png name (default cornell.png when run with\n"
                  "no arguments). Every output is checked before any work: a bad or shared\n"
                  "path is refused and nothing is written")
        ->type_name("FILE");
    c->add_option("--oracle", out.oracle,
                  "also write the visibility oracle: the same VPLs, clamp, BRDF and jitter\n"
                  "with every shadow ray traced on the CPU (Embree) instead of looked up in a\n"
                  "shadow map, and print the shadow maps' error against it")
        ->type_name("FILE.exr");
    c->add_option("--exposure", out.exposure, "preview exposure in stops")->type_name("E")->check(finiteNumber())
        ->capture_default_str();
    addSharedRenderOptions(*c, s, out.environment);
    c->add_option("--paths", s.paths,
                  "render exactly N light paths (a fixed N); without it the render is\n"
                  "progressive: scrambled replicates are added until irad's own error\n"
                  "estimate reaches --target-error or --time runs out, whichever first")
        ->type_name("N")->check(integerIn(1, 100000000));
    c->add_option("--target-error", out.targetError, "progressive: stop once the estimated relRMSE_lit is <= E")
        ->type_name("E")->check(numberAbove(0))->capture_default_str();
    c->add_option("--time", out.timeBudget, "progressive: stop before a replicate would end past S seconds")
        ->type_name("S")->check(numberAbove(0))->capture_default_str();
    c->add_option("--replicate-paths", out.replicatePaths,
                  "progressive: light paths per replicate (default 32, raised where the\n"
                  "levels its walk leaves out would hold more than E/3 of the light)")
        ->type_name("n")->check(integerIn(1, 100000000));
    c->add_option("--replicates", out.replicates,
                  "fixed N: the error estimate's replicates, ceil(N / K) paths each,\n"
                  "rendered after the image (at least 4)")
        ->type_name("K")->check(integerIn(4, 4096))->capture_default_str();
    c->add_option("--error-image", out.errorImage, "the per-pixel error estimate on irad compare's error-image ramp")
        ->type_name("F.png");
    c->add_option("--max-vpls", s.maxVpls, "VPL budget (default 10 N, which does not bind for rho-bar <= 0.9)")
        ->type_name("M")->check(integerIn(1, 1000000000));
    addInterleaveOption(*c, s);
    addParsedOption(*c, "--clamp-kind", s.clampKind, parseClampKind,
                    "geometry: G <= 1/(C R)^2 (default) | distance: d >= C R in G (Mitsuba's)")
        ->type_name("K");
    c->add_option("--compensate", out.compensateSpp,
                  "add back what the clamp removed (Kollig & Keller 2004), traced on the\n"
                  "CPU with SPP gather paths per pixel (0: off)")
        ->type_name("SPP")->check(integerIn(0, 1 << 20))->capture_default_str();
    addParsedOption(*c, "--brdf", s.brdf, parseBrdfModel,
                    "receivers' BRDF: auto (what the materials ask for; default) | diffuse |\n"
                    "gltf (Lambert + GGX metallic-roughness); VPLs stay diffuse")
        ->type_name("B");
    addParsedOption(*c, "--vpl-placement", s.placement, parsePlacement,
                    "light (Keller's walk; default) | view (resampled from camera sub-paths,\n"
                    "Segovia et al. 2006) | prune (drop VPLs no visible point receives) |\n"
                    "auto (a pre-pass picks light or view; the log says why)")
        ->type_name("P");
    c->add_option_function<std::string>(
         "--shadow-lod", [&s](const std::string& v) { s.shadowLevelsOfDetail = v == "on"; },
         "large meshes' shadows simplified and in chunks, as far as each VPL's\n"
         "texels allow (default on); off draws every triangle into every map")
        ->type_name("on|off")
        ->check(satisfying([](const std::string& v) { return v == "on" || v == "off"; }, "on or off"));
    c->add_option_function<std::string>(
         "--shadow-normals", [&s](const std::string& v) { s.shadowNormals = v == "on"; },
         "shadow maps that also hold each texel's surface normal, so that concave edges\n"
         "are not darkened (default on; docs/visibility.md); off: depth-only maps, faster")
        ->type_name("on|off")
        ->check(satisfying([](const std::string& v) { return v == "on" || v == "off"; }, "on or off"));
    c->add_option("--bench-csv", out.benchCsv,
                  "with --target-error E: render the cheapest setting of this 'irad bench'\n"
                  "CSV measured at relRMSE_lit <= E (a fixed N): it sets --paths, --sampler,\n"
                  "--shadow-res, --clamp, --interleave and --batch (do not give them); rows\n"
                  "at this image size are used, else those of the CSV's largest size")
        ->type_name("FILE");
    addParsedOption(*c, "--shard", out.shard, parseShard,
                    "render only shard k (0 <= k < K) of K into -o PART.exr, for 'irad merge'\n"
                    "(docs/cluster.md)")
        ->type_name("k/K");
    addValidation(*c, out.validation);
    c->footer(std::string("Every render ends with the line 'estimate: relRMSE_lit E' (on stdout), irad's estimate of its\n"
                          "relRMSE_lit against the converged image, from independently scrambled replicates; E is also\n"
                          "stored in the EXR header (irad_estimate.relRMSE_lit). It sees noise, not the bias that every\n"
                          "replicate shares (clamp, shadow-map resolution, interleave filter; docs/error-estimate.md).\n") +
              kValueForms);
    return c;
}

std::string finishRender(const CLI::App& c, bool noArguments, RenderOptions& out) {
    auto given = [&c](const char* name) { return c.count(name) > 0; };
    if (noArguments) out.png = "cornell.png";
    out.replicatePathsGiven = given("--replicate-paths");
    // Options --target-error sets itself from a bench CSV, and options its bench rows were all
    // measured without (the defaults), so that a measured relRMSE_lit would not describe the render.
    const bool benchChoice = !out.benchCsv.empty();
    if (benchChoice) {
        for (const char* name : {"--paths", "--sampler", "--shadow-res", "--clamp", "--interleave", "--batch"})
            if (given(name)) return std::string("--target-error chooses ") + name + " itself; give one or the other";
        for (const char* name : {"--clamp-kind", "--brdf", "--vpl-placement", "--compensate"})
            if (given(name))
                return std::string("--target-error uses settings 'irad bench' measured with the default ") + name +
                       "; give one or the other";
        if (!given("--target-error")) return "--bench-csv needs --target-error";
    }
    const bool pathsGiven = given("--paths");
    // A fixed N: given, chosen from a bench, or what a shard, the oracle or the compensation needs
    // (each replays or splits one walk).
    out.progressive = !pathsGiven && !benchChoice && !out.shard && out.oracle.empty() && out.compensateSpp == 0;
    const char* fixedBy = pathsGiven ? "--paths" : benchChoice ? "--bench-csv" : out.shard ? "--shard"
                                                 : !out.oracle.empty() ? "--oracle" : "--compensate";
    if (!out.progressive && !benchChoice && given("--target-error"))
        return std::string("--target-error stops a progressive render, which ") + fixedBy +
               " (a fixed N) is not; give one or the other";
    if (!out.progressive && given("--time"))
        return std::string("--time bounds a progressive render, which ") + fixedBy +
               " (a fixed N) is not; give one or the other";
    const bool outputGiven = given("--output");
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
    return checkEnvironmentOptions(c, out.environment);
}

CLI::App* addReferenceCommand(CLI::App& app, ReferenceOptions& out) {
    ReferenceSettings& s = out.settings;
    CLI::App* c = addCommand(app, "reference", "converged CPU path-traced reference of the same scene");
    c->add_option("SCENE", out.scene, "as for 'irad render' (default the built-in Cornell box)")->type_name("");
    c->add_option("-o,--output", out.output, "OpenEXR output, a .exr name")->type_name("FILE")->required();
    c->add_option("--width", s.width, "image width")->type_name("W")->check(integerIn(1, 16384))->capture_default_str();
    c->add_option("--height", s.height, "image height")->type_name("H")->check(integerIn(1, 16384))->capture_default_str();
    c->add_option("--spp", s.samplesPerPixel, "samples per pixel")->type_name("S")->check(integerIn(1, 1 << 24))
        ->capture_default_str();
    c->add_option("--max-bounces", s.maxDepth, "at most B reflections (default: no limit)")
        ->type_name("B")->check(integerIn(0, 100000));
    addParsedOption(*c, "--brdf", s.brdf, parseBrdfModel, "camera-visible surface's BRDF: auto (default) | diffuse | gltf")
        ->type_name("B");
    c->add_option("--camera", s.camera, "which glTF camera")->type_name("K")->check(integerIn(0, 1000000))
        ->capture_default_str();
    c->add_option("--seed", s.seed, "the image's seed")->type_name("S")->check(seedRange())->capture_default_str();
    c->add_option("--threads", s.threads, "CPU threads (0: all cores)")->type_name("T")->check(integerIn(0, 1024))
        ->capture_default_str();
    c->add_option("--time", out.time, "pose an animated scene at T seconds first (default: as loaded, the rest pose)")
        ->type_name("T")->check(numberAtLeast(0));
    addEnvironmentOptions(*c, out.environment);
    c->add_flag("--no-cache", [&out](int64_t) { out.useCache = false; }, "neither read nor store the cache")
        ->disable_flag_override();
    c->footer(std::string("The image is cached by a content hash of (scene data, size, spp, max bounces, BRDF, camera, seed,\n"
                          "reference code version) in $IRAD_CACHE_DIR, else $XDG_CACHE_HOME/irad, else ~/.cache/irad;\n"
                          "a later identical request copies the cached image ('reference: cache hit PATH').\n") +
              kValueForms);
    return c;
}

std::string finishReference(const CLI::App& command, const ReferenceOptions& out) {
    return checkEnvironmentOptions(command, out.environment);
}

CLI::App* addCompareCommand(CLI::App& app, CompareOptions& out) {
    CLI::App* c = addCommand(app, "compare", "error of an image against a reference (conventions.md §3)");
    c->add_option("IMAGE", out.image, "the image, OpenEXR")->required()->type_name("");
    c->add_option("REFERENCE", out.reference, "the reference, OpenEXR")->required()->type_name("");
    c->add_option("--error-image", out.errorImage,
                  "a false-colour map (.png) of e = mean over RGB of |x - r| / (r + 0.1 r-bar):\n"
                  "black e = 0, blue 0.25, green 0.5, yellow 0.75, white e >= 1 (and NaN),\n"
                  "brighter where the error is larger")
        ->type_name("ERR.png");
    c->footer("Prints, one per line (x the image, r the reference, over R, G and B; r-bar the mean of r):\n"
              "  relRMSE         sqrt(mean (x - r)^2) / r-bar over all pixels\n"
              "  relRMSE_lit     the same over the lit pixels: those whose largest reference channel is at most\n"
              "                  4x the reference's 95th percentile (directly seen emitters left out); the\n"
              "                  headline figure\n"
              "  relMSE          mean (x - r)^2 / (r^2 + (0.1 r-bar)^2): relative, robust to bright pixels\n"
              "  mean_ratio      x-bar / r-bar per channel, whole image; mean_ratio_lit: over the lit pixels\n"
              "                  (energy lost below 1, gained above)\n"
              "  lit_fraction    the share of pixels in the lit set\n"
              "  max_abs_error   the largest |x - r| over the channels, and its pixel (x y, from the top left)");
    return c;
}

namespace {

// "a,b,c" (or "none": empty) with each item read by `item`; false on a bad item.
template <class T>
bool readList(const std::string& value, std::vector<T>& out, const std::function<bool(const std::string&, T&)>& item) {
    out.clear();
    if (value == "none") return true;
    size_t start = 0;
    while (true) {
        const size_t comma = value.find(',', start);
        T v;
        if (!item(value.substr(start, comma == std::string::npos ? std::string::npos : comma - start), v)) return false;
        out.push_back(v);
        if (comma == std::string::npos) return true;
        start = comma + 1;
    }
}

// A list option: its items each pass `check` (a validator from command_line.h) and are read by
// `item`; "none" is the empty list.
template <class T>
CLI::Option* addListOption(CLI::App& command, const std::string& name, std::vector<T>& target, CLI::Validator check,
                           std::function<bool(const std::string&, T&)> item, const std::string& help) {
    auto read = [check, item](const std::string& text, T& v) {
        std::string copy = text;
        return check(copy).empty() && item(text, v);
    };
    return command
        .add_option_function<std::string>(name, [&target, read](const std::string& v) { readList<T>(v, target, read); },
                                          help)
        ->type_name("LIST")
        ->check(CLI::Validator(
            [read](std::string& v) {
                std::vector<T> items;
                return readList<T>(v, items, read) ? std::string() : "bad list item in '" + v + "'";
            },
            ""));
}

bool readUnsigned(const std::string& t, uint32_t& v) {
    v = uint32_t(std::strtoul(t.c_str(), nullptr, 10));
    return true;
}

bool readFloat(const std::string& t, float& v) {
    v = std::strtof(t.c_str(), nullptr);
    return true;
}

bool readSampler(const std::string& t, SamplerKind& v) {
    auto k = parseSampler(t);
    if (k) v = *k;
    return bool(k);
}

}  // namespace

CLI::App* addBenchCommand(CLI::App& app, BenchOptions& out) {
    CLI::App* c = addCommand(app, "bench", "speed versus accuracy: sweep the settings, measure, plot, pick a target error");
    c->add_option("SCENE", out.scene, "as for 'irad render' (default the built-in Cornell box)")->type_name("");
    c->add_option("-o,--output", out.outDir, "output directory")->type_name("DIR")->capture_default_str();
    c->add_option("--width", out.width, "base image width")->type_name("W")->check(integerIn(1, 16384))->capture_default_str();
    c->add_option("--height", out.height, "base image height")->type_name("H")->check(integerIn(1, 16384))
        ->capture_default_str();
    addListOption<SamplerKind>(*c, "--samplers", out.samplers, CLI::Validator(), readSampler,
                               "comma-separated (default halton,hammersley,scrambled,random)")
        ->check(satisfying([](const std::string& v) { return v != "none"; }, "at least one sampler"));
    c->add_option("--min-paths", out.minPaths, "first N of the N series")->type_name("N")->check(integerIn(1, 100000000))
        ->capture_default_str();
    c->add_option("--max-paths", out.maxPaths, "last N of the N series")->type_name("N")->check(integerIn(1, 100000000))
        ->capture_default_str();
    c->add_option("--max-seconds", out.maxSeconds,
                  "skip points predicted to take longer than S seconds each; a series stops\n"
                  "there (the default sweep of the Cornell box takes minutes)")
        ->type_name("S")->check(numberAbove(0))->capture_default_str();
    c->add_option("--base-paths", out.basePaths, "N of the one-factor sweeps (default: the renderer's default N)")
        ->type_name("N")->check(integerIn(1, 100000000));
    c->add_option("--floor-paths", out.floorPaths, "repeat them at this N, where bias shows above noise (0: no)")
        ->type_name("N")->check(integerIn(0, 100000000))->capture_default_str();
    addListOption<uint32_t>(*c, "--shadow-res-values", out.shadowResValues, integerIn(4, 16384), readUnsigned,
                            "shadow resolutions to sweep (default 32,64,128,512,1024; none: skip)");
    addListOption<float>(*c, "--clamp-values", out.clampValues, numberIn(0, kMaxClamp), readFloat,
                         "clamps to sweep (default 0.01,0.03,0.1,0.3, less the base's; 0 (off) is\n"
                         "added to the list when the base clamps; none: skip)");
    addListOption<uint32_t>(*c, "--interleave-values", out.interleaveValues, integerIn(1, 4), readUnsigned,
                            "--interleave tile sides T, 1..4 (default 2,4; 'none': no sweep)");
    addShadowClampAndBatchOptions(*c, out.base);
    addInterleaveOption(*c, out.base);
    addListOption<uint32_t>(*c, "--sizes", out.sizeDivisors, integerIn(2, 4096), readUnsigned,
                            "divisors d of the base size, compared against the reference box-filtered\n"
                            "down by d (default 2,4; none)");
    c->add_option("--ref-spp", out.refSpp, "samples per pixel of the converged reference")->type_name("S")
        ->check(integerIn(1, 1 << 24))->capture_default_str();
    c->add_option("--pt-max-spp", out.ptMaxSpp, "path-tracer curve up to S spp (default ref-spp / 4; 0: none)")
        ->type_name("S")->check(integerIn(0, 1 << 24));
    c->add_option("--repeat", out.repeat, "render every point K times and keep the fastest")->type_name("K")
        ->check(integerIn(1, 100))->capture_default_str();
    c->add_option("--seed", out.seed, "seed of the scrambled and random samplers")->type_name("S")->check(seedRange())
        ->capture_default_str();
    c->add_flag("--no-cache", [&out](int64_t) { out.useCache = false; }, "neither read nor store cached references and CSVs")
        ->disable_flag_override();
    c->add_option("--target-error", out.targetError,
                  "then print the cheapest measured setting with relRMSE_lit <= E at the\n"
                  "base size, and the 'irad render' options for it (exit 1 if none)")
        ->type_name("E")->check(numberAbove(0));
    c->add_option("--from", out.fromCsv,
                  "with --target-error: no sweep, choose from this CSV (rows at --width x\n"
                  "--height if given, else at the CSV's largest size)")
        ->type_name("CSV");
    addValidation(*c, out.validation);
    c->footer(std::string("Sweeps the settings that trade speed for accuracy and measures each point against the\n"
                          "converged reference (rendered once, then cached like 'irad reference'): the N series (N, 2N,\n"
                          "...) of every sampler, the path tracer at 1, 2, 4, ... spp (seeds other than the reference's),\n"
                          "and one factor at a time around the base settings (--shadow-res, --clamp, --interleave,\n"
                          "--batch; default the renderer's) at the base N and at --floor-paths. Writes DIR/bench.csv (one\n"
                          "row per point, columns documented in samples/irad/bench_csv.h), DIR/bench.png (relRMSE_lit\n"
                          "versus time, log-log, a curve per sampler and one for the path tracer) and DIR/summary.txt\n"
                          "(convergence slopes, crossings with the path tracer, bias floors), also printed.\n") +
              kValueForms);
    return c;
}

std::string finishBench(const CLI::App& command, BenchOptions& out) {
    out.sizeGiven = command.count("--width") + command.count("--height") > 0;
    if (out.minPaths > out.maxPaths) return "--min-paths must not exceed --max-paths";
    if (!out.fromCsv.empty() && !out.targetError) return "--from needs --target-error";
    if (!out.fromCsv.empty() && !out.scene.empty()) return "--from reads a CSV; it takes no scene";
    return {};
}

}  // namespace irad::cli
