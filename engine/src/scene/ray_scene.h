// Ray queries against the scene, with Embree hidden behind this small non-copyable class
// (Mitsuba 3's pattern): no Embree header leaks out of ray_scene.cpp. A mesh used by several
// instances (or by any instance of a Movable scene) is one Embree scene, placed by one instance
// geometry per irad::Instance; in a Static scene a mesh of one instance is copied into the top
// level in world space.
#pragma once

#include <glm/glm.hpp>
#include <memory>
#include <vector>

#include "irad/result.h"
#include "scene/scene_geometry.h"

namespace irad {

struct RayHit {
    bool hit = false;
    float t = 0;
    int instance = -1, primitive = -1;
    uint32_t triangle = 0;
    float u = 0, v = 0;  // Embree's barycentrics
};

// Owns an Embree device and its scenes; the SceneGeometry must outlive it. Queries are const
// and safe from many threads.
class RayScene {
public:
    // Static: a mesh that only one instance uses is copied into the top-level scene in world
    // space, which saves Embree the instance step (the Cornell box is one instance: 1.15x the
    // rays per second); meshes used several times stay instanced, so memory does not grow.
    // Movable: every mesh stays instanced, as updateInstanceTransforms needs.
    enum class Motion { Static, Movable };
    static Result<std::unique_ptr<RayScene>> build(const SceneGeometry& geometry, Motion motion = Motion::Static);
    ~RayScene();
    RayScene(const RayScene&) = delete;
    RayScene& operator=(const RayScene&) = delete;

    // Moves the listed instances to the transforms `geometry` gives them now, for a scene that
    // changed only in its instance transforms (same meshes, same instances of them as at
    // build()): each changed instance geometry gets its new transform and the top-level BVH is
    // rebuilt over the instances; the meshes' BVHs are kept. An instance whose transform
    // is singular gets a world-space copy of its mesh instead (as build() does). Needs a scene
    // built Movable; not safe while queries run.
    Status updateInstanceTransforms(const SceneGeometry& geometry, const std::vector<int>& changed);

    RayHit intersect(glm::vec3 origin, glm::vec3 direction, float tMax = INFINITY) const;
    // hits[k] = intersect(origins[k], directions[k]) for k < count, traced as packets of 8
    // (rtcIntersect8): in a small scene a packet visits each BVH node once for all its rays,
    // which measured 1.6x the rays per second of single rays on a 36-triangle box. The hits are
    // the same up to rounding of t and the barycentrics.
    void intersect(const glm::vec3* origins, const glm::vec3* directions, size_t count, RayHit* hits) const;
    bool occluded(glm::vec3 origin, glm::vec3 direction, float tMax) const;

    struct Impl;

private:
    explicit RayScene(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

// Where a ray leaving a surface point starts: offset along the geometric normal, to the side
// the ray leaves by, by an amount relative to the scene (scale-free) and to the point's own
// magnitude (float precision).
glm::vec3 offsetRayOrigin(glm::vec3 position, glm::vec3 geometricNormal, glm::vec3 direction, float sceneRadius);

}  // namespace irad
