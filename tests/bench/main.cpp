// irad_bench_floor: what a VPL and a walk ray cost on this device at the least (the floor:
// minimal Vulkan pipelines, bare Embree) against what irad spends on them, in one run.
//
//   build/bin/irad_bench_floor                        # everything, 5 interleaved repetitions
//   build/bin/irad_bench_floor --benchmark_filter=cornell --benchmark_repetitions=3
//
// Google Benchmark runs the cases; each reports its time per unit of work in counters (us/cube,
// us/light, us/vpl, Mrays/s), the repetitions are interleaved in random order so that the
// machine's load drifts over all cases alike, and the medians are kept. After the run the
// summary tables hold irad against the floor (ratios of medians of this run only).
//
// GPU time: every Vulkan case records its repetitions into one command buffer, submits once and
// waits; "wall" is submit to fence, "ts" the sum of top-of-pipe..bottom-of-pipe timestamps, the
// way RenderSession fills RenderStats. On lavapipe the two differ: see the README.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_scenes.h"
#include "embree_floor.h"
#include "gpu_floor.h"
#include "irad/renderer.h"
#include "irad/session.h"
#include "lights/light_sampler.h"
#include "lights/shadow_frame.h"
#include "sampling/point_set.h"
#include "scene/camera_setup.h"
#include "scene/ray_scene.h"
#include "vk/vk_context.h"
#include "walk/quasi_random_walk.h"

namespace irad::bench {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

constexpr uint32_t kShadowRes = 256;  // the chosen settings: 256^2 cube faces,
constexpr uint32_t kImage = 512;      // 512^2 RGBA32F accumulation,
constexpr uint32_t kBatch = 32;       // 32 VPLs a pass (irad's default)
constexpr size_t kRays = 1u << 20;    // rays per Embree measurement

[[noreturn]] void fail(const std::string& what) {
    std::fprintf(stderr, "irad_bench_floor: %s\n", what.c_str());
    std::exit(1);
}

// ---------------------------------------------------------------------------------------------
// What the cases share, made on first use and kept for the run.

struct SceneData {
    uint64_t requested = 0;
    Scene scene;
    std::unique_ptr<SceneGeometry> geometry;
    TriangleSoup soup;
    std::vector<Vpl> vpls;  // kBatch of the walk's surface VPLs
    ShadowFrame frame;
    std::unique_ptr<FloorShadows> shadows;
    std::unique_ptr<EmbreeFloor> embree;
    std::unique_ptr<RayScene> rayScene;
    std::unique_ptr<RaySet> rays;
};

struct Env {
    std::unique_ptr<VulkanContext> ctx;  // the floor's device
    std::unique_ptr<Renderer> renderer;  // irad's, on a device of its own
    std::map<uint64_t, std::unique_ptr<SceneData>> scenes;
    std::map<std::pair<uint64_t, uint32_t>, std::unique_ptr<FloorShading>> shading;
    std::map<std::string, std::unique_ptr<RenderSession>> sessions;
};

Env& env() {
    static Env e;
    if (!e.ctx) {
        // The floor's cube-map lookups (shaders/floor_shade.*) need cube-map array views, which
        // irad itself does not use (it samples its maps as a 2D array).
        VkPhysicalDeviceFeatures cubeArrays{};
        cubeArrays.imageCubeArray = VK_TRUE;
        auto ctx = VulkanContext::create({}, cubeArrays);
        if (!ctx) fail(ctx.message());
        e.ctx = std::move(*ctx);
        auto r = Renderer::create();
        if (!r) fail(r.message());
        e.renderer = std::move(*r);
    }
    return e;
}

SceneData& sceneData(uint64_t triangles) {
    Env& e = env();
    auto& slot = e.scenes[triangles];
    if (!slot) {
        auto d = std::make_unique<SceneData>();
        d->requested = triangles;
        d->scene = cornellWithSphere(triangles);
        d->geometry = std::make_unique<SceneGeometry>(d->scene);
        d->soup = soupOf(*d->geometry);
        d->vpls = walkVpls(*d->geometry, 256, kBatch);
        if (d->vpls.size() != kBatch) fail("the walk left too few surface VPLs");
        d->frame = shadowFrameFor(d->geometry->center(), d->geometry->radius());
        // irad's near and far planes (lights/shadow_frame.h).
        float farPlane = 1.0f / d->frame.invFar;
        auto s = FloorShadows::create(*e.ctx, d->soup, d->vpls, kShadowRes, d->frame.nearPlane, farPlane);
        if (!s) fail(s.message());
        d->shadows = std::move(*s);
        slot = std::move(d);
    }
    return *slot;
}

FloorShading& floorShading(uint64_t triangles, uint32_t size) {
    Env& e = env();
    auto& slot = e.shading[{triangles, size}];
    if (!slot) {
        SceneData& d = sceneData(triangles);
        auto cam = cameraFor(*d.geometry, 0);
        if (!cam) fail(cam.message());
        glm::mat4 clip = jitteredClipFromWorld(*cam, size, size, glm::vec2(0));
        auto s = FloorShading::create(*e.ctx, d.soup, *d.shadows, clip, size, size);
        if (!s) fail(s.message());
        slot = std::move(*s);
    }
    return *slot;
}

void prepareRays(SceneData& d) {
    if (d.rays) return;
    d.embree = EmbreeFloor::create(d.soup);
    if (!d.embree) fail("Embree: could not create a device");
    auto rs = RayScene::build(*d.geometry);
    if (!rs) fail(rs.message());
    d.rayScene = std::move(*rs);
    d.rays = std::make_unique<RaySet>(makeRays(d.soup, kRays, d.geometry->radius(), 7));
}

// ---------------------------------------------------------------------------------------------
// Counters: per-iteration values averaged over the iterations of a repetition.

struct Tally {
    std::map<std::string, double> sums;
    int n = 0;
    void add(const std::map<std::string, double>& v) {
        for (auto& [k, x] : v) sums[k] += x;
        ++n;
    }
    void publish(benchmark::State& st) const {
        for (auto& [k, x] : sums) st.counters[k] = n ? x / n : 0.0;
    }
};

// ---------------------------------------------------------------------------------------------
// (a) cube shadow maps, (b) G-buffer and light passes: the floor.

void floorShadow(benchmark::State& st, uint64_t tris, FloorShadows::Variant v, uint32_t cubes, uint32_t reps) {
    SceneData& d = sceneData(tris);
    if (auto w = d.shadows->run(v, cubes, 1); !w) fail(w.message());  // warm-up (llvmpipe compiles on first use)
    Tally t;
    for (auto _ : st) {
        auto r = d.shadows->run(v, cubes, reps);
        if (!r) fail(r.message());
        st.SetIterationTime(r->wallSeconds);
        double n = double(reps) * cubes;
        t.add({{"us/cube", 1e6 * r->wallSeconds / n},
               {"cpu_us/cube", 1e6 * r->cpuSeconds / n},
               {"ts_us/cube", 1e6 * r->timestampSeconds / n}});
    }
    t.publish(st);
    st.counters["triangles"] = double(d.soup.triangleCount());
}

void floorGBuffer(benchmark::State& st, uint64_t tris, uint32_t size, uint32_t reps) {
    FloorShading& s = floorShading(tris, size);
    if (auto w = s.runGBuffer(1); !w) fail(w.message());
    Tally t;
    for (auto _ : st) {
        auto r = s.runGBuffer(reps);
        if (!r) fail(r.message());
        st.SetIterationTime(r->wallSeconds);
        t.add({{"us/pass", 1e6 * r->wallSeconds / reps},
               {"cpu_us/pass", 1e6 * r->cpuSeconds / reps},
               {"ts_us/pass", 1e6 * r->timestampSeconds / reps}});
    }
    t.publish(st);
}

void floorLights(benchmark::State& st, uint32_t size, uint32_t lightsPerPass, uint32_t passes, uint32_t reps,
                 FloorShading::LightVariant v = {}) {
    FloorShading& s = floorShading(0, size);
    if (auto w = s.runLights(lightsPerPass, passes, 1, v); !w) fail(w.message());
    Tally t;
    for (auto _ : st) {
        auto r = s.runLights(lightsPerPass, passes, reps, v);
        if (!r) fail(r.message());
        st.SetIterationTime(r->wallSeconds);
        double n = double(reps) * passes * lightsPerPass;
        t.add({{"us/light", 1e6 * r->wallSeconds / n},
               {"cpu_us/light", 1e6 * r->cpuSeconds / n},
               {"ts_us/light", 1e6 * r->timestampSeconds / n}});
    }
    t.publish(st);
}

// The light pass rendered with irad's shadow encoding and with the alternatives, compared.
void checkVisibility(benchmark::State& st) {
    SceneData& d = sceneData(0);
    FloorShading& s = floorShading(0, kImage);
    FloorShading::VisibilityCheck c;
    for (auto _ : st) {
        auto t0 = Clock::now();
        auto r = s.checkVisibility(*d.shadows);
        if (!r) fail(r.message());
        c = *r;
        st.SetIterationTime(since(t0));
    }
    st.counters["relL1_reversedZ"] = c.relL1ReversedZ;
    st.counters["pixels_reversedZ"] = c.pixelsReversedZ;
    st.counters["relL1_texelFetch"] = c.relL1Fetch;
    st.counters["pixels_texelFetch"] = c.pixelsFetch;
}

// Every light-pass formulation's 32-light image against the storage buffer's.
void checkFormulations(benchmark::State& st) {
    SceneData& d = sceneData(0);
    FloorShading& s = floorShading(0, kImage);
    std::vector<FloorShading::FormulationError> errors;
    for (auto _ : st) {
        auto t0 = Clock::now();
        auto r = s.checkFormulations(*d.shadows);
        if (!r) fail(r.message());
        errors = *r;
        st.SetIterationTime(since(t0));
    }
    for (size_t i = 0; i < errors.size(); ++i) {
        std::string name = formulationName(kLightFormulations[i]);
        st.counters["relRMSE_" + name] = errors[i].relRmse;
        st.counters["maxrel_" + name] = errors[i].maxRelative;
    }
}

// (c) rays: bare Embree, irad's RayScene, irad's walk.

void floorEmbree(benchmark::State& st, uint64_t tris, unsigned threads) {
    SceneData& d = sceneData(tris);
    prepareRays(d);
    d.embree->trace(*d.rays, threads);  // warm-up
    Tally t;
    uint64_t hits = 0;
    for (auto _ : st) {
        double c0 = processCpuSeconds();
        double s = d.embree->trace(*d.rays, threads, &hits);
        double c = processCpuSeconds() - c0;
        st.SetIterationTime(s);
        double n = double(d.rays->origins.size());
        t.add({{"Mrays/s", 1e-6 * n / s}, {"Mrays/cpu_s", 1e-6 * n / c}});
    }
    t.publish(st);
    st.counters["hit_fraction"] = double(hits) / double(d.rays->origins.size());
}

void iradRayScene(benchmark::State& st, uint64_t tris, unsigned threads) {
    SceneData& d = sceneData(tris);
    prepareRays(d);
    traceRayScene(*d.rayScene, *d.rays, threads);
    Tally t;
    for (auto _ : st) {
        double c0 = processCpuSeconds();
        double s = traceRayScene(*d.rayScene, *d.rays, threads);
        double c = processCpuSeconds() - c0;
        st.SetIterationTime(s);
        double n = double(d.rays->origins.size());
        t.add({{"Mrays/s", 1e-6 * n / s}, {"Mrays/cpu_s", 1e-6 * n / c}});
    }
    t.publish(st);
}

// `rounds` walks of `paths` paths an iteration: 2^17 paths make a VPL list of ~14 MB, which
// the walk writes through memory; the 4096 paths of a typical render keep it in cache.
void iradWalk(benchmark::State& st, uint64_t tris, unsigned threads, uint64_t paths, int rounds = 1) {
    SceneData& d = sceneData(tris);
    prepareRays(d);
    LightSampler lights(*d.geometry);
    WalkSettings ws;
    ws.paths = paths;
    ws.threads = threads;
    quasiRandomWalk(*d.geometry, *d.rayScene, lights, ws);  // warm-up
    Tally t;
    uint64_t rays = 0, vpls = 0;
    for (auto _ : st) {
        auto t0 = Clock::now();
        double c0 = processCpuSeconds();
        rays = 0;
        for (int r = 0; r < rounds; ++r) {
            WalkResult w = quasiRandomWalk(*d.geometry, *d.rayScene, lights, ws);
            rays += w.raysTraced;
            vpls = w.vpls.size();
        }
        double c = processCpuSeconds() - c0;
        double s = since(t0);
        st.SetIterationTime(s);
        t.add({{"Mrays/s", 1e-6 * double(rays) / s}, {"Mrays/cpu_s", 1e-6 * double(rays) / c}});
    }
    t.publish(st);
    st.counters["rays"] = double(rays) / rounds;
    st.counters["vpls"] = double(vpls);
}

// irad's own cost: a RenderSession (walk done once), restarted and rendered each iteration.
// passes = 0: all of them; else the first `passes` (the VPLs in them counted exactly).

uint64_t vplsInFirstPasses(uint64_t vplCount, uint32_t passCount, uint32_t k) {
    // RenderSession's layout (render_session.cpp): VPL i in pass i % P, passes in van der Corput order.
    std::vector<uint32_t> order(passCount);
    for (uint32_t p = 0; p < passCount; ++p) order[p] = p;
    std::stable_sort(order.begin(), order.end(),
                     [](uint32_t a, uint32_t b) { return RadicalInverse(0, a) < RadicalInverse(0, b); });
    uint64_t n = 0;
    for (uint32_t s = 0; s < std::min(k, passCount); ++s)
        n += vplCount / passCount + (order[s] < vplCount % passCount ? 1 : 0);
    return n;
}

// shadowLod: RenderSettings::shadowLevelsOfDetail (false: every triangle into every map).
void iradSession(benchmark::State& st, uint64_t tris, uint32_t size, uint32_t paths, uint32_t passes,
                 bool shadowLod = true) {
    Env& e = env();
    std::string key = std::to_string(tris) + "/" + std::to_string(size) + "/" + std::to_string(paths) +
                      (shadowLod ? "" : "/exact");
    auto& session = e.sessions[key];
    if (!session) {
        SceneData& d = sceneData(tris);
        RenderSettings rs;
        rs.width = rs.height = size;
        rs.paths = paths;
        rs.shadowResolution = kShadowRes;
        rs.vplsPerBatch = kBatch;
        rs.shadowLevelsOfDetail = shadowLod;
        auto s = e.renderer->beginSession(d.scene, rs);
        if (!s) fail(s.message());
        session = std::move(*s);
    }
    RenderSession& s = *session;
    const uint32_t k = passes ? std::min(passes, s.passCount()) : s.passCount();
    const uint64_t vpls = passes ? vplsInFirstPasses(s.vplCount(), s.passCount(), k) : s.vplCount();
    auto renderOnce = [&]() {
        if (Status r = s.restart(); !r) fail(r.message());
        if (Status r = s.renderPasses(k); !r) fail(r.message());
    };
    renderOnce();  // warm-up
    Tally t;
    for (auto _ : st) {
        RenderStats before = s.stats();
        if (Status r = s.restart(); !r) fail(r.message());
        auto t0 = Clock::now();
        double c0 = processCpuSeconds();
        if (Status r = s.renderPasses(k); !r) fail(r.message());
        double cpu = processCpuSeconds() - c0;
        double wall = since(t0);
        st.SetIterationTime(wall);
        const RenderStats& after = s.stats();
        double n = double(std::max<uint64_t>(vpls, 1));
        double shadow = after.shadowSeconds - before.shadowSeconds;
        double shading = after.shadingSeconds - before.shadingSeconds;
        double triangles = double(after.shadowTriangles - before.shadowTriangles);
        t.add({{"shadow_tris/vpl", triangles / n},
               {"shadow_ts_us/vpl", 1e6 * shadow / n},
               {"shading_ts_us/vpl", 1e6 * shading / n},
               {"wall_us/vpl", 1e6 * wall / n},
               {"cpu_us/vpl", 1e6 * cpu / n},
               {"wall_ms", 1e3 * wall}});
    }
    t.publish(st);
    st.counters["vpls"] = double(vpls);
    st.counters["passes"] = double(k);
    st.counters["walk_s"] = s.stats().walkSeconds;
}

// ---------------------------------------------------------------------------------------------
// The cases.

const uint64_t kTriangleSweep[] = {10000, 100000, 1000000};
const uint32_t kSizeSweep[] = {128, 256, 512, 1024};
const uint32_t kPathSweep[] = {64, 256, 1024};

std::string triName(uint64_t t) { return t == 0 ? "cornell" : "tris:" + std::to_string(t); }

// Cubes a pass and reps an iteration, so that an iteration stays well under a second.
uint32_t cubesFor(uint64_t tris) { return tris >= 1000000 ? 2 : tris >= 100000 ? 8 : 32; }
uint32_t shadowRepsFor(uint64_t tris) { return tris == 0 ? 8 : 1; }

void registerAll() {
    using benchmark::RegisterBenchmark;
    auto gpu = [](benchmark::internal::Benchmark* b, int iterations = 2) {
        b->UseManualTime()->Iterations(iterations)->Unit(benchmark::kMillisecond);
    };
    // (a) shadows: the floor variants and the probes that separate irad's choices.
    struct Named {
        const char* name;
        FloorShadows::Variant v;
    };
    const Named shadowCases[] = {
        {"floor/shadow/cornell/layered/faces:6", {6, false, false, false}},
        {"floor/shadow/cornell/layered/faces:5", {5, false, false, false}},
        {"floor/shadow/cornell/percube/faces:6", {6, false, false, true}},
        {"floor/shadow/cornell/percube/faces:5", {5, false, false, true}},
        {"probe/shadow/cornell/layered/faces:6+vscull", {6, true, false, false}},
        {"probe/shadow/cornell/layered/faces:5+lineardepth", {5, false, true, false}},
        {"probe/shadow/cornell/layered/faces:6+vscull+lineardepth", {6, true, true, false}},
    };
    for (const Named& c : shadowCases) {
        FloorShadows::Variant v = c.v;
        gpu(RegisterBenchmark(c.name, [v](benchmark::State& st) { floorShadow(st, 0, v, kBatch, 8); }));
    }
    // (b) light passes and the G-buffer at the chosen size.
    gpu(RegisterBenchmark("floor/gbuffer/cornell/512", [](benchmark::State& st) { floorGBuffer(st, 0, kImage, 16); }));
    gpu(RegisterBenchmark("floor/light/cornell/512/lights:1",
                          [](benchmark::State& st) { floorLights(st, kImage, 1, kBatch, 2); }));
    gpu(RegisterBenchmark("floor/light/cornell/512/lights:32",
                          [](benchmark::State& st) { floorLights(st, kImage, kBatch, 1, 4); }));
    FloorShading::LightVariant fetch, none;
    fetch.lookup = 1;
    none.lookup = 2;
    gpu(RegisterBenchmark("probe/light/cornell/512/lights:32+texelfetch",
                          [fetch](benchmark::State& st) { floorLights(st, kImage, kBatch, 1, 4, fetch); }));
    gpu(RegisterBenchmark("probe/light/cornell/512/lights:32+nolookup",
                          [none](benchmark::State& st) { floorLights(st, kImage, kBatch, 1, 4, none); }));
    // The floor's formulation is LightFormulation::Lean; the others as probes against it.
    for (LightFormulation f : kLightFormulations) {
        if (f == LightFormulation::Lean) continue;
        FloorShading::LightVariant v;
        v.formulation = f;
        gpu(RegisterBenchmark(("probe/light/cornell/512/lights:32+" + std::string(formulationName(f))).c_str(),
                              [v](benchmark::State& st) { floorLights(st, kImage, kBatch, 1, 4, v); }));
    }
    gpu(RegisterBenchmark("check/formulations/cornell/512", checkFormulations)->Repetitions(1), 1);
    gpu(RegisterBenchmark("check/visibility/cornell/512", checkVisibility)->Repetitions(1), 1);
    // (c) rays.
    for (unsigned threads : {1u, 2u}) {
        std::string t = "/threads:" + std::to_string(threads);
        gpu(RegisterBenchmark(("floor/embree/cornell" + t).c_str(),
                              [threads](benchmark::State& st) { floorEmbree(st, 0, threads); }),
            3);
        gpu(RegisterBenchmark(("irad/rayscene/cornell" + t).c_str(),
                              [threads](benchmark::State& st) { iradRayScene(st, 0, threads); }),
            3);
        gpu(RegisterBenchmark(("irad/walk/cornell" + t).c_str(),
                              [threads](benchmark::State& st) { iradWalk(st, 0, threads, 1u << 17); }),
            3);
        gpu(RegisterBenchmark(("irad/walk/cornell/paths:4096" + t).c_str(),
                              [threads](benchmark::State& st) { iradWalk(st, 0, threads, 4096, 32); }),
            3);
    }
    // irad's per-VPL cost against the VPL count.
    // (3 repetitions whatever --benchmark_repetitions says: a session of 1024 paths takes seconds.)
    for (uint32_t paths : kPathSweep)
        gpu(RegisterBenchmark(("irad/session/cornell/512/paths:" + std::to_string(paths)).c_str(),
                              [paths](benchmark::State& st) { iradSession(st, 0, kImage, paths, 0); })
                ->Repetitions(3),
            1);
    // Image size.
    for (uint32_t size : kSizeSweep) {
        std::string s = std::to_string(size);
        gpu(RegisterBenchmark(("floor/light/cornell/" + s + "/lights:32").c_str(),
                              [size](benchmark::State& st) { floorLights(st, size, kBatch, 1, size >= 1024 ? 1 : 4); }));
        gpu(RegisterBenchmark(("floor/gbuffer/cornell/" + s).c_str(),
                              [size](benchmark::State& st) { floorGBuffer(st, 0, size, 8); }));
        // The first 4 of the session's 16 passes (~28 VPLs each).
        gpu(RegisterBenchmark(("irad/session/cornell/" + s + "/paths:256/passes:4").c_str(),
                              [size](benchmark::State& st) { iradSession(st, 0, size, 256, 4); }),
            1);
    }
    // Triangle count: a sphere of 1e4 .. 1e6 triangles in the box.
    for (uint64_t tris : kTriangleSweep) {
        std::string n = triName(tris);
        uint32_t cubes = cubesFor(tris);
        gpu(RegisterBenchmark(("floor/shadow/" + n + "/layered/faces:5").c_str(),
                              [tris, cubes](benchmark::State& st) {
                                  floorShadow(st, tris, {5, false, false, false}, cubes, shadowRepsFor(tris));
                              }),
            1);
        gpu(RegisterBenchmark(("probe/shadow/" + n + "/layered/faces:6+vscull+lineardepth").c_str(),
                              [tris, cubes](benchmark::State& st) {
                                  floorShadow(st, tris, {6, true, true, false}, cubes, shadowRepsFor(tris));
                              }),
            1);
        gpu(RegisterBenchmark(("floor/gbuffer/" + n + "/512").c_str(),
                              [tris](benchmark::State& st) { floorGBuffer(st, tris, kImage, 1); }),
            1);
        // Few paths and passes: a pass of irad holds ~V/P VPLs, about as many as `cubes`.
        uint32_t paths = tris >= 1000000 ? 16 : tris >= 100000 ? 64 : 256;
        uint32_t passes = tris >= 1000000 ? 1 : 2;
        gpu(RegisterBenchmark(("irad/session/" + n + "/512/paths:" + std::to_string(paths)).c_str(),
                              [tris, paths, passes](benchmark::State& st) { iradSession(st, tris, kImage, paths, passes); }),
            1);
        // The same without the shadow maps' levels of detail: what they save.
        gpu(RegisterBenchmark(("irad/session/" + n + "/512/paths:" + std::to_string(paths) + "+lod:off").c_str(),
                              [tris, paths, passes](benchmark::State& st) {
                                  iradSession(st, tris, kImage, paths, passes, false);
                              }),
            1);
        gpu(RegisterBenchmark(("floor/embree/" + n + "/threads:2").c_str(),
                              [tris](benchmark::State& st) { floorEmbree(st, tris, 2); }),
            1);
        gpu(RegisterBenchmark(("irad/walk/" + n + "/threads:2").c_str(),
                              [tris](benchmark::State& st) { iradWalk(st, tris, 2, 1u << 15); }),
            1);
    }
}

// ---------------------------------------------------------------------------------------------
// Medians of this run, and the tables built from them.

std::map<std::string, std::map<std::string, double>> gMedians;

class Reporter : public benchmark::ConsoleReporter {
public:
    void ReportRuns(const std::vector<Run>& runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const Run& r : runs) {
            bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
            bool single = r.run_type == Run::RT_Iteration && r.repetitions <= 1;
            if (!median && !single) continue;
            auto& m = gMedians[r.run_name.function_name];
            for (auto& [k, c] : r.counters) m[k] = c.value;
        }
    }
};

double get(const std::string& name, const std::string& counter) {
    auto it = gMedians.find(name);
    if (it == gMedians.end()) return NAN;
    auto c = it->second.find(counter);
    return c == it->second.end() ? NAN : c->second;
}

std::string fmt(double v, int digits = 3) {
    if (!std::isfinite(v)) return "-";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}
std::string ratio(double a, double b) { return std::isfinite(a) && std::isfinite(b) && b > 0 ? fmt(a / b) + "x" : "-"; }

std::string loadAverage() {
    std::ifstream f("/proc/loadavg");
    std::string a, b, c;
    f >> a >> b >> c;
    return a + " " + b + " " + c;
}

void printSummary(const std::string& loadStart, const std::string& device) {
    std::ostringstream o;
    o << "\n== irad_bench_floor summary (medians of this run) ==\n";
    o << "device: " << device << ", " << std::thread::hardware_concurrency() << " CPU threads"
      << "; load average (1/5/15 min) at start " << loadStart << ", at end " << loadAverage() << "\n";
    o << "settings: Cornell box, " << kImage << "^2 RGBA32F, " << kShadowRes << "^2 D32 cube faces, " << kBatch
      << " VPLs a pass. cpu = CPU time of the process (all of lavapipe's threads), wall = submit to fence, "
         "ts = GPU timestamps as RenderStats records them\n";

    const std::string session = "irad/session/cornell/512/paths:" + std::to_string(kPathSweep[2]);
    // The floor's cheapest maps: 5 faces, a render pass per cube (as irad renders them).
    const std::string fs = "floor/shadow/cornell/percube/faces:5", fl = "floor/light/cornell/512/lights:32",
                      fg = "floor/gbuffer/cornell/512";
    auto floorShadow = [&](const char* m) { return get(fs, std::string(m) + "/cube"); };
    auto floorShade = [&](const char* m) {
        return get(fl, std::string(m) + "/light") + get(fg, std::string(m) + "/pass") / kBatch;
    };
    const double iShadow = get(session, "shadow_ts_us/vpl"), iShade = get(session, "shading_ts_us/vpl");

    o << "\nPer VPL (" << session << ": " << fmt(get(session, "vpls"), 5) << " VPLs; floor shadow: 5 faces, a render pass "
      << "per cube; floor shading: 32-light pass + G-buffer / 32)\n";
    o << "| us per VPL | floor ts | irad ts | irad / floor (ts) | floor cpu | irad cpu | irad / floor (cpu) | floor wall | "
         "irad wall | irad / floor (wall) |\n";
    o << "|---|---|---|---|---|---|---|---|---|---|\n";
    o << "| shadow | " << fmt(floorShadow("ts_us")) << " | " << fmt(iShadow) << " | " << ratio(iShadow, floorShadow("ts_us"))
      << " | " << fmt(floorShadow("cpu_us")) << " | | | " << fmt(floorShadow("us")) << " | | |\n";
    o << "| shading | " << fmt(floorShade("ts_us")) << " | " << fmt(iShade) << " | " << ratio(iShade, floorShade("ts_us"))
      << " | " << fmt(floorShade("cpu_us")) << " | | | " << fmt(floorShade("us")) << " | | |\n";
    {
        double ft = floorShadow("ts_us") + floorShade("ts_us"), fc = floorShadow("cpu_us") + floorShade("cpu_us"),
               fw = floorShadow("us") + floorShade("us");
        double ic = get(session, "cpu_us/vpl"), iw = get(session, "wall_us/vpl");
        o << "| total | " << fmt(ft) << " | " << fmt(iShadow + iShade) << " | " << ratio(iShadow + iShade, ft) << " | "
          << fmt(fc) << " | " << fmt(ic) << " | " << ratio(ic, fc) << " | " << fmt(fw) << " | " << fmt(iw) << " | "
          << ratio(iw, fw) << " |\n";
    }

    o << "\nWalk rays (Cornell box, single incoherent rays; Mrays per second of wall time and per CPU second)\n";
    o << "| threads | walk paths | Embree wall | Embree cpu | irad RayScene wall | RayScene cpu | irad walk wall | "
         "walk cpu | walk / Embree (wall) | walk / Embree (cpu) |\n";
    o << "|---|---|---|---|---|---|---|---|---|---|\n";
    for (int t : {1, 2})
        for (const char* paths : {"", "/paths:4096"}) {
            std::string s = "/threads:" + std::to_string(t);
            std::string e = "floor/embree/cornell" + s, r = "irad/rayscene/cornell" + s,
                        w = "irad/walk/cornell" + std::string(paths) + s;
            o << "| " << t << " | " << (*paths ? "4096 (x32)" : "131072") << " | " << fmt(get(e, "Mrays/s")) << " | "
              << fmt(get(e, "Mrays/cpu_s")) << " | " << fmt(get(r, "Mrays/s")) << " | " << fmt(get(r, "Mrays/cpu_s"))
              << " | " << fmt(get(w, "Mrays/s")) << " | " << fmt(get(w, "Mrays/cpu_s")) << " | "
              << ratio(get(w, "Mrays/s"), get(e, "Mrays/s")) << " | " << ratio(get(w, "Mrays/cpu_s"), get(e, "Mrays/cpu_s"))
              << " |\n";
        }

    o << "\nShadow variants (Cornell, 32 cubes a pass, us per cube; the ratio is cpu against the 5-face per-cube floor)\n";
    o << "| variant | cpu | wall | ts | / floor (cpu) |\n|---|---|---|---|---|\n";
    for (const char* v : {"floor/shadow/cornell/layered/faces:6", "floor/shadow/cornell/layered/faces:5",
                          "floor/shadow/cornell/percube/faces:6", "floor/shadow/cornell/percube/faces:5",
                          "probe/shadow/cornell/layered/faces:6+vscull", "probe/shadow/cornell/layered/faces:5+lineardepth",
                          "probe/shadow/cornell/layered/faces:6+vscull+lineardepth"}) {
        double c = get(v, "cpu_us/cube");
        o << "| " << v << " | " << fmt(c) << " | " << fmt(get(v, "us/cube")) << " | " << fmt(get(v, "ts_us/cube"))
          << " | " << ratio(c, floorShadow("cpu_us")) << " |\n";
    }
    o << "\nLight passes (512^2, us per light, cpu / wall): 1 light a pass "
      << fmt(get("floor/light/cornell/512/lights:1", "cpu_us/light")) << " / "
      << fmt(get("floor/light/cornell/512/lights:1", "us/light")) << "; 32 looped in one pass "
      << fmt(get(fl, "cpu_us/light")) << " / " << fmt(get(fl, "us/light")) << "; G-buffer pass "
      << fmt(get(fg, "cpu_us/pass")) << " / " << fmt(get(fg, "us/pass")) << " us\n";

    o << "Light-pass probes (512^2, 32 lights, cpu us/light): shadow test by texelFetch with the face picked by hand "
      << fmt(get("probe/light/cornell/512/lights:32+texelfetch", "cpu_us/light")) << " ("
      << ratio(get("probe/light/cornell/512/lights:32+texelfetch", "cpu_us/light"), get(fl, "cpu_us/light"))
      << " of the cube lookup), no shadow test " << fmt(get("probe/light/cornell/512/lights:32+nolookup", "cpu_us/light"))
      << " (" << ratio(get("probe/light/cornell/512/lights:32+nolookup", "cpu_us/light"), get(fl, "cpu_us/light"))
      << ")\n";
    {
        const std::string c = "check/visibility/cornell/512";
        o << "Same image? 32-light pass, relative L1 difference (fraction of pixels off by > 1 %): reversed-Z hardware "
             "depth vs irad's distance/far encoding "
          << fmt(get(c, "relL1_reversedZ")) << " (" << fmt(get(c, "pixels_reversedZ")) << "); texelFetch vs cube lookup "
          << fmt(get(c, "relL1_texelFetch")) << " (" << fmt(get(c, "pixels_texelFetch")) << ")\n";
    }

    {
        // ns per pixel and light: us per light over the 512^2 pixels.
        const double perPixel = 1e3 / (double(kImage) * kImage);
        const std::string c = "check/formulations/cornell/512";
        const std::string storage = "probe/light/cornell/512/lights:32+storage";
        o << "\nLight-pass formulations (512^2, 32 lights a pass; ns per pixel and light; image against the "
             "storage buffer's: relRMSE, largest difference / mean)\n";
        o << "| formulation | cpu ns | wall ns | ts ns | storage / this (cpu) | relRMSE | max diff |\n"
          << "|---|---|---|---|---|---|---|\n";
        for (LightFormulation f : kLightFormulations) {
            std::string name = formulationName(f);
            std::string n = f == LightFormulation::Lean ? fl : "probe/light/cornell/512/lights:32+" + name;
            o << "| " << name << (f == LightFormulation::Lean ? " (the floor)" : "") << " | "
              << fmt(perPixel * get(n, "cpu_us/light")) << " | " << fmt(perPixel * get(n, "us/light")) << " | "
              << fmt(perPixel * get(n, "ts_us/light")) << " | "
              << ratio(get(storage, "cpu_us/light"), get(n, "cpu_us/light")) << " | " << fmt(get(c, "relRMSE_" + name))
              << " | " << fmt(get(c, "maxrel_" + name)) << " |\n";
        }
        const std::string s256 = "irad/session/cornell/512/paths:256";
        o << "irad's shading (" << s256 << ", " << fmt(get(s256, "vpls"), 4) << " VPLs): "
          << fmt(perPixel * get(s256, "shading_ts_us/vpl")) << " ns per pixel and VPL (ts), shadow maps + shading "
          << fmt(perPixel * get(s256, "cpu_us/vpl")) << " cpu ns per pixel and VPL\n";
    }

    o << "\nirad against VPL count (Cornell, 512^2, all passes of a session)\n";
    o << "| paths | VPLs | passes | shadow ts us/VPL | shading ts us/VPL | cpu us/VPL | wall us/VPL | cpu ms | wall ms |\n";
    o << "|---|---|---|---|---|---|---|---|---|\n";
    std::vector<double> xs, cs, ws;
    for (uint32_t p : kPathSweep) {
        std::string n = "irad/session/cornell/512/paths:" + std::to_string(p);
        double v = get(n, "vpls"), c = get(n, "cpu_us/vpl") * v * 1e-3, w = get(n, "wall_ms");
        o << "| " << p << " | " << fmt(v, 6) << " | " << fmt(get(n, "passes"), 5) << " | "
          << fmt(get(n, "shadow_ts_us/vpl")) << " | " << fmt(get(n, "shading_ts_us/vpl")) << " | "
          << fmt(get(n, "cpu_us/vpl")) << " | " << fmt(get(n, "wall_us/vpl")) << " | " << fmt(c, 4) << " | "
          << fmt(w, 4) << " |\n";
        if (std::isfinite(v) && std::isfinite(c) && std::isfinite(w)) {
            xs.push_back(v);
            cs.push_back(c);
            ws.push_back(w);
        }
    }
    auto fit = [&](const std::vector<double>& ys, const char* what) {
        double mx = 0, my = 0;
        for (size_t i = 0; i < xs.size(); ++i) mx += xs[i] / xs.size(), my += ys[i] / xs.size();
        double sxy = 0, sxx = 0, worst = 0;
        for (size_t i = 0; i < xs.size(); ++i) sxy += (xs[i] - mx) * (ys[i] - my), sxx += (xs[i] - mx) * (xs[i] - mx);
        double b = sxy / sxx, a = my - b * mx;
        for (size_t i = 0; i < xs.size(); ++i) worst = std::max(worst, std::abs(a + b * xs[i] - ys[i]) / ys[i]);
        o << "fit (" << what << "): ms = " << fmt(a) << " + " << fmt(1e3 * b) << " us x VPLs; worst relative residual "
          << fmt(100 * worst, 2) << " %\n";
    };
    if (xs.size() >= 2) {
        fit(cs, "cpu");
        fit(ws, "wall");
    }

    o << "\nTriangle count (a sphere in the box, 512^2, 256^2 maps; us per cube or VPL)\n";
    o << "| triangles | floor 5-face cpu | floor ts | irad-method probe cpu | probe ts | irad shadow ts | irad / floor (ts) | "
         "irad / probe (ts) | floor G-buffer cpu ms | irad cpu us/VPL | irad wall us/VPL | Embree Mrays/cpu-s | "
         "walk Mrays/cpu-s | shadow tris/VPL | exact: irad shadow ts | exact: tris/VPL |\n";
    o << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (uint64_t t : kTriangleSweep) {
        std::string n = triName(t);
        std::string sess, exact;  // with the shadow maps' levels of detail, and without
        for (auto& entry : gMedians)
            if (entry.first.rfind("irad/session/" + n + "/", 0) == 0)
                (entry.first.find("+lod:off") == std::string::npos ? sess : exact) = entry.first;
        std::string f = "floor/shadow/" + n + "/layered/faces:5";
        std::string pr = "probe/shadow/" + n + "/layered/faces:6+vscull+lineardepth";
        double ft = get(f, "ts_us/cube"), it = get(sess, "shadow_ts_us/vpl"), pt = get(pr, "ts_us/cube");
        o << "| " << fmt(get(f, "triangles"), 7) << " | " << fmt(get(f, "cpu_us/cube")) << " | " << fmt(ft) << " | "
          << fmt(get(pr, "cpu_us/cube")) << " | " << fmt(pt) << " | " << fmt(it) << " | " << ratio(it, ft) << " | "
          << ratio(it, pt) << " | " << fmt(1e-3 * get("floor/gbuffer/" + n + "/512", "cpu_us/pass")) << " | "
          << fmt(get(sess, "cpu_us/vpl")) << " | " << fmt(get(sess, "wall_us/vpl")) << " | "
          << fmt(get("floor/embree/" + n + "/threads:2", "Mrays/cpu_s")) << " | "
          << fmt(get("irad/walk/" + n + "/threads:2", "Mrays/cpu_s")) << " | " << fmt(get(sess, "shadow_tris/vpl"))
          << " | " << fmt(get(exact, "shadow_ts_us/vpl")) << " | " << fmt(get(exact, "shadow_tris/vpl")) << " |\n";
    }

    o << "\nImage size (Cornell, 256 paths, 4 passes; floor shading = 32-light pass + G-buffer / 32; us per VPL)\n";
    o << "| size | floor shading ts | irad shading ts | irad / floor (ts) | floor shading cpu | floor shadow + shading cpu | "
         "irad cpu | irad / floor (cpu) | irad wall |\n";
    o << "|---|---|---|---|---|---|---|---|---|\n";
    for (uint32_t z : kSizeSweep) {
        std::string sz = std::to_string(z);
        std::string sess = "irad/session/cornell/" + sz + "/paths:256/passes:4";
        std::string l = "floor/light/cornell/" + sz + "/lights:32", g = "floor/gbuffer/cornell/" + sz;
        double ft = get(l, "ts_us/light") + get(g, "ts_us/pass") / kBatch;
        double fc = get(l, "cpu_us/light") + get(g, "cpu_us/pass") / kBatch;
        double is = get(sess, "shading_ts_us/vpl"), ic = get(sess, "cpu_us/vpl");
        o << "| " << z << "^2 | " << fmt(ft) << " | " << fmt(is) << " | " << ratio(is, ft) << " | " << fmt(fc) << " | "
          << fmt(fc + floorShadow("cpu_us")) << " | " << fmt(ic) << " | " << ratio(ic, fc + floorShadow("cpu_us"))
          << " | " << fmt(get(sess, "wall_us/vpl")) << " |\n";
    }
    std::cout << o.str() << std::flush;
}

}  // namespace
}  // namespace irad::bench

int main(int argc, char** argv) {
    using namespace irad::bench;
    // Defaults a plain run gets (any flag given on the command line wins).
    std::vector<std::string> extra = {"--benchmark_repetitions=5", "--benchmark_report_aggregates_only=true",
                                      "--benchmark_enable_random_interleaving=true"};
    std::vector<char*> args(argv, argv + argc);
    std::vector<std::string> keep;
    for (const std::string& e : extra) {
        std::string flag = e.substr(0, e.find('='));
        bool given = false;
        for (int i = 1; i < argc; ++i) given |= std::strncmp(argv[i], flag.c_str(), flag.size()) == 0;
        if (!given) keep.push_back(e);
    }
    for (std::string& k : keep) args.insert(args.begin() + 1, k.data());
    int n = int(args.size());
    args.push_back(nullptr);
    benchmark::Initialize(&n, args.data());
    if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
    const std::string load = loadAverage();
    registerAll();
    Reporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    std::string device = gMedians.empty() ? "" : env().ctx->deviceName();
    if (!gMedians.empty()) printSummary(load, device);
    benchmark::Shutdown();
    return 0;
}
