// The walk's per-triangle hit records (walk/walk_surfaces.h) against walkHitPoint, which derives
// the same point from the mesh at every hit: flat walls, smooth normals, textured albedo, and
// instances that scale, rotate, mirror and share a mesh.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <random>

#include "extreme_scenes.h"
#include "scene/ray_scene.h"
#include "scene/scene_geometry.h"
#include "walk/quasi_random_walk.h"
#include "walk/walk_surfaces.h"

using namespace irad;
using namespace irad::test;

namespace {

// A floor with a 2 x 2 texture and uvs repeated twice, in a closed white cube.
Scene texturedFloorInCube() {
    Scene s = closedCube(0.7f, 1.0f);
    TextureImage image;
    image.name = "checker";
    image.width = image.height = 2;
    image.rgba = {250, 40, 40, 255, 40, 250, 40, 255, 40, 40, 250, 255, 200, 200, 200, 255};
    s.images = {image};
    Material floor = diffuseMaterial(0.9f, 0.0f, "textured floor");
    floor.baseColorTexture.image = 0;
    floor.baseColorTexture.filter = Filter::Nearest;
    s.materials.push_back(floor);
    Primitive p;
    addQuad(p, {-0.9f, -0.9f, 0.9f}, {0.9f, -0.9f, 0.9f}, {0.9f, -0.9f, -0.9f}, {-0.9f, -0.9f, -0.9f});
    for (Vec2 uv : {Vec2{0, 0}, Vec2{2, 0}, Vec2{2, 2}, Vec2{0, 2}}) p.uvs.push_back(uv);
    p.material = int(s.materials.size()) - 1;
    s.meshes[0].primitives.push_back(p);
    // A wall textured only through metallic (the blue channel), which the albedo reads too.
    Material metal = diffuseMaterial(0.8f, 0.0f, "textured metallic wall");
    metal.metallicRoughnessTexture.image = 0;
    metal.metallicRoughnessTexture.filter = Filter::Nearest;
    s.materials.push_back(metal);
    Primitive w;
    addQuad(w, {-0.9f, -0.9f, -0.9f}, {0.9f, -0.9f, -0.9f}, {0.9f, 0.9f, -0.9f}, {-0.9f, 0.9f, -0.9f});
    for (Vec2 uv : {Vec2{0, 0}, Vec2{1, 0}, Vec2{1, 1}, Vec2{0, 1}}) w.uvs.push_back(uv);
    w.material = int(s.materials.size()) - 1;
    s.meshes[0].primitives.push_back(w);
    return s;
}

// A smooth sphere seen through a scaled, rotated, mirrored instance: its interpolated normals
// go through normalToWorld.
Scene mirroredSmoothSphere() {
    return transformed(furnaceSphere(0.8f, 1.0f, 16),
                       glm::rotate(glm::mat4(1), 0.4f, glm::normalize(glm::vec3(1, 0.5f, 0.2f))) *
                           glm::scale(glm::mat4(1), glm::vec3(-0.7f, 1.2f, 0.9f)));
}

// The Cornell box twice from one mesh: as is, and scaled, rotated and mirrored beside it.
Scene twoMirroredCornellBoxes() {
    Scene s = cornellBox();
    glm::mat4 m = glm::translate(glm::mat4(1), glm::vec3(2.5f, 0.2f, -0.3f)) *
                  glm::rotate(glm::mat4(1), 0.6f, glm::normalize(glm::vec3(0.3f, 1, 0.2f))) *
                  glm::scale(glm::mat4(1), glm::vec3(-0.8f, 1.3f, 0.9f));
    Instance copy = s.instances[0];
    copy.transform = toMat(m * fromMat(copy.transform));
    copy.name = "mirrored copy";
    s.instances.push_back(copy);
    return s;
}

struct Counts {
    int hits = 0, smooth = 0, textured = 0, metallic = 0;
};

// Rays from random points in the bounds in random directions; every hit's record point against
// walkHitPoint. Float rounding differs (the inset is applied to the edges instead of the
// barycentrics; flat corner normals within 1e-6 are taken for the face normal), hence the
// tolerances: 1e-5 of the scene radius in position, 1e-5 in the unit normals and in the
// texture coordinates, which the records keep where the albedo is textured.
Counts compareHits(const Scene& scene) {
    SceneGeometry geometry(scene);
    auto rays = RayScene::build(geometry);
    EXPECT_TRUE(rays.ok()) << rays.message();
    WalkSurfaces surfaces(geometry);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    const float tolerance = 1e-5f * geometry.radius();
    Counts counts;
    for (int k = 0; k < 4000; ++k) {
        glm::vec3 origin = geometry.boundsMin() + (geometry.boundsMax() - geometry.boundsMin()) *
                                                      glm::vec3(u01(rng), u01(rng), u01(rng));
        glm::vec3 direction = glm::normalize(glm::vec3(u01(rng), u01(rng), u01(rng)) - 0.5f);
        RayHit hit = (*rays)->intersect(origin, direction);
        if (!hit.hit) continue;
        ++counts.hits;
        const SurfacePoint expected = walkHitPoint(geometry, hit, direction);
        const SurfacePoint got = surfaces.hitPoint(hit, direction);
        EXPECT_EQ(got.material, expected.material);
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(got.position[c], expected.position[c], tolerance) << "ray " << k;
            EXPECT_NEAR(got.geometricNormal[c], expected.geometricNormal[c], 1e-5f) << "ray " << k;
            EXPECT_NEAR(got.shadingNormal[c], expected.shadingNormal[c], 1e-5f) << "ray " << k;
        }
        const Material& material = geometry.materials()[size_t(expected.material)];
        const bool textured = material.baseColorTexture.present() || material.metallicRoughnessTexture.present();
        if (textured) {
            EXPECT_NEAR(got.uv.x, expected.uv.x, 1e-5f) << "ray " << k;
            EXPECT_NEAR(got.uv.y, expected.uv.y, 1e-5f) << "ray " << k;
        }
        const glm::vec3 rho = geometry.albedo(expected.material, expected.uv), gotRho = surfaces.albedo(got);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(gotRho[c], rho[c], 1e-6f) << "ray " << k;
        counts.smooth += glm::length(expected.shadingNormal - expected.geometricNormal) > 1e-3f;
        counts.textured += material.baseColorTexture.present();
        counts.metallic += material.metallicRoughnessTexture.present();
    }
    return counts;
}

TEST(WalkSurfaces, FlatCornellBoxAnswersAsWalkHitPoint) {
    Counts c = compareHits(cornellBox());
    EXPECT_GT(c.hits, 3000);
}

TEST(WalkSurfaces, SmoothSphereAnswersAsWalkHitPoint) {
    Counts c = compareHits(furnaceSphere(0.8f, 1.0f, 16));
    EXPECT_GT(c.hits, 2000);  // rays from the bounds' corners miss the sphere
    EXPECT_GT(c.smooth, c.hits / 2);  // the interpolated normals are exercised
}

TEST(WalkSurfaces, TexturedFloorAnswersAsWalkHitPoint) {
    Counts c = compareHits(texturedFloorInCube());
    EXPECT_GT(c.textured, 200);
    EXPECT_GT(c.metallic, 200);
}

TEST(WalkSurfaces, SmoothMirroredInstanceAnswersAsWalkHitPoint) {
    Counts c = compareHits(mirroredSmoothSphere());
    EXPECT_GT(c.hits, 1000);
    EXPECT_GT(c.smooth, c.hits / 2);
}

TEST(WalkSurfaces, ScaledRotatedMirroredInstancesAnswerAsWalkHitPoint) {
    Counts c = compareHits(twoMirroredCornellBoxes());
    EXPECT_GT(c.hits, 1000);
}

// Records cost about what a hit saves: built when a walk thread traces at least as many rays
// as the scene has triangles.
TEST(WalkSurfaces, PayWhenRaysPerThreadReachTheTriangles) {
    Scene scene = cornellBox();
    SceneGeometry geometry(scene);
    EXPECT_TRUE(WalkSurfaces::pay(geometry, geometry.triangleCount()));
    EXPECT_FALSE(WalkSurfaces::pay(geometry, geometry.triangleCount() - 1));
}

}  // namespace
