// The invariants the renderer relies on, for any Scene: loaded from glTF, built in, or built
// by a host in memory. loadGltf() guarantees that the file was read without out-of-bounds
// reads; this guarantees that the data read makes sense: indices and references in range,
// attribute arrays of matching length, finite numbers, and something that emits light.
#include <algorithm>
#include <cmath>
#include <string>

#include "irad/scene.h"

namespace irad {
namespace {

bool isFinite(float v) { return std::isfinite(v); }
bool isFinite(const Vec2& v) { return isFinite(v.x) && isFinite(v.y); }
bool isFinite(const Vec3& v) { return isFinite(v.x) && isFinite(v.y) && isFinite(v.z); }
bool isFinite(const Mat4& m) { return std::all_of(m.m.begin(), m.m.end(), [](float v) { return isFinite(v); }); }

float maxComponent(const Vec3& v) { return std::max({v.x, v.y, v.z}); }
bool isNonNegative(const Vec3& v) { return v.x >= 0 && v.y >= 0 && v.z >= 0; }

// "mesh 'floor'" for named meshes, "mesh 3" otherwise; gltf_loader.cpp words it alike.
std::string describeMesh(size_t index, const std::string& name) {
    return name.empty() ? "mesh " + std::to_string(index) : "mesh '" + name + "'";
}

// "light 2 ('key')" for named objects, "light 2" otherwise.
std::string describe(const char* kind, size_t index, const std::string& name) {
    std::string text = std::string(kind) + " " + std::to_string(index);
    return name.empty() ? text : text + " ('" + name + "')";
}

class SceneValidator {
public:
    explicit SceneValidator(const Scene& scene) : scene_(scene) {}

    Status validate() const {
        for (Status s : {checkImages(), checkMaterials(), checkMeshes(), checkInstances(), checkLights(),
                         checkCameras(), checkEnvironment()})
            if (!s) return s;
        return checkSomethingEmits();
    }

private:
    Status fail(const std::string& what) const { return Status::failure(ErrorCode::InvalidScene, scene_.source + ": " + what); }

    Status checkImages() const {
        for (size_t i = 0; i < scene_.images.size(); ++i) {
            const TextureImage& image = scene_.images[i];
            // In 64 bits: 2^32 x 2^32 texels cannot wrap around.
            uint64_t bytes = uint64_t(image.width) * uint64_t(image.height) * 4u;
            if (bytes != image.rgba.size())
                return fail(describe("image", i, image.name) + " is " + std::to_string(image.width) + " x " +
                            std::to_string(image.height) + " but holds " + std::to_string(image.rgba.size()) +
                            " bytes of RGBA8");
        }
        return {};
    }

    Status checkTextureRef(const TextureRef& ref, const std::string& who) const {
        if (!ref.present()) return {};
        if (size_t(ref.image) >= scene_.images.size())
            return fail(who + " uses image " + std::to_string(ref.image) + ", out of range (images: " +
                        std::to_string(scene_.images.size()) + ")");
        if (scene_.images[size_t(ref.image)].rgba.empty())
            return fail(who + " uses image " + std::to_string(ref.image) + ", which has no texels");
        return {};
    }

    Status checkMaterials() const {
        for (size_t m = 0; m < scene_.materials.size(); ++m) {
            const Material& material = scene_.materials[m];
            const std::string who = describe("material", m, material.name);
            if (!isFinite(material.baseColor) || !isFinite(material.metallic) ||
                !isFinite(material.roughness) || !isFinite(material.emissive) ||
                !isFinite(material.emissiveStrength))
                return fail(who + " has a non-finite factor");
            if (!isNonNegative(material.emissive) || material.emissiveStrength < 0)
                return fail(who + " has a negative emission");
            for (Status s : {checkTextureRef(material.baseColorTexture, who + " baseColorTexture"),
                             checkTextureRef(material.metallicRoughnessTexture, who + " metallicRoughnessTexture"),
                             checkTextureRef(material.emissiveTexture, who + " emissiveTexture")})
                if (!s) return s;
        }
        return {};
    }

    Status checkPrimitive(const Primitive& primitive, const std::string& who) const {
        const size_t vertices = primitive.positions.size();
        if (primitive.material < -1 || primitive.material >= int(scene_.materials.size()))
            return fail(who + ": material " + std::to_string(primitive.material) + " out of range (materials: " +
                        std::to_string(scene_.materials.size()) + ")");
        if (primitive.indices.size() % 3 != 0)
            return fail(who + ": " + std::to_string(primitive.indices.size()) +
                        " indices, not a multiple of 3 (a triangle list)");
        for (uint32_t index : primitive.indices)
            if (index >= vertices)
                return fail(who + ": index " + std::to_string(index) + " out of range (positions: " +
                            std::to_string(vertices) + ")");
        if (!primitive.normals.empty() && primitive.normals.size() != vertices)
            return fail(who + ": " + std::to_string(primitive.normals.size()) + " normals for " +
                        std::to_string(vertices) + " positions");
        if (!primitive.uvs.empty() && primitive.uvs.size() != vertices)
            return fail(who + ": " + std::to_string(primitive.uvs.size()) + " texture coordinates for " +
                        std::to_string(vertices) + " positions");
        for (size_t v = 0; v < vertices; ++v) {
            const char* what = !isFinite(primitive.positions[v])                       ? "position"
                               : !primitive.normals.empty() && !isFinite(primitive.normals[v]) ? "normal"
                               : !primitive.uvs.empty() && !isFinite(primitive.uvs[v])         ? "texture coordinate"
                                                                                               : nullptr;
            if (what) return fail(who + " vertex " + std::to_string(v) + " has a non-finite " + what);
        }
        return {};
    }

    Status checkMeshes() const {
        for (size_t m = 0; m < scene_.meshes.size(); ++m) {
            const Mesh& mesh = scene_.meshes[m];
            for (size_t p = 0; p < mesh.primitives.size(); ++p) {
                Status s = checkPrimitive(mesh.primitives[p], describeMesh(m, mesh.name) + " primitive " +
                                                                  std::to_string(p));
                if (!s) return s;
            }
        }
        return {};
    }

    Status checkInstances() const {
        for (size_t i = 0; i < scene_.instances.size(); ++i) {
            const Instance& instance = scene_.instances[i];
            const std::string who = describe("instance", i, instance.name);
            if (instance.mesh < 0 || size_t(instance.mesh) >= scene_.meshes.size())
                return fail(who + " uses mesh " + std::to_string(instance.mesh) + ", out of range (meshes: " +
                            std::to_string(scene_.meshes.size()) + ")");
            if (!isFinite(instance.transform)) return fail(who + " has a non-finite transform");
        }
        return {};
    }

    Status checkLights() const {
        for (size_t l = 0; l < scene_.lights.size(); ++l) {
            const Light& light = scene_.lights[l];
            const std::string who = describe("light", l, light.name);
            if (!isFinite(light.color) || !isFinite(light.intensity) || !isFinite(light.position) ||
                !isFinite(light.direction) || !isFinite(light.innerConeAngle) || !isFinite(light.outerConeAngle))
                return fail(who + " has a non-finite value");
            if (light.intensity < 0 || !isNonNegative(light.color))
                return fail(who + " has a negative intensity or colour");
            // KHR_lights_punctual: 0 <= inner < outer <= pi/2. inner == outer (a hard edge) is
            // accepted, since exporters write it for spots without blend.
            const float halfPi = 1.5707964f;
            if (light.type == LightType::Spot &&
                !(light.innerConeAngle >= 0 && light.innerConeAngle <= light.outerConeAngle &&
                  light.outerConeAngle > 0 && light.outerConeAngle <= halfPi))
                return fail(who + " has cone angles inner " + std::to_string(light.innerConeAngle) + ", outer " +
                            std::to_string(light.outerConeAngle) + "; need 0 <= inner <= outer <= pi/2, outer > 0");
            float length = std::sqrt(light.direction.x * light.direction.x + light.direction.y * light.direction.y +
                                     light.direction.z * light.direction.z);
            if (light.type != LightType::Point && !(length > 0)) return fail(who + " has no direction");
        }
        return {};
    }

    Status checkCameras() const {
        for (size_t c = 0; c < scene_.cameras.size(); ++c) {
            const Camera& camera = scene_.cameras[c];
            const std::string who = describe("camera", c, camera.name);
            if (!isFinite(camera.cameraToWorld)) return fail(who + " has a non-finite transform");
            if (camera.projection == Projection::Orthographic) {
                if (!(camera.ymag > 0 && std::isfinite(camera.ymag)))
                    return fail(who + " is orthographic with ymag " + std::to_string(camera.ymag) +
                                "; expected a finite ymag > 0");
                if (!(camera.xmag > 0 && std::isfinite(camera.xmag)))
                    return fail(who + " is orthographic with xmag " + std::to_string(camera.xmag) +
                                "; expected a finite xmag > 0");
            } else if (!(camera.yfov > 0 && camera.yfov < 3.1415926f)) {
                return fail(who + " has yfov " + std::to_string(camera.yfov) + "; expected 0 < yfov < pi");
            }
        }
        return {};
    }

    bool primitiveEmits(const Primitive& primitive) const {
        if (primitive.material < 0) return false;  // Material{} does not emit
        const Material& material = scene_.materials[size_t(primitive.material)];
        return maxComponent(material.emissive) * material.emissiveStrength > 0;
    }

    // Whether some triangle keeps a non-zero area once placed in the world (a zero scale in
    // the instance transform flattens it).
    static bool hasWorldArea(const Primitive& primitive, const Mat4& transform) {
        auto place = [&](const Vec3& p) {
            const auto& m = transform.m;
            return Vec3{m[0] * p.x + m[4] * p.y + m[8] * p.z + m[12], m[1] * p.x + m[5] * p.y + m[9] * p.z + m[13],
                        m[2] * p.x + m[6] * p.y + m[10] * p.z + m[14]};
        };
        for (size_t t = 0; t + 2 < primitive.indices.size(); t += 3) {
            Vec3 a = place(primitive.positions[primitive.indices[t]]);
            Vec3 b = place(primitive.positions[primitive.indices[t + 1]]);
            Vec3 c = place(primitive.positions[primitive.indices[t + 2]]);
            Vec3 e1{b.x - a.x, b.y - a.y, b.z - a.z}, e2{c.x - a.x, c.y - a.y, c.z - a.z};
            Vec3 n{e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z, e1.x * e2.y - e1.y * e2.x};
            if (n.x != 0 || n.y != 0 || n.z != 0) return true;
        }
        return false;
    }

    Status checkEnvironment() const {
        if (!scene_.environment.present() && scene_.environment.rgb.empty()) return {};
        return checkEnvironmentMap(scene_.environment);
    }

    // Runs after the other checks: indices and material references are known to be in range.
    Status checkSomethingEmits() const {
        if (scene_.environment.present()) return {};  // checkEnvironmentMap: it emits
        for (const Light& light : scene_.lights)
            if (light.intensity * maxComponent(light.color) > 0) return {};
        bool emitterPlaced = false;
        for (const Instance& instance : scene_.instances)
            for (const Primitive& primitive : scene_.meshes[size_t(instance.mesh)].primitives) {
                if (!primitiveEmits(primitive)) continue;
                if (hasWorldArea(primitive, instance.transform)) return {};
                emitterPlaced = true;
            }
        if (emitterPlaced) return fail("every emissive surface has zero area");
        return fail("the scene has no light (no punctual light and no emissive surface with non-zero area); "
                    "an environment map (Scene::environment) can light it");
    }

    const Scene& scene_;
};

}  // namespace

Status validateScene(const Scene& scene) { return SceneValidator(scene).validate(); }

}  // namespace irad
