#include "session/clamp_compensation.h"

#include <algorithm>
#include <cmath>

#include "lights/glossy_sampling.h"
#include "lights/light_sampler.h"
#include "scene/brdf_model.h"
#include "session/traced_vpl_light.h"

namespace irad {
namespace {

constexpr float kInvPi = 0.318309886183790671538f;
// Russian roulette on the gather path from this level on (the first levels carry most of it).
constexpr int kRouletteStart = 3;

float maxComponent(glm::vec3 c) { return std::max({c.x, c.y, c.z}); }

}  // namespace

ClampModel ClampModel::of(const RenderSettings& settings, float sceneRadius) {
    ClampModel m;
    m.kind = settings.clampKind;
    if (!(settings.clamp > 0)) return m;
    // The same float expressions RenderSession pushes to shade.frag.
    float d2 = std::pow(settings.clamp * sceneRadius, 2.0f);
    if (settings.clampKind == ClampKind::GeometryTerm) m.maxGeometryTerm = 1.0f / d2;
    else m.minDistance2 = d2;
    m.reach = std::sqrt(d2);
    return m;
}

float ClampModel::clamped(float cosCos, float d2) const {
    float g = cosCos / d2;
    if (maxGeometryTerm > 0) g = std::min(g, maxGeometryTerm);
    else if (minDistance2 > 0) g = cosCos / std::max(d2, minDistance2);
    return g;
}

float ClampModel::residualFraction(float cosCos, float d2) const {
    if (!(cosCos > 0) || !(d2 > 0)) return 0.0f;
    if (maxGeometryTerm > 0) {
        float g = cosCos / d2;
        return g > maxGeometryTerm ? 1.0f - maxGeometryTerm / g : 0.0f;
    }
    if (minDistance2 > 0) return d2 < minDistance2 ? 1.0f - d2 / minDistance2 : 0.0f;
    return 0.0f;
}

ClampCompensation::ClampCompensation(const SceneGeometry& geometry, const RayScene& rays,
                                     const std::vector<Vpl>& vpls, ClampModel clamp, bool gltfBrdf, int maxDepth)
    : geometry_(&geometry), rays_(&rays), vpls_(&vpls), clamp_(clamp), gltfBrdf_(gltfBrdf), maxDepth_(maxDepth),
      sceneRadius_(geometry.radius()) {}

ClampCompensation::Vertex ClampCompensation::vertexAt(const SurfacePoint& sp, glm::vec3 incoming) const {
    // Both faces reflect; the geometric normal decides which one is seen (as the G-buffer does).
    float side = glm::dot(sp.geometricNormal, incoming) > 0 ? -1.0f : 1.0f;
    Vertex v;
    v.position = sp.position;
    v.geometricNormal = side * sp.geometricNormal;
    v.shadingNormal = side * sp.shadingNormal;
    v.albedo = geometry_->albedo(sp.material, sp.uv);
    return v;
}

bool ClampCompensation::sampleDirection(const Vertex& x, Pcg32& rng, glm::vec3& wi, glm::vec3& weight) const {
    const glm::vec3 n = x.shadingNormal;
    if (!x.glossy) {
        double u0 = rng.nextDouble(), u1 = rng.nextDouble();
        wi = cosineDirection(n, u0, u1);
        weight = x.albedo;  // f cos / pdf = rho
    } else {
        if (!sampleGlossyMixture(x.surface, n, x.toViewer, x.specularChance, rng, wi)) return false;
        float cosX = glm::dot(n, wi);
        if (!(cosX > 0)) return false;
        float pdf = glossyMixturePdf(x.surface, n, x.toViewer, x.specularChance, wi, cosX);
        if (!(pdf > 0)) return false;
        weight = brdf::evaluate(x.surface, n, x.toViewer, wi) * (cosX / pdf);
    }
    // Light cannot arrive from below the geometric surface (as in the reference).
    return glm::dot(n, wi) > 0 && glm::dot(x.geometricNormal, wi) > 0;
}

// The clamped sum of shade.frag's vplIrradiance at y, times rho(y) / pi (the walk is diffuse).
glm::vec3 ClampCompensation::reflectedVplLight(const Vertex& y, CompensationCounters& counters) const {
    if (!(maxComponent(y.albedo) > 0)) return glm::vec3(0);
    const Receiver receiver{y.position, y.geometricNormal, y.shadingNormal};
    glm::vec3 sum(0);
    uint64_t shadowRays = 0;
    for (const Vpl& v : *vpls_) {
        TracedVplLight light = tracedVplLight(*rays_, sceneRadius_, clamp_, v, receiver);
        shadowRays += light.traced ? 1 : 0;
        sum += light.irradiance;
    }
    counters.shadowRays += shadowRays;
    return y.albedo * kInvPi * sum;
}

glm::vec3 ClampCompensation::sample(glm::vec3 origin, glm::vec3 direction, Pcg32& rng,
                                    CompensationCounters& counters) const {
    if (!clamp_.active()) return glm::vec3(0);
    RayHit hit = rays_->intersect(origin, direction);
    if (!hit.hit) return glm::vec3(0);
    SurfacePoint sp = geometry_->surfacePoint(hit.instance, hit.primitive, hit.triangle, hit.u, hit.v);
    Vertex x = vertexAt(sp, direction);
    if (gltfBrdf_) {
        x.glossy = true;
        x.surface = brdfSurfaceAt(*geometry_, sp.material, sp.uv);
        x.toViewer = -direction;
        x.specularChance = brdf::specularSelection(x.surface, glm::dot(x.shadingNormal, x.toViewer));
    } else if (!(maxComponent(x.albedo) > 0)) {
        return glm::vec3(0);
    }

    glm::vec3 total(0), beta(1.0f);
    for (int depth = 0; depth < maxDepth_; ++depth) {
        glm::vec3 wi, weight;
        if (!sampleDirection(x, rng, wi, weight)) break;
        ++counters.gatherRays;
        glm::vec3 from = offsetRayOrigin(x.position, x.geometricNormal, wi, sceneRadius_);
        // Bounded: nothing beyond d_min is clamped (a little slack for the offset origin).
        RayHit g = rays_->intersect(from, wi, clamp_.reach * 1.001f + glm::length(from - x.position));
        if (!g.hit) break;
        SurfacePoint ys = geometry_->surfacePoint(g.instance, g.primitive, g.triangle, g.u, g.v);
        glm::vec3 d = ys.position - x.position;
        float d2 = glm::dot(d, d);
        float cosX = glm::dot(x.shadingNormal, wi);
        float cosY = std::abs(glm::dot(ys.shadingNormal, wi));
        float fraction = clamp_.residualFraction(cosX * cosY, d2);
        if (!(fraction > 0)) break;
        ++counters.gatherHits;
        beta *= weight * fraction;
        Vertex y = vertexAt(ys, wi);
        // L(y -> x): emission toward x (front face or double-sided), the clamped VPL sum at y,
        // and (next iteration) y's own residual.
        bool front = glm::dot(ys.geometricNormal, wi) < 0;
        glm::vec3 le = front || geometry_->materials()[size_t(ys.material)].doubleSided
                           ? geometry_->emission(ys.material, ys.uv)
                           : glm::vec3(0);
        total += beta * (le + reflectedVplLight(y, counters));
        x = y;  // diffuse from here on, like the walk
        if (!(maxComponent(x.albedo) > 0)) break;
        if (depth + 1 >= kRouletteStart) {
            float survival = std::min(0.95f, maxComponent(beta * x.albedo));
            if (!(rng.nextDouble() < survival)) break;
            beta /= survival;
        }
    }
    return total;
}

}  // namespace irad
