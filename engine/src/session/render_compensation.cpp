// renderClampCompensation: the renderer's walk again, then rows of pixels over the threads as
// renderReference hands them out; each pixel's generator is seeded from (seed, pixel), so the
// image does not depend on the thread count.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <vector>

#include "irad/reference.h"
#include "lights/light_sampler.h"
#include "render/clamp_range.h"
#include "sampling/point_set.h"
#include "scene/brdf_model.h"
#include "scene/camera_rays.h"
#include "scene/camera_setup.h"
#include "scene/ray_scene.h"
#include "scene/scene_geometry.h"
#include "session/clamp_compensation.h"
#include "util/parallel.h"
#include "walk/quasi_random_walk.h"
#include "walk/vpl_placement.h"

namespace irad {

Status addCompensation(Image& image, const Image& compensation) {
    if (image.width != compensation.width || image.height != compensation.height)
        return Status::failure(ErrorCode::InvalidSettings, "compensation: the image is " + std::to_string(image.width) + "x" +
                               std::to_string(image.height) + ", the compensation " +
                               std::to_string(compensation.width) + "x" + std::to_string(compensation.height));
    for (size_t i = 0; i < image.rgba.size(); i += 4)
        for (int c = 0; c < 3; ++c) image.rgba[i + c] += compensation.rgba[i + c];
    return {};
}

Result<Image> renderClampCompensation(const Scene& scene, const RenderSettings& settings,
                                      const CompensationSettings& compensation, CompensationStats* stats,
                                      const std::function<void(double fraction)>& progress) {
    auto start = std::chrono::steady_clock::now();
    if (settings.width < 1 || settings.height < 1)
        return Status::failure(ErrorCode::InvalidSettings, "compensation: the image size must be at least 1 x 1");
    if (Status c = checkClamp(settings.clamp); !c) return c;
    Image image(settings.width, settings.height);
    std::fill(image.rgba.begin(), image.rgba.end(), 0.0f);
    CompensationStats local;
    if (settings.clamp == 0) {  // nothing was clamped: nothing to trace
        if (stats) *stats = local;
        if (progress) progress(1.0);
        return image;
    }
    if (compensation.samplesPerPixel < 1) return Status::failure(ErrorCode::InvalidSettings, "CompensationSettings::samplesPerPixel must be at least 1");
    if (Status s = validateScene(scene); !s) return s;
    SceneGeometry geometry(scene);
    auto camera = cameraFor(geometry, settings.camera);
    if (!camera) return camera.status();
    auto rays = RayScene::build(geometry);
    if (!rays) return Status::failure(ErrorCode::InvalidSettings, scene.source + ": " + rays.message());
    LightSampler lights(geometry);
    if (lights.empty())
        return Status::failure(ErrorCode::InvalidScene, scene.source + ": no light emits (every emitter has zero power or zero area)");
    // The renderer's VPLs for these settings (the walk is deterministic).
    std::vector<Vpl> vpls = placeVpls(geometry, **rays, lights, *camera, settings).walk.vpls;
    local.vplCount = vpls.size();
    ClampCompensation tracer(geometry, **rays, vpls, ClampModel::of(settings, geometry.radius()),
                             usesGltfBrdf(geometry, settings.brdf), std::max(1, compensation.maxDepth));
    CameraRays cameraRays(*camera, settings.width, settings.height);

    CompensationCounters counters;
    ChunkQueue rows(settings.height, 1);
    std::atomic<uint32_t> rowsDone{0};
    const uint32_t spp = compensation.samplesPerPixel;
    runOnThreads(std::min(threadCount(compensation.threads), settings.height), [&](unsigned worker) {
        for (uint64_t row, end; rows.take(row, end);) {
            const uint32_t y = uint32_t(row);
            for (uint32_t x = 0; x < settings.width; ++x) {
                uint64_t pixel = uint64_t(y) * settings.width + x;
                Pcg32 rng(hashCombine(compensation.seed, pixel), pixel);
                glm::dvec3 sum(0);
                for (uint32_t k = 0; k < spp; ++k) {
                    // The passes' sub-pixel jitters (RenderSession::writeCameras): Halton (2, 3).
                    double jx = RadicalInverse(0, k + 1) - 0.5, jy = RadicalInverse(1, k + 1) - 0.5;
                    const CameraRay ray = cameraRays.through(x + 0.5 - jx, y + 0.5 - jy);
                    sum += glm::dvec3(tracer.sample(ray.origin, ray.direction, rng, counters));
                }
                float* p = image.pixel(x, y);
                for (int c = 0; c < 3; ++c) p[c] = float(sum[c] / spp);
            }
            uint32_t done = rowsDone.fetch_add(1) + 1;
            if (worker == 0 && progress) progress(double(done) / settings.height);
        }
    });
    if (progress) progress(1.0);
    local.gatherRays = counters.gatherRays;
    local.gatherHits = counters.gatherHits;
    local.shadowRays = counters.shadowRays;
    local.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (stats) *stats = local;
    return image;
}

}  // namespace irad
