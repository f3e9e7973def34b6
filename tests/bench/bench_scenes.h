// The scenes the floor benchmark renders and traces, built in code, and what the floor needs of
// them: the geometry as one world-space triangle soup, and a batch of the walk's own VPLs.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <memory>
#include <vector>

#include "irad/scene.h"
#include "lights/vpl.h"
#include "scene/scene_geometry.h"

namespace irad::bench {

// The Cornell box with, for triangles > 0, a UV sphere of about that many triangles floating in
// it (white, radius 0.1 m): the triangle-count sweep.
Scene cornellWithSphere(uint64_t triangles);

// Every instance's triangles in world space, with per-vertex normal and albedo.
struct TriangleSoup {
    std::vector<glm::vec3> positions, normals, albedo;
    std::vector<uint32_t> indices;
    size_t triangleCount() const { return indices.size() / 3; }
};
TriangleSoup soupOf(const SceneGeometry& geometry);

// `count` surface VPLs of the walk with `paths` paths, taken evenly from its list (so the batch
// mixes levels as irad's passes do).
std::vector<Vpl> walkVpls(const SceneGeometry& geometry, uint64_t paths, uint32_t count);

}  // namespace irad::bench
