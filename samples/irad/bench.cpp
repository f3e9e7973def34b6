#include "bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <thread>

#include "irad/compare.h"
#include "irad/image.h"
#include "irad/reference.h"
#include "irad/session.h"
#include "irad/visibility_oracle.h"
#include "output_files.h"
#include "plot.h"
#include "progress_bar.h"
#include "reference_cache.h"
#include "scene_source.h"
#include "setting_names.h"

namespace irad::cli {

Fit fitLogLog(const std::vector<double>& x, const std::vector<double>& y) {
    Fit f;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t i = 0; i < x.size() && i < y.size(); ++i) {
        if (!(x[i] > 0 && y[i] > 0 && std::isfinite(x[i]) && std::isfinite(y[i]))) continue;
        double lx = std::log(x[i]), ly = std::log(y[i]);
        sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
        ++f.points;
    }
    if (f.points < 2) return f;
    double n = double(f.points), d = n * sxx - sx * sx;
    if (d <= 0) return f;
    f.slope = (n * sxy - sx * sy) / d;
    f.intercept = (sy - f.slope * sx) / n;
    return f;
}

int reportTarget(const std::vector<BenchRow>& rows, double target, uint32_t width, uint32_t height,
                 const std::string& csvName) {
    TargetChoice c = cheapestMeeting(rows, target, width, height);
    char buf[512];
    if (!c.found) {
        if (c.candidates == 0)
            std::snprintf(buf, sizeof buf, "%s: no irad rows at %ux%u", csvName.c_str(), width, height);
        else
            std::snprintf(buf, sizeof buf, "%s: no measured setting reaches relRMSE_lit <= %g at %ux%u (best %.4g: %s)",
                          csvName.c_str(), target, width, height, rows[*c.best].relRmseLit,
                          describeSettings(rows[*c.best]).c_str());
        std::fprintf(stderr, "irad: %s\n", buf);
        return 1;
    }
    const BenchRow& r = rows[c.index];
    std::printf("target relRMSE_lit <= %g: row %zu of %s: %s: relRMSE_lit %.4g in %.3g s (of %zu rows at %ux%u)\n",
                target, c.index + 1, csvName.c_str(), describeSettings(r).c_str(), r.relRmseLit, r.totalS,
                c.candidates, width, height);
    std::printf("irad render %s%s\n", r.scene.empty() || r.scene == "builtin:cornell-box" ? "" : (r.scene + " ").c_str(),
                renderOptions(r).c_str());
    return 0;
}

namespace {

double secondsSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

double loadAverage() {
    std::ifstream in("/proc/loadavg");
    double v = -1;
    in >> v;
    return v;
}

// The box filter of conventions.md §1 makes this exact: a pixel of the smaller image is the mean of
// the d x d pixels it covers.
Image downsample(const Image& image, uint32_t d) {
    Image out(image.width / d, image.height / d);
    for (uint32_t y = 0; y < out.height; ++y)
        for (uint32_t x = 0; x < out.width; ++x) {
            double sum[4] = {0, 0, 0, 0};
            for (uint32_t j = 0; j < d; ++j)
                for (uint32_t i = 0; i < d; ++i) {
                    const float* p = image.pixel(x * d + i, y * d + j);
                    for (int c = 0; c < 4; ++c) sum[c] += p[c];
                }
            float* q = out.pixel(x, y);
            for (int c = 0; c < 4; ++c) q[c] = float(sum[c] / (double(d) * d));
        }
    return out;
}

void fillMetrics(BenchRow& row, const ErrorMetrics& m) {
    row.relRmse = m.relRmse;
    row.relRmseLit = m.relRmseLit;
    row.relMse = m.relMse;
    for (int c = 0; c < 3; ++c) row.meanRatio[c] = m.meanRatio[c], row.meanRatioLit[c] = m.meanRatioLit[c];
}

std::string fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* format, ...) {
    char buf[1024];
    va_list args;
    va_start(args, format);
    std::vsnprintf(buf, sizeof buf, format, args);
    va_end(args);
    return buf;
}

struct Curve {
    std::string name;
    std::vector<double> time, error, count;  // count: N or spp
};

// Times where two log-log polylines (sorted by time) cross, over the range both cover.
std::vector<std::pair<double, double>> crossings(const Curve& a, const Curve& b) {
    std::vector<std::pair<double, double>> out;
    auto at = [](const Curve& c, double lt) -> double {
        for (size_t i = 0; i + 1 < c.time.size(); ++i) {
            double l0 = std::log(c.time[i]), l1 = std::log(c.time[i + 1]);
            if (lt >= l0 && lt <= l1) {
                double f = l1 > l0 ? (lt - l0) / (l1 - l0) : 0;
                return std::log(c.error[i]) * (1 - f) + std::log(c.error[i + 1]) * f;
            }
        }
        return NAN;
    };
    if (a.time.size() < 2 || b.time.size() < 2) return out;
    double lo = std::max(std::log(a.time.front()), std::log(b.time.front()));
    double hi = std::min(std::log(a.time.back()), std::log(b.time.back()));
    if (!(lo < hi)) return out;
    std::vector<double> knots{lo, hi};
    for (const Curve* c : {&a, &b})
        for (double t : c->time)
            if (std::log(t) > lo && std::log(t) < hi) knots.push_back(std::log(t));
    std::sort(knots.begin(), knots.end());
    double prevT = NAN, prevD = NAN;
    for (double lt : knots) {
        double d = at(a, lt) - at(b, lt);
        if (std::isnan(d)) continue;
        if (!std::isnan(prevD) && ((prevD < 0) != (d < 0)) && d != prevD) {
            double f = prevD / (prevD - d);
            double ct = prevT + f * (lt - prevT);
            out.emplace_back(std::exp(ct), std::exp(at(a, ct)));
        }
        prevT = lt, prevD = d;
    }
    return out;
}

// Time is not monotone in N on a busy machine; the curves are drawn and fitted by N.
Curve sortedByTime(Curve c) {
    std::vector<size_t> idx(c.time.size());
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](size_t x, size_t y) { return c.time[x] < c.time[y]; });
    Curve s{c.name, {}, {}, {}};
    for (size_t i : idx) s.time.push_back(c.time[i]), s.error.push_back(c.error[i]), s.count.push_back(c.count[i]);
    return s;
}

class Bench {
public:
    explicit Bench(const BenchOptions& o) : opt_(o) {}
    int run();

private:
    struct Stored {
        size_t row;
        Image image;
    };

    std::string key(const RenderSettings& s) const {
        return fmt("%s/%u/%u/%u/%g/%ux%u/%u/%u", samplerName(s.sampler), s.paths, s.maxBounces, s.shadowResolution,
                   double(s.clamp), s.width, s.height, s.interleave, s.vplsPerBatch);
    }
    bool isBaseLike(const RenderSettings& s) const {
        return s.sampler == base_.sampler && s.shadowResolution == base_.shadowResolution && s.clamp == base_.clamp &&
               s.width == base_.width && s.height == base_.height && s.interleave == base_.interleave &&
               s.vplsPerBatch == base_.vplsPerBatch;
    }
    const Image& referenceFor(uint32_t width) {
        uint32_t d = base_.width / width;
        if (d <= 1) return reference_;
        auto it = smallReferences_.find(d);
        if (it == smallReferences_.end()) it = smallReferences_.emplace(d, downsample(reference_, d)).first;
        return it->second;
    }
    // Renders (or finds) a point; returns its row index, or nothing when it failed (message set).
    std::optional<size_t> point(const RenderSettings& s, const std::string& factor, Image* imageOut = nullptr);
    std::optional<double> visibilityOf(const RenderSettings& s, const Image& image);
    void pathTracerCurve();
    bool series(SamplerKind sampler);
    bool oneFactor(uint32_t paths);
    std::vector<Curve> curves() const;
    std::string summary();
    void plot(const std::string& path);

    const BenchOptions& opt_;
    Scene scene_;
    std::string sceneName_, sceneHash_, device_, referenceNote_;
    std::unique_ptr<Renderer> renderer_;
    RenderSettings base_;
    Image reference_;
    std::map<uint32_t, Image> smallReferences_;
    std::vector<BenchRow> rows_;
    std::map<std::string, Stored> done_;
    std::string error_;
    double loadStart_ = -1;
};

std::optional<size_t> Bench::point(const RenderSettings& s, const std::string& factor, Image* imageOut) {
    std::string k = key(s);
    if (auto it = done_.find(k); it != done_.end()) {
        if (imageOut) *imageOut = it->second.image;
        return it->second.row;
    }
    RenderStats best;
    Image image;
    for (int rep = 0; rep < std::max(1, opt_.repeat); ++rep) {
        RenderStats stats;
        auto result = renderer_->render(scene_, s, &stats);
        if (!result) {
            error_ = result.message();
            return std::nullopt;
        }
        if (rep == 0 || stats.totalSeconds < best.totalSeconds) best = stats, image = std::move(*result);
    }
    BenchRow r;
    r.kind = "irad";
    r.factor = factor;
    r.scene = sceneName_;
    r.sceneHash = sceneHash_;
    r.sampler = samplerName(s.sampler);
    r.paths = s.paths;
    r.width = s.width, r.height = s.height, r.shadowRes = s.shadowResolution;
    r.clamp = s.clamp;
    r.maxBounces = s.maxBounces;
    r.seed = s.seed;
    r.interleave = s.interleave;
    r.batch = s.vplsPerBatch;
    r.vpls = best.vplCount;
    r.levels = best.levels;
    r.walkS = best.walkSeconds, r.shadowS = best.shadowSeconds, r.shadingS = best.shadingSeconds;
    r.resolveS = best.resolveSeconds, r.totalS = best.totalSeconds;
    r.refSpp = opt_.refSpp;
    auto m = compareImages(image, referenceFor(s.width));
    if (!m) {
        error_ = "compare: " + m.message();
        return std::nullopt;
    }
    fillMetrics(r, *m);
    rows_.push_back(r);
    std::fprintf(stderr, "bench: %-10s %-10s N=%-6u shadow-res %-4u clamp %-5g %ux%u: %8.3f s, relRMSE_lit %.4g\n",
                 factor.c_str(), r.sampler.c_str(), s.paths, s.shadowResolution, double(s.clamp), s.width, s.height,
                 r.totalS, r.relRmseLit);
    if (imageOut) *imageOut = image;
    Stored st{rows_.size() - 1, {}};
    if (isBaseLike(s)) st.image = std::move(image);
    done_.emplace(k, std::move(st));
    return rows_.size() - 1;
}

// The shadow maps' error at these settings: the image against the visibility oracle of its own
// VPLs (docs/visibility.md), which shares the estimator's noise, so the figure is their bias alone.
std::optional<double> Bench::visibilityOf(const RenderSettings& s, const Image& image) {
    auto session = renderer_->beginSession(scene_, s);
    auto oracle = session ? renderVisibilityOracle(**session) : Result<Image>(session.status());
    auto m = oracle ? compareVisibility(image, *oracle) : Result<ErrorMetrics>(oracle.status());
    if (!m) {
        std::fprintf(stderr, "bench: visibility at shadow-res %u not measured: %s\n", s.shadowResolution,
                     m.message().c_str());
        return std::nullopt;
    }
    std::fprintf(stderr, "bench: shadow-res %-4u visibility relRMSE_lit %.4g\n", s.shadowResolution, m->relRmseLit);
    return m->relRmseLit;
}

void Bench::pathTracerCurve() {
    int64_t maxSpp = opt_.ptMaxSpp < 0 ? std::max<int64_t>(1, opt_.refSpp / 4) : opt_.ptMaxSpp;
    double last = 0;
    for (int64_t spp = 1, k = 0; spp <= maxSpp; spp *= 2, ++k) {
        if (k > 0 && 2 * last > opt_.maxSeconds) {
            std::fprintf(stderr, "bench: path tracer stops at %lld spp (%lld spp would take about %.0f s > --max-seconds %g)\n",
                         static_cast<long long>(spp / 2), static_cast<long long>(spp), 2 * last, opt_.maxSeconds);
            break;
        }
        ReferenceSettings rs;
        rs.width = base_.width, rs.height = base_.height;
        rs.samplesPerPixel = uint32_t(spp);
        rs.camera = base_.camera;
        rs.maxDepth = base_.maxBounces;
        rs.seed = 1000 + uint64_t(k);  // never the converged reference's seed (0): independent noise
        auto start = std::chrono::steady_clock::now();
        auto image = renderReference(scene_, rs);
        last = secondsSince(start);
        if (!image) {
            error_ = image.message();
            return;
        }
        BenchRow r;
        r.kind = "pathtracer";
        r.factor = "pathtracer";
        r.scene = sceneName_;
        r.sceneHash = sceneHash_;
        r.sampler = "pathtracer";
        r.spp = uint64_t(spp);
        r.width = rs.width, r.height = rs.height;
        r.maxBounces = rs.maxDepth;
        r.seed = rs.seed;
        r.totalS = last;
        r.refSpp = opt_.refSpp;
        auto m = compareImages(*image, reference_);
        if (!m) {
            error_ = "compare: " + m.message();
            return;
        }
        fillMetrics(r, *m);
        rows_.push_back(r);
        std::fprintf(stderr, "bench: pathtracer %lld spp: %8.3f s, relRMSE_lit %.4g\n", static_cast<long long>(spp),
                     last, r.relRmseLit);
    }
}

bool Bench::series(SamplerKind sampler) {
    double last = 0;
    uint64_t lastN = 0;
    for (uint64_t n = std::max<uint64_t>(1, opt_.minPaths); n <= opt_.maxPaths; n *= 2) {
        double predicted = lastN ? last * double(n) / double(lastN) : 0;
        if (predicted > opt_.maxSeconds) {
            std::fprintf(stderr, "bench: %s stops at N=%llu (N=%llu would take about %.0f s > --max-seconds %g)\n",
                         samplerName(sampler), static_cast<unsigned long long>(lastN),
                         static_cast<unsigned long long>(n), predicted, opt_.maxSeconds);
            break;
        }
        RenderSettings s = base_;
        s.sampler = sampler;
        s.paths = uint32_t(n);
        auto row = point(s, "paths");
        if (!row) return false;
        last = rows_[*row].totalS;
        lastN = n;
    }
    return true;
}

bool Bench::oneFactor(uint32_t paths) {
    RenderSettings b = base_;
    b.paths = paths;
    // The base point's time, predicted from the base sampler's series, decides whether the
    // sweep fits the budget.
    if (!done_.count(key(b))) {
        double predicted = 0;
        for (const BenchRow& r : rows_)
            if (r.kind == "irad" && r.factor == "paths" && r.sampler == samplerName(b.sampler) && r.paths <= paths &&
                r.width == b.width && r.shadowRes == b.shadowResolution && r.clamp == double(b.clamp))
                predicted = r.totalS * double(paths) / double(r.paths);
        if (predicted > opt_.maxSeconds) {
            std::fprintf(stderr, "bench: one-factor sweeps at N=%u skipped (about %.0f s a point > --max-seconds %g)\n",
                         paths, predicted, opt_.maxSeconds);
            return true;
        }
    }
    Image baseImage;
    auto baseRow = point(b, "base", &baseImage);
    if (!baseRow) return false;
    if (!rows_[*baseRow].visibilityRelRmseLit) rows_[*baseRow].visibilityRelRmseLit = visibilityOf(b, baseImage);
    const BenchRow baseCopy = rows_[*baseRow];

    auto run = [&](const RenderSettings& s, const std::string& factor, double predicted, uint32_t divisor) {
        if (predicted > opt_.maxSeconds) {
            std::fprintf(stderr, "bench: %s point N=%u shadow-res %u clamp %g %ux%u skipped (about %.0f s > --max-seconds %g)\n",
                         factor.c_str(), s.paths, s.shadowResolution, double(s.clamp), s.width, s.height, predicted,
                         opt_.maxSeconds);
            return true;
        }
        Image image;
        auto row = point(s, factor, &image);
        if (!row) return false;
        // What this factor alone changes: against the base image at the same N (the same VPLs).
        auto m = compareImages(image, divisor > 1 ? downsample(baseImage, divisor) : baseImage);
        if (m) rows_[*row].relRmseLitVsBase = m->relRmseLit;
        if (factor == "shadow-res") rows_[*row].visibilityRelRmseLit = visibilityOf(s, image);
        return true;
    };
    for (uint32_t res : opt_.shadowResValues) {
        if (res == b.shadowResolution) continue;
        RenderSettings s = b;
        s.shadowResolution = res;
        double ratio = double(res) * res / (double(b.shadowResolution) * b.shadowResolution);
        if (!run(s, "shadow-res", baseCopy.totalS + baseCopy.shadowS * (ratio - 1), 1)) return false;
    }
    std::vector<float> clamps = opt_.clampValues;
    if (!clamps.empty() && b.clamp != 0 && std::find(clamps.begin(), clamps.end(), 0.0f) == clamps.end())
        clamps.insert(clamps.begin(), 0.0f);
    for (float c : clamps) {
        if (c == b.clamp) continue;
        RenderSettings s = b;
        s.clamp = c;
        if (!run(s, "clamp", baseCopy.totalS, 1)) return false;
    }
    for (uint32_t t : opt_.interleaveValues) {
        if (t == b.interleave) continue;
        RenderSettings s = b;
        s.interleave = t;
        if (!run(s, "interleave", baseCopy.totalS - baseCopy.shadingS * (1 - 1.0 / (t * t)), 1)) return false;
    }
    for (uint32_t d : opt_.sizeDivisors) {
        if (d <= 1 || b.width / d < 1 || b.height / d < 1 || b.width % d || b.height % d) {
            std::fprintf(stderr, "bench: size divisor %u skipped (%ux%u is not a multiple)\n", d, b.width, b.height);
            continue;
        }
        RenderSettings s = b;
        s.width = b.width / d, s.height = b.height / d;
        if (!run(s, "size", baseCopy.totalS - baseCopy.shadingS * (1 - 1.0 / (d * d)), d)) return false;
    }
    return true;
}

std::vector<Curve> Bench::curves() const {
    std::vector<Curve> out;
    for (SamplerKind k : opt_.samplers) {
        Curve c{samplerName(k), {}, {}, {}};
        for (const BenchRow& r : rows_)
            if (r.kind == "irad" && r.factor == "paths" && r.sampler == c.name)
                c.time.push_back(r.totalS), c.error.push_back(r.relRmseLit), c.count.push_back(double(r.paths));
        if (!c.time.empty()) out.push_back(c);
    }
    Curve pt{"pathtracer", {}, {}, {}};
    for (const BenchRow& r : rows_)
        if (r.kind == "pathtracer")
            pt.time.push_back(r.totalS), pt.error.push_back(r.relRmseLit), pt.count.push_back(double(r.spp));
    if (!pt.time.empty()) out.push_back(pt);
    return out;
}

std::string Bench::summary() {
    std::ostringstream s;
    unsigned cores = std::thread::hardware_concurrency();
    s << "irad bench: " << sceneName_ << " (scene hash " << sceneHash_ << "), " << base_.width << "x" << base_.height
      << "\n";
    s << "machine: " << device_ << ", " << cores << " CPU cores, load average " << fmt("%.2f", loadStart_) << " at the start, "
      << fmt("%.2f", loadAverage()) << " at the end\n";
    s << "reference: " << opt_.refSpp << " spp path tracer, " << referenceNote_ << "\n";
    s << "base settings: " << samplerName(base_.sampler) << " N=" << base_.paths << " shadow-res "
      << base_.shadowResolution << " clamp " << fmt("%g", double(base_.clamp)) << " max-bounces " << base_.maxBounces
      << " interleave " << base_.interleave << " batch " << base_.vplsPerBatch << "\n";
    s << "\nconvergence (least squares of log relRMSE_lit; the reference's own noise flattens the tail):\n";
    std::vector<Curve> cs = curves();
    for (const Curve& c : cs) {
        Fit byCount = fitLogLog(c.count, c.error), byTime = fitLogLog(c.time, c.error);
        // The upper half of the series: closer to the asymptotic rate.
        size_t h = c.count.size() / 2;
        std::vector<double> tc(c.count.begin() + long(h), c.count.end()), te(c.error.begin() + long(h), c.error.end());
        Fit tail = fitLogLog(tc, te);
        const char* unit = c.name == "pathtracer" ? "spp" : "N";
        s << fmt("slope %-10s %s^%+.3f  time^%+.3f  over %s=%g..%g (%zu points); upper half %s^%+.3f\n", c.name.c_str(),
                 unit, byCount.slope, byTime.slope, unit, c.count.front(), c.count.back(), byCount.points, unit,
                 tail.slope);
    }
    s << "\ncrossings with the path tracer's curve (equal time):\n";
    const Curve* pt = nullptr;
    for (const Curve& c : cs)
        if (c.name == "pathtracer") pt = &c;
    for (const Curve& c : cs) {
        if (!pt || &c == pt) continue;
        auto xs = crossings(sortedByTime(c), sortedByTime(*pt));
        if (xs.empty()) {
            s << "crossing " << c.name << ": none in the time range both curves cover\n";
            continue;
        }
        for (auto [t, e] : xs) s << fmt("crossing %-10s at %.3g s (relRMSE_lit %.3g)\n", c.name.c_str(), t, e);
    }
    s << "\ndefault and one-factor points (relRMSE_lit against the reference; vs_base: against the base settings' "
         "image at the same N):\n";
    for (const BenchRow& r : rows_) {
        if (r.kind != "irad") continue;
        bool isDefault = r.sampler == samplerName(base_.sampler) && r.paths == base_.paths &&
                         r.shadowRes == base_.shadowResolution && r.clamp == double(base_.clamp) &&
                         r.width == base_.width;
        if (r.factor == "paths" && !isDefault) continue;
        s << fmt("%-10s %s: %.3f s, relRMSE %.4g, relRMSE_lit %.4g, relMSE %.4g, mean_ratio_lit %.4f %.4f %.4f%s%s\n",
                 r.factor.c_str(), describeSettings(r).c_str(), r.totalS, r.relRmse, r.relRmseLit, r.relMse,
                 r.meanRatioLit[0], r.meanRatioLit[1], r.meanRatioLit[2],
                 r.relRmseLitVsBase ? fmt(", vs_base %.4g", *r.relRmseLitVsBase).c_str() : "",
                 r.visibilityRelRmseLit ? fmt(", visibility %.4g", *r.visibilityRelRmseLit).c_str() : "");
    }
    return s.str();
}

void Bench::plot(const std::string& path) {
    static const plot::Colour colours[] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {214, 39, 40}};
    static const plot::Marker markers[] = {plot::Marker::Circle, plot::Marker::Square, plot::Marker::Triangle,
                                           plot::Marker::Diamond};
    plot::LogLogChart chart;
    chart.title = "relRMSE_lit versus time: " + sceneName_ + " " + std::to_string(base_.width) + "x" +
                  std::to_string(base_.height);
    std::string tuned;
    if (base_.interleave > 1) tuned += fmt(", interleave %u", base_.interleave);
    if (base_.vplsPerBatch != RenderSettings{}.vplsPerBatch) tuned += fmt(", batch %u", base_.vplsPerBatch);
    chart.notes.push_back(fmt("%s, %u cores; reference %u spp; irad: shadow-res %u, clamp %g%s; labels: N, spp",
                              device_.c_str(), std::thread::hardware_concurrency(), opt_.refSpp, base_.shadowResolution,
                              double(base_.clamp), tuned.c_str()));
    chart.xLabel = "wall time per image (s)";
    chart.yLabel = "relRMSE_lit";
    size_t i = 0;
    for (const Curve& c : curves()) {
        plot::Series s;
        s.x = c.time;
        s.y = c.error;
        bool pt = c.name == "pathtracer";
        s.label = pt ? "path tracer (spp)" : c.name;
        s.colour = pt ? plot::Colour{40, 40, 40} : colours[i % 4];
        s.marker = pt ? plot::Marker::Cross : markers[i % 4];
        s.dashed = pt;
        if (i == 0 || pt)
            for (double n : c.count) s.pointLabels.push_back(fmt("%g", n));
        chart.series.push_back(s);
        ++i;
    }
    if (Status st = writePng(plot::drawLogLog(chart), path); !st) error_ = st.message();
}

int Bench::run() {
    loadStart_ = loadAverage();
    // The directory is made only when there are results to put in it, so that a bench that is
    // interrupted or fails leaves none behind; whether it can be made is known now.
    if (std::string e = directoryWriteError(opt_.outDir); !e.empty())
        return std::fprintf(stderr, "irad: %s\n", e.c_str()), 1;
    sceneName_ = sceneDisplayName(opt_.scene);
    auto scene = loadScene(opt_.scene);
    if (!scene) return std::fprintf(stderr, "irad: %s\n", scene.message().c_str()), 1;
    scene_ = std::move(*scene);
    sceneHash_ = hex64(sceneContentHash(scene_));
    base_ = opt_.base;
    base_.width = opt_.width, base_.height = opt_.height;
    base_.paths = opt_.basePaths;
    base_.seed = opt_.seed;

    ReferenceSettings rs;
    rs.width = base_.width, rs.height = base_.height;
    rs.samplesPerPixel = opt_.refSpp;
    rs.camera = base_.camera;
    rs.maxDepth = base_.maxBounces;
    rs.seed = 0;
    ProgressBar bar;
    auto reference = cachedReference(
        scene_, sceneName_, rs, opt_.useCache, [&](double f) { bar.update("reference", f); },
        [&](const std::string& line) {
            bar.finish();
            std::fprintf(stderr, "%s\n", line.c_str());
        });
    bar.finish();
    if (!reference) return std::fprintf(stderr, "irad: %s\n", reference.message().c_str()), 1;
    reference_ = std::move(reference->image);
    referenceNote_ = reference->cacheHit ? "cache hit " + reference->cachePath
                                         : fmt("rendered in %.1f s", reference->seconds) +
                                               (reference->cachePath.empty() ? "" : ", cached " + reference->cachePath);

    DeviceOptions device;
    const char* v = std::getenv("IRAD_VALIDATION");
    device.validation = opt_.validation || (v && *v && std::strcmp(v, "0") != 0);
    auto renderer = Renderer::create(device);
    if (!renderer) return std::fprintf(stderr, "irad: %s\n", renderer.message().c_str()), 1;
    renderer_ = std::move(*renderer);
    device_ = renderer_->deviceName();
    {  // Warm-up: the first render of a process pays for pipeline creation; keep it out of the figures.
        RenderSettings w = base_;
        w.width = w.height = 8;
        w.paths = 2;
        auto warm = renderer_->render(scene_, w);
        if (!warm) return std::fprintf(stderr, "irad: %s\n", warm.message().c_str()), 1;
    }
    bool ok = true;
    pathTracerCurve();
    ok = error_.empty();
    for (SamplerKind k : opt_.samplers)
        if (ok) ok = series(k);
    if (ok && (!opt_.shadowResValues.empty() || !opt_.clampValues.empty() || !opt_.sizeDivisors.empty() ||
               !opt_.interleaveValues.empty())) {
        ok = oneFactor(base_.paths);
        if (ok && opt_.floorPaths && opt_.floorPaths != base_.paths) ok = oneFactor(opt_.floorPaths);
    }
    if (!ok || !error_.empty()) return std::fprintf(stderr, "irad: %s\n", inCliTerms(error_).c_str()), 1;

    if (!makeDirectories(opt_.outDir))
        return std::fprintf(stderr, "irad: %s: cannot create directory: %s\n", opt_.outDir.c_str(), std::strerror(errno)), 1;
    const std::string csv = opt_.outDir + "/bench.csv", png = opt_.outDir + "/bench.png",
                      txt = opt_.outDir + "/summary.txt";
    if (Status st = writeBenchCsv(rows_, csv); !st) return std::fprintf(stderr, "irad: %s\n", st.message().c_str()), 1;
    plot(png);
    if (!error_.empty()) return std::fprintf(stderr, "irad: %s\n", error_.c_str()), 1;
    std::string text = summary();
    {
        std::ofstream out(txt);
        out << text;
        if (!out) return std::fprintf(stderr, "irad: %s: cannot write file\n", txt.c_str()), 1;
    }
    std::printf("%s", text.c_str());
    // The latest bench of this scene, kept where a later `irad render --target-error E --bench-csv`
    // can be pointed at it (the line below names the file).
    if (opt_.useCache) {
        std::string cached = benchCachePath(sceneName_, sceneContentHash(scene_));
        if (!cached.empty() && makeDirectories(cached.substr(0, cached.find_last_of('/'))) &&
            writeBenchCsv(rows_, cached).ok())
            std::fprintf(stderr, "bench: cached the CSV as %s\n", cached.c_str());
    }
    std::fprintf(stderr, "wrote %s, %s and %s (%zu rows)\n", csv.c_str(), png.c_str(), txt.c_str(), rows_.size());
    if (opt_.targetError) return reportTarget(rows_, *opt_.targetError, base_.width, base_.height, csv);
    return 0;
}

}  // namespace

int runBench(const BenchOptions& options) {
    if (options.targetError && !options.fromCsv.empty()) {
        auto rows = readBenchCsv(options.fromCsv);
        if (!rows) return std::fprintf(stderr, "irad: %s\n", rows.message().c_str()), 1;
        uint32_t w = options.width, h = options.height;
        if (!options.sizeGiven) largestSize(*rows, w, h);
        return reportTarget(*rows, *options.targetError, w, h, options.fromCsv);
    }
    Bench bench(options);
    return bench.run();
}

}  // namespace irad::cli
