// The dynamic renderer (irad/dynamic.h): per frame, pose -> move Embree and the GPU scene ->
// one generation of the fixed-length walk -> a session on just its VPLs -> the mean of the
// last H resolved frames.
#include "irad/dynamic.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>

#include "irad/session.h"
#include "lights/light_sampler.h"
#include "session/dynamic_renderer_impl.h"
#include "session/render_session_impl.h"

namespace irad {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string format(double v, int precision = 4) {
    std::ostringstream s;
    s.precision(precision);
    s << v;
    return s.str();
}

// What the scene holds. Scene::nodes is kept only for an animated scene (the loader flattens a
// static one into instances), so a static scene is described by what it places, not by a
// node count of 0.
std::string describeContents(const Scene& scene) {
    const std::string placed = std::to_string(scene.instances.size()) + " instance(s) of " +
                               std::to_string(scene.meshes.size()) + " mesh(es), " +
                               std::to_string(scene.lights.size()) + " punctual light(s), " +
                               std::to_string(scene.cameras.size()) + " camera(s)";
    if (scene.nodes.empty()) return "no animation; " + placed;
    return std::to_string(scene.nodes.size()) + " node(s) placing " + placed + "; " +
           std::to_string(scene.animations.size()) + " animation(s), " + format(animationDuration(scene)) + " s long";
}

}  // namespace

Result<std::unique_ptr<DynamicRenderer>> DynamicRenderer::Impl::create(const VulkanContext& ctx, const Scene& scene,
                                                                        const DynamicSettings& settings) {
    if (settings.pathsPerFrame < 1) return Status::failure(ErrorCode::InvalidSettings, "DynamicSettings::pathsPerFrame must be at least 1");
    if (Status s = validateScene(scene); !s) return s;
    if (Status s = validateAnimation(scene); !s) return s;
    auto impl = std::make_unique<Impl>();
    Impl& m = *impl;
    m.ctx = &ctx;
    m.settings = settings;
    m.scene = scene;
    Scene first = scene;
    if (Status s = poseScene(first, 0.0); !s) return s;
    DynamicWalkSettings ws;
    ws.pathsPerFrame = settings.pathsPerFrame;
    ws.framesOfHistory = settings.framesOfHistory;
    ws.sampler = settings.render.sampler;
    ws.seed = settings.render.seed;
    ws.maxBounces = settings.render.maxBounces;
    auto walk = DynamicWalk::create(first, ws);
    if (!walk) return walk.status();
    m.walk = std::move(*walk);
    auto gpu = GpuScene::upload(ctx, m.walk->geometry(), settings.render.shadowLevelsOfDetail);
    if (!gpu) return gpu.status();
    m.gpuScene = std::move(*gpu);

    const DynamicWalk& w = *m.walk;
    const uint64_t n = uint64_t(w.pathsPerFrame()) * w.framesOfHistory();
    const int lastLevel = settings.render.maxBounces >= 0 ? std::min(w.maxLevel(), settings.render.maxBounces - 1)
                                                          : w.maxLevel();
    const uint64_t fullFrame = LightSampler(w.geometry()).punctualVpls().size() +
                               w.pathsPerFrame() * uint64_t(std::max(0, lastLevel + 1));
    m.jitterStride = RenderSession::Impl::passCountFor(ctx, settings.render, fullFrame);
    m.log.lines.push_back("scene: " + scene.source + ": " + describeContents(scene));
    m.log.lines.push_back("derived: rho-bar " + format(w.meanAlbedo()) + "; N = M H = " +
                          std::to_string(w.pathsPerFrame()) + " x " + std::to_string(w.framesOfHistory()) + " = " +
                          std::to_string(n) + " paths; l_max = ceil(-log N / log rho-bar) = " +
                          std::to_string(w.maxLevel()) + " (levels 0.." + std::to_string(w.maxLevel()) +
                          ", about " + std::to_string(w.pathsPerFrame() * uint64_t(w.maxLevel() + 1)) +
                          " VPLs per frame)");
    m.log.lines.push_back(std::string("history: ") + std::to_string(w.framesOfHistory()) + " frames superposed" +
                          (settings.framesOfHistory == 0 ? " (H = l_max: every path at most l_max frames old)"
                                                         : " (DynamicSettings::framesOfHistory)") +
                          ", weight 1/H each; superposed on the CPU over resolved RGBA32F frames");
    return std::make_unique<DynamicRenderer>(std::move(impl));
}

Result<Image> DynamicRenderer::Impl::renderFrame(double time, FrameStats* stats) {
    auto start = Clock::now();
    FrameStats fs;
    fs.time = time;
    Scene posed = scene;
    if (Status s = poseScene(posed, time); !s) return s;
    if (Status s = walk->advance(std::move(posed), time); !s) return s;
    const Generation& g = walk->generations().back();
    fs.frame = g.frame;
    fs.walkSeconds = g.walkSeconds;
    fs.instancesMoved = uint32_t(walk->movedInstances().size());
    // Always (a loop over the draws): the GPU scene then follows the walk's state even after a
    // frame that failed between moving the scene and rendering it.
    if (Status s = gpuScene->updateTransforms(walk->geometry()); !s) return s;
    fs.poseSeconds = secondsSince(start) - fs.walkSeconds;

    auto renderStart = Clock::now();
    // Frame k's passes take the Halton jitters from k * jitterStride on, where frame k - 1's
    // ended (or a little further, when fewer of its paths left VPLs), so the H superposed frames
    // sample H times as many sub-pixel positions as one.
    auto session = RenderSession::Impl::beginWithVpls(*ctx, walk->scene(), settings.render, g.vpls, gpuScene,
                                                      g.frame * jitterStride);
    if (!session) return session.status();
    if (Status s = (*session)->renderPasses((*session)->passCount()); !s) return s;
    auto image = (*session)->readback();
    if (!image) return image.status();
    fs.renderSeconds = secondsSince(renderStart);
    fs.shadowSeconds = (*session)->stats().shadowSeconds;
    fs.shadingSeconds = (*session)->stats().shadingSeconds;

    auto superposeStart = Clock::now();
    frames.push_back(std::move(*image));
    while (frames.size() > walk->framesOfHistory()) frames.pop_front();
    weights.assign(frames.size(), 1.0 / double(frames.size()));
    const size_t values = frames.back().rgba.size();
    std::vector<double> sum(values, 0.0);
    for (size_t f = 0; f < frames.size(); ++f) {
        const std::vector<float>& src = frames[f].rgba;
        if (src.size() != values) return Status::failure(ErrorCode::InvalidSettings, "frame images of different sizes");
        const double w = weights[f];
        for (size_t i = 0; i < values; ++i) sum[i] += w * double(src[i]);
    }
    Image out(frames.back().width, frames.back().height);
    for (size_t i = 0; i < values; ++i) out.rgba[i] = float(sum[i]);
    fs.superposeSeconds = secondsSince(superposeStart);

    fs.vplsReplaced = g.vpls.size();
    fs.vplsDropped = walk->vplsDropped();
    for (const Generation& kept : walk->generations()) fs.vplsInHistory += kept.vpls.size();
    fs.framesSuperposed = uint32_t(frames.size());
    fs.totalSeconds = secondsSince(start);
    if (stats) *stats = fs;
    return out;
}

void DynamicRenderer::Impl::restartAt(uint64_t frame) {
    walk->restartAt(frame);
    frames.clear();
    weights.clear();
}

DynamicRenderer::DynamicRenderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
void DynamicRenderer::restartAt(uint64_t frame) { impl_->restartAt(frame); }
DynamicRenderer::~DynamicRenderer() = default;
Result<Image> DynamicRenderer::renderFrame(double time, FrameStats* stats) { return impl_->renderFrame(time, stats); }
int DynamicRenderer::maxLevel() const { return impl_->walk->maxLevel(); }
uint32_t DynamicRenderer::framesOfHistory() const { return impl_->walk->framesOfHistory(); }
uint32_t DynamicRenderer::pathsPerFrame() const { return uint32_t(impl_->walk->pathsPerFrame()); }
double DynamicRenderer::meanAlbedo() const { return impl_->walk->meanAlbedo(); }
const std::vector<double>& DynamicRenderer::frameWeights() const { return impl_->weights; }
const RenderLog& DynamicRenderer::log() const { return impl_->log; }

Result<std::string> framePath(const std::string& pattern, uint64_t frame) {
    std::string out;
    int conversions = 0;
    for (size_t i = 0; i < pattern.size(); ++i) {
        if (pattern[i] != '%') {
            out += pattern[i];
            continue;
        }
        if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
            out += '%';
            ++i;
            continue;
        }
        size_t j = i + 1;
        bool zero = j < pattern.size() && pattern[j] == '0';
        if (zero) ++j;
        int width = 0;
        while (j < pattern.size() && pattern[j] >= '0' && pattern[j] <= '9' && width < 100)
            width = width * 10 + (pattern[j++] - '0');
        if (j >= pattern.size() || pattern[j] != 'd' || width >= 100)
            return Status::failure(ErrorCode::InvalidSettings, "output pattern '" + pattern +
                                   "': only an integer conversion such as %04d (and %% for '%') is allowed");
        if (++conversions > 1)
            return Status::failure(ErrorCode::InvalidSettings, "output pattern '" + pattern + "' has more than one %d conversion");
        std::string digits = std::to_string(frame);
        if (int(digits.size()) < width) digits.insert(0, size_t(width) - digits.size(), zero ? '0' : ' ');
        out += digits;
        i = j;
    }
    if (conversions == 0)
        return Status::failure(ErrorCode::InvalidSettings, "output pattern '" + pattern + "' has no frame number conversion (e.g. out_%04d.exr)");
    return out;
}

}  // namespace irad
