#include "session/traced_vpl_light.h"

#include <algorithm>
#include <cmath>

#include "lights/light_sampler.h"

namespace irad {
namespace {

float maxComponent(glm::vec3 c) { return std::max({c.x, c.y, c.z}); }

}  // namespace

bool tracedVisible(const RayScene& rays, float sceneRadius, const Receiver& x, glm::vec3 target,
                   glm::vec3 targetNormal, bool hasNormal) {
    glm::vec3 d = target - x.position;
    float len = glm::length(d);
    if (!(len > 0)) return false;
    glm::vec3 w = d / len;
    glm::vec3 from = offsetRayOrigin(x.position, x.geometricNormal, w, sceneRadius);
    glm::vec3 to = hasNormal ? offsetRayOrigin(target, targetNormal, -w, sceneRadius) : target;
    glm::vec3 e = to - from;
    float distance = glm::length(e);
    if (!(distance > 0)) return true;
    return !rays.occluded(from, e / distance, distance);
}

TracedVplLight tracedVplLight(const RayScene& rays, float sceneRadius, const ClampModel& clamp, const Vpl& v,
                              const Receiver& x) {
    TracedVplLight out;
    const glm::vec3 n = x.shadingNormal;
    if (v.kind == VplKind::Directional) {
        glm::vec3 wi = -glm::normalize(v.normal);
        float cosX = glm::dot(n, wi);
        if (cosX <= 0 || glm::dot(x.geometricNormal, wi) <= 0) return out;
        out.traced = true;
        glm::vec3 from = offsetRayOrigin(x.position, x.geometricNormal, wi, sceneRadius);
        if (rays.occluded(from, wi, INFINITY)) return out;
        out.irradiance = v.power * cosX;
        out.toLight = wi;
        return out;
    }
    glm::vec3 toLight = v.position - x.position;
    float d2 = glm::dot(toLight, toLight);
    if (!(d2 > 0)) return out;
    glm::vec3 w = toLight / std::sqrt(d2);
    float cosX = glm::dot(n, w);
    if (cosX <= 0) return out;
    float g;
    if (v.kind == VplKind::Surface) {
        float cosY = glm::dot(v.normal, -w);
        if (v.doubleSided) cosY = std::abs(cosY);
        if (cosY <= 0) return out;
        g = clamp.clamped(cosX * cosY, d2);
    } else {
        g = cosX / d2;
        if (v.kind == VplKind::Spot) g *= spotFalloff(glm::dot(glm::normalize(v.normal), -w), v.cosInner, v.cosOuter);
        if (g <= 0) return out;
    }
    if (!(maxComponent(v.power) * g > 0)) return out;
    out.traced = true;
    bool surface = v.kind == VplKind::Surface;
    glm::vec3 vplSide = surface && v.doubleSided && glm::dot(v.normal, -w) < 0 ? -v.normal : v.normal;
    if (!tracedVisible(rays, sceneRadius, x, v.position, vplSide, surface)) return out;
    out.irradiance = v.power * g;
    out.toLight = w;
    return out;
}

}  // namespace irad
