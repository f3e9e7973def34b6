// Small pieces the built-in scenes (cornell_box.cpp, door_scene.cpp) are assembled from.
#pragma once

#include <array>
#include <cstdint>
#include <glm/glm.hpp>

#include "irad/scene.h"

namespace irad {

using Quad = std::array<glm::vec3, 4>;

inline Vec3 toVec3(glm::vec3 v) { return {v.x, v.y, v.z}; }

// A Lambertian material of albedo rho (glTF's default is fully metallic).
inline Material diffuseMaterial(const char* name, glm::vec3 rho) {
    Material m;
    m.name = name;
    m.baseColor = toVec3(rho);
    m.metallic = 0.0f;
    return m;
}

// Appends the quad q0 q1 q2 q3 (counter-clockwise seen from its front) as two triangles with the
// flat normal n.
inline void appendQuad(Primitive& prim, const Quad& q, glm::vec3 n) {
    uint32_t base = uint32_t(prim.positions.size());
    for (const glm::vec3& p : q) {
        prim.positions.push_back(toVec3(p));
        prim.normals.push_back(toVec3(n));
    }
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) prim.indices.push_back(base + i);
}

// The Cornell box without its two blocks: walls, floor, ceiling, light and camera (cornell_box.cpp),
// one mesh whose primitives are white, red, green and the light.
Scene emptyCornellBox();

}  // namespace irad
