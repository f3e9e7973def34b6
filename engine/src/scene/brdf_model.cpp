#include "scene/brdf_model.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "scene/texture_lookup.h"

namespace irad {

namespace {

constexpr std::array<const char*, 3> kBrdfNames = {"auto", "diffuse", "gltf"};

}  // namespace

const char* brdfModelName(BrdfModel model) { return kBrdfNames[size_t(model)]; }

const char* clampKindName(ClampKind kind) { return kind == ClampKind::Distance ? "distance" : "geometry"; }

Result<ClampKind> parseClampKind(const std::string& name) {
    if (name == "geometry") return ClampKind::GeometryTerm;
    if (name == "distance") return ClampKind::Distance;
    return Status::failure(ErrorCode::InvalidSettings, "unknown clamp kind '" + name + "' (expected geometry or distance)");
}

Result<BrdfModel> parseBrdfModel(const std::string& name) {
    for (size_t k = 0; k < kBrdfNames.size(); ++k)
        if (name == kBrdfNames[k]) return BrdfModel(k);
    return Status::failure(ErrorCode::InvalidSettings, "unknown BRDF '" + name + "' (expected auto, diffuse or gltf)");
}

bool isPurelyDiffuse(const Scene& scene, const Material& material) {
    float metallicMax = 1.0f, roughnessMin = 1.0f;  // the texture's extremes, linear
    const TextureRef& mr = material.metallicRoughnessTexture;
    if (mr.present() && size_t(mr.image) < scene.images.size()) {
        const TextureImage& image = scene.images[size_t(mr.image)];
        uint8_t bMax = 0, gMin = 255;
        for (size_t i = 0; i + 3 < image.rgba.size(); i += 4) {
            gMin = std::min(gMin, image.rgba[i + 1]);
            bMax = std::max(bMax, image.rgba[i + 2]);
        }
        metallicMax = float(bMax) / 255.0f;
        roughnessMin = float(gMin) / 255.0f;
    }
    // NaN factors count as not diffuse (the comparisons fail).
    bool noMetal = material.metallic * metallicMax <= 0.0f;
    bool fullyRough = material.roughness * roughnessMin >= 1.0f;
    return noMetal && fullyRough;
}

bool usesGltfBrdf(const SceneGeometry& geometry, BrdfModel model) {
    if (model == BrdfModel::Diffuse) return false;
    if (model == BrdfModel::Gltf) return true;
    const auto& materials = geometry.materials();
    std::vector<char> checked(materials.size(), 0);
    for (const PreparedInstance& inst : geometry.instances())
        for (const PreparedPrimitive& p : geometry.meshes()[inst.mesh].primitives) {
            if (p.triangleCount() == 0 || p.material < 0 || size_t(p.material) >= materials.size()) continue;
            if (checked[size_t(p.material)]) continue;
            checked[size_t(p.material)] = 1;
            if (!isPurelyDiffuse(geometry.scene(), materials[size_t(p.material)])) return true;
        }
    return false;
}

brdf::Surface brdfSurfaceAt(const SceneGeometry& geometry, int material, glm::vec2 uv) {
    const Material& m = geometry.materials()[size_t(material)];
    const Scene& scene = geometry.scene();
    glm::vec3 base = toGlm(m.baseColor);
    if (m.baseColorTexture.present())
        base *= glm::vec3(lookupTexture(scene.images[size_t(m.baseColorTexture.image)], m.baseColorTexture, uv, true));
    float metallic = m.metallic;
    float roughness = std::isnan(m.roughness) ? 1.0f : m.roughness;
    if (m.metallicRoughnessTexture.present()) {
        glm::vec4 mr = lookupTexture(scene.images[size_t(m.metallicRoughnessTexture.image)], m.metallicRoughnessTexture,
                                     uv, false);
        metallic *= mr.z;
        roughness *= mr.y;
    }
    return brdf::surfaceFrom(base, metallic, roughness);
}

}  // namespace irad
