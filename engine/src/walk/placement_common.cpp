#include "walk/placement_common.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sampling/point_set.h"
#include "scene/camera_rays.h"

namespace irad {
namespace {

constexpr double kPi = 3.14159265358979323846;

// One visible point's term of p_C at (y, n): cos_m / pi |cos_y| / d^2 for directions above x_m's
// surface and x_m on the side n faces; 0 otherwise (before visibility).
double densityTerm(const ViewPoint& x, glm::vec3 y, glm::vec3 n) {
    glm::vec3 d = y - x.position;
    float d2 = glm::dot(d, d);
    if (!(d2 > 0)) return 0;
    glm::vec3 w = d / std::sqrt(d2);  // from x_m toward y
    float cosM = glm::dot(x.shadingNormal, w);
    if (cosM <= 0 || glm::dot(x.geometricNormal, w) <= 0) return 0;
    float cosY = glm::dot(n, -w);
    return cosY > 0 ? double(cosM) * kInvPi * cosY / d2 : 0.0;
}

size_t subsetSize(size_t points, size_t stride) { return stride ? (points + stride - 1) / stride : 0; }

}  // namespace

std::string format(double v, int precision) {
    std::ostringstream s;
    s.precision(precision);
    s << v;
    return s.str();
}

uint64_t mixSeed(uint64_t seed, uint64_t salt) { return splitMix64(seed + 0x9e3779b97f4a7c15ULL * salt); }

double fluxOf(const Vpl& v, float sceneRadius) {
    double p = std::max(0.0, mean3(v.power));
    switch (v.kind) {
    case VplKind::Surface: return kPi * p * (v.doubleSided ? 2.0 : 1.0);
    case VplKind::Point: return 4.0 * kPi * p;
    case VplKind::Spot: return 2.0 * kPi * (1.0 - v.cosOuter) * p;
    case VplKind::Directional: return kPi * double(sceneRadius) * sceneRadius * p;
    }
    return 0;
}

std::vector<ViewPoint> traceVisiblePoints(const SceneGeometry& geometry, const RayScene& rays,
                                          const CameraSetup& camera, const PlacementSettings& s) {
    // Halton (2, 3) over the image area, from index 1 (index 0 is the image corner).
    CameraRays primary(camera, s.width, s.height);
    std::vector<ViewPoint> points;
    for (uint64_t i = 1; i <= s.visiblePoints; ++i) {
        const CameraRay ray = primary.through(RadicalInverse(0, i) * s.width, RadicalInverse(1, i) * s.height);
        const glm::vec3 dir = ray.direction;
        RayHit hit = rays.intersect(ray.origin, dir);
        if (!hit.hit) continue;
        SurfacePoint sp = geometry.surfacePoint(hit.instance, hit.primitive, hit.triangle, hit.u, hit.v);
        if (glm::dot(sp.geometricNormal, dir) > 0) {
            sp.geometricNormal = -sp.geometricNormal;
            sp.shadingNormal = -sp.shadingNormal;
        }
        points.push_back({sp.position, sp.geometricNormal, sp.shadingNormal,
                          geometry.albedo(sp.material, sp.uv) * kInvPi});
    }
    return points;
}

glm::vec3 vplIrradiance(const Vpl& v, glm::vec3 x, glm::vec3 n, float maxG) {
    if (v.kind == VplKind::Directional) {
        float cosX = glm::dot(n, -v.normal);
        return cosX > 0 ? v.power * cosX : glm::vec3(0);
    }
    glm::vec3 d = v.position - x;
    float d2 = glm::dot(d, d);
    if (!(d2 > 0)) return glm::vec3(0);
    glm::vec3 w = d / std::sqrt(d2);
    float cosX = glm::dot(n, w);
    if (cosX <= 0) return glm::vec3(0);
    float g;
    if (v.kind == VplKind::Surface) {
        float cosY = glm::dot(v.normal, -w);
        if (v.doubleSided) cosY = std::abs(cosY);
        if (cosY <= 0) return glm::vec3(0);
        g = cosX * cosY / d2;
        if (maxG > 0) g = std::min(g, maxG);
    } else {
        g = cosX / d2;
        if (v.kind == VplKind::Spot) g *= spotFalloff(glm::dot(v.normal, -w), v.cosInner, v.cosOuter);
        if (g <= 0) return glm::vec3(0);
    }
    return v.power * g;
}

bool unoccluded(const RayScene& rays, glm::vec3 p, glm::vec3 ng, const Vpl& v, float radius) {
    if (v.kind == VplKind::Directional) {
        glm::vec3 wi = -v.normal;
        return !rays.occluded(offsetRayOrigin(p, ng, wi, radius), wi, INFINITY);
    }
    glm::vec3 wi = glm::normalize(v.position - p);
    glm::vec3 from = offsetRayOrigin(p, ng, wi, radius);
    glm::vec3 to = v.kind == VplKind::Surface ? offsetRayOrigin(v.position, v.normal, -wi, radius) : v.position;
    glm::vec3 d = to - from;
    float distance = glm::length(d);
    if (!(distance > 0)) return true;
    return !rays.occluded(from, d / distance, distance);
}

CandidateView viewOf(const RayScene& rays, const std::vector<ViewPoint>& points, const Vpl& v, const ViewQuery& query,
                     float radius, uint64_t& traced) {
    CandidateView out;
    Vpl unit = v;
    unit.power = glm::vec3(1);
    const bool surface = v.kind == VplKind::Surface;
    for (size_t i = 0; i < points.size(); ++i) {
        const ViewPoint& x = points[i];
        glm::vec3 g = vplIrradiance(unit, x.position, x.shadingNormal, query.maxG);
        double pBar = 0, pTrue = 0;
        if (query.density && surface) {
            pBar = densityTerm(x, v.position, v.normal);
            if (query.trueNormal) pTrue = densityTerm(x, v.position, *query.trueNormal);
        }
        if (!hasEnergy(g) && pBar <= 0 && pTrue <= 0) continue;
        ++traced;
        if (!unoccluded(rays, x.position, x.geometricNormal, v, radius)) continue;
        out.received += x.albedo * g;
        out.density += pBar;
        out.trueDensity += pTrue;
        if (query.stride && i % query.stride == 0) out.subsetDensity += pBar;
        if (hasEnergy(g)) {
            out.anyReceiver = true;
            if (query.stopAtFirstReceiver) break;
        }
    }
    double m = double(std::max<size_t>(1, points.size()));
    out.density /= m;
    out.trueDensity /= m;
    if (query.stride) out.subsetDensity /= double(subsetSize(points.size(), query.stride));
    return out;
}

double subsetDensityAt(const RayScene& rays, const std::vector<ViewPoint>& points, size_t stride, glm::vec3 y,
                       glm::vec3 n, float radius, uint64_t& traced) {
    Vpl probe;
    probe.position = y;
    probe.normal = n;
    double sum = 0;
    for (size_t i = 0; i < points.size(); i += stride) {
        double p = densityTerm(points[i], y, n);
        if (p <= 0) continue;
        ++traced;
        if (unoccluded(rays, points[i].position, points[i].geometricNormal, probe, radius)) sum += p;
    }
    return sum / double(std::max<size_t>(1, subsetSize(points.size(), stride)));
}

}  // namespace irad
