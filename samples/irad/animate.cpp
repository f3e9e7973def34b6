#include "animate.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>

#include "cli_args.h"
#include "command_line.h"
#include "irad/image.h"
#include "irad/renderer.h"
#include "output_files.h"
#include "scene_source.h"
#include "setting_names.h"

namespace irad::cli {

namespace {

// "a:b" with 0 <= a < b.
bool readFrameRange(const std::string& value, uint32_t& first, uint32_t& end) {
    const size_t colon = value.find(':');
    if (colon == std::string::npos) return false;
    std::string a = value.substr(0, colon), b = value.substr(colon + 1);
    if (!integerIn(0, 1000000)(a).empty() || !integerIn(1, 1000000)(b).empty()) return false;
    first = uint32_t(std::stoul(a));
    end = uint32_t(std::stoul(b));
    return first < end;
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

CLI::App* addAnimateCommand(CLI::App& app, AnimateOptions& out) {
    DynamicSettings& d = out.settings;
    CLI::App* c = addCommand(app, "animate", "frames of an animated scene over time (Keller's dynamic instant radiosity)");
    c->add_option("SCENE", out.scene,
                  ".gltf/.glb file (its glTF animation), builtin:animated-cornell-box (a 4 s\n"
                  "animation), or a static one: builtin:cornell-box (default), builtin:furnace,\n"
                  "builtin:point-light-sphere")->type_name("");
    c->add_option("-o,--output", out.output,
                  "OpenEXR frames, a .exr name; one printf integer conversion (%d, %04d)\n"
                  "takes the frame number")
        ->type_name("PATTERN");
    c->add_option("--png", out.png,
                  "sRGB previews beside them, same kind of pattern, a .png name; every\n"
                  "frame's files are checked before the first frame: none may be another's")
        ->type_name("PATTERN");
    c->add_option("--exposure", out.exposure, "preview exposure in stops")->type_name("E")->check(finiteNumber())
        ->capture_default_str();
    c->add_option("--frames", out.frames, "frames to render")->type_name("F")->check(integerIn(1, 1000000))
        ->capture_default_str();
    c->add_option("--fps", out.fps, "frames per second of scene time")->type_name("R")->check(numberAbove(0))
        ->capture_default_str();
    c->add_option("--start", out.start, "scene time of the first frame, seconds")->type_name("T")
        ->check(numberAtLeast(0))->capture_default_str();
    c->add_option_function<std::string>(
         "--frame-range", [&out](const std::string& v) { readFrameRange(v, out.firstFrame, out.endFrame); },
         "write only frames a .. b-1 (0 <= a < b <= F), each as the whole run shows\n"
         "it: rendering starts H - 1 frames before a to fill the history (for\n"
         "splitting an animation over jobs; docs/cluster.md)")
        ->type_name("a:b")
        ->check(satisfying(
            [](const std::string& v) {
                uint32_t a, b;
                return readFrameRange(v, a, b);
            },
            "a:b with 0 <= a < b (frames a .. b-1)"));
    c->add_option("--paths-per-frame", d.pathsPerFrame, "light paths re-traced each frame (M)")->type_name("M")
        ->check(integerIn(1, 10000000))->capture_default_str();
    c->add_option("--history", d.framesOfHistory, "frames superposed (H); 0: l_max")->type_name("H")
        ->check(integerIn(0, 100000))->capture_default_str();
    addSharedRenderOptions(*c, d.render, out.environment);
    c->add_flag("--validation", out.validation, "enable the Vulkan validation layer (also IRAD_VALIDATION=1)")
        ->disable_flag_override();
    c->footer("Renders frame k = 0 .. F-1 of the scene at time start + k / fps with Keller's dynamic instant\n"
              "radiosity: each frame re-traces one generation of M light paths (every path makes l_max\n"
              "reflections, l_max = ceil(-log N / log rho-bar), N = M H) and shows the mean of the last H\n"
              "frames, so no light path is more than H - 1 frames old. --sampler hammersley is a point set,\n"
              "not a sequence, and cannot be continued frame after frame.\n"
              "Prints one line per frame (time, VPLs replaced / dropped / in history, instances moved, the\n"
              "frame's wall time and the time left), then the mean time per frame, l_max, H and M.");
    return c;
}

namespace {

// After parsing: the reason when the options do not go together, else empty.
std::string finishAnimate(const CLI::App& command, const AnimateOptions& out) {
    if (out.settings.render.sampler == SamplerKind::Hammersley)
        return "--sampler hammersley is a point set, not a sequence: animate needs halton, scrambled or random";
    if (out.endFrame > out.frames)
        return "--frame-range " + std::to_string(out.firstFrame) + ":" + std::to_string(out.endFrame) +
               " ends after the last frame (--frames " + std::to_string(out.frames) + ")";
    if (out.output.empty()) return "animate needs -o OUT_%04d.exr (a file pattern with the frame number)";
    if (std::string e = checkPattern("-o", out.output); !e.empty()) return e;
    if (!out.png.empty())
        if (std::string e = checkPattern("--png", out.png); !e.empty()) return e;
    return checkEnvironmentOptions(command, out.environment);
}

}  // namespace

int runAnimate(const CLI::App& command, AnimateOptions& opt) {
    if (std::string e = finishAnimate(command, opt); !e.empty()) return report(2, e);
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
