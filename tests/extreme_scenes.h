// Small scenes built in code for the extremes tests: closed boxes, floors under
// directional lights, scaled and mirrored copies of a scene. Each is a few triangles, so that
// shadow maps (bound by lavapipe's geometry stage) stay cheap.
#pragma once

#include <array>
#include <cmath>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "irad/scene.h"

namespace irad::test {

inline Vec3 toVec(glm::vec3 v) { return {v.x, v.y, v.z}; }

inline Mat4 toMat(const glm::mat4& m) {
    Mat4 out;
    std::copy(glm::value_ptr(m), glm::value_ptr(m) + 16, out.m.begin());
    return out;
}

inline glm::mat4 fromMat(const Mat4& m) { return glm::make_mat4(m.m.data()); }

inline Material diffuseMaterial(float albedo, float emission = 0.0f, const char* name = "diffuse") {
    Material m;
    m.name = name;
    m.baseColor = {albedo, albedo, albedo};
    m.metallic = 0.0f;
    m.emissive = {emission, emission, emission};
    return m;
}

// Appends the quad a, b, c, d (counter-clockwise seen from its front) as two triangles with
// the face normal.
inline void addQuad(Primitive& p, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
    glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    uint32_t base = uint32_t(p.positions.size());
    for (glm::vec3 v : {a, b, c, d}) {
        p.positions.push_back(toVec(v));
        p.normals.push_back(toVec(n));
    }
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) p.indices.push_back(base + i);
}

// The inside of the cube [-1, 1]^3, faces pointing inward, each face split into k x k quads
// (k = 1: 12 triangles). Camera at the centre looking down -Z.
inline Primitive inwardCube(int k = 1) {
    Primitive p;
    // For each axis and sign: the face at axis = sign, seen from inside.
    for (int axis = 0; axis < 3; ++axis)
        for (int sign : {-1, 1}) {
            glm::vec3 n(0);
            n[axis] = float(-sign);  // inward
            glm::vec3 u(0), v(0);
            u[(axis + 1) % 3] = 1;
            v[(axis + 2) % 3] = 1;
            if (glm::dot(glm::cross(u, v), n) < 0) std::swap(u, v);
            glm::vec3 origin(0);
            origin[axis] = float(sign);
            for (int i = 0; i < k; ++i)
                for (int j = 0; j < k; ++j) {
                    float u0 = -1 + 2.0f * i / k, u1 = -1 + 2.0f * (i + 1) / k;
                    float v0 = -1 + 2.0f * j / k, v1 = -1 + 2.0f * (j + 1) / k;
                    addQuad(p, origin + u0 * u + v0 * v, origin + u1 * u + v0 * v, origin + u1 * u + v1 * v,
                            origin + u0 * u + v1 * v);
                }
        }
    return p;
}

inline Camera centreCamera() {
    Camera c;
    c.name = "centre";
    c.yfov = 1.2f;
    return c;
}

// A closed cube of uniform albedo and emission: radiance Le / (1 - rho) everywhere (a
// furnace whose corners put VPLs next to receivers).
inline Scene closedCube(float albedo, float emission, int k = 1) {
    Scene s;
    s.source = "closed cube";
    s.materials.push_back(diffuseMaterial(albedo, emission, "walls"));
    Mesh mesh;
    mesh.name = "cube";
    mesh.primitives.push_back(inwardCube(k));
    mesh.primitives[0].material = 0;
    s.meshes.push_back(mesh);
    s.instances.push_back({0, Mat4{}, "cube"});
    s.cameras.push_back(centreCamera());
    return s;
}

// A 2 x 2 floor quad in the plane y = 0 (facing +y), albedo rho, seen from above by a camera
// whose view it fills, lit by `lights` directional lights of irradiance E / lights each from
// the direction that makes angle theta with the normal: L = rho / pi * E * cos(theta) on every
// pixel, independent of position (no distance, no cosine at the light).
inline Scene directionalFloor(int lights, float rho, float totalIrradiance, float theta) {
    Scene s;
    s.source = "floor under directional lights";
    s.materials.push_back(diffuseMaterial(rho, 0.0f, "floor"));
    Mesh mesh;
    mesh.name = "floor";
    Primitive p;
    addQuad(p, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}, {-1, 0, -1});
    p.material = 0;
    mesh.primitives.push_back(p);
    s.meshes.push_back(mesh);
    s.instances.push_back({0, Mat4{}, "floor"});
    for (int i = 0; i < lights; ++i) {
        Light l;
        l.type = LightType::Directional;
        l.intensity = totalIrradiance / float(lights);
        l.direction = {std::sin(theta), -std::cos(theta), 0.0f};
        s.lights.push_back(l);
    }
    // Looking straight down from y = 1 with a 45 degree field: the floor's centre square.
    Camera c;
    c.name = "above";
    c.yfov = 0.785398f;
    c.cameraToWorld = toMat(glm::translate(glm::mat4(1), glm::vec3(0, 1, 0)) *
                            glm::rotate(glm::mat4(1), -1.5707963f, glm::vec3(1, 0, 0)));
    s.cameras.push_back(c);
    return s;
}

// The scene with every instance, camera and punctual light moved by `transform` (applied in
// world space); radiance unchanged.
inline Scene transformed(Scene s, const glm::mat4& transform) {
    for (Instance& i : s.instances) i.transform = toMat(transform * fromMat(i.transform));
    for (Camera& c : s.cameras) c.cameraToWorld = toMat(transform * fromMat(c.cameraToWorld));
    for (Light& l : s.lights) {
        l.position = toVec(glm::vec3(transform * glm::vec4(l.position.x, l.position.y, l.position.z, 1)));
        glm::vec3 d = glm::mat3(transform) * glm::vec3(l.direction.x, l.direction.y, l.direction.z);
        l.direction = toVec(glm::normalize(d));
    }
    return s;
}

inline Scene scaled(Scene s, float factor) { return transformed(std::move(s), glm::scale(glm::mat4(1), glm::vec3(factor))); }

}  // namespace irad::test
