// renderReference: the scene prepared once, then rows of pixels handed out to the threads
// through an atomic counter. Every pixel draws from its own generator, seeded from (seed,
// pixel index), so the image does not depend on which thread rendered which row.
#include <algorithm>
#include <atomic>
#include <vector>

#include "irad/reference.h"
#include "util/parallel.h"
#include "reference_version.h"
#include "reference/area_lights.h"
#include "reference/path_tracer.h"
#include "sampling/point_set.h"
#include "scene/brdf_model.h"
#include "scene/camera_rays.h"
#include "scene/camera_setup.h"
#include "scene/ray_scene.h"
#include "scene/scene_geometry.h"

namespace irad {
namespace {

// Nearby (seed, pixel) pairs give unrelated generator states.
Pcg32 pixelGenerator(uint64_t seed, uint64_t pixel) { return Pcg32(hashCombine(seed, pixel), pixel); }

// Box filter: the average over uniformly distributed points of the pixel's area.
void renderPixel(const PathTracer& tracer, const CameraRays& camera, const ReferenceSettings& s, uint32_t px,
                 uint32_t py, float* rgba) {
    Pcg32 rng = pixelGenerator(s.seed, uint64_t(py) * s.width + px);
    glm::dvec3 sum(0);
    uint32_t covered = 0;
    for (uint32_t k = 0; k < s.samplesPerPixel; ++k) {
        double x = px + rng.nextDouble(), y = py + rng.nextDouble();
        const CameraRay ray = camera.through(x, y);
        PathSample sample = tracer.trace(ray.origin, ray.direction, rng);
        sum += glm::dvec3(sample.radiance);
        covered += sample.hitGeometry ? 1 : 0;
    }
    glm::dvec3 mean = sum / double(s.samplesPerPixel);
    rgba[0] = float(mean.x);
    rgba[1] = float(mean.y);
    rgba[2] = float(mean.z);
    rgba[3] = float(double(covered) / double(s.samplesPerPixel));
}

Status checkSettings(const ReferenceSettings& s) {
    if (s.width == 0 || s.height == 0)
        return Status::failure(ErrorCode::InvalidSettings, "reference: the image size must be at least 1 x 1, got " + std::to_string(s.width) +
                               " x " + std::to_string(s.height));
    if (s.samplesPerPixel == 0) return Status::failure(ErrorCode::InvalidSettings, "reference: samples per pixel must be at least 1");
    if (s.maxDepth < -1)
        return Status::failure(ErrorCode::InvalidSettings, "reference: max depth must be -1 (unbounded) or at least 0, got " +
                               std::to_string(s.maxDepth));
    return {};
}

}  // namespace

Result<Image> renderReference(const Scene& scene, const ReferenceSettings& settings,
                              const std::function<void(double fraction)>& progress) {
    if (Status s = validateScene(scene); !s) return s;
    if (Status s = checkSettings(settings); !s) return s;
    SceneGeometry geometry(scene);
    Result<CameraSetup> camera = cameraFor(geometry, settings.camera);
    if (!camera) return camera.status();
    Result<std::unique_ptr<RayScene>> rays = RayScene::build(geometry);
    if (!rays) return rays.status();
    AreaLights areaLights(geometry);
    PathTracer tracer(geometry, **rays, areaLights, settings.maxDepth, usesGltfBrdf(geometry, settings.brdf));
    // validateScene accepts an emissive factor whose texture is black everywhere; that is no light.
    if (!tracer.hasLight()) return Status::failure(ErrorCode::InvalidScene, scene.source + ": the scene has no light with non-zero power");
    CameraRays cameraRays(*camera, settings.width, settings.height);

    Image image(settings.width, settings.height);
    ChunkQueue rows(settings.height, 1);
    // Counted per pixel over all threads: a row of a converged reference can take seconds, and
    // progress counted in rows would sit at 0 % for all that time.
    std::atomic<uint64_t> pixelsDone{0};
    const double pixelCount = double(settings.width) * double(settings.height);
    runOnThreads(std::min(threadCount(settings.threads), settings.height), [&](unsigned worker) {
        for (uint64_t y, end; rows.take(y, end);) {
            for (uint32_t x = 0; x < settings.width; ++x) {
                renderPixel(tracer, cameraRays, settings, x, uint32_t(y), image.pixel(x, uint32_t(y)));
                const uint64_t done = pixelsDone.fetch_add(1, std::memory_order_relaxed) + 1;
                if (worker == 0 && progress) progress(double(done) / pixelCount);
            }
        }
    });
    if (progress) progress(1.0);
    return image;
}

const char* referenceCodeVersion() { return IRAD_REFERENCE_CODE_VERSION; }

}  // namespace irad
