// irad: the sample executable, a thin user of the engine's public API (conventions.md §4).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <new>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "animate.h"
#include "bench.h"
#include "bench_csv.h"
#include "cli_args.h"
#include "command_line.h"
#include "output_files.h"
#include "setting_names.h"
#include "irad/compare.h"
#include "irad/image.h"
#include "irad/reference.h"
#include "irad/renderer.h"
#include "irad/scene.h"
#include "irad/session.h"
#include "irad/visibility_oracle.h"
#include "merge.h"
#include "progress_bar.h"
#include "reference_cache.h"
#include "render_estimate.h"
#include "scene_source.h"

namespace {

using namespace irad;
using cli::loadScene;

// Library messages name RenderSettings members; the user gave options.
int fail(const std::string& message) {
    std::fprintf(stderr, "irad: %s\n", cli::inCliTerms(message).c_str());
    return 1;
}

// One line saying what is wrong, and where the whole usage is: not the usage itself, which
// would bury that line.
int usageError(const std::string& message, const std::string& command) {
    std::fprintf(stderr, "irad: %s\n%s\n", message.c_str(), cli::seeHelp(command).c_str());
    return 2;
}

bool validationFromEnvironment() {
    const char* v = std::getenv("IRAD_VALIDATION");
    return v && std::strcmp(v, "0") != 0 && *v;
}

double secondsSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// --target-error --bench-csv: the cheapest row of the bench CSV reaching relRMSE_lit <= E at
// this image size (else at the CSV's largest size) sets N, the sampler, the shadow resolution,
// the clamp and the interleaving.
Status applyTargetError(cli::RenderOptions& opt) {
    const std::string sceneName = cli::sceneDisplayName(opt.scene);
    const std::string& csv = opt.benchCsv;
    auto rows = cli::readBenchCsv(csv);
    if (!rows) return rows.status();
    std::vector<cli::BenchRow> sceneRows;
    for (const cli::BenchRow& r : *rows)
        if (r.scene == sceneName) sceneRows.push_back(r);
    if (sceneRows.empty()) return Status::failure(csv + ": no rows for scene " + sceneName);
    uint32_t w = opt.settings.width, h = opt.settings.height;
    cli::TargetChoice c = cli::cheapestMeeting(sceneRows, opt.targetError, w, h);
    if (c.candidates == 0) {
        cli::largestSize(sceneRows, w, h);
        c = cli::cheapestMeeting(sceneRows, opt.targetError, w, h);
    }
    char buf[1024];
    if (!c.found) {
        std::snprintf(buf, sizeof buf, "%s: no measured setting reaches relRMSE_lit <= %g at %ux%u", csv.c_str(),
                      opt.targetError, w, h);
        std::string best = c.best ? " (best " + std::to_string(sceneRows[*c.best].relRmseLit) + ": " +
                                        cli::describeSettings(sceneRows[*c.best]) + ")"
                                  : std::string();
        return Status::failure(buf + best);
    }
    const cli::BenchRow& r = sceneRows[c.index];
    auto sampler = parseSampler(r.sampler);
    if (!sampler) return Status::failure(csv + ": " + sampler.message());
    opt.settings.paths = uint32_t(r.paths);
    opt.settings.sampler = *sampler;
    opt.settings.shadowResolution = r.shadowRes;
    opt.settings.clamp = float(r.clamp);
    opt.settings.interleave = r.interleave;
    opt.settings.vplsPerBatch = r.batch;
    std::snprintf(buf, sizeof buf,
                  "target-error %g: %s N=%llu shadow-res %u clamp %g interleave %u batch %u (measured relRMSE_lit %.4g in %.3g s "
                  "at %ux%u; %s)",
                  opt.targetError, r.sampler.c_str(), static_cast<unsigned long long>(r.paths), r.shadowRes, r.clamp,
                  r.interleave, r.batch, r.relRmseLit, r.totalS, r.width, r.height, csv.c_str());
    std::fprintf(stderr, "%s\n", buf);
    if (r.width != opt.settings.width || r.height != opt.settings.height)
        std::fprintf(stderr, "target-error: measured at %ux%u, not at this image's %ux%u; the error here may differ\n",
                     r.width, r.height, opt.settings.width, opt.settings.height);
    return {};
}

// The outputs' usage errors (exit 2) and whether they can be written (exit 1), before any work.
// Returns the exit code, 0 when all is well.
int checkOutputs(const std::vector<cli::OutputFile>& outputs, const std::string& command) {
    if (std::string e = cli::outputUsageError(outputs); !e.empty()) return usageError(e, command);
    if (std::string e = cli::outputWriteError(outputs); !e.empty()) return fail(e);
    return 0;
}

// --compensate: Kollig & Keller's estimate of what the clamp removed, traced on the CPU against
// the same VPLs (the walk is deterministic), added to the rendered image; `seconds` is its time.
Status addClampCompensation(const Scene& scene, const cli::RenderOptions& opt, Image& image, double& seconds) {
    auto start = std::chrono::steady_clock::now();
    if (opt.settings.clamp == 0) {
        std::fprintf(stderr, "compensation: --clamp 0 clamps nothing; nothing to add\n");
        return {};
    }
    CompensationSettings c;
    c.samplesPerPixel = opt.compensateSpp;
    c.seed = opt.settings.seed;
    CompensationStats stats;
    cli::ProgressBar bar;
    auto compensation = renderClampCompensation(scene, opt.settings, c, &stats,
                                                [&](double f) { bar.update("compensate", f); });
    bar.finish();
    if (!compensation) return compensation.status();
    if (Status s = addCompensation(image, *compensation); !s) return s;
    std::fprintf(stderr,
                 "compensation: %u gather paths per pixel, %llu gather rays (%llu within the clamp distance), "
                 "%llu shadow rays, %.3f s\n",
                 c.samplesPerPixel, static_cast<unsigned long long>(stats.gatherRays),
                 static_cast<unsigned long long>(stats.gatherHits), static_cast<unsigned long long>(stats.shadowRays),
                 stats.seconds);
    seconds = secondsSince(start);
    return {};
}

// The render through a session, so that the visibility oracle can replay the same VPLs.
Result<Image> renderWithOracle(Renderer& renderer, const Scene& scene, const RenderSettings& settings,
                               RenderStats& stats, Image& oracle, cli::ProgressBar& bar) {
    auto progress = [&](const char* phase, double f) { bar.update(phase, f); };
    auto session = renderer.beginSession(scene, settings, progress);
    if (!session) return session.status();
    if (Status s = (*session)->renderPasses((*session)->passCount(), progress); !s) return s;
    auto image = (*session)->readback();
    if (!image) return image.status();
    stats = (*session)->stats();
    auto traced = renderVisibilityOracle(**session, {}, [&](double f) { bar.update("oracle", f); });
    if (!traced) return traced.status();
    oracle = std::move(*traced);
    return image;
}

// The shadow maps' error: the render against the oracle of its own VPLs.
// The largest radiance of any channel in the image.
float largestValue(const Image& image) {
    float m = 0;
    for (size_t i = 0; i < image.rgba.size(); i += 4) m = std::max({m, image.rgba[i], image.rgba[i + 1], image.rgba[i + 2]});
    return m;
}

Status reportVisibilityError(const Image& image, const Image& oracle, const std::string& path) {
    if (Status s = writeExr(oracle, path); !s) return s;
    // No VPL reaches what the camera sees (a room no light gets into): there is no relative
    // error to give, and every bit of light in the render came through an occluder.
    if (!(largestValue(oracle) > 0)) {
        std::fprintf(stderr, "visibility: the oracle is black; the render's largest value is %.6g (%s)\n",
                     double(largestValue(image)), path.c_str());
        return {};
    }
    auto m = compareVisibility(image, oracle);
    if (!m) return Status::failure(path + ": " + m.message());
    std::fprintf(stderr, "visibility: relRMSE_lit %.6g, relRMSE %.6g, lit mean ratio %.4f / %.4f / %.4f against the "
                 "oracle (%s)\n", m->relRmseLit, m->relRmse, m->meanRatioLit[0], m->meanRatioLit[1],
                 m->meanRatioLit[2], path.c_str());
    return {};
}

void printLog(const RenderStats& stats) {
    for (const std::string& line : stats.log.lines) std::fprintf(stderr, "%s\n", cli::inCliTerms(line).c_str());
}

// Without --paths: replicates until the estimate or the time budget says stop (render_estimate.h).
Status renderProgressively(Renderer& renderer, const Scene& scene, const cli::RenderOptions& opt, Image& image,
                           RenderStats& stats, cli::EstimateReport& estimate) {
    auto progressive = cli::renderProgressive(renderer, scene, opt);
    if (!progressive) return progressive.status();
    image = std::move(progressive->image);
    stats = progressive->stats;
    estimate = progressive->estimate;
    printLog(stats);
    std::fprintf(stderr, "%s\n", cli::describeStop(*progressive, opt).c_str());
    return {};
}

// The fixed-N render exactly as the library renders it (and its oracle), then its estimate.
Status renderFixedN(Renderer& renderer, const Scene& scene, const cli::RenderOptions& opt, Image& image,
                    RenderStats& stats, cli::EstimateReport& estimate) {
    cli::ProgressBar bar;
    Image oracle;
    auto rendered = opt.oracle.empty()
                        ? renderer.render(scene, opt.settings, &stats,
                                          [&](const char* phase, double f) { bar.update(phase, f); })
                        : renderWithOracle(renderer, scene, opt.settings, stats, oracle, bar);
    bar.finish();
    if (!rendered) return rendered.status();
    image = std::move(*rendered);
    printLog(stats);
    if (!opt.oracle.empty())
        if (Status s = reportVisibilityError(image, oracle, opt.oracle); !s) return s;
    auto estimated = cli::estimateFixedRender(renderer, scene, opt);
    if (!estimated) return estimated.status();
    estimate = std::move(*estimated);
    std::fprintf(stderr, "estimate: from %u scrambled replicates of %u paths rendered after the image, %.2f s\n",
                 estimate.replicates, estimate.pathsPerReplicate, estimate.seconds);
    return {};
}

int runRender(const CLI::App& command, bool noArguments, cli::RenderOptions& opt) {
    if (std::string e = cli::finishRender(command, noArguments, opt); !e.empty()) return usageError(e, "render");
    std::vector<cli::OutputFile> outputs{{"-o", opt.output, ".exr"}};
    if (!opt.png.empty()) outputs.push_back({"--png", opt.png, ".png"});
    if (!opt.oracle.empty()) outputs.push_back({"--oracle", opt.oracle, ".exr"});
    if (!opt.errorImage.empty()) outputs.push_back({"--error-image", opt.errorImage, ".png"});
    if (int code = checkOutputs(outputs, "render")) return code;
    auto loadStart = std::chrono::steady_clock::now();
    auto scene = loadScene(opt.scene);
    if (!scene) return fail(scene.message());
    if (Status s = attachEnvironment(*scene, opt.environment); !s) return fail(s.message());
    double loadSeconds = secondsSince(loadStart);
    if (!opt.benchCsv.empty())
        if (Status s = applyTargetError(opt); !s) return fail(s.message());
    DeviceOptions device;
    device.validation = opt.validation || validationFromEnvironment();
    auto renderer = Renderer::create(device);
    if (!renderer) return fail(renderer.message());
    if (opt.shard) return cli::renderShard(**renderer, *scene, opt, loadSeconds);
    RenderStats stats;
    Image image;
    cli::EstimateReport estimate;
    if (Status s = opt.progressive ? renderProgressively(**renderer, *scene, opt, image, stats, estimate)
                                   : renderFixedN(**renderer, *scene, opt, image, stats, estimate);
        !s)
        return fail(s.message());
    double compensationSeconds = 0;
    if (opt.compensateSpp > 0)
        if (Status s = addClampCompensation(*scene, opt, image, compensationSeconds); !s) return fail(s.message());
    if (Status s = writeExr(image, opt.output, cli::estimateNumbers(estimate)); !s) return fail(s.message());
    if (!opt.errorImage.empty())
        if (Status s = writePng(estimate.errorImage, opt.errorImage); !s) return fail(s.message());
    if (!opt.png.empty())
        if (Status s = writePng(image, opt.png, opt.exposure); !s) return fail(s.message());
    // The total is the render's and the compensation's: both are the image's cost.
    std::fprintf(stderr,
                 "device: %s\ntime: load %.3f s, walk %.3f s, shadow maps %.3f s, shading %.3f s, "
                 "resolve+readback %.3f s, compensation %.3f s, render total %.3f s\nVPLs: %llu (%d levels from %llu paths)\n",
                 (*renderer)->deviceName().c_str(), loadSeconds, stats.walkSeconds, stats.shadowSeconds,
                 stats.shadingSeconds, stats.resolveSeconds, compensationSeconds, stats.totalSeconds + compensationSeconds,
                 static_cast<unsigned long long>(stats.vplCount), stats.levels,
                 static_cast<unsigned long long>(stats.pathCount));
    std::fprintf(stderr, "shadow work: %.0f triangles a VPL (most %llu), %llu draws\n",
                 stats.vplCount ? double(stats.shadowTriangles) / double(stats.vplCount) : 0.0,
                 static_cast<unsigned long long>(stats.shadowTrianglesMaxVpl),
                 static_cast<unsigned long long>(stats.shadowDraws));
    std::fprintf(stderr, "wrote %s%s%s%s%s\n", opt.output.c_str(), opt.png.empty() ? "" : " and ", opt.png.c_str(),
                 opt.errorImage.empty() ? "" : " and ", opt.errorImage.c_str());
    // Last, on a line of its own: what scripts read.
    std::printf("estimate: relRMSE_lit %.6g\n", estimate.relRmseLit);
    return 0;
}

int runReference(const CLI::App& command, const cli::ReferenceOptions& opt) {
    if (std::string e = cli::finishReference(command, opt); !e.empty()) return usageError(e, "reference");
    if (int code = checkOutputs({{"-o", opt.output, ".exr"}}, "reference")) return code;
    auto scene = loadScene(opt.scene);
    if (!scene) return fail(scene.message());
    if (Status s = attachEnvironment(*scene, opt.environment); !s) return fail(s.message());
    if (opt.time)
        if (Status s = poseScene(*scene, *opt.time); !s) return fail(s.message());
    cli::ProgressBar bar;
    auto image = cli::cachedReference(
        *scene, cli::sceneDisplayName(opt.scene), opt.settings, opt.useCache, [&](double f) { bar.update("trace", f); },
        [&](const std::string& line) {
            bar.finish();
            std::fprintf(stderr, "%s\n", line.c_str());
        });
    bar.finish();
    if (!image) return fail(image.message());
    if (Status s = writeExr(image->image, opt.output); !s) return fail(s.message());
    std::fprintf(stderr, "reference: %u spp %s %.2f s, wrote %s\n", opt.settings.samplesPerPixel,
                 image->cacheHit ? "read from the cache in" : "in", image->seconds, opt.output.c_str());
    return 0;
}

int runBench(const CLI::App& command, cli::BenchOptions& opt) {
    if (std::string e = cli::finishBench(command, opt); !e.empty()) return usageError(e, "bench");
    return cli::runBench(opt);
}

int runCompare(const cli::CompareOptions& opt) {
    if (!opt.errorImage.empty()) {
        // The error image must not overwrite what it compares (the two inputs may be one file).
        for (const std::string* input : {&opt.image, &opt.reference})
            if (cli::resolvedOutput(*input) == cli::resolvedOutput(opt.errorImage))
                return usageError("--error-image " + opt.errorImage + " is the input " + *input +
                                      ": it would overwrite it",
                                  "compare");
        if (int code = checkOutputs({{"--error-image", opt.errorImage, ".png"}}, "compare")) return code;
    }
    auto image = readExr(opt.image);
    if (!image) return fail(image.message());
    auto reference = readExr(opt.reference);
    if (!reference) return fail(reference.message());
    auto m = compareImages(*image, *reference);
    if (!m) return fail(opt.image + " vs " + opt.reference + ": " + m.message());
    std::printf("relRMSE %.6g\nrelRMSE_lit %.6g\nrelMSE %.6g\n", m->relRmse, m->relRmseLit, m->relMse);
    std::printf("mean_ratio %.6g %.6g %.6g\nmean_ratio_lit %.6g %.6g %.6g\n", m->meanRatio[0], m->meanRatio[1],
                m->meanRatio[2], m->meanRatioLit[0], m->meanRatioLit[1], m->meanRatioLit[2]);
    std::printf("lit_fraction %.6g\nmax_abs_error %.6g at %u %u\n", m->litFraction, m->maxAbsError, m->maxX, m->maxY);
    if (!opt.errorImage.empty())
        if (Status s = writePng(errorImage(*image, *reference), opt.errorImage); !s) return fail(s.message());
    return 0;
}

}  // namespace

static int runCommandLine(int argc, char** argv);

// No exception may end the program with a crash: whatever escapes becomes a one-line error.
int main(int argc, char** argv) {
    try {
        return runCommandLine(argc, argv);
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "irad: out of memory\n");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "irad: internal error: %s\n", e.what());
    }
    return 1;
}

static int runCommandLine(int argc, char** argv) {
    using namespace irad;
    const std::vector<std::string> args(argv + 1, argv + argc);
    CLI::App app;
    cli::describeMainApp(app);
    cli::RenderOptions render;
    cli::ReferenceOptions reference;
    cli::CompareOptions compare;
    cli::BenchOptions bench;
    cli::AnimateOptions animate;
    cli::MergeOptions merge;
    CLI::App* renderCommand = cli::addRenderCommand(app, render);
    CLI::App* referenceCommand = cli::addReferenceCommand(app, reference);
    CLI::App* compareCommand = cli::addCompareCommand(app, compare);
    CLI::App* benchCommand = cli::addBenchCommand(app, bench);
    CLI::App* animateCommand = cli::addAnimateCommand(app, animate);
    CLI::App* mergeCommand = cli::addMergeCommand(app, merge);
    if (args.empty()) {
        std::printf("%s", app.help().c_str());
        return 2;
    }
    const std::string& first = args.front();
    const bool known = !app.get_subcommands([&](CLI::App* c) { return c->get_name() == first; }).empty();
    if (!known && first.rfind('-', 0) != 0) return usageError("unknown command '" + first + "'", "");
    const cli::ParseOutcome parsed = cli::parseCommandLine(app, args);
    if (parsed.help) {
        std::printf("%s", app.help().c_str());
        return 0;
    }
    if (!parsed.error.empty()) return usageError(parsed.error, parsed.command);
    if (renderCommand->parsed()) return runRender(*renderCommand, args.size() == 1, render);
    if (referenceCommand->parsed()) return runReference(*referenceCommand, reference);
    if (compareCommand->parsed()) return runCompare(compare);
    if (benchCommand->parsed()) return runBench(*benchCommand, bench);
    if (animateCommand->parsed()) return cli::runAnimate(*animateCommand, animate);
    if (mergeCommand->parsed()) return cli::runMerge(merge);
    return usageError("no command given", "");
}
