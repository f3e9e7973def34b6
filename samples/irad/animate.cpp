#include "animate.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>

#include "arg_parsing.h"
#include "cli_args.h"
#include "irad/image.h"
#include "irad/renderer.h"
#include "output_files.h"
#include "scene_source.h"
#include "setting_names.h"

namespace irad::cli {

const char* kAnimateUsage =
    "usage: irad animate [SCENE] -o OUT_%04d.exr [options]\n"
    "  Renders frame k = 0 .. F-1 of the scene at time start + k / fps with Keller's dynamic\n"
    "  instant radiosity: each frame re-traces one generation of M light paths (every path makes\n"
    "  l_max reflections, l_max = ceil(-log N / log rho-bar), N = M H) and shows the mean of the\n"
    "  last H frames, so no light path is more than H - 1 frames old.\n"
    "  SCENE               .gltf/.glb file (its glTF animation), builtin:animated-cornell-box (a 4 s\n"
    "                      animation), or a static one: builtin:cornell-box (default), builtin:furnace,\n"
    "                      builtin:point-light-sphere\n"
    "  -o, --output PATTERN  OpenEXR frames, a .exr name; one printf integer conversion (%d, %04d) takes\n"
    "                      the frame number\n"
    "  --png PATTERN       sRGB previews beside them, same kind of pattern, a .png name; every frame's\n"
    "                      files are checked before the first frame: none may be another's\n"
    "  --exposure E        preview exposure in stops (default 0)\n"
    "  --frames F          frames to render (default 48)\n"
    "  --fps R             frames per second of scene time (default 24)\n"
    "  --start T           scene time of the first frame, seconds >= 0 (default 0)\n"
    "  --frame-range a:b   write only frames a .. b-1 (0 <= a < b <= F), each as the whole run shows\n"
    "                      it: rendering starts H - 1 frames before a to fill the history (for\n"
    "                      splitting an animation over jobs; docs/cluster.md)\n"
    "  --paths-per-frame M light paths re-traced each frame (default 16)\n"
    "  --history H         frames superposed; 0: l_max (default 0)\n"
    "  --width W --height H  image size (default 512 x 512)\n"
    "  --sampler S         halton | scrambled | random (default halton; hammersley is a point set,\n"
    "                      not a sequence, and cannot be continued frame after frame)\n"
    "  --seed S --max-bounces B --clamp C --shadow-res R --camera K --batch K  as for 'irad render'\n"
    "  --environment FILE --environment-strength S  as for 'irad render'\n"
    "  --validation        enable the Vulkan validation layer (also IRAD_VALIDATION=1)\n"
    "  Prints one line per frame (time, VPLs replaced / dropped / in history, instances moved,\n"
    "  the frame's wall time and the time left), then the mean time per frame, l_max, H and M.\n";

namespace {

// The options animate hands to parseRender unchanged (each takes one value).
const std::set<std::string> kRenderOptions = {"--width", "--height",     "--sampler", "--seed",  "--max-bounces",
                                              "--clamp", "--shadow-res", "--camera",  "--batch",
                                              "--environment", "--environment-strength"};

std::string positiveNumber(const char* name, float& to, bool zeroAllowed, const std::string& value) {
    float v;
    if (!parseFloat(value, v) || v < 0 || (!zeroAllowed && v == 0))
        return std::string(name) + " expects a number " + (zeroAllowed ? ">= 0" : "> 0") + ", got '" + value + "'";
    to = v;
    return {};
}

// "a:b" with 0 <= a < b.
std::string parseFrameRange(const std::string& value, AnimateOptions& out) {
    const std::string what = "--frame-range expects a:b with 0 <= a < b (frames a .. b-1), got '" + value + "'";
    const size_t colon = value.find(':');
    if (colon == std::string::npos) return what;
    long long a, b;
    if (!parseInteger(value.substr(0, colon), 0, 1000000, a) || !parseInteger(value.substr(colon + 1), 1, 1000000, b) ||
        a >= b)
        return what;
    out.firstFrame = uint32_t(a);
    out.endFrame = uint32_t(b);
    return {};
}

std::string checkPattern(const char* option, const std::string& pattern) {
    auto path = framePath(pattern, 0);
    return path ? std::string() : std::string(option) + ": " + path.message();
}

// "irad: <message>" on stderr, after a usage error (code 2) a pointer to the usage; returns the
// exit code.
int report(int code, const std::string& message) {
    std::fprintf(stderr, "irad: %s\n", inCliTerms(message).c_str());
    if (code == 2) std::fprintf(stderr, "%s\n", seeHelp("animate").c_str());
    return code;
}

// Every file the frames will write, named by option and frame, so that a pattern pair that
// meets at some frame (out_%d.exr and out_%02d.exr at frame 10) is found before frame 0.
// (The extensions are the patterns', checked on them: see patternOutputs.)
std::vector<OutputFile> frameOutputs(const AnimateOptions& opt) {
    std::vector<OutputFile> files;
    files.reserve(size_t(opt.frames) * (opt.png.empty() ? 1 : 2));
    for (uint32_t k = 0; k < opt.frames; ++k) {
        const std::string frame = " (frame " + std::to_string(k) + ")";
        files.push_back({"-o" + frame, *framePath(opt.output, k), ""});
        if (!opt.png.empty()) files.push_back({"--png" + frame, *framePath(opt.png, k), ""});
    }
    return files;
}

// The patterns themselves, for their extensions.
std::vector<OutputFile> patternOutputs(const AnimateOptions& opt) {
    std::vector<OutputFile> files{{"-o", opt.output, ".exr"}};
    if (!opt.png.empty()) files.push_back({"--png", opt.png, ".png"});
    return files;
}

double secondsFrom(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

std::string parseAnimate(const std::vector<std::string>& args, AnimateOptions& out, bool& help) {
    DynamicSettings& d = out.settings;
    std::vector<std::string> renderArgs;
    std::map<std::string, Handler> options{
        {"-o", [&](const std::string& v) { out.output = v; return std::string(); }},
        {"--output", [&](const std::string& v) { out.output = v; return std::string(); }},
        {"--png", [&](const std::string& v) { out.png = v; return std::string(); }},
        {"--exposure", [&](const std::string& v) {
             return parseFloat(v, out.exposure) ? std::string() : "--exposure expects a number, got '" + v + "'";
         }},
        {"--frames", [&](const std::string& v) { return integerOption("--frames", 1, 1000000, [&](long long x) { out.frames = uint32_t(x); }, v); }},
        {"--fps", [&](const std::string& v) { return positiveNumber("--fps", out.fps, false, v); }},
        {"--start", [&](const std::string& v) { return positiveNumber("--start", out.start, true, v); }},
        {"--paths-per-frame", [&](const std::string& v) { return integerOption("--paths-per-frame", 1, 10000000, [&](long long x) { d.pathsPerFrame = uint32_t(x); }, v); }},
        {"--history", [&](const std::string& v) { return integerOption("--history", 0, 100000, [&](long long x) { d.framesOfHistory = uint32_t(x); }, v); }},
        {"--frame-range", [&](const std::string& v) { return parseFrameRange(v, out); }},
    };
    for (const std::string& name : kRenderOptions)
        options[name] = [&renderArgs, name](const std::string& v) {
            renderArgs.insert(renderArgs.end(), {name, v});
            return std::string();
        };
    std::map<std::string, std::function<void()>> flags{{"--validation", [&] { out.validation = true; }}};
    std::vector<std::string> positionals;
    if (std::string e = walkArgs(args, options, flags, positionals, help); !e.empty() || help) return e;
    RenderOptions render;
    bool renderHelp = false;
    if (std::string e = parseRender(renderArgs, render, renderHelp); !e.empty()) return e;
    d.render = render.settings;
    out.environment = render.environment;
    if (d.render.sampler == SamplerKind::Hammersley)
        return "--sampler hammersley is a point set, not a sequence: animate needs halton, scrambled or random";
    if (positionals.size() > 1) return "animate takes one scene, got '" + positionals[1] + "' too";
    if (!positionals.empty()) out.scene = positionals[0];
    if (out.endFrame > out.frames)
        return "--frame-range " + std::to_string(out.firstFrame) + ":" + std::to_string(out.endFrame) +
               " ends after the last frame (--frames " + std::to_string(out.frames) + ")";
    if (out.output.empty()) return "animate needs -o OUT_%04d.exr (a file pattern with the frame number)";
    if (std::string e = checkPattern("-o", out.output); !e.empty()) return e;
    if (!out.png.empty())
        if (std::string e = checkPattern("--png", out.png); !e.empty()) return e;
    return {};
}

int runAnimate(const std::vector<std::string>& args) {
    AnimateOptions opt;
    bool help = false;
    if (std::string e = parseAnimate(args, opt, help); !e.empty()) return report(2, e);
    if (help) {
        std::printf("%s", kAnimateUsage);
        return 0;
    }
    const std::vector<OutputFile> outputs = frameOutputs(opt);
    if (std::string e = outputUsageError(patternOutputs(opt)); !e.empty()) return report(2, e);
    if (std::string e = outputUsageError(outputs); !e.empty()) return report(2, e);
    if (std::string e = outputWriteError(outputs); !e.empty()) return report(1, e);
    auto scene = loadScene(opt.scene);
    if (!scene) return report(1, scene.message());
    if (Status s = attachEnvironment(*scene, opt.environment); !s) return report(1, s.message());
    if (!isAnimated(*scene))
        std::fprintf(stderr, "animate: %s has no animation; every frame shows the same scene\n",
                     sceneDisplayName(opt.scene).c_str());
    DeviceOptions device;
    const char* env = std::getenv("IRAD_VALIDATION");
    device.validation = opt.validation || (env && *env && std::strcmp(env, "0") != 0);
    auto renderer = Renderer::create(device);
    if (!renderer) return report(1, renderer.message());
    auto dynamic = (*renderer)->beginDynamic(*scene, opt.settings);  // destroyed before the renderer
    if (!dynamic) return report(1, dynamic.message());
    DynamicRenderer& dyn = **dynamic;
    for (const std::string& line : dyn.log().lines) std::fprintf(stderr, "%s\n", inCliTerms(line).c_str());
    const uint32_t m = dyn.pathsPerFrame(), f = dyn.framesOfHistory();
    std::fprintf(stderr,
                 "animate: %u frames of %ux%u at %g fps from t = %g s (scene animation %g s); M = %u paths per "
                 "frame, H = %u frames of history (N = M H = %llu), l_max = %d, rho-bar %.4g; device: %s\n",
                 opt.frames, opt.settings.render.width, opt.settings.render.height, double(opt.fps), double(opt.start),
                 animationDuration(*scene), m, f, static_cast<unsigned long long>(uint64_t(m) * f), dyn.maxLevel(),
                 dyn.meanAlbedo(), (*renderer)->deviceName().c_str());

    // --frame-range a:b: the image of frame a is the mean of frames a - H + 1 .. a, so rendering
    // starts there (frames before a are rendered for the history, not written).
    const uint32_t first = opt.endFrame ? opt.firstFrame : 0, end = opt.endFrame ? opt.endFrame : opt.frames;
    const uint32_t warmup = std::min(first, f > 0 ? f - 1 : 0), from = first - warmup;
    if (from > 0) dyn.restartAt(from);
    if (opt.endFrame)
        std::fprintf(stderr, "animate: --frame-range %u:%u: frames %u .. %u are rendered to fill the history of "
                             "frame %u (not written), then frames %u .. %u written\n",
                     first, end, from, first > 0 ? first - 1 : 0, first, first, end - 1);
    const uint32_t written = end - first;
    const auto start = std::chrono::steady_clock::now();
    double renderSum = 0, renderMin = 1e300, renderMax = 0;
    uint64_t replacedSum = 0;
    for (uint32_t k = from; k < end; ++k) {
        const auto frameStart = std::chrono::steady_clock::now();
        const double t = double(opt.start) + double(k) / double(opt.fps);
        FrameStats st;
        auto image = dyn.renderFrame(t, &st);
        if (!image) return report(1, "frame " + std::to_string(k) + ": " + image.message());
        if (k < first) {
            std::fprintf(stderr, "frame %u/%u t %.4f s: history only (%.3f s)\n", k, opt.frames, t,
                         st.totalSeconds);
            continue;
        }
        const std::string exr = *framePath(opt.output, k);
        if (Status s = writeExr(*image, exr); !s) return report(1, s.message());
        if (!opt.png.empty())
            if (Status s = writePng(*image, *framePath(opt.png, k), opt.exposure); !s) return report(1, s.message());
        const double wall = secondsFrom(frameStart), elapsed = secondsFrom(start);
        renderSum += st.totalSeconds;
        renderMin = std::min(renderMin, st.totalSeconds);
        renderMax = std::max(renderMax, st.totalSeconds);
        replacedSum += st.vplsReplaced;
        std::fprintf(stderr,
                     "frame %u/%u t %.4f s: VPLs replaced %llu dropped %llu in history %llu (%u frames), "
                     "instances moved %u; %.3f s (pose %.3f walk %.3f render %.3f superpose %.3f, files %.3f); "
                     "%.0f%% done, %.1f s left\n",
                     k, opt.frames, t, static_cast<unsigned long long>(st.vplsReplaced),
                     static_cast<unsigned long long>(st.vplsDropped), static_cast<unsigned long long>(st.vplsInHistory),
                     st.framesSuperposed, st.instancesMoved, st.totalSeconds, st.poseSeconds, st.walkSeconds,
                     st.renderSeconds, st.superposeSeconds, wall - st.totalSeconds,
                     100.0 * (k + 1 - from) / (end - from), elapsed / (k + 1 - from) * (end - k - 1));
    }
    std::fprintf(stderr,
                 "summary: %u frames, mean %.3f s per frame (min %.3f, max %.3f; %.2f s in all, files and %u "
                 "history frames included), mean VPLs replaced per frame %.1f; l_max %d, M %u paths per frame, "
                 "H %u frames of history\n",
                 written, renderSum / written, renderMin, renderMax, secondsFrom(start), warmup,
                 double(replacedSum) / written, dyn.maxLevel(), m, f);
    std::fprintf(stderr, "wrote %s .. %s%s%s\n", framePath(opt.output, first)->c_str(),
                 framePath(opt.output, end - 1)->c_str(), opt.png.empty() ? "" : " and the PNGs ",
                 opt.png.c_str());
    return 0;
}

}  // namespace irad::cli
