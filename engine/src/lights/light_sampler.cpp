#include "lights/light_sampler.h"

#include "environment/environment_light.h"
#include "lights/shadow_frame.h"

#include <algorithm>
#include <cmath>

namespace irad {

static_assert(kEdgeDistance >= 2.0 * double(kShadowNear), "VPLs must stay farther than near from edges");
namespace {

constexpr double kPi = 3.14159265358979323846;

double channelMean(glm::vec3 c) { return (double(c.x) + c.y + c.z) / 3.0; }

struct SinCos {
    float sin, cos;
};
// sin x and cos x for |x| <= pi/4 from their Taylor polynomials to x^9 and x^10: the
// truncation errors, below (pi/4)^11/11! = 1.8e-9 and (pi/4)^12/12! = 1.1e-10, are far under
// float's 6e-8, so this is as exact as std::sin and std::cos in float, without the calls
// (double sincos was a tenth of the walk's time).
SinCos sinCosQuarterPi(float x) {
    float x2 = x * x;
    float s = x * (1.0f + x2 * (-1.0f / 6 + x2 * (1.0f / 120 + x2 * (-1.0f / 5040 + x2 * (1.0f / 362880)))));
    float c = 1.0f + x2 * (-0.5f + x2 * (1.0f / 24 + x2 * (-1.0f / 720 + x2 * (1.0f / 40320 + x2 * (-1.0f / 3628800)))));
    return {s, c};
}

glm::vec3 uniformSphere(double u0, double u1) {
    double z = 1.0 - 2.0 * u0;
    double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    double phi = 2.0 * kPi * u1;
    return glm::vec3(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
}

// Uniform in the cone of half-angle acos(cosMax) around axis.
glm::vec3 uniformCone(glm::vec3 axis, double cosMax, double u0, double u1) {
    double z = 1.0 - u0 * (1.0 - cosMax);
    double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    double phi = 2.0 * kPi * u1;
    glm::vec3 t, b;
    orthonormalBasis(axis, t, b);
    return glm::normalize(float(r * std::cos(phi)) * t + float(r * std::sin(phi)) * b + float(z) * axis);
}

// Area-uniform point on a triangle (the square-root map, which keeps the stratification).
// The barycentrics are mapped affinely onto a copy of the triangle shrunk about its centroid
// by edgeMargin (still area-uniform), so that no sample lies on or next to an edge:
// low-discrepancy points with a zero coordinate (Halton's first, and those that the
// power-proportional pick rescales to 0) would otherwise start paths exactly on an edge, and
// at a concave corner the ray leaving there starts in the plane of the neighbouring wall and
// slips through it (measured: 4 of 255 paths a level escaped a closed cube).
glm::vec3 uniformTriangle(const EmissiveTriangle& e, double u0, double u1, double margin) {
    double s = std::sqrt(u0);
    double b0 = 1.0 - s, b1 = u1 * s;
    b0 = margin + (1.0 - 3.0 * margin) * b0;
    b1 = margin + (1.0 - 3.0 * margin) * b1;
    return float(b0) * e.p0 + float(b1) * e.p1 + float(1.0 - b0 - b1) * e.p2;
}

// Le at a point of a textured emitter, at its texture coordinate: barycentrics recovered from
// the position.
glm::vec3 texturedEmission(const SceneGeometry& geometry, const EmissiveTriangle& e, glm::vec3 position) {
    glm::vec3 d = position - e.p0, e1 = e.p1 - e.p0, e2 = e.p2 - e.p0;
    float d11 = glm::dot(e1, e1), d12 = glm::dot(e1, e2), d22 = glm::dot(e2, e2);
    float dd1 = glm::dot(d, e1), dd2 = glm::dot(d, e2), den = d11 * d22 - d12 * d12;
    float bu = den != 0 ? (d22 * dd1 - d12 * dd2) / den : 0, bv = den != 0 ? (d11 * dd2 - d12 * dd1) / den : 0;
    SurfacePoint sp = geometry.surfacePoint(e.instance, e.primitive, e.triangle, bu, bv);
    return geometry.emission(e.material, sp.uv);
}

// Flux leaving a spot light: I times the solid-angle integral of the falloff, which is
// 2 pi (1 - cosOuter) for a hard cone and less with the smooth edge; integrated numerically.
double spotSolidAngle(float cosInner, float cosOuter) {
    const int steps = 256;
    double sum = 0;
    for (int k = 0; k < steps; ++k) {
        double c = cosOuter + (1.0 - cosOuter) * (k + 0.5) / steps;
        sum += spotFalloff(float(c), cosInner, cosOuter);
    }
    return 2.0 * kPi * (1.0 - cosOuter) * sum / steps;
}

}  // namespace

float edgeMargin(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, float sceneRadius) {
    glm::vec3 e1 = p1 - p0, e2 = p2 - p0, e3 = p2 - p1;
    float longest = std::sqrt(std::max({glm::dot(e1, e1), glm::dot(e2, e2), glm::dot(e3, e3)}));
    return edgeMargin(glm::length(glm::cross(e1, e2)), longest, sceneRadius);
}

float edgeMargin(float twiceArea, float longestEdge, float sceneRadius) {
    // The smallest height is 2 A / (longest edge); margin m keeps m * height from each edge.
    // Float is ample: the margin is at least 1e-5.
    float wanted = float(kEdgeDistance) * sceneRadius * longestEdge;
    if (!(twiceArea > 0) || !(wanted < float(kMaxEdgeInset) * twiceArea)) return float(kMaxEdgeInset);
    return std::max(float(kEdgeInset), wanted / twiceArea);
}

float spotFalloff(float cosAngle, float cosInner, float cosOuter) {
    float scale = 1.0f / std::max(0.001f, cosInner - cosOuter);
    float a = std::clamp((cosAngle - cosOuter) * scale, 0.0f, 1.0f);
    return a * a;
}

void orthonormalBasis(glm::vec3 n, glm::vec3& t, glm::vec3& b) {
    float sign = std::copysign(1.0f, n.z);
    float a = -1.0f / (sign + n.z);
    float c = n.x * n.y * a;
    t = glm::vec3(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
    b = glm::vec3(c, sign + n.y * n.y * a, -n.y);
}

glm::vec3 cosineDirection(glm::vec3 t, glm::vec3 bt, glm::vec3 n, double u0, double u1) {
    // Concentric map of Shirley and Chiu: area-preserving and low-distortion, so stratified
    // points stay stratified on the disk. Its angle is pi/4 t (|a| > |b|) or pi/2 - pi/4 t with
    // t in [-1, 1], so only the sine and cosine of [-pi/4, pi/4] are needed. Both cases are
    // computed as one, by selects: the branch on random points mispredicted half the time.
    float a = float(2.0 * u0 - 1.0), b = float(2.0 * u1 - 1.0);
    const bool wide = std::abs(a) > std::abs(b);
    const float r = wide ? a : b, q = wide ? b : a;
    const SinCos sc = sinCosQuarterPi(r != 0 ? float(kPi / 4) * (q / r) : 0.0f);
    const float x = r * (wide ? sc.cos : sc.sin), y = r * (wide ? sc.sin : sc.cos);  // cos(pi/2 - t) = sin t
    float z = std::sqrt(std::max(0.0f, 1.0f - x * x - y * y));
    // Unit to rounding without a normalize (x^2 + y^2 + z^2 = 1 in an orthonormal frame): its
    // square root and division were 40 % of this function's time in the walk (perf).
    return x * t + y * bt + z * n;
}

glm::vec3 cosineDirection(glm::vec3 n, double u0, double u1) {
    glm::vec3 t, b;
    orthonormalBasis(n, t, b);
    return cosineDirection(t, b, n, u0, u1);
}

LightSampler::LightSampler(const SceneGeometry& geometry) : geometry_(&geometry) {
    const auto& emitters = geometry.emitters();
    for (size_t i = 0; i < emitters.size(); ++i) {
        const EmissiveTriangle& e = emitters[i];
        double sides = e.doubleSided ? 2.0 : 1.0;
        double power = sides * kPi * e.area * channelMean(e.meanRadiance);
        if (power > 0) {
            EmitterEntry entry;
            entry.index = int(i);
            entry.power = power;
            entry.edgeMargin = edgeMargin(e.p0, e.p1, e.p2, geometry.radius());
            entry.texturedEmission = geometry.materials()[e.material].emissiveTexture.present();
            entries_.push_back(entry);
        }
    }
    triangleLights_ = entries_.size();
    const auto& lights = geometry.scene().lights;
    double r = geometry.radius();
    for (size_t i = 0; i < lights.size(); ++i) {
        const Light& l = lights[i];
        double intensity = l.intensity * channelMean(toGlm(l.color));
        double power = 0;
        if (l.type == LightType::Point) power = 4.0 * kPi * intensity;
        if (l.type == LightType::Spot)
            power = intensity * spotSolidAngle(std::cos(l.innerConeAngle), std::cos(l.outerConeAngle));
        // A directional light's flux is what crosses the scene's bounding disk.
        if (l.type == LightType::Directional) power = intensity * kPi * r * r;
        if (power > 0) {
            EmitterEntry entry;
            entry.kind = EmitterEntry::Kind::Punctual;
            entry.index = int(i);
            entry.power = power;
            entries_.push_back(entry);
        }
    }
    // The environment's flux is what crosses the scene's bounding disk from every direction:
    // pi R^2 times the integral of L over the sphere.
    if (const EnvironmentLight* env = geometry.environment()) {
        EmitterEntry entry;
        entry.kind = EmitterEntry::Kind::Environment;
        entry.power = kPi * r * r * env->radianceIntegral();
        if (entry.power > 0) {
            entries_.push_back(entry);
            hasEnvironment_ = true;
        }
    }
    for (const EmitterEntry& e : entries_) {
        totalPower_ += e.power;
        cdf_.push_back(totalPower_);
    }
    for (EmitterEntry& entry : entries_) {
        entry.probability = entry.power / totalPower_;
        if (entry.kind != EmitterEntry::Kind::Triangle) continue;
        const EmissiveTriangle& e = emitters[size_t(entry.index)];
        if (!entry.texturedEmission)
            entry.vplPower = geometry.emission(e.material, glm::vec2(0)) * float(e.area / entry.probability);
        orthonormalBasis(e.frontNormal, entry.frontTangent, entry.frontBitangent);
        orthonormalBasis(-e.frontNormal, entry.backTangent, entry.backBitangent);
    }
}

const EmitterEntry& LightSampler::pick(double& u, double& probability) const {
    double target = u * totalPower_;
    size_t k = size_t(std::upper_bound(cdf_.begin(), cdf_.end(), target) - cdf_.begin());
    k = std::min(k, entries_.size() - 1);
    double lo = k ? cdf_[k - 1] : 0.0;
    probability = entries_[k].probability;
    u = std::clamp((target - lo) / entries_[k].power, 0.0, 0x1.fffffffffffffp-1);
    return entries_[k];
}

LightSample LightSampler::sampleLight(double u0, double u1) const {
    double probability = 0;
    const EmitterEntry& entry = pick(u0, probability);
    // Initialised, not assigned: the point is then written where the sample is (copying the
    // returned point stalled on store forwarding, perf).
    return LightSample{&entry, probability, u0, u1,
                       entry.kind == EmitterEntry::Kind::Triangle      ? sampleTriangle(entry, probability, u0, u1)
                       : entry.kind == EmitterEntry::Kind::Environment ? sampleEnvironment(probability, u0, u1)
                                                                       : LightPositionSample{}};
}

LightPositionSample LightSampler::samplePosition(double u0, double u1) const { return sampleLight(u0, u1).position; }

PathStart LightSampler::samplePath(double u0, double u1, double u2, double u3) const {
    return startPath(sampleLight(u0, u1), u2, u3);
}

LightPositionSample LightSampler::sampleTriangle(const EmitterEntry& entry, double pL, double u0, double u1) const {
    LightPositionSample s;
    const EmissiveTriangle& e = geometry_->emitters()[entry.index];
    s.perPath = true;
    s.vpl.kind = VplKind::Surface;
    s.vpl.level = 0;
    s.vpl.position = uniformTriangle(e, u0, u1, entry.edgeMargin);
    s.vpl.normal = e.frontNormal;
    s.vpl.doubleSided = e.doubleSided;
    // P = Le / p(y0), p(y0) = pL / A.
    s.vpl.power = entry.texturedEmission ? texturedEmission(*geometry_, e, s.vpl.position) * float(e.area / pL)
                                         : entry.vplPower;
    return s;
}

// Dims (0, 1) choose the direction omega the light comes from, by the map's importance; the
// level-0 VPL is a directional light along -omega whose irradiance L(omega) / p(omega) (per path,
// before the walk's 1/N) makes the sum over paths the Monte Carlo estimate of
// E(x) = integral of L(omega) cos V d omega, as Keller's level-0 VPLs on area lights do.
LightPositionSample LightSampler::sampleEnvironment(double pL, double u0, double u1) const {
    LightPositionSample s;
    const EnvironmentSample e = geometry_->environment()->sample(u0, u1);
    if (!(e.pdf > 0)) return s;
    s.perPath = true;
    s.vpl.kind = VplKind::Directional;
    s.vpl.level = 0;
    s.vpl.position = geometry_->center();
    s.vpl.normal = -e.direction;
    s.vpl.power = e.radiance * float(1.0 / (pL * double(e.pdf)));
    return s;
}

// The path enters through the disk of radius R that faces omega, upstream of the bounding
// sphere (area-uniform with dims (2, 3)), and carries beta_1 = L(omega) pi R^2 / p(omega): the
// flux through the disk from omega over the density of choosing it.
PathStart LightSampler::startFromEnvironment(const LightPositionSample& s, double u2, double u3) const {
    PathStart p;
    if (!s.perPath) return p;
    const double r = geometry_->radius();
    const glm::vec3 axis = s.vpl.normal;
    glm::vec3 t, b;
    orthonormalBasis(axis, t, b);
    const double radius = r * std::sqrt(u2), phi = 2.0 * kPi * u3;
    p.valid = true;
    p.position = geometry_->center() - axis * float(2.0 * r) + float(radius * std::cos(phi)) * t +
                 float(radius * std::sin(phi)) * b;
    p.direction = axis;
    p.throughput = s.vpl.power * float(kPi * r * r);
    return p;
}

PathStart LightSampler::startPath(const LightSample& light, double u2, double u3) const {
    PathStart p;
    const EmitterEntry& entry = *light.entry;
    const double pL = light.probability, u0 = light.u0, u1 = light.u1;
    if (entry.kind == EmitterEntry::Kind::Environment) return startFromEnvironment(light.position, u2, u3);
    if (entry.kind == EmitterEntry::Kind::Triangle) {
        const LightPositionSample& s = light.position;
        glm::vec3 n = s.vpl.normal, t = entry.frontTangent, b = entry.frontBitangent;
        float sides = 1.0f;
        if (s.vpl.doubleSided) {  // pick the side with u2, rescaled to keep its strata
            sides = 2.0f;
            if (u2 < 0.5) {
                u2 *= 2.0;
            } else {
                u2 = (u2 - 0.5) * 2.0;
                n = -n;
                t = entry.backTangent;
                b = entry.backBitangent;
            }
        }
        p.valid = true;
        p.position = s.vpl.position;
        p.normal = n;
        p.direction = cosineDirection(t, b, n, u2, u3);
        // beta_1 = Le pi / p(y0): the cosine-distributed direction cancels cos / pdf.
        p.throughput = s.vpl.power * float(kPi) * sides;
        return p;
    }
    const Light& l = geometry_->scene().lights[entry.index];
    glm::vec3 intensity = toGlm(l.color) * l.intensity;
    glm::vec3 axis = glm::normalize(toGlm(l.direction));
    p.valid = true;
    if (l.type == LightType::Point) {
        p.position = toGlm(l.position);
        p.direction = uniformSphere(u2, u3);
        p.throughput = intensity * float(4.0 * kPi / pL);
    } else if (l.type == LightType::Spot) {
        double cosOuter = std::cos(l.outerConeAngle);
        p.position = toGlm(l.position);
        p.direction = uniformCone(axis, cosOuter, u2, u3);
        float falloff = spotFalloff(glm::dot(p.direction, axis), std::cos(l.innerConeAngle), float(cosOuter));
        p.throughput = intensity * falloff * float(2.0 * kPi * (1.0 - cosOuter) / pL);
    } else {
        // Directional: uniform on the disk that covers the bounding sphere, upstream of it.
        double r = geometry_->radius();
        glm::vec3 t, b;
        orthonormalBasis(axis, t, b);
        double radius = r * std::sqrt(u0), phi = 2.0 * kPi * u1;
        p.position = geometry_->center() - axis * float(2.0 * r) + float(radius * std::cos(phi)) * t +
                     float(radius * std::sin(phi)) * b;
        p.direction = axis;
        p.throughput = intensity * float(kPi * r * r / pL);
    }
    return p;
}

std::vector<Vpl> LightSampler::punctualVpls() const {
    std::vector<Vpl> vpls;
    for (const Light& l : geometry_->scene().lights) {
        Vpl v;
        v.level = 0;
        v.position = toGlm(l.position);
        v.normal = glm::normalize(toGlm(l.direction));
        v.power = toGlm(l.color) * l.intensity;
        if (!(std::max({v.power.x, v.power.y, v.power.z}) > 0)) continue;
        v.kind = l.type == LightType::Point ? VplKind::Point
                 : l.type == LightType::Spot ? VplKind::Spot
                                             : VplKind::Directional;
        v.cosInner = std::cos(l.innerConeAngle);
        v.cosOuter = std::cos(l.outerConeAngle);
        vpls.push_back(v);
    }
    return vpls;
}

}  // namespace irad

