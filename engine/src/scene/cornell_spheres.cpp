// A scene of real size for the shadow maps' levels of detail (docs/large-scenes.md): the
// Cornell box with its blocks replaced by a 3 x 3 grid of finely tessellated white spheres on
// the floor, one mesh instanced nine times, as glTF stores a repeated object.
#include <algorithm>
#include <cmath>
#include <string>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "irad/scene.h"
#include "scene/scene_building.h"

namespace irad {
namespace {

// A closed unit sphere of `segments` around and segments / 2 rings, every vertex shared by the
// triangles around it (one vertex per pole, no seam): segments^2 - 2 segments triangles, wound
// counter-clockwise seen from outside.
Primitive outwardSphere(int segments) {
    Primitive prim;
    const int rings = segments / 2;
    auto vertex = [&](float theta, float phi) {
        Vec3 p{std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
        prim.positions.push_back(p);
        prim.normals.push_back(p);
    };
    vertex(0.0f, 0.0f);
    for (int r = 1; r < rings; ++r)
        for (int s = 0; s < segments; ++s)
            vertex(float(M_PI) * r / rings, 2.0f * float(M_PI) * s / segments);
    vertex(float(M_PI), 0.0f);
    const uint32_t south = uint32_t(prim.positions.size() - 1);
    auto index = [&](int r, int s) {
        if (r == 0) return 0u;
        if (r == rings) return south;
        return uint32_t(1 + (r - 1) * segments + s % segments);
    };
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            uint32_t a = index(r, s), b = index(r + 1, s), c = index(r + 1, s + 1), d = index(r, s + 1);
            if (r != rings - 1) prim.indices.insert(prim.indices.end(), {a, c, b});
            if (r != 0) prim.indices.insert(prim.indices.end(), {a, d, c});
        }
    return prim;
}

}  // namespace

Scene cornellSpheres(int segments) {
    Scene scene = emptyCornellBox();
    scene.source = "built-in Cornell box with 9 spheres of " + std::to_string(segments * segments - 2 * segments) +
                   " triangles";
    Mesh sphere;
    sphere.name = "sphere";
    sphere.primitives.push_back(outwardSphere(segments));
    sphere.primitives[0].material = 0;  // the box's white
    scene.meshes.push_back(sphere);
    // Radius 70 mm, resting on the floor, 155 mm apart: 15 mm gaps, so that many VPLs lie close
    // to another sphere, where its shadow needs its detail.
    const float radius = 0.07f, spacing = 0.155f;
    const glm::vec3 centre(0.278f, radius, 0.2796f);
    for (int i = -1; i <= 1; ++i)
        for (int k = -1; k <= 1; ++k) {
            glm::mat4 m = glm::translate(glm::mat4(1.0f), centre + glm::vec3(i * spacing, 0.0f, k * spacing)) *
                          glm::scale(glm::mat4(1.0f), glm::vec3(radius));
            Instance inst{1, Mat4{}, "sphere"};
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) inst.transform.m[4 * c + r] = m[c][r];
            scene.instances.push_back(inst);
        }
    return scene;
}

int cornellSpheresSegments(uint64_t triangles) {
    // 9 (s^2 - 2 s) = triangles, s even.
    const double s = 1.0 + std::sqrt(1.0 + double(triangles) / 9.0);
    return std::max(4, 2 * int(std::lround(s / 2.0)));
}

}  // namespace irad
