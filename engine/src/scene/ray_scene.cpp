#include "scene/ray_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace irad {

struct RayScene::Impl {
    RTCDevice device = nullptr;
    RTCScene top = nullptr;
    std::vector<RTCScene> meshScenes;
    // Per instance: the world-space copy updateInstanceTransforms() made for a singular
    // transform (null: none), replaced and released when the instance moves again.
    std::vector<RTCScene> movedCopies;
    // Per top-level geometry ID past the instances: the (instance, primitive) whose world-space
    // copy it is (meshes of one instance in a static scene).
    std::vector<std::pair<int, int>> worldCopies;
    bool movable = false;
    bool packets = false;  // rtcIntersect8 native (Embree built with packets, on an AVX machine)
    std::string error;

    // Embree's hit in irad's terms: instance and primitive, through worldCopies for copied
    // meshes.
    RayHit hitAt(unsigned geomID, unsigned instID, unsigned primID, float t, float u, float v) const {
        RayHit hit;
        hit.hit = true;
        hit.t = t;
        if (instID != RTC_INVALID_GEOMETRY_ID) {
            hit.instance = int(instID);
            hit.primitive = int(geomID);
        } else {
            const std::pair<int, int>& owner = worldCopies[geomID - firstCopyID];
            hit.instance = owner.first;
            hit.primitive = owner.second;
        }
        hit.triangle = primID;
        hit.u = u;
        hit.v = v;
        return hit;
    }
    // Instances keep their index as geometry ID; the copies are numbered after them (Embree
    // keeps a table as long as the largest ID).
    unsigned firstCopyID = 0;

    ~Impl() {
        if (top) rtcReleaseScene(top);
        for (RTCScene s : movedCopies)
            if (s) rtcReleaseScene(s);
        for (RTCScene s : meshScenes)
            if (s) rtcReleaseScene(s);
        if (device) rtcReleaseDevice(device);
    }
};

static void recordEmbreeError(void* user, RTCError, const char* message) {
    auto* impl = static_cast<RayScene::Impl*>(user);
    if (impl->error.empty()) impl->error = message ? message : "unknown Embree error";
}

static RTCGeometry triangleGeometry(RTCDevice device, const PreparedPrimitive& p,
                                   const glm::mat4& transform = glm::mat4(1.0f)) {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // rtcSetNewGeometryBuffer pads the vertex buffer so Embree's 16-byte loads stay inside.
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                 3 * sizeof(float), p.positions.size()));
    for (size_t i = 0; i < p.positions.size(); ++i) {
        glm::vec3 v = glm::vec3(transform * glm::vec4(p.positions[i], 1.0f));
        vertices[3 * i] = v.x;
        vertices[3 * i + 1] = v.y;
        vertices[3 * i + 2] = v.z;
    }
    auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                   3 * sizeof(uint32_t), p.triangleCount()));
    std::copy(p.indices.begin(), p.indices.begin() + 3 * p.triangleCount(), indices);
    rtcCommitGeometry(geom);
    return geom;
}

// Attaches the mesh's primitives that have triangles to `scene`, transformed, primitive pi with
// geometry ID id(pi).
template <class Id>
static void attachPrimitives(RTCDevice device, RTCScene scene, const PreparedMesh& mesh, const glm::mat4& transform,
                             Id id) {
    for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
        if (mesh.primitives[pi].triangleCount() == 0) continue;
        RTCGeometry geom = triangleGeometry(device, mesh.primitives[pi], transform);
        rtcAttachGeometryByID(scene, geom, id(pi));
        rtcReleaseGeometry(geom);
    }
}

// A committed scene of the mesh, transformed; a hit's geometry ID is its primitive.
static RTCScene meshScene(RTCDevice device, const PreparedMesh& mesh, const glm::mat4& transform = glm::mat4(1.0f)) {
    RTCScene scene = rtcNewScene(device);
    attachPrimitives(device, scene, mesh, transform, [](size_t pi) { return unsigned(pi); });
    rtcCommitScene(scene);
    return scene;
}

// Whether a linear map is too close to singular to invert in float: the volume it gives the
// unit cube, relative to the product of its columns' lengths (1 for orthogonal columns).
static bool isSingular(const glm::mat3& m) {
    double scale = double(glm::length(m[0])) * glm::length(m[1]) * glm::length(m[2]);
    return !(std::abs(double(glm::determinant(m))) > 1e-6 * scale);
}

Result<std::unique_ptr<RayScene>> RayScene::build(const SceneGeometry& geometry, Motion motion) {
    auto impl = std::make_unique<Impl>();
    impl->movable = motion == Motion::Movable;
    impl->device = rtcNewDevice(nullptr);
    if (!impl->device) return Status::failure(ErrorCode::Internal, "Embree: could not create a device");
    rtcSetDeviceErrorFunction(impl->device, recordEmbreeError, impl.get());
    impl->packets = rtcGetDeviceProperty(impl->device, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED) != 0;

    const auto& instances = geometry.instances();
    std::vector<int> users(geometry.meshes().size(), 0);
    for (const PreparedInstance& inst : instances) users[size_t(inst.mesh)]++;
    // A mesh copied into the top level (static, one instance) needs no scene of its own.
    auto copiedToTop = [&](int mesh) { return !impl->movable && users[size_t(mesh)] == 1; };
    for (size_t m = 0; m < geometry.meshes().size(); ++m) {
        if (copiedToTop(int(m))) {
            impl->meshScenes.push_back(nullptr);
            continue;
        }
        impl->meshScenes.push_back(meshScene(impl->device, geometry.meshes()[m]));
    }
    impl->top = rtcNewScene(impl->device);
    impl->firstCopyID = unsigned(instances.size());
    for (size_t i = 0; i < instances.size(); ++i) {
        if (copiedToTop(instances[i].mesh)) {
            attachPrimitives(impl->device, impl->top, geometry.meshes()[instances[i].mesh], instances[i].toWorld,
                             [&](size_t pi) {
                                 impl->worldCopies.emplace_back(int(i), int(pi));
                                 return impl->firstCopyID + unsigned(impl->worldCopies.size() - 1);
                             });
            continue;
        }
        RTCGeometry inst = rtcNewGeometry(impl->device, RTC_GEOMETRY_TYPE_INSTANCE);
        glm::mat4 toWorld = instances[i].toWorld;
        RTCScene placed = impl->meshScenes[instances[i].mesh];
        if (isSingular(glm::mat3(toWorld))) {
            // Embree transforms rays into an instance's space with the inverse transform,
            // which a flattening (zero-scale) transform lacks: such an instance gets its own
            // copy of the mesh in world space, placed with the identity. Primitive ids stay.
            placed = meshScene(impl->device, geometry.meshes()[instances[i].mesh], toWorld);
            impl->meshScenes.push_back(placed);
            toWorld = glm::mat4(1.0f);
        }
        rtcSetGeometryInstancedScene(inst, placed);
        rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &toWorld[0][0]);
        rtcCommitGeometry(inst);
        rtcAttachGeometryByID(impl->top, inst, unsigned(i));
        rtcReleaseGeometry(inst);
    }
    rtcCommitScene(impl->top);
    if (!impl->error.empty()) return Status::failure(ErrorCode::Internal, "Embree: " + impl->error);
    return std::unique_ptr<RayScene>(new RayScene(std::move(impl)));
}

Status RayScene::updateInstanceTransforms(const SceneGeometry& geometry, const std::vector<int>& changed) {
    if (!impl_->movable) return Status::failure(ErrorCode::Internal, "Embree: the scene was built static; its instances cannot move");
    const auto& instances = geometry.instances();
    for (int i : changed) {
        if (i < 0 || size_t(i) >= instances.size())
            return Status::failure(ErrorCode::Internal, "Embree: instance " + std::to_string(i) + " to move is out of range");
        RTCGeometry inst = rtcGetGeometry(impl_->top, unsigned(i));
        if (!inst || instances[i].mesh < 0 || size_t(instances[i].mesh) >= geometry.meshes().size())
            return Status::failure(ErrorCode::Internal, "Embree: instance " + std::to_string(i) + " is not the one built");
        glm::mat4 toWorld = instances[i].toWorld;
        RTCScene placed = impl_->meshScenes[instances[i].mesh];
        RTCScene copy = nullptr;
        if (isSingular(glm::mat3(toWorld))) {
            // As in build(): a flattening transform has no inverse for Embree to use.
            placed = copy = meshScene(impl_->device, geometry.meshes()[instances[i].mesh], toWorld);
            toWorld = glm::mat4(1.0f);
        }
        rtcSetGeometryInstancedScene(inst, placed);  // the instance holds its own reference
        rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &toWorld[0][0]);
        rtcCommitGeometry(inst);
        if (impl_->movedCopies.size() < instances.size()) impl_->movedCopies.resize(instances.size(), nullptr);
        if (impl_->movedCopies[size_t(i)]) rtcReleaseScene(impl_->movedCopies[size_t(i)]);
        impl_->movedCopies[size_t(i)] = copy;
    }
    if (!changed.empty()) rtcCommitScene(impl_->top);
    if (!impl_->error.empty()) return Status::failure(ErrorCode::Internal, "Embree: " + impl_->error);
    return {};
}

RayScene::RayScene(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RayScene::~RayScene() = default;

RayHit RayScene::intersect(glm::vec3 origin, glm::vec3 direction, float tMax) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh{};
    rh.ray.org_x = origin.x;
    rh.ray.org_y = origin.y;
    rh.ray.org_z = origin.z;
    rh.ray.dir_x = direction.x;
    rh.ray.dir_y = direction.y;
    rh.ray.dir_z = direction.z;
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = tMax;
    rh.ray.mask = ~0u;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(impl_->top, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return RayHit{};
    return impl_->hitAt(rh.hit.geomID, rh.hit.instID[0], rh.hit.primID, rh.ray.tfar, rh.hit.u, rh.hit.v);
}

void RayScene::intersect(const glm::vec3* origins, const glm::vec3* directions, size_t count, RayHit* hits) const {
    if (!impl_->packets) {  // built without packets, rtcIntersect8 is an error; emulated, no faster
        for (size_t k = 0; k < count; ++k) hits[k] = intersect(origins[k], directions[k]);
        return;
    }
    constexpr size_t kWidth = 8;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (size_t first = 0; first < count; first += kWidth) {
        const size_t n = std::min(kWidth, count - first);
        alignas(32) int valid[kWidth];
        alignas(32) RTCRayHit8 rh;
        for (size_t k = 0; k < kWidth; ++k) {
            valid[k] = k < n ? -1 : 0;
            const glm::vec3 o = origins[first + std::min(k, n - 1)], d = directions[first + std::min(k, n - 1)];
            rh.ray.org_x[k] = o.x;
            rh.ray.org_y[k] = o.y;
            rh.ray.org_z[k] = o.z;
            rh.ray.dir_x[k] = d.x;
            rh.ray.dir_y[k] = d.y;
            rh.ray.dir_z[k] = d.z;
            rh.ray.tnear[k] = 0.0f;
            rh.ray.tfar[k] = INFINITY;
            rh.ray.time[k] = 0.0f;
            rh.ray.mask[k] = ~0u;
            rh.ray.id[k] = 0;
            rh.ray.flags[k] = 0;
            rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect8(valid, impl_->top, &context, &rh);
        for (size_t k = 0; k < n; ++k)
            hits[first + k] = rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID
                                  ? RayHit{}
                                  : impl_->hitAt(rh.hit.geomID[k], rh.hit.instID[0][k], rh.hit.primID[k],
                                                 rh.ray.tfar[k], rh.hit.u[k], rh.hit.v[k]);
    }
}

bool RayScene::occluded(glm::vec3 origin, glm::vec3 direction, float tMax) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay ray{};
    ray.org_x = origin.x;
    ray.org_y = origin.y;
    ray.org_z = origin.z;
    ray.dir_x = direction.x;
    ray.dir_y = direction.y;
    ray.dir_z = direction.z;
    ray.tnear = 0.0f;
    ray.tfar = tMax;
    ray.mask = ~0u;
    rtcOccluded1(impl_->top, &context, &ray);
    return ray.tfar < 0.0f;  // Embree sets tfar to -inf on a hit
}

glm::vec3 offsetRayOrigin(glm::vec3 position, glm::vec3 geometricNormal, glm::vec3 direction, float sceneRadius) {
    // 1e-5 of the scene radius clears the surface at any scene scale; the magnitude term
    // covers float rounding of positions far from the origin (a few ulps of |p|).
    float magnitude = std::max({std::abs(position.x), std::abs(position.y), std::abs(position.z)});
    float offset = 1e-5f * sceneRadius + 32.0f * magnitude * 1.2e-7f;
    glm::vec3 side = glm::dot(geometricNormal, direction) < 0 ? -geometricNormal : geometricNormal;
    return position + offset * side;
}

}  // namespace irad
