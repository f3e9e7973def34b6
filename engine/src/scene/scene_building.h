// Small pieces the built-in scenes (cornell_box.cpp, door_scene.cpp, sealed_rooms.cpp, ...) are
// assembled from.
#pragma once

#include <array>
#include <cstdint>
#include <utility>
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

// Appends the axis-aligned rectangle on the plane `axis` = `at`, spanning [lo, hi] in the two
// other axes (in x, y, z order), wound counter-clockwise as seen from the side `facing` points to.
inline void addRect(Primitive& prim, int axis, float at, glm::vec2 lo, glm::vec2 hi, float facing) {
    int a = (axis + 1) % 3, b = (axis + 2) % 3;
    if (a > b) std::swap(a, b);
    auto corner = [&](float u, float v) {
        glm::vec3 p(0);
        p[axis] = at;
        p[a] = u;
        p[b] = v;
        return p;
    };
    Quad q{corner(lo.x, lo.y), corner(hi.x, lo.y), corner(hi.x, hi.y), corner(lo.x, hi.y)};
    glm::vec3 n(0);
    n[axis] = facing;
    if (glm::dot(glm::cross(q[1] - q[0], q[2] - q[0]), n) < 0) std::swap(q[1], q[3]);
    appendQuad(prim, q, n);
}

// The Cornell box without its two blocks: walls, floor, ceiling, light and camera (cornell_box.cpp),
// one mesh whose primitives are white, red, green and the light.
Scene emptyCornellBox();

}  // namespace irad
