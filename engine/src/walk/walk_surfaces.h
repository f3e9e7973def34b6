// The walk's hit points from one precomputed record per world triangle. walkHitPoint
// (quasi_random_walk.h) derives a hit from the mesh: the corners through the instance
// transform, a cross product and two square roots for the edge margin and the face normal,
// the normal transform and a normalize for the shading normal; that arithmetic, in series, was
// a fifth of the walk's time (perf, Cornell box). A record keeps what does not depend on the
// hit: the triangle in world space with the margin's inset folded into its corner and edges,
// and its unit face normal; corner normals and texture coordinates only for the triangles
// that need them (shading normals that differ from the face normal, textured albedo).
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "lights/light_sampler.h"
#include "scene/ray_scene.h"
#include "scene/scene_geometry.h"

namespace irad {

class WalkSurfaces {
public:
    explicit WalkSurfaces(const SceneGeometry& geometry);

    // Building a record costs about what it saves one hit, so a walk builds them only when
    // each of its threads traces at least as many rays as the scene has triangles (a
    // 10^6-triangle scene walked with 10^4 paths keeps walkHitPoint).
    static bool pay(const SceneGeometry& geometry, uint64_t raysPerThread);

    // walkHitPoint(geometry, hit, direction), except the texture coordinate: kept only where
    // the albedo is textured (the walk reads it for nothing else), (0, 0) elsewhere.
    // Inline: a few multiply-adds on the walk's hottest loop.
    SurfacePoint hitPoint(const RayHit& hit, glm::vec3 direction) const;
    // geometry.albedo(sp.material, sp.uv), taken from a per-material table where the material
    // is untextured.
    glm::vec3 albedo(const SurfacePoint& sp) const;

private:
    static constexpr uint32_t kFlat = ~0u;
    // One cache line per hit: 60 bytes used.
    struct alignas(64) Record {
        glm::vec3 corner;        // p0, the triangle's first corner in world space
        glm::vec3 edge1, edge2;  // p1 - p0, p2 - p0
        glm::vec3 normal;  // unit face normal (either side; the walk turns it to the ray)
        int material = 0;
        uint32_t detail = kFlat;  // index into details_, or kFlat: shading normal = face normal
        float margin = 0;         // keepOffEdges' barycentric margin
    };
    struct Detail {
        glm::vec3 n0, n1, n2;  // corner normals in world space (not normalised)
        glm::vec2 uv0{0}, uv1{0}, uv2{0};
    };

    const SceneGeometry* geometry_;
    std::vector<uint32_t> firstPrimitive_;  // per instance: its first entry in firstRecord_
    std::vector<uint32_t> firstRecord_;     // per (instance, primitive): its first record
    std::vector<Record> records_;
    std::vector<Detail> details_;
    std::vector<glm::vec3> albedo_;       // per material: rho where it is untextured
    std::vector<uint8_t> texturedAlbedo_;  // per material
};

inline SurfacePoint WalkSurfaces::hitPoint(const RayHit& hit, glm::vec3 direction) const {
    const Record& r = records_[firstRecord_[firstPrimitive_[size_t(hit.instance)] + uint32_t(hit.primitive)] + hit.triangle];
    SurfacePoint s;
    s.material = r.material;
    float u = hit.u, v = hit.v;
    keepOffEdges(u, v, r.margin);
    s.position = r.corner + u * r.edge1 + v * r.edge2;
    s.geometricNormal = r.normal;
    s.shadingNormal = r.normal;
    if (r.detail != kFlat) {
        const Detail& d = details_[r.detail];
        const float w = 1.0f - u - v;
        const glm::vec3 ns = w * d.n0 + u * d.n1 + v * d.n2;
        const float len = glm::length(ns);
        if (len > 0) s.shadingNormal = ns * (1.0f / len);
        if (glm::dot(s.shadingNormal, s.geometricNormal) < 0) s.shadingNormal = -s.shadingNormal;
        s.uv = w * d.uv0 + u * d.uv1 + v * d.uv2;
    }
    if (glm::dot(s.geometricNormal, direction) > 0) {
        s.geometricNormal = -s.geometricNormal;
        s.shadingNormal = -s.shadingNormal;
    }
    return s;
}

}  // namespace irad
