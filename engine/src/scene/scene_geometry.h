// The scene as the walk and the renderer both see it: primitives with complete normals,
// instance transforms as matrices, materials evaluated per conventions.md §1, world bounds, the
// area-weighted mean albedo rho-bar and the list of emitting triangles. Built once per render
// from an irad::Scene; everything derived from the scene (never a constant) starts here.
#pragma once

#include <glm/glm.hpp>
#include <memory>
#include <string>
#include <vector>

#include "irad/scene.h"

namespace irad {

struct PreparedPrimitive {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;  // unit length; face normals where the file had none
    std::vector<glm::vec2> uvs;      // empty when the primitive has no TEXCOORD_0
    std::vector<uint32_t> indices;
    int material = 0;  // index into SceneGeometry::materials (the default material included)
    size_t triangleCount() const { return indices.size() / 3; }
};

struct PreparedMesh {
    std::vector<PreparedPrimitive> primitives;
    std::string name;
};

struct PreparedInstance {
    int mesh = 0;
    glm::mat4 toWorld{1.0f};
    glm::mat3 normalToWorld{1.0f};  // |det| * inverse transpose of the upper 3x3 (normalise after)
    bool mirrored = false;          // negative determinant: winding flips (glTF rule)
};

struct EmissiveTriangle {
    glm::vec3 p0, p1, p2;  // world space
    glm::vec3 frontNormal;  // unit, the emitting side (both sides if doubleSided)
    float area = 0;
    int instance = 0, primitive = 0;
    uint32_t triangle = 0;
    int material = 0;
    glm::vec3 meanRadiance{0};  // Le averaged over the emission texture
    bool doubleSided = false;
};

struct SurfacePoint {
    glm::vec3 position;
    glm::vec3 geometricNormal;  // unit, front side (CCW after the instance's winding rule)
    glm::vec3 shadingNormal;    // unit, interpolated, same side as geometricNormal
    glm::vec2 uv{0};
    int material = 0;
};

class EnvironmentLight;

class SceneGeometry {
public:
    explicit SceneGeometry(const Scene& scene);

    const Scene& scene() const { return *scene_; }
    const std::vector<PreparedMesh>& meshes() const { return meshes_; }
    const std::vector<PreparedInstance>& instances() const { return instances_; }
    const std::vector<Material>& materials() const { return materials_; }
    const std::vector<EmissiveTriangle>& emitters() const { return emitters_; }

    glm::vec3 boundsMin() const { return boundsMin_; }
    glm::vec3 boundsMax() const { return boundsMax_; }
    glm::vec3 center() const { return 0.5f * (boundsMin_ + boundsMax_); }
    float radius() const { return radius_; }  // half the bounding box diagonal
    double surfaceArea() const { return surfaceArea_; }
    // rho-bar of conventions.md §2: area-weighted, channel- and texture-averaged, before the clamp.
    double meanAlbedo() const { return meanAlbedo_; }
    size_t triangleCount() const { return triangleCount_; }
    // The scene's environment map as a light; null when the scene has none.
    const EnvironmentLight* environment() const { return environment_.get(); }
    bool usesTextures() const { return usesTextures_; }

    // Diffuse albedo rho(y) and emitted radiance Le(y) of a material at a texture coordinate.
    glm::vec3 albedo(int material, glm::vec2 uv) const;
    glm::vec3 emission(int material, glm::vec2 uv) const;
    glm::vec3 meanAlbedoOf(int material) const;    // averaged over its textures
    glm::vec3 meanEmissionOf(int material) const;  // averaged over its textures

    // The surface point on triangle `triangle` of (instance, primitive) at Embree's
    // barycentrics (u, v): p = (1-u-v) p0 + u p1 + v p2.
    SurfacePoint surfacePoint(int instance, int primitive, uint32_t triangle, float u, float v) const;

private:
    void prepareMaterials();
    void prepareMeshes();
    void prepareInstances();
    void gatherBoundsAndAlbedo();
    void gatherEmitters();

    const Scene* scene_;
    std::vector<PreparedMesh> meshes_;
    std::vector<PreparedInstance> instances_;
    std::vector<Material> materials_;  // the scene's, then glTF's default material last
    std::vector<glm::vec3> meanTexture_;  // per scene image: mean decoded RGB (sRGB decoded)
    std::vector<glm::vec3> meanTextureLinear_;  // per scene image: mean raw RGB / 255
    std::vector<EmissiveTriangle> emitters_;
    glm::vec3 boundsMin_{0}, boundsMax_{0};
    float radius_ = 0;
    double surfaceArea_ = 0;
    double meanAlbedo_ = 0;
    size_t triangleCount_ = 0;
    bool usesTextures_ = false;
    std::shared_ptr<const EnvironmentLight> environment_;
};

glm::mat4 toGlm(const Mat4& m);
glm::vec3 toGlm(const Vec3& v);

}  // namespace irad
