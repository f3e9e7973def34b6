#include "scene/scene_geometry.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/type_ptr.hpp>

#include "environment/environment_light.h"
#include "scene/texture_lookup.h"

namespace irad {

glm::mat4 toGlm(const Mat4& m) { return glm::make_mat4(m.m.data()); }
glm::vec3 toGlm(const Vec3& v) { return {v.x, v.y, v.z}; }

SceneGeometry::SceneGeometry(const Scene& scene) : scene_(&scene) {
    prepareMaterials();
    prepareMeshes();
    prepareInstances();
    gatherBoundsAndAlbedo();
    gatherEmitters();
    if (scene.environment.present()) environment_ = std::make_shared<const EnvironmentLight>(scene.environment);
}

void SceneGeometry::prepareMaterials() {
    materials_ = scene_->materials;
    materials_.push_back(Material{});  // for primitives without a material (Primitive::material)
    meanTexture_.clear();
    meanTextureLinear_.clear();
    for (const TextureImage& image : scene_->images) {
        meanTexture_.push_back(meanTexel(image, true));
        meanTextureLinear_.push_back(meanTexel(image, false));
    }
}

static glm::vec3 faceNormal(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    glm::vec3 n = glm::cross(b - a, c - a);
    float len = glm::length(n);
    return len > 0 ? n / len : glm::vec3(0, 0, 1);
}

// Primitives without normals are shaded flat: each face gets its own three vertices, so that
// the renderer and the walk both interpolate the face normal (conventions.md §1: "computed from the
// faces when missing").
static PreparedPrimitive flatShaded(const Primitive& p, int material) {
    PreparedPrimitive out;
    out.material = material;
    for (size_t t = 0; t + 2 < p.indices.size(); t += 3) {
        glm::vec3 v[3];
        for (int k = 0; k < 3; ++k) v[k] = toGlm(p.positions[p.indices[t + k]]);
        glm::vec3 n = faceNormal(v[0], v[1], v[2]);
        for (int k = 0; k < 3; ++k) {
            out.indices.push_back(uint32_t(out.positions.size()));
            out.positions.push_back(v[k]);
            out.normals.push_back(n);
            if (!p.uvs.empty()) {
                Vec2 uv = p.uvs[p.indices[t + k]];
                out.uvs.push_back({uv.x, uv.y});
            }
        }
    }
    return out;
}

static PreparedPrimitive withNormals(const Primitive& p, int material) {
    PreparedPrimitive out;
    out.material = material;
    out.indices = p.indices;
    out.positions.reserve(p.positions.size());
    for (const Vec3& v : p.positions) out.positions.push_back(toGlm(v));
    for (const Vec2& uv : p.uvs) out.uvs.push_back({uv.x, uv.y});
    out.normals.assign(p.positions.size(), glm::vec3(0));
    // Degenerate (zero) normals borrow the face normal of a triangle that uses the vertex.
    std::vector<glm::vec3> fallback(p.positions.size(), glm::vec3(0, 0, 1));
    for (size_t t = 0; t + 2 < p.indices.size(); t += 3) {
        glm::vec3 n = faceNormal(out.positions[p.indices[t]], out.positions[p.indices[t + 1]],
                                 out.positions[p.indices[t + 2]]);
        for (int k = 0; k < 3; ++k) fallback[p.indices[t + k]] = n;
    }
    for (size_t i = 0; i < p.normals.size(); ++i) {
        glm::vec3 n = toGlm(p.normals[i]);
        float len = glm::length(n);
        out.normals[i] = len > 1e-20f ? n / len : fallback[i];
    }
    return out;
}

void SceneGeometry::prepareMeshes() {
    int defaultMaterial = int(materials_.size()) - 1;
    for (const Mesh& mesh : scene_->meshes) {
        PreparedMesh prepared;
        prepared.name = mesh.name;
        for (const Primitive& p : mesh.primitives) {
            int material = p.material >= 0 ? p.material : defaultMaterial;
            prepared.primitives.push_back(p.normals.empty() ? flatShaded(p, material) : withNormals(p, material));
            const Material& m = materials_[material];
            if (!prepared.primitives.back().uvs.empty() &&
                (m.baseColorTexture.present() || m.metallicRoughnessTexture.present() || m.emissiveTexture.present()))
                usesTextures_ = true;
        }
        meshes_.push_back(std::move(prepared));
    }
}

void SceneGeometry::prepareInstances() {
    for (const Instance& inst : scene_->instances) {
        PreparedInstance p;
        p.mesh = inst.mesh;
        p.toWorld = toGlm(inst.transform);
        glm::mat3 linear(p.toWorld);
        // The cofactor matrix, det * inverse-transpose, with the determinant's sign dropped:
        // the same normals once normalised, and defined for singular transforms too (a zero
        // scale in a glTF node flattens its mesh; the inverse would fill the normals with
        // Inf/NaN and the walk's rays with NaN, which Embree asserts on).
        glm::mat3 cofactor(glm::cross(linear[1], linear[2]), glm::cross(linear[2], linear[0]),
                           glm::cross(linear[0], linear[1]));
        float det = glm::determinant(linear);
        p.normalToWorld = det < 0 ? -cofactor : cofactor;
        p.mirrored = det < 0;
        instances_.push_back(p);
    }
}

static double channelMean(glm::vec3 c) { return (double(c.x) + c.y + c.z) / 3.0; }

void SceneGeometry::gatherBoundsAndAlbedo() {
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    double weightedAlbedo = 0;
    surfaceArea_ = 0;
    triangleCount_ = 0;
    for (const PreparedInstance& inst : instances_) {
        for (const PreparedPrimitive& p : meshes_[inst.mesh].primitives) {
            double albedo = channelMean(meanAlbedoOf(p.material));
            triangleCount_ += p.triangleCount();
            for (size_t t = 0; t + 2 < p.indices.size(); t += 3) {
                glm::vec3 w[3];
                for (int k = 0; k < 3; ++k) {
                    w[k] = glm::vec3(inst.toWorld * glm::vec4(p.positions[p.indices[t + k]], 1.0f));
                    lo = glm::min(lo, w[k]);
                    hi = glm::max(hi, w[k]);
                }
                double area = 0.5 * glm::length(glm::cross(w[1] - w[0], w[2] - w[0]));
                surfaceArea_ += area;
                weightedAlbedo += area * albedo;
            }
        }
    }
    // Punctual lights extend the bounds: their shadow maps and paths start there.
    for (const Light& light : scene_->lights) {
        if (light.type == LightType::Directional) continue;
        lo = glm::min(lo, toGlm(light.position));
        hi = glm::max(hi, toGlm(light.position));
    }
    if (!(lo.x <= hi.x)) lo = hi = glm::vec3(0);
    boundsMin_ = lo;
    boundsMax_ = hi;
    radius_ = 0.5f * glm::length(hi - lo);
    if (!(radius_ > 0)) radius_ = 1.0f;
    meanAlbedo_ = surfaceArea_ > 0 ? weightedAlbedo / surfaceArea_ : 0.0;
}

void SceneGeometry::gatherEmitters() {
    for (size_t i = 0; i < instances_.size(); ++i) {
        const PreparedInstance& inst = instances_[i];
        const PreparedMesh& mesh = meshes_[inst.mesh];
        for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
            const PreparedPrimitive& p = mesh.primitives[pi];
            glm::vec3 meanLe = meanEmissionOf(p.material);
            if (!(std::max({meanLe.x, meanLe.y, meanLe.z}) > 0)) continue;
            for (size_t t = 0; t + 2 < p.indices.size(); t += 3) {
                EmissiveTriangle e;
                e.p0 = glm::vec3(inst.toWorld * glm::vec4(p.positions[p.indices[t]], 1.0f));
                e.p1 = glm::vec3(inst.toWorld * glm::vec4(p.positions[p.indices[t + 1]], 1.0f));
                e.p2 = glm::vec3(inst.toWorld * glm::vec4(p.positions[p.indices[t + 2]], 1.0f));
                glm::vec3 n = glm::cross(e.p1 - e.p0, e.p2 - e.p0);
                e.area = 0.5f * glm::length(n);
                if (!(e.area > 0) || !std::isfinite(e.area)) continue;
                e.frontNormal = (inst.mirrored ? -n : n) / (2.0f * e.area);
                e.instance = int(i);
                e.primitive = int(pi);
                e.triangle = uint32_t(t / 3);
                e.material = p.material;
                e.meanRadiance = meanLe;
                e.doubleSided = materials_[p.material].doubleSided;
                emitters_.push_back(e);
            }
        }
    }
}

glm::vec3 SceneGeometry::albedo(int material, glm::vec2 uv) const {
    const Material& m = materials_[material];
    glm::vec3 base = toGlm(m.baseColor);
    if (m.baseColorTexture.present())
        base *= glm::vec3(lookupTexture(scene_->images[m.baseColorTexture.image], m.baseColorTexture, uv, true));
    float metallic = m.metallic;
    if (m.metallicRoughnessTexture.present())
        metallic *= lookupTexture(scene_->images[m.metallicRoughnessTexture.image], m.metallicRoughnessTexture, uv,
                                  false).b;
    return base * (1.0f - glm::clamp(metallic, 0.0f, 1.0f));
}

glm::vec3 SceneGeometry::emission(int material, glm::vec2 uv) const {
    const Material& m = materials_[material];
    glm::vec3 le = toGlm(m.emissive) * m.emissiveStrength;
    if (m.emissiveTexture.present())
        le *= glm::vec3(lookupTexture(scene_->images[m.emissiveTexture.image], m.emissiveTexture, uv, true));
    return le;
}

// Texture means are multiplied channel by channel: the mean of a product is approximated by
// the product of the means (exact when at most one slot is textured).
glm::vec3 SceneGeometry::meanAlbedoOf(int material) const {
    const Material& m = materials_[material];
    glm::vec3 base = toGlm(m.baseColor);
    if (m.baseColorTexture.present()) base *= meanTexture_[m.baseColorTexture.image];
    float metallic = m.metallic;
    if (m.metallicRoughnessTexture.present()) metallic *= meanTextureLinear_[m.metallicRoughnessTexture.image].z;
    return base * (1.0f - glm::clamp(metallic, 0.0f, 1.0f));
}

glm::vec3 SceneGeometry::meanEmissionOf(int material) const {
    const Material& m = materials_[material];
    glm::vec3 le = toGlm(m.emissive) * m.emissiveStrength;
    if (m.emissiveTexture.present()) le *= meanTexture_[m.emissiveTexture.image];
    return le;
}

SurfacePoint SceneGeometry::surfacePoint(int instance, int primitive, uint32_t triangle, float u, float v) const {
    const PreparedInstance& inst = instances_[instance];
    const PreparedPrimitive& p = meshes_[inst.mesh].primitives[primitive];
    uint32_t i0 = p.indices[3 * triangle], i1 = p.indices[3 * triangle + 1], i2 = p.indices[3 * triangle + 2];
    float w = 1.0f - u - v;
    SurfacePoint s;
    s.material = p.material;
    glm::vec3 local = w * p.positions[i0] + u * p.positions[i1] + v * p.positions[i2];
    s.position = glm::vec3(inst.toWorld * glm::vec4(local, 1.0f));
    glm::vec3 ng = inst.normalToWorld * glm::cross(p.positions[i1] - p.positions[i0], p.positions[i2] - p.positions[i0]);
    float len = glm::length(ng);
    s.geometricNormal = len > 0 ? ng / len : glm::vec3(0, 0, 1);
    glm::vec3 ns = inst.normalToWorld * (w * p.normals[i0] + u * p.normals[i1] + v * p.normals[i2]);
    len = glm::length(ns);
    s.shadingNormal = len > 0 ? ns / len : s.geometricNormal;
    // The shading normal belongs to the side the geometric normal names.
    if (glm::dot(s.shadingNormal, s.geometricNormal) < 0) s.shadingNormal = -s.shadingNormal;
    if (!p.uvs.empty()) s.uv = w * p.uvs[i0] + u * p.uvs[i1] + v * p.uvs[i2];
    return s;
}

}  // namespace irad
