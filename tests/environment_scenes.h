// Scenes and maps for the environment-lighting tests: a convex sphere seen from outside, the
// Cornell box with its ceiling and light taken away, a uniform sky and a sky with a sun.
#pragma once

#include <cmath>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "irad/environment.h"
#include "irad/scene.h"

namespace irad::test {

inline Mat4 toMat4(const glm::mat4& m) {
    Mat4 out;
    std::copy(glm::value_ptr(m), glm::value_ptr(m) + 16, out.m.begin());
    return out;
}

inline EnvironmentMap uniformSky(float radiance, uint32_t width = 16, uint32_t height = 8) {
    EnvironmentMap m;
    m.width = width;
    m.height = height;
    m.rgb.assign(size_t(width) * height * 3, radiance);
    m.source = "uniform sky";
    return m;
}

// A dim sky, brighter above the horizon, with a sun of ~1000x the sky's radiance covering
// 4 x 3 texels of a 128 x 64 map at u ~ 0.6, v ~ 0.25 (up and to the +X side of -Z): most of
// the power comes from the sun, so importance sampling decides the error.
inline EnvironmentMap peakedSky() {
    EnvironmentMap m;
    m.width = 128;
    m.height = 64;
    m.source = "peaked sky";
    for (uint32_t y = 0; y < m.height; ++y)
        for (uint32_t x = 0; x < m.width; ++x) {
            glm::vec3 c = y < m.height / 2 ? glm::vec3(0.2f, 0.3f, 0.5f) : glm::vec3(0.05f);
            if (x >= 75 && x < 79 && y >= 15 && y < 18) c = glm::vec3(400.0f, 360.0f, 300.0f);
            m.rgb.insert(m.rgb.end(), {c.x, c.y, c.z});
        }
    return m;
}

// A sky that changes smoothly everywhere, the u = 0 seam included.
inline EnvironmentMap smoothSky() {
    EnvironmentMap m;
    m.width = 64;
    m.height = 32;
    m.source = "smooth sky";
    for (uint32_t y = 0; y < m.height; ++y)
        for (uint32_t x = 0; x < m.width; ++x) {
            const float u = (x + 0.5f) / m.width, v = (y + 0.5f) / m.height;
            m.rgb.insert(m.rgb.end(), {1.0f + 0.5f * std::sin(6.2831853f * u), 1.0f + std::cos(3.1415927f * v), 0.5f});
        }
    return m;
}

// The map turned by 90 degrees about +Y (a world rotation R): L'(d) = L(R^-1 d). Turning by
// +90 degrees moves every direction's u down by 1/4 (docs/conventions.md's mapping), so texel
// column i of the turned map is column i + width / 4 of the original.
inline EnvironmentMap turnedQuarterAboutY(const EnvironmentMap& m) {
    EnvironmentMap out = m;
    for (uint32_t y = 0; y < m.height; ++y)
        for (uint32_t x = 0; x < m.width; ++x)
            for (int c = 0; c < 3; ++c)
                out.rgb[(size_t(y) * m.width + x) * 3 + c] =
                    m.rgb[(size_t(y) * m.width + (x + m.width / 4) % m.width) * 3 + c];
    return out;
}

// The closed sphere of radius 1 (faces inward, both faces reflect) without emission, seen from
// outside: camera 3 units out along +Z with a 45 degree field of view, so the sky shows around it.
inline Scene sphereSeenFromOutside(float albedo) {
    Scene scene = furnaceSphere(albedo, 0.0f, 32);
    scene.source = "sphere under the sky";
    scene.cameras[0].cameraToWorld = toMat4(glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 3)));
    scene.cameras[0].yfov = 0.78539816f;
    return scene;
}

// The Cornell box without its light and its ceiling: what lights it comes in from the sky
// through the open top and the open front.
inline Scene openTopCornellBox() {
    Scene scene = cornellBox();
    scene.source = "open-top Cornell box";
    Mesh& mesh = scene.meshes[0];
    mesh.primitives.pop_back();  // the light
    Primitive& white = mesh.primitives[0];
    std::vector<uint32_t> kept;
    for (size_t t = 0; t + 2 < white.indices.size(); t += 3) {
        bool ceiling = true;
        for (int k = 0; k < 3; ++k) ceiling = ceiling && std::abs(white.positions[white.indices[t + k]].y - 0.5488f) < 1e-6f;
        if (!ceiling) kept.insert(kept.end(), white.indices.begin() + long(t), white.indices.begin() + long(t) + 3);
    }
    white.indices = kept;
    return scene;
}

// The scene turned by `radians` about +Y: instances and cameras, so that it looks the same.
inline Scene turnedAboutY(Scene scene, float radians) {
    const glm::mat4 r = glm::rotate(glm::mat4(1.0f), radians, glm::vec3(0, 1, 0));
    for (Instance& i : scene.instances) i.transform = toMat4(r * glm::make_mat4(i.transform.m.data()));
    for (Camera& c : scene.cameras) c.cameraToWorld = toMat4(r * glm::make_mat4(c.cameraToWorld.m.data()));
    return scene;
}

}  // namespace irad::test
