#include "scene_source.h"

#include <cstdio>

namespace irad::cli {

Result<Scene> loadScene(const std::string& name) {
    if (name.empty() || name == "builtin:cornell-box") return cornellBox();
    if (name == "builtin:furnace") return furnaceSphere(0.8f, 1.0f);
    if (name == "builtin:point-light-sphere") return pointLightSphere(0.5f, 3.14159265f);
    if (name == "builtin:door") return doorScene();
    if (name == "builtin:sealed-rooms") return sealedRooms();
    if (name == "builtin:animated-cornell-box") return animatedCornellBox();
    if (name == "builtin:cornell-spheres-10k") return cornellSpheres(cornellSpheresSegments(10000));
    if (name == "builtin:cornell-spheres-100k") return cornellSpheres(cornellSpheresSegments(100000));
    if (name == "builtin:cornell-spheres-1m") return cornellSpheres(cornellSpheresSegments(1000000));
    if (name.rfind("builtin:", 0) == 0)
        return Status::failure("unknown built-in scene '" + name +
                               "' (builtin:cornell-box, builtin:furnace, builtin:point-light-sphere, builtin:door, builtin:sealed-rooms, "
                               "builtin:animated-cornell-box, builtin:cornell-spheres-10k, -100k, -1m)");
    return loadGltf(name);
}

std::string sceneDisplayName(const std::string& name) { return name.empty() ? "builtin:cornell-box" : name; }

Hasher& Hasher::bytes(const void* data, size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) {
        state_ ^= p[i];
        state_ *= 0x100000001b3ULL;
    }
    return *this;
}

uint64_t Hasher::digest() const {
    uint64_t z = state_ + 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

std::string hex64(uint64_t v) {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
    return text;
}

namespace {

// Field by field, never whole structs: padding bytes are not part of the content.
void addVec3(Hasher& h, const Vec3& v) { h.f32(v.x).f32(v.y).f32(v.z); }

template <class T>
void addArray(Hasher& h, const std::vector<T>& v) {
    h.u64(v.size());
    if (!v.empty()) h.bytes(v.data(), v.size() * sizeof(T));
}

void addTexture(Hasher& h, const TextureRef& t) {
    h.i64(t.image).i64(int(t.wrapS)).i64(int(t.wrapT)).i64(int(t.filter));
}

void addMatrix(Hasher& h, const Mat4& m) {
    for (float f : m.m) h.f32(f);
}

}  // namespace

uint64_t sceneContentHash(const Scene& scene) {
    static_assert(sizeof(Vec3) == 12 && sizeof(Vec2) == 8, "vertex arrays are hashed as packed floats");
    Hasher h;
    h.text("irad-scene-hash/1");
    h.u64(scene.meshes.size());
    for (const Mesh& mesh : scene.meshes) {
        h.u64(mesh.primitives.size());
        for (const Primitive& p : mesh.primitives) {
            addArray(h, p.positions);
            addArray(h, p.normals);
            addArray(h, p.uvs);
            addArray(h, p.indices);
            h.i64(p.material);
        }
    }
    h.u64(scene.instances.size());
    for (const Instance& inst : scene.instances) {
        h.i64(inst.mesh);
        addMatrix(h, inst.transform);
    }
    h.u64(scene.materials.size());
    for (const Material& m : scene.materials) {
        addVec3(h, m.baseColor);
        addTexture(h, m.baseColorTexture);
        h.f32(m.metallic).f32(m.roughness);
        addTexture(h, m.metallicRoughnessTexture);
        addVec3(h, m.emissive);
        addTexture(h, m.emissiveTexture);
        h.f32(m.emissiveStrength).i64(m.doubleSided ? 1 : 0);
    }
    h.u64(scene.images.size());
    for (const TextureImage& img : scene.images) {
        h.u64(img.width).u64(img.height);
        addArray(h, img.rgba);
    }
    h.u64(scene.lights.size());
    for (const Light& l : scene.lights) {
        h.i64(int(l.type));
        addVec3(h, l.color);
        h.f32(l.intensity);
        addVec3(h, l.position);
        addVec3(h, l.direction);
        h.f32(l.innerConeAngle).f32(l.outerConeAngle);
    }
    h.u64(scene.cameras.size());
    for (const Camera& c : scene.cameras) {
        addMatrix(h, c.cameraToWorld);
        h.f32(c.yfov);
        if (c.projection == Projection::Orthographic) h.text("orthographic").f32(c.ymag).f32(c.xmag);
    }
    // Only when there is one, so that a scene without an environment keeps the hash it had.
    if (scene.environment.present()) {
        h.text("environment").u64(scene.environment.width).u64(scene.environment.height);
        addArray(h, scene.environment.rgb);
        h.f32(scene.environment.strength);
    }
    return h.digest();
}

}  // namespace irad::cli
