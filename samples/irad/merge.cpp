#include "merge.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <unistd.h>

#include "command_line.h"
#include "irad/image.h"
#include "irad/shard.h"
#include "progress_bar.h"
#include "scene_source.h"

namespace irad::cli {

namespace {

int fail(const std::string& message) {
    std::fprintf(stderr, "irad: %s\n", message.c_str());
    return 1;
}

bool validationFromEnvironment() {
    const char* v = std::getenv("IRAD_VALIDATION");
    return v && *v && std::strcmp(v, "0") != 0;
}

double secondsSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::string hostName() {
    char name[256] = {};
    if (gethostname(name, sizeof name - 1) != 0) return "unknown";
    return name;
}

}  // namespace

int renderShard(Renderer& renderer, const Scene& scene, const RenderOptions& opt, double loadSeconds) {
    const auto start = std::chrono::steady_clock::now();
    ProgressBar bar;
    RenderStats stats;
    auto part = renderer.renderPart(scene, opt.settings, *opt.shard, &stats,
                                    [&](const char* phase, double f) { bar.update(phase, f); });
    bar.finish();
    if (!part) return fail(part.message());
    for (const std::string& line : stats.log.lines) std::fprintf(stderr, "%s\n", line.c_str());
    part->identity["scene-hash"] = hex64(sceneContentHash(scene));
    part->info["scene"] = sceneDisplayName(opt.scene);
    part->info["host"] = hostName();
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.3f", secondsSince(start));
    part->info["render-seconds"] = seconds;
    if (Status s = writePart(*part, opt.output); !s) return fail(s.message());
    std::fprintf(stderr,
                 "device: %s\ntime: load %.3f s, walk %.3f s, shadow maps %.3f s, shading %.3f s, part %s s\n"
                 "part: shard %u/%u, %llu of %llu VPLs, passes [%u, %u) of %u\nwrote part %s\n",
                 renderer.deviceName().c_str(), loadSeconds, stats.walkSeconds, stats.shadowSeconds,
                 stats.shadingSeconds, seconds, part->shard.index, part->shard.count,
                 static_cast<unsigned long long>(part->vplCount), static_cast<unsigned long long>(part->totalVplCount),
                 part->firstPass, part->firstPass + part->passCount, part->passes, opt.output.c_str());
    return 0;
}

CLI::App* addMergeCommand(CLI::App& app, MergeOptions& out) {
    CLI::App* c = addCommand(app, "merge", "sum the parts of a sharded render (render --shard k/K) into its image");
    c->add_option("PART", out.parts, "the parts, OpenEXR")->required()->type_name("");
    c->add_option("-o,--output", out.output, "OpenEXR output, RGBA float")->type_name("FILE")->required();
    c->add_option("--png", out.png, "sRGB preview beside it")->type_name("FILE");
    c->add_option("--exposure", out.exposure, "preview exposure in stops")->type_name("E")->check(finiteNumber())
        ->capture_default_str();
    c->add_flag("--validation", out.validation, "enable the Vulkan validation layer (also IRAD_VALIDATION=1)")
        ->disable_flag_override();
    c->footer("Sums the parts of one sharded render ('irad render ... --shard k/K -o PART.exr', every k of K\n"
              "exactly once, in any order) and resolves them as the renderer does: the image equals the\n"
              "unsharded render of the same settings up to the order of float additions. Parts of another\n"
              "render (scene, settings, irad build, walk), duplicated, missing or corrupt parts are refused\n"
              "with a line naming the file, and nothing is written.");
    return c;
}

int runMerge(const MergeOptions& opt) {
    const std::vector<std::string>& parts = opt.parts;
    for (const std::string& p : parts)
        if (p == opt.output) return fail(opt.output + ": is one of the parts; give the merged image another name");

    const auto start = std::chrono::steady_clock::now();
    // The headers first: a part that is not a whole irad part fails here, before any pixels are
    // read; then the parts are summed starting from one of the largest group of parts that agree
    // on their render, so that a stray part is the one named, whatever the order given.
    std::map<std::string, size_t> groups;
    std::vector<std::string> keys;
    for (const std::string& path : parts) {
        auto header = readPartHeader(path);
        if (!header) return fail(header.message());
        std::string key = std::to_string(header->shard.count);
        for (const auto& [k, v] : header->identity) key += "\n" + k + "=" + v;
        keys.push_back(key);
        ++groups[key];
    }
    size_t reference = 0;
    for (size_t i = 0; i < parts.size(); ++i)
        if (groups[keys[i]] > groups[keys[reference]]) reference = i;
    std::vector<std::string> order{parts[reference]};
    for (size_t i = 0; i < parts.size(); ++i)
        if (i != reference) order.push_back(parts[i]);

    ProgressBar bar;
    PartSum sum;
    for (size_t i = 0; i < order.size(); ++i) {
        auto part = readPart(order[i]);
        if (!part) {
            bar.finish();
            return fail(part.message());
        }
        if (Status s = sum.add(*part, order[i]); !s) {
            bar.finish();
            return fail(s.message());
        }
        bar.update("read", double(i + 1) / double(parts.size()));
    }
    bar.finish();
    auto total = sum.result();
    if (!total) return fail(total.message());
    const double readSeconds = secondsSince(start);

    const auto resolveStart = std::chrono::steady_clock::now();
    DeviceOptions device;
    device.validation = opt.validation || validationFromEnvironment();
    auto renderer = Renderer::create(device);
    if (!renderer) return fail(renderer.message());
    auto image = (*renderer)->resolvePart(*total);
    if (!image) return fail(opt.output + ": " + image.message());
    const double resolveSeconds = secondsSince(resolveStart);
    if (Status s = writeExr(*image, opt.output); !s) return fail(s.message());
    if (!opt.png.empty())
        if (Status s = writePng(*image, opt.png, opt.exposure); !s) return fail(s.message());
    const auto scene = total->info.find("scene");
    std::fprintf(stderr,
                 "merged %zu parts of %s (%llu VPLs, %u passes, %ux%u): read and summed in %.3f s, resolved in "
                 "%.3f s (device: %s)\nwrote %s%s%s\n",
                 parts.size(), scene == total->info.end() ? "the render" : scene->second.c_str(),
                 static_cast<unsigned long long>(total->vplCount), total->passes, total->width, total->height,
                 readSeconds, resolveSeconds, (*renderer)->deviceName().c_str(), opt.output.c_str(),
                 opt.png.empty() ? "" : " and ", opt.png.c_str());
    return 0;
}

}  // namespace irad::cli
