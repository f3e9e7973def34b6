// Kollig & Keller, "Illumination in the presence of weak singularities" (2004): the part of the
// transport that RenderSettings::clamp removes, recovered by gather paths from the receivers,
// so that the clamped image plus this one is unbiased again.
//
// The renderer estimates, at a receiver x,
//   L_vpl(x) = sum_v f_x P_v V G_b(x, y_v),   G_b the clamped geometry term,
// an estimator of the integral of f_x L(y) G_b V dA(y). What is missing is
//   R(x) = integral of f_x L(y) (G - G_b)(x, y) V dA(y)
//        = integral over directions of f_x L(y(w)) w_b(x, y) cos theta_x dw,
// with w_b = (G - G_b) / G in [0, 1): 1 - b / G for the geometry-term clamp (b = 1 / d_min^2),
// 1 - d^2 / d_min^2 for the distance clamp. Both vanish beyond d_min = clamp * R (G <= 1 / d^2),
// so a gather ray need only look that far: a bounded Embree query, which misses for most
// receivers. Where it hits y, L(y) is estimated the way the renderer would: the emission
// Le(y), plus the clamped VPL sum at y (Embree shadow rays to every VPL), plus R(y) again,
// recursively (a path of bounded gather rays; Russian roulette from the third level). Every
// step is unbiased for the integral it replaces, so E[L_vpl + R] = the unclamped estimator's
// expectation.
//
// Receivers are what the camera sees through the jittered pixel (one primary ray per sample),
// with the renderer's BRDF at x (Lambertian or glTF, scene/brdf.h; cosine sampling, or the
// glTF mixture of visible normals and cosine) and Lambertian beyond, like the walk.
#pragma once

#include <atomic>
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "irad/renderer.h"
#include "lights/vpl.h"
#include "sampling/point_set.h"
#include "scene/brdf.h"
#include "scene/ray_scene.h"
#include "scene/scene_geometry.h"

namespace irad {

// The clamp exactly as shade.frag applies it (the same float values RenderSession pushes).
struct ClampModel {
    ClampKind kind = ClampKind::GeometryTerm;
    float maxGeometryTerm = 0;  // GeometryTerm: 1 / d_min^2; 0: off
    float minDistance2 = 0;     // Distance: d_min^2; 0: off
    float reach = 0;            // d_min: beyond it nothing is clamped

    static ClampModel of(const RenderSettings& settings, float sceneRadius);
    bool active() const { return maxGeometryTerm > 0 || minDistance2 > 0; }
    float clamped(float cosCos, float d2) const;  // G_b
    // (G - G_b) / G in [0, 1].
    float residualFraction(float cosCos, float d2) const;
};

struct CompensationCounters {
    std::atomic<uint64_t> gatherRays{0}, gatherHits{0}, shadowRays{0};
};

class ClampCompensation {
public:
    ClampCompensation(const SceneGeometry& geometry, const RayScene& rays, const std::vector<Vpl>& vpls,
                      ClampModel clamp, bool gltfBrdf, int maxDepth);

    // R(x) for the camera ray (origin, direction), one sample.
    glm::vec3 sample(glm::vec3 origin, glm::vec3 direction, Pcg32& rng, CompensationCounters& counters) const;

private:
    struct Vertex {
        glm::vec3 position, geometricNormal, shadingNormal;  // normals on the side seen
        glm::vec3 albedo;
        bool glossy = false;
        brdf::Surface surface;
        glm::vec3 toViewer{0};
        float specularChance = 0;
    };
    Vertex vertexAt(const SurfacePoint& sp, glm::vec3 incoming) const;
    // f cos / pdf of a sampled direction at x; false when it carries nothing.
    bool sampleDirection(const Vertex& x, Pcg32& rng, glm::vec3& wi, glm::vec3& weight) const;
    // rho(y) / pi * the clamped VPL sum at y, as shade.frag computes it (Embree visibility).
    glm::vec3 reflectedVplLight(const Vertex& y, CompensationCounters& counters) const;

    const SceneGeometry* geometry_;
    const RayScene* rays_;
    const std::vector<Vpl>* vpls_;
    ClampModel clamp_;
    bool gltfBrdf_;
    int maxDepth_;
    float sceneRadius_;
};

}  // namespace irad
