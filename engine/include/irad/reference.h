// The CPU reference of conventions.md §3: an unbiased path tracer (Embree) that renders the same scene
// under the same conventions as the instant radiosity renderer, so that its converged image is
// what `irad compare` measures against.
//
// Conventions (conventions.md §1), shared with the renderer:
// - Lambertian f = rho / pi, rho the material's diffuse albedo at the hit's TEXCOORD_0. Both
//   faces reflect, with the normals turned to the side the light arrives from; the side is
//   decided by the geometric normal, the cosine taken with the interpolated shading normal.
//   A direction below the geometric surface (possible around a shading normal) ends the path,
//   as it ends the light paths of the walk.
// - Emission Le leaves the front face only, or both faces of a doubleSided material; the
//   camera sees the emitters' Le directly. Background radiance is 0, or the environment map's
//   (Scene::environment), which also lights the scene.
// - Point and spot lights have intensity I = color * intensity (W/sr), spots the smooth
//   KHR_lights_punctual falloff; a directional light gives irradiance E = color * intensity
//   to a surface facing it, along Light::direction (where the light travels).
// - The camera is the renderer's (scene/camera_setup.h): both images line up pixel for pixel.
//   A pixel is the average radiance over its area (box filter, uniform random sub-pixel
//   positions); alpha is the fraction of its samples that hit geometry.
// - The BRDF (ReferenceSettings::brdf, decided from the scene as the renderer decides it): with
//   the glTF BRDF, the surface the camera sees reflects with glTF's metallic-roughness BRDF
//   (scene/brdf.h) and every later reflection stays Lambertian, which is exactly what the
//   renderer models (glossy receivers, diffuse VPLs).
#pragma once

#include <cstdint>
#include <functional>

#include "irad/image.h"
#include "irad/renderer.h"
#include "irad/result.h"
#include "irad/scene.h"

namespace irad {

struct ReferenceSettings {
    uint32_t width = 512, height = 512;
    uint32_t samplesPerPixel = 256;
    int camera = 0;  // index into Scene::cameras
    uint64_t seed = 0;  // the image is a function of the seed only, not of the thread count
    unsigned threads = 0;  // 0: all cores
    // B: paths with at most B reflections, the receiver's included, as the renderer's
    // --max-bounces counts them: B = 0 shows only the emitters the camera sees, B = 1 direct
    // light only. -1: unbounded, with Russian roulette from the 16th reflection on.
    int maxDepth = -1;
    BrdfModel brdf = BrdfModel::Auto;  // the camera-visible surface's BRDF, as RenderSettings::brdf
};

// Kollig & Keller's bias compensation (2004) of RenderSettings::clamp: the radiance the clamp
// removed from `settings`' render, estimated by gather paths of bounded length from the
// receivers (session/clamp_compensation.h has the derivation). Adding it to
// Renderer::render(scene, settings)'s image (RGB) gives the unclamped estimator's expectation
// with the clamped estimator's noise plus this image's own. It re-runs the renderer's walk
// (deterministic: the same VPLs), then traces on the CPU; settings.clamp == 0 gives an all-zero
// image at once (nothing traced). A = 0 everywhere.
struct CompensationSettings {
    uint32_t samplesPerPixel = 16;  // gather paths per pixel, over the passes' sub-pixel jitters
    uint64_t seed = 0;
    unsigned threads = 0;  // 0: all cores
    int maxDepth = 16;     // gather rays per path at most (Russian roulette from the third)
};

struct CompensationStats {
    double seconds = 0;
    uint64_t vplCount = 0;
    uint64_t gatherRays = 0, gatherHits = 0;  // hits: within d_min, where something was clamped
    uint64_t shadowRays = 0;                  // to the VPLs, from the hits
};

Result<Image> renderClampCompensation(const Scene& scene, const RenderSettings& settings,
                                      const CompensationSettings& compensation = {},
                                      CompensationStats* stats = nullptr,
                                      const std::function<void(double fraction)>& progress = {});

// Adds the RGB of `compensation` to `image` (same size); alpha stays the image's.
Status addCompensation(Image& image, const Image& compensation);

// Fails with validateScene's message, or when the settings are impossible (an empty image,
// 0 spp, maxDepth < -1), the camera does not exist or no light has non-zero power. `progress`
// receives the fraction of rows done, always from the calling thread, ending with 1.
Result<Image> renderReference(const Scene& scene, const ReferenceSettings& settings,
                              const std::function<void(double fraction)>& progress = {});

// Identifies the path tracer's code: a hash, taken at build time, of its sources and of all it
// may include, so that a cache of references can tell when a cached image is out of date.
const char* referenceCodeVersion();

}  // namespace irad
