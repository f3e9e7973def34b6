#include "walk/walk_surfaces.h"

#include <algorithm>
#include <cmath>

#include "lights/light_sampler.h"
#include "walk/quasi_random_walk.h"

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
        for (const PreparedPrimitive& p : geometry.meshes()[size_t(inst.mesh)].primitives) {
            firstRecord_.push_back(uint32_t(records_.size()));
            const bool needsUv = texturedAlbedo_[size_t(p.material)] != 0;
            for (size_t t = 0; t < p.triangleCount(); ++t) {
                const uint32_t i0 = p.indices[3 * t], i1 = p.indices[3 * t + 1], i2 = p.indices[3 * t + 2];
                const WalkTriangle tri = walkTriangle(inst, p, i0, i1, i2, geometry.radius());
                Record r;
                r.corner = tri.p0;
                r.edge1 = tri.e1;
                r.edge2 = tri.e2;
                r.normal = tri.normal;
                r.material = p.material;
                r.margin = tri.margin;
                Detail d;
                d.n0 = inst.normalToWorld * p.normals[i0];
                d.n1 = inst.normalToWorld * p.normals[i1];
                d.n2 = inst.normalToWorld * p.normals[i2];
                const float side = glm::dot(d.n0, r.normal) < 0 ? -1.0f : 1.0f;
                const bool flat = tri.hasArea && sameAsFace(d.n0, r.normal, side) &&
                                  sameAsFace(d.n1, r.normal, side) && sameAsFace(d.n2, r.normal, side);
                if (!flat || needsUv) {
                    if (needsUv && !p.uvs.empty()) {
                        d.uv0 = p.uvs[i0];
                        d.uv1 = p.uvs[i1];
                        d.uv2 = p.uvs[i2];
                    }
                    if (flat) d.n0 = d.n1 = d.n2 = r.normal;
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
