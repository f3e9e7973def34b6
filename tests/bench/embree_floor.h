// The walk's floor: bare Embree, one world-space triangle geometry in one scene (no instancing),
// single incoherent rtcIntersect1 rays from random surface points in cosine directions, the
// rays made beforehand so that only the queries are timed. The same rays can be sent through
// irad's RayScene to see what its two-level (instanced) scene costs.
#pragma once

#include <memory>
#include <vector>

#include "bench_scenes.h"
#include "scene/ray_scene.h"

namespace irad::bench {

struct RaySet {
    std::vector<glm::vec3> origins, directions;
};
// Area-uniform points on the soup's triangles, pushed off by 1e-4 of `sceneRadius` to the side
// of the vertex normals, with cosine-distributed directions about them.
RaySet makeRays(const TriangleSoup& soup, size_t count, float sceneRadius, uint64_t seed);

class EmbreeFloor {
public:
    static std::unique_ptr<EmbreeFloor> create(const TriangleSoup& soup);
    ~EmbreeFloor();
    // Seconds to trace all rays on `threads` threads (each a contiguous share); hits counted.
    double trace(const RaySet& rays, unsigned threads, uint64_t* hits = nullptr) const;

private:
    EmbreeFloor() = default;
    void* device_ = nullptr;  // RTCDevice
    void* scene_ = nullptr;   // RTCScene
};

// The same rays through irad's RayScene::intersect.
double traceRayScene(const RayScene& scene, const RaySet& rays, unsigned threads, uint64_t* hits = nullptr);

}  // namespace irad::bench
