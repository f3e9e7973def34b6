// The estimator of the reference (conventions.md §3): unbiased path tracing of the Lambertian scene of
// conventions.md §1. At every reflection, next-event estimation samples one point on the area lights
// (by power), every punctual light exactly and one direction of the environment map (by its
// importance); the cosine-sampled continuation also collects the emission it hits and the
// environment where it escapes. Both strategies see the area lights and the environment, so
// their estimates are combined with the power heuristic (Veach's multiple importance sampling).
//
// With the glTF BRDF (ReferenceSettings::brdf), the first reflection, the surface the camera
// sees, reflects with glTF's metallic-roughness BRDF (scene/brdf.h), as the renderer's
// receivers do; every later reflection stays Lambertian, as the walk's VPLs are. That vertex
// samples a mixture of GGX visible normals (Heitz 2018) and the cosine, and both its light
// sample and its BSDF sample are weighted with the mixture's density.
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "irad/scene.h"
#include "reference/area_lights.h"
#include "sampling/point_set.h"
#include "scene/brdf.h"
#include "scene/ray_scene.h"
#include "scene/scene_geometry.h"

namespace irad {

struct PathSample {
    glm::vec3 radiance{0};
    bool hitGeometry = false;  // the camera ray hit something (the pixel's coverage)
};

class PathTracer {
public:
    // maxDepth: at most this many reflections per path; -1: unbounded (Russian roulette).
    // gltfBrdf: the camera-visible surface uses glTF's BRDF (else every surface is Lambertian).
    PathTracer(const SceneGeometry& geometry, const RayScene& rays, const AreaLights& areaLights, int maxDepth,
               bool gltfBrdf = false);

    bool hasLight() const { return !areaLights_->empty() || !punctual_.empty() || geometry_->environment(); }

    // Radiance arriving at `origin` from `direction` (unit), one path's estimate.
    PathSample trace(glm::vec3 origin, glm::vec3 direction, Pcg32& rng) const;

private:
    // A reflection: the surface with its normals turned toward the side the path came from.
    struct Vertex {
        glm::vec3 position, geometricNormal, shadingNormal;
        glm::vec3 albedo;
        // The glTF BRDF (first reflection only): its parameters, the direction to the viewer
        // and the chance of sampling the specular lobe.
        bool glossy = false;
        brdf::Surface surface;
        glm::vec3 toViewer{0};
        float specularChance = 0;
    };
    struct PunctualLight {
        LightType type;
        glm::vec3 position, axis;  // axis: where the light travels (spot, directional)
        glm::vec3 intensity;       // I (W/sr) for point and spot, E for directional
        float cosInner, cosOuter;
    };

    SurfacePoint surfaceAt(const RayHit& hit) const;
    Vertex reflectionAt(const SurfacePoint& sp, glm::vec3 incoming) const;
    // Le leaving the surface toward the ray's origin: front face or double-sided only.
    glm::vec3 emittedToward(const SurfacePoint& sp, glm::vec3 rayDirection) const;

    // f(x, wi) and the density with which x's BSDF sampling picks wi (solid angle).
    glm::vec3 reflectance(const Vertex& x, glm::vec3 wi) const;
    float bsdfPdf(const Vertex& x, glm::vec3 wi, float cosX) const;
    // The glossy vertex's continuation: false when the sample carries nothing.
    bool sampleGlossy(const Vertex& x, Pcg32& rng, glm::vec3& wi, glm::vec3& weight, float& pdf) const;

    glm::vec3 sampleAreaLight(const Vertex& x, Pcg32& rng) const;
    glm::vec3 punctualLightsAt(const Vertex& x) const;
    glm::vec3 sampleEnvironment(const Vertex& x, Pcg32& rng) const;
    glm::vec3 escapedRadiance(glm::vec3 wi, float bsdfPdfOfWi) const;
    glm::vec3 punctualLightAt(const Vertex& x, const PunctualLight& light) const;
    // The MIS weight of emission found by BSDF sampling from x with solid-angle density pdf.
    float emissionHitWeight(const Vertex& x, float pdf, const RayHit& hit, const SurfacePoint& y) const;

    bool canReceiveFrom(const Vertex& x, glm::vec3 wi) const;
    bool unoccludedBetween(const Vertex& x, glm::vec3 y, glm::vec3 yNormal) const;

    const SceneGeometry* geometry_;
    const RayScene* rays_;
    const AreaLights* areaLights_;
    std::vector<PunctualLight> punctual_;
    int maxDepth_;
    float sceneRadius_;
    bool gltfBrdf_ = false;
};

}  // namespace irad
