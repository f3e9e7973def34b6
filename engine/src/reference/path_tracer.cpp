#include "reference/path_tracer.h"

#include <algorithm>
#include <cmath>

#include "environment/environment_light.h"
#include "lights/glossy_sampling.h"
#include "lights/light_sampler.h"
#include "scene/brdf_model.h"

namespace irad {
namespace {

constexpr float kInvPi = 0.318309886183790671538f;

// Paths are never rouletted before this many reflections: the short paths, which carry most
// of the energy, keep the variance of plain path tracing.
constexpr int kRouletteStart = 16;
// Russian roulette survives with min(1, max throughput); capped below 1 so that a path in a
// closed scene of albedo 1 still ends. Any survival probability above 0 stays unbiased.
constexpr float kMaxSurvival = 1.0f - 1e-4f;

float maxComponent(glm::vec3 c) { return std::max({c.x, c.y, c.z}); }
bool hasEnergy(glm::vec3 c) { return maxComponent(c) > 0.0f; }

// Power heuristic (beta = 2) for the strategy with density `chosen` against `other`, written
// as a ratio so that an infinite density (a grazing light sample) gives weight 1, not NaN.
float powerHeuristic(float chosen, float other) {
    float r = other / chosen;
    return 1.0f / (1.0f + r * r);
}

}  // namespace

PathTracer::PathTracer(const SceneGeometry& geometry, const RayScene& rays, const AreaLights& areaLights,
                       int maxDepth, bool gltfBrdf)
    : geometry_(&geometry), rays_(&rays), areaLights_(&areaLights), maxDepth_(maxDepth),
      sceneRadius_(geometry.radius()), gltfBrdf_(gltfBrdf) {
    for (const Light& l : geometry.scene().lights) {
        glm::vec3 intensity = toGlm(l.color) * l.intensity;
        if (!hasEnergy(intensity)) continue;
        punctual_.push_back({l.type, toGlm(l.position), glm::normalize(toGlm(l.direction)), intensity,
                             std::cos(l.innerConeAngle), std::cos(l.outerConeAngle)});
    }
}

SurfacePoint PathTracer::surfaceAt(const RayHit& hit) const {
    return geometry_->surfacePoint(hit.instance, hit.primitive, hit.triangle, hit.u, hit.v);
}

PathTracer::Vertex PathTracer::reflectionAt(const SurfacePoint& sp, glm::vec3 incoming) const {
    // Both faces reflect (conventions.md §1): the geometric normal decides which one was hit.
    float side = glm::dot(sp.geometricNormal, incoming) > 0 ? -1.0f : 1.0f;
    return {sp.position, side * sp.geometricNormal, side * sp.shadingNormal, geometry_->albedo(sp.material, sp.uv)};
}

glm::vec3 PathTracer::emittedToward(const SurfacePoint& sp, glm::vec3 rayDirection) const {
    bool front = glm::dot(sp.geometricNormal, rayDirection) < 0;
    if (!front && !geometry_->materials()[sp.material].doubleSided) return glm::vec3(0);
    return geometry_->emission(sp.material, sp.uv);
}

glm::vec3 PathTracer::reflectance(const Vertex& x, glm::vec3 wi) const {
    if (x.glossy) return brdf::evaluate(x.surface, x.shadingNormal, x.toViewer, wi);
    return x.albedo * kInvPi;
}

float PathTracer::bsdfPdf(const Vertex& x, glm::vec3 wi, float cosX) const {
    if (!x.glossy) return cosX * kInvPi;
    return glossyMixturePdf(x.surface, x.shadingNormal, x.toViewer, x.specularChance, wi, cosX);
}

// The glossy mixture's direction (lights/glossy_sampling.h); weight = f cos / pdf.
bool PathTracer::sampleGlossy(const Vertex& x, Pcg32& rng, glm::vec3& wi, glm::vec3& weight, float& pdf) const {
    if (!sampleGlossyMixture(x.surface, x.shadingNormal, x.toViewer, x.specularChance, rng, wi)) return false;
    if (!canReceiveFrom(x, wi)) return false;
    float cosX = glm::dot(x.shadingNormal, wi);
    pdf = bsdfPdf(x, wi, cosX);
    if (!(pdf > 0)) return false;
    weight = reflectance(x, wi) * (cosX / pdf);
    return true;
}

// The shading normal gives the cosine, but light cannot arrive from below the geometric
// surface: such directions carry nothing, for light samples and cosine samples alike.
bool PathTracer::canReceiveFrom(const Vertex& x, glm::vec3 wi) const {
    return glm::dot(x.shadingNormal, wi) > 0 && glm::dot(x.geometricNormal, wi) > 0;
}

bool PathTracer::unoccludedBetween(const Vertex& x, glm::vec3 y, glm::vec3 yNormal) const {
    glm::vec3 wi = glm::normalize(y - x.position);
    // Both ends leave their surfaces, so neither the receiver nor the light occludes itself.
    glm::vec3 from = offsetRayOrigin(x.position, x.geometricNormal, wi, sceneRadius_);
    glm::vec3 to = offsetRayOrigin(y, yNormal, -wi, sceneRadius_);
    glm::vec3 d = to - from;
    float distance = glm::length(d);
    return !rays_->occluded(from, d / distance, distance);
}

// One point on the area lights: f Le cosX cosY / d^2 / p_A, weighted against the chance that
// cosine sampling from x finds the same point.
glm::vec3 PathTracer::sampleAreaLight(const Vertex& x, Pcg32& rng) const {
    if (areaLights_->empty()) return glm::vec3(0);
    double uPick = rng.nextDouble(), u0 = rng.nextDouble(), u1 = rng.nextDouble();
    AreaLightSample light = areaLights_->sample(uPick, u0, u1);
    glm::vec3 toLight = light.position - x.position;
    float distance2 = glm::dot(toLight, toLight);
    if (!(distance2 > 0) || !hasEnergy(light.radiance)) return glm::vec3(0);
    glm::vec3 wi = toLight / std::sqrt(distance2);
    if (!canReceiveFrom(x, wi)) return glm::vec3(0);
    float cosY = -glm::dot(light.frontNormal, wi);
    if (light.doubleSided) cosY = std::abs(cosY);
    if (cosY <= 0) return glm::vec3(0);
    if (!unoccludedBetween(x, light.position, light.frontNormal)) return glm::vec3(0);
    float cosX = glm::dot(x.shadingNormal, wi);
    float pdfLight = light.pdfArea * distance2 / cosY;  // per unit solid angle at x
    float pdfBsdf = bsdfPdf(x, wi, cosX);
    return reflectance(x, wi) * light.radiance * (cosX / pdfLight * powerHeuristic(pdfLight, pdfBsdf));
}

glm::vec3 PathTracer::punctualLightAt(const Vertex& x, const PunctualLight& light) const {
    if (light.type == LightType::Directional) {
        glm::vec3 wi = -light.axis;
        if (!canReceiveFrom(x, wi)) return glm::vec3(0);
        glm::vec3 from = offsetRayOrigin(x.position, x.geometricNormal, wi, sceneRadius_);
        if (rays_->occluded(from, wi, INFINITY)) return glm::vec3(0);
        return reflectance(x, wi) * light.intensity * glm::dot(x.shadingNormal, wi);
    }
    glm::vec3 toLight = light.position - x.position;
    float distance2 = glm::dot(toLight, toLight);
    if (!(distance2 > 0)) return glm::vec3(0);
    glm::vec3 wi = toLight / std::sqrt(distance2);
    if (!canReceiveFrom(x, wi)) return glm::vec3(0);
    float falloff =
        light.type == LightType::Spot ? spotFalloff(glm::dot(light.axis, -wi), light.cosInner, light.cosOuter) : 1.0f;
    if (falloff <= 0) return glm::vec3(0);
    glm::vec3 from = offsetRayOrigin(x.position, x.geometricNormal, wi, sceneRadius_);
    if (rays_->occluded(from, wi, glm::length(light.position - from))) return glm::vec3(0);
    return reflectance(x, wi) * light.intensity * (falloff * glm::dot(x.shadingNormal, wi) / distance2);
}

// One direction from the environment's importance sampling: f L cosX / p, weighted against the
// chance that x's BSDF sampling picks the same direction and escapes (Veach's power heuristic).
glm::vec3 PathTracer::sampleEnvironment(const Vertex& x, Pcg32& rng) const {
    const EnvironmentLight* env = geometry_->environment();
    if (!env) return glm::vec3(0);
    double u0 = rng.nextDouble(), u1 = rng.nextDouble();
    EnvironmentSample e = env->sample(u0, u1);
    if (!(e.pdf > 0) || !hasEnergy(e.radiance)) return glm::vec3(0);
    glm::vec3 wi = e.direction;
    if (!canReceiveFrom(x, wi)) return glm::vec3(0);
    glm::vec3 from = offsetRayOrigin(x.position, x.geometricNormal, wi, sceneRadius_);
    if (rays_->occluded(from, wi, INFINITY)) return glm::vec3(0);
    float cosX = glm::dot(x.shadingNormal, wi);
    return reflectance(x, wi) * e.radiance * (cosX / e.pdf * powerHeuristic(e.pdf, bsdfPdf(x, wi, cosX)));
}

// What a BSDF-sampled ray that escapes sees of the environment, weighted against the
// environment's own sampling of that direction.
glm::vec3 PathTracer::escapedRadiance(glm::vec3 wi, float bsdfPdfOfWi) const {
    const EnvironmentLight* env = geometry_->environment();
    if (!env) return glm::vec3(0);
    return env->radiance(wi) * powerHeuristic(bsdfPdfOfWi, env->pdf(wi));
}

// Punctual lights are delta distributions that no cosine sample can hit: each is sampled
// exactly, at every reflection, with weight 1.
glm::vec3 PathTracer::punctualLightsAt(const Vertex& x) const {
    glm::vec3 sum(0);
    for (const PunctualLight& light : punctual_) sum += punctualLightAt(x, light);
    return sum;
}

float PathTracer::emissionHitWeight(const Vertex& x, float pdf, const RayHit& hit, const SurfacePoint& y) const {
    float pdfArea = areaLights_->pdfArea(hit.instance, hit.primitive, hit.triangle);
    if (pdfArea <= 0) return 1.0f;  // light sampling never picks this triangle
    glm::vec3 d = y.position - x.position;
    float distance2 = glm::dot(d, d);
    float cosY = std::abs(glm::dot(y.geometricNormal, d)) / std::sqrt(distance2);
    return powerHeuristic(pdf, pdfArea * distance2 / cosY);
}

PathSample PathTracer::trace(glm::vec3 origin, glm::vec3 direction, Pcg32& rng) const {
    PathSample out;
    RayHit hit = rays_->intersect(origin, direction);
    if (!hit.hit) {
        // The camera sees the environment where no geometry is (alpha 0 there).
        if (const EnvironmentLight* env = geometry_->environment()) out.radiance = env->radiance(direction);
        return out;
    }
    out.hitGeometry = true;
    SurfacePoint y = surfaceAt(hit);
    // The emission the camera sees directly: no other strategy can find it.
    out.radiance = emittedToward(y, direction);

    glm::vec3 throughput(1.0f);
    for (int reflections = 1; maxDepth_ < 0 || reflections <= maxDepth_; ++reflections) {
        Vertex x = reflectionAt(y, direction);
        if (gltfBrdf_ && reflections == 1) {
            // The receiver the camera sees: glTF's BRDF (f0 >= 0.04, so it always reflects).
            x.glossy = true;
            x.surface = brdfSurfaceAt(*geometry_, y.material, y.uv);
            x.toViewer = -direction;
            x.specularChance = brdf::specularSelection(x.surface, glm::dot(x.shadingNormal, x.toViewer));
        } else if (!hasEnergy(x.albedo)) {
            break;
        }
        out.radiance += throughput * (sampleAreaLight(x, rng) + punctualLightsAt(x) + sampleEnvironment(x, rng));

        glm::vec3 wi;
        float pdf;
        if (x.glossy) {
            glm::vec3 weight;
            if (!sampleGlossy(x, rng, wi, weight, pdf)) break;
            throughput *= weight;
            if (!hasEnergy(throughput)) break;
        } else {
            // Cosine sampling: f cos / pdf = rho.
            double u0 = rng.nextDouble(), u1 = rng.nextDouble();
            wi = cosineDirection(x.shadingNormal, u0, u1);
            if (!canReceiveFrom(x, wi)) break;
            float cosX = glm::dot(x.shadingNormal, wi);
            pdf = cosX * kInvPi;
            throughput *= x.albedo;
        }
        hit = rays_->intersect(offsetRayOrigin(x.position, x.geometricNormal, wi, sceneRadius_), wi);
        if (!hit.hit) {
            out.radiance += throughput * escapedRadiance(wi, pdf);
            break;
        }
        y = surfaceAt(hit);
        glm::vec3 le = emittedToward(y, wi);
        if (hasEnergy(le)) out.radiance += throughput * le * emissionHitWeight(x, pdf, hit, y);
        direction = wi;

        if (reflections >= kRouletteStart) {
            float survival = std::min(kMaxSurvival, maxComponent(throughput));
            if (rng.nextDouble() >= survival) break;
            throughput /= survival;
        }
    }
    return out;
}

}  // namespace irad
