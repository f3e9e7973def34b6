#include "walk/walk_surfaces.h"

#include <algorithm>
#include <cmath>

#include "walk/light_sampler.h"

namespace irad {
namespace {

// A corner normal this close to the face normal (after walkHitPoint's turn to its side) is
// taken for it: the record needs no detail, and the VPL's normal moves by at most 1e-6 (under ten
// ulps of a unit vector, far below what the cosine of a bounce resolves).
constexpr float kFlatTolerance = 1e-6f;

bool sameAsFace(glm::vec3 cornerNormal, glm::vec3 face, float side) {
    const float len = glm::length(cornerNormal);
    if (!(len > 0)) return false;
    return glm::length(cornerNormal * (side / len) - face) <= kFlatTolerance;
}

}  // namespace

bool WalkSurfaces::pay(const SceneGeometry& geometry, uint64_t raysPerThread) {
    return geometry.triangleCount() <= raysPerThread;
}

WalkSurfaces::WalkSurfaces(const SceneGeometry& geometry) : geometry_(&geometry) {
    const std::vector<Material>& materials = geometry.materials();
    for (size_t m = 0; m < materials.size(); ++m) {
        const bool textured = materials[m].baseColorTexture.present() || materials[m].metallicRoughnessTexture.present();
        texturedAlbedo_.push_back(textured);
        albedo_.push_back(textured ? glm::vec3(0) : geometry.albedo(int(m), glm::vec2(0)));
    }
    records_.reserve(geometry.triangleCount());
    for (const PreparedInstance& inst : geometry.instances()) {
        firstPrimitive_.push_back(uint32_t(firstRecord_.size()));
        const glm::mat3 linear(inst.toWorld);
        for (const PreparedPrimitive& p : geometry.meshes()[size_t(inst.mesh)].primitives) {
            firstRecord_.push_back(uint32_t(records_.size()));
            const bool needsUv = texturedAlbedo_[size_t(p.material)] != 0;
            for (size_t t = 0; t < p.triangleCount(); ++t) {
                const uint32_t i0 = p.indices[3 * t], i1 = p.indices[3 * t + 1], i2 = p.indices[3 * t + 2];
                // The same world corners, margin and face normal as walkHitPoint.
                const glm::vec3 p0 = glm::vec3(inst.toWorld * glm::vec4(p.positions[i0], 1.0f));
                const glm::vec3 e1 = linear * (p.positions[i1] - p.positions[i0]);
                const glm::vec3 e2 = linear * (p.positions[i2] - p.positions[i0]);
                const glm::vec3 face = glm::cross(e1, e2);
                const float twiceArea = glm::length(face);
                const glm::vec3 e3 = e2 - e1;
                const float longest = std::sqrt(std::max({glm::dot(e1, e1), glm::dot(e2, e2), glm::dot(e3, e3)}));
                const float margin = edgeMargin(twiceArea, longest, geometry.radius());
                const float keep = float(1.0 - 3.0 * double(margin));
                Record r;
                r.corner = p0 + margin * (e1 + e2);
                r.edge1 = keep * e1;
                r.edge2 = keep * e2;
                r.normal = twiceArea > 0 ? face * (1.0f / twiceArea) : glm::vec3(0, 0, 1);
                r.material = p.material;
                Detail d;
                d.n0 = inst.normalToWorld * p.normals[i0];
                d.n1 = inst.normalToWorld * p.normals[i1];
                d.n2 = inst.normalToWorld * p.normals[i2];
                const float side = glm::dot(d.n0, r.normal) < 0 ? -1.0f : 1.0f;
                const bool flat = twiceArea > 0 && sameAsFace(d.n0, r.normal, side) &&
                                  sameAsFace(d.n1, r.normal, side) && sameAsFace(d.n2, r.normal, side);
                if (!flat || needsUv) {
                    if (needsUv && !p.uvs.empty()) {
                        d.uv0 = p.uvs[i0];
                        d.uv1 = p.uvs[i1];
                        d.uv2 = p.uvs[i2];
                    }
                    if (flat) d.n0 = d.n1 = d.n2 = r.normal;
                    d.margin = margin;
                    r.detail = uint32_t(details_.size());
                    details_.push_back(d);
                }
                records_.push_back(r);
            }
        }
    }
}

glm::vec3 WalkSurfaces::albedo(const SurfacePoint& sp) const {
    const size_t m = size_t(sp.material);
    return texturedAlbedo_[m] ? geometry_->albedo(sp.material, sp.uv) : albedo_[m];
}

}  // namespace irad
