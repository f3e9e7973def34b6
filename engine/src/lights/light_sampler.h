// Chooses where light paths start: lights are picked in proportion to their emitted power
// (conventions.md §2), then a point is taken area-uniformly on an emitting triangle (or the punctual
// light's position) and a direction is drawn as the light emits. The environment map is one
// more emitter: a direction importance-sampled from the map, and a point on the disk that covers
// the scene's bounding sphere, upstream of it, as for a directional light.
#pragma once

#include <algorithm>
#include <glm/glm.hpp>
#include <vector>

#include "lights/vpl.h"
#include "scene/scene_geometry.h"

namespace irad {

struct PathStart {
    bool valid = false;
    glm::vec3 position{0};
    glm::vec3 normal{0};  // area lights: the emitting side; punctual: zero
    glm::vec3 direction{0};
    glm::vec3 throughput{0};  // beta_1: the flux the path carries after leaving the light
};

struct LightPositionSample {
    // Area lights and the environment leave a level-0 VPL per path; punctual lights do not
    // (punctualVpls gives each one exact VPL).
    bool perPath = false;
    // Area lights: a surface VPL, power = Le(y0) / p(y0). The environment: a directional VPL
    // along -omega, power = L(omega) / p(omega), p including the choice of the emitter. The walk
    // divides by N.
    Vpl vpl;
};

struct EmitterEntry;

// Dims (0, 1) of a path: the light chosen in proportion to its power, and where on it.
struct LightSample {
    const EmitterEntry* entry = nullptr;
    double probability = 0;  // of choosing the entry
    double u0 = 0, u1 = 0;   // the coordinates, u0 rescaled into the entry's share
    LightPositionSample position;  // area lights: the point and its level-0 VPL
};

// What one emitter offers to the power distribution. A triangle's per-sample constants are
// computed once here, not per path: the level-0 VPL's power of an untextured emitter and the
// tangent frames of its sides.
struct EmitterEntry {
    enum class Kind { Triangle, Punctual, Environment } kind = Kind::Triangle;
    int index = 0;  // into SceneGeometry::emitters() or Scene::lights (not used by the environment)
    double power = 0;
    double probability = 0;  // power / total
    double edgeMargin = 0;  // triangles: edgeMargin(), computed once rather than per sample
    bool texturedEmission = false;  // triangles: Le varies over it (its uv is needed)
    glm::vec3 vplPower{0};  // untextured triangles: Le / p(y0) = Le A / probability
    glm::vec3 frontTangent{0}, frontBitangent{0};  // triangles: orthonormalBasis(frontNormal)
    glm::vec3 backTangent{0}, backBitangent{0};    // and of -frontNormal (double-sided)
};

class LightSampler {
public:
    explicit LightSampler(const SceneGeometry& geometry);

    bool empty() const { return entries_.empty(); }
    double totalPower() const { return totalPower_; }
    size_t triangleLightCount() const { return triangleLights_; }
    size_t punctualLightCount() const { return entries_.size() - triangleLights_ - (hasEnvironment_ ? 1 : 0); }
    bool hasEnvironment() const { return hasEnvironment_; }
    // The probability that a path starts from the environment (0 without one).
    double environmentShare() const { return hasEnvironment_ ? entries_.back().probability : 0.0; }

    // dims (0, 1) of a path's point: the light and the point on it (the level-0 VPL of an
    // area light), and the path leaving it with dims (2, 3): startPath(sampleLight(u0, u1), ...)
    // is samplePath(u0, u1, ...), so a walk that also keeps the level-0 VPL samples once.
    LightSample sampleLight(double u0, double u1) const;
    PathStart startPath(const LightSample& light, double u2, double u3) const;
    LightPositionSample samplePosition(double u0, double u1) const;
    PathStart samplePath(double u0, double u1, double u2, double u3) const;

    // The exact level-0 VPL of every punctual light (one each, never N identical ones).
    std::vector<Vpl> punctualVpls() const;

private:
    // Picks an entry with probability power / total; u is rescaled to [0, 1) inside it, which
    // keeps the low-discrepancy stratification of the coordinate.
    const EmitterEntry& pick(double& u, double& probability) const;
    LightPositionSample sampleTriangle(const EmitterEntry& entry, double probability, double u0, double u1) const;
    LightPositionSample sampleEnvironment(double probability, double u0, double u1) const;
    PathStart startFromEnvironment(const LightPositionSample& s, double u2, double u3) const;

    const SceneGeometry* geometry_;
    std::vector<EmitterEntry> entries_;
    std::vector<double> cdf_;
    double totalPower_ = 0;
    size_t triangleLights_ = 0;
    bool hasEnvironment_ = false;
};

// Light samples and walk hit points are kept off triangle edges (see uniformTriangle in
// light_sampler.cpp) by a barycentric margin that puts them at least kEdgeDistance R (R the
// scene radius) from every edge, and at least kEdgeInset, but never more than kMaxEdgeInset:
// light samples by mapping them onto the triangle shrunk about its centroid (area-uniform),
// walk hits by moving only those nearer an edge than that (keepOffEdges). kEdgeDistance is
// twice the shadow maps' near plane (lights/shadow_frame.h, checked in light_sampler.cpp): a
// VPL closer than near to the neighbouring wall at a concave edge clips that wall out of its
// cube map and lights what lies behind it.
inline constexpr double kEdgeInset = 1e-5;
inline constexpr double kEdgeDistance = 2e-5;
inline constexpr double kMaxEdgeInset = 1e-2;
// The margin for the triangle p0 p1 p2 (world space).
float edgeMargin(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, float sceneRadius);
// The same from the triangle's doubled area and its longest edge, where the caller has them.
float edgeMargin(float twiceArea, float longestEdge, float sceneRadius);
// Maps Embree barycentrics (u, v) onto the triangle shrunk by `margin` about its centroid.
inline void insetBarycentrics(float& u, float& v, double margin = kEdgeInset) {
    u = float(margin + (1.0 - 3.0 * margin) * double(u));
    v = float(margin + (1.0 - 3.0 * margin) * double(v));
}
// Moves a hit point (Embree barycentrics u, v) that lies within `margin` of an edge to that
// distance, perpendicular to the edge, and leaves every other point where it is. Walk hits use
// this rather than insetBarycentrics: shrinking the whole triangle moves points in its interior
// too, and one that lies next to a wall standing on the triangle (a T-junction: a zero-thickness
// divider on a floor quad that spans both rooms) is carried through the wall into the other
// room, where its VPL lights what no light reaches.
inline void keepOffEdges(float& u, float& v, float margin) {
    const float w = 1.0f - u - v;
    if (u >= margin && v >= margin && w >= margin) return;
    float cu = std::max(u, margin), cv = std::max(v, margin), cw = std::max(w, margin);
    const float scale = 1.0f / (cu + cv + cw);
    u = cu * scale;
    v = cv * scale;
}

// Smooth spot falloff of KHR_lights_punctual between the inner and outer cone.
float spotFalloff(float cosAngle, float cosInner, float cosOuter);

// Unit vectors t, b completing n to an orthonormal frame (Duff et al. 2017).
void orthonormalBasis(glm::vec3 n, glm::vec3& t, glm::vec3& b);
// Cosine-distributed direction around the unit vector n from two uniform numbers (concentric
// disk map); unit length up to float rounding.
glm::vec3 cosineDirection(glm::vec3 n, double u0, double u1);
// The same in the frame (t, b, n) of orthonormalBasis(n), where the caller has it.
glm::vec3 cosineDirection(glm::vec3 t, glm::vec3 b, glm::vec3 n, double u0, double u1);

}  // namespace irad
