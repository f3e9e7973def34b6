// Orthographic cameras (glTF's xmag, ymag): read from files, refused with the camera named when
// irad cannot use them, the reference's camera rays and the rasteriser's projection agreeing
// pixel for pixel, and a render of the Cornell box through one against the path tracer.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/glm.hpp>

#include "irad/compare.h"
#include "irad/reference.h"
#include "irad/scene.h"
#include "malformed_gltf.h"
#include "scene/camera_rays.h"
#include "scene/camera_setup.h"
#include "render_helpers.h"
#include "scene/scene_geometry.h"
#include "test_support.h"

namespace irad {
namespace {

TEST(OrthographicCamera, IsReadFromGltf) {
    auto scene = loadGltf(test::dataPath("gltf/valid/orthographic_camera.gltf"));
    ASSERT_TRUE(scene.ok()) << scene.message();
    ASSERT_EQ(scene->cameras.size(), 1u);
    const Camera& c = scene->cameras[0];
    EXPECT_EQ(c.name, "side view");
    EXPECT_EQ(c.projection, Projection::Orthographic);
    EXPECT_FLOAT_EQ(c.xmag, 1.1f);
    EXPECT_FLOAT_EQ(c.ymag, 1.1f);
    EXPECT_FLOAT_EQ(c.cameraToWorld.m[13], 2.4f);
    EXPECT_FLOAT_EQ(c.cameraToWorld.m[14], 2.0f);
}

TEST(OrthographicCamera, OneIrradCannotUseIsAnErrorNamingIt) {
    test::expectMalformed({"orthographic_zero_ymag.gltf", test::FailsIn::Load,
                           "camera 0 ('plan') is orthographic with xmag 1, ymag 0"});
    test::expectMalformed({"orthographic_negative_xmag.gltf", test::FailsIn::Load,
                           "camera 0 ('plan') is orthographic with xmag -1, ymag 1"});
    // The same for a scene built in code.
    Scene scene = cornellBox();
    scene.cameras[0].projection = Projection::Orthographic;
    scene.cameras[0].ymag = 0;
    Status s = validateScene(scene);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("camera 0 ('cornell camera') is orthographic with ymag 0"), std::string::npos)
        << s.message();
}

// The Cornell box seen straight in through its open side, 0.6 m of it from top to bottom.
Scene orthographicCornellBox() {
    Scene scene = cornellBox();
    scene.cameras[0].projection = Projection::Orthographic;
    scene.cameras[0].ymag = 0.3f;
    scene.cameras[0].xmag = 0.3f;
    return scene;
}

// Projects with the rasteriser's matrix: pixel coordinates (0, 0 at the top-left corner) and depth.
glm::vec3 rasterPosition(const glm::mat4& clipFromWorld, glm::vec3 world, uint32_t width, uint32_t height) {
    glm::vec4 clip = clipFromWorld * glm::vec4(world, 1.0f);
    glm::vec3 ndc = glm::vec3(clip) / clip.w;
    return {(ndc.x + 1) * 0.5f * float(width), (ndc.y + 1) * 0.5f * float(height), ndc.z};
}

// Every point along a reference camera ray lands, under the rasteriser's projection, on the
// pixel position the ray was made for, with depths inside [0, 1] over the scene and falling
// with distance (reversed Z): the reference and the renderer see the same thing in each pixel.
TEST(OrthographicCamera, ReferenceRaysAndRasterProjectionAgree) {
    const Scene scene = orthographicCornellBox();
    SceneGeometry geometry(scene);
    auto camera = cameraFor(geometry, 0);
    ASSERT_TRUE(camera.ok()) << camera.message();
    ASSERT_TRUE(camera->orthographic);
    const uint32_t width = 40, height = 30;
    const glm::mat4 clip = jitteredClipFromWorld(*camera, width, height, glm::vec2(0));
    CameraRays rays(*camera, width, height);
    const glm::vec3 viewDirection = glm::normalize(glm::vec3(0, 0, 1));  // the CPG camera looks down +Z
    const float r = geometry.radius();
    for (double x : {0.0, 7.25, 20.0, 39.5, 40.0})
        for (double y : {0.0, 3.5, 15.0, 30.0}) {
            const CameraRay ray = rays.through(x, y);
            EXPECT_NEAR(glm::dot(ray.direction, viewDirection), 1.0, 1e-6) << "rays are parallel";
            float lastDepth = 2;
            for (float t : {0.1f * r, 1.0f * r, 2.0f * r, 3.0f * r}) {
                const glm::vec3 p = rasterPosition(clip, ray.origin + t * ray.direction, width, height);
                EXPECT_NEAR(p.x, x, 1e-3) << "x " << x << " y " << y << " t " << t;
                EXPECT_NEAR(p.y, y, 1e-3) << "x " << x << " y " << y << " t " << t;
                EXPECT_GT(p.z, 0.0f);
                EXPECT_LT(p.z, 1.0f);
                EXPECT_LT(p.z, lastDepth);
                lastDepth = p.z;
            }
        }
    // The view is 2 ymag high and, with square pixels, 2 ymag * width / height wide.
    const glm::vec3 left = rays.through(0, 15).origin, right = rays.through(40, 15).origin;
    const glm::vec3 top = rays.through(20, 0).origin, bottom = rays.through(20, 30).origin;
    EXPECT_NEAR(glm::length(top - bottom), 0.6, 1e-5);
    EXPECT_NEAR(glm::length(right - left), 0.6 * 40.0 / 30.0, 1e-5);
    EXPECT_GT(top.y, bottom.y) << "row 0 is the top of the view";
}

// irad's render against the path tracer through the orthographic camera, held to the same
// standard as the perspective camera's render of the same box at the same settings: the
// estimator is the same, only the camera differs, so the errors must be alike. (Looking
// straight in, the orthographic camera sees the floor, ceiling and side walls edge on: its
// image is mostly the back wall and the blocks' fronts.) Unclamped, the estimator is unbiased,
// so the lit mean ratios are bounded on their own. Measured on lavapipe: relRMSE_lit 0.14
// (perspective 0.17), lit mean ratios 0.995 / 1.009 / 1.012 (perspective 0.998 / 1.012 /
// 1.019).
TEST(OrthographicCamera, CornellBoxRenderMatchesTheReference) {
    RenderSettings s;
    s.width = s.height = 48;
    s.paths = 2048;
    s.shadowResolution = 64;
    s.clamp = 0;
    ReferenceSettings rs;
    rs.width = rs.height = 48;
    rs.samplesPerPixel = 256;
    auto errorOf = [&](const Scene& scene, RenderStats* stats) {
        Image image = test::renderOrFail(scene, s, stats);
        auto reference = renderReference(scene, rs);
        EXPECT_TRUE(reference.ok()) << reference.message();
        auto m = compareImages(image, *reference);
        EXPECT_TRUE(m.ok()) << m.message();
        return *m;
    };
    RenderStats stats;
    const ErrorMetrics ortho = errorOf(orthographicCornellBox(), &stats);
    const ErrorMetrics perspective = errorOf(cornellBox(), nullptr);
    bool logged = false;
    for (const std::string& line : stats.log.lines) logged |= line.find("orthographic, ymag 0.3") != std::string::npos;
    EXPECT_TRUE(logged) << "the log does not say the camera is orthographic";
    std::printf("orthographic: relRMSE_lit %.4f, lit mean ratio %.4f %.4f %.4f; perspective: relRMSE_lit %.4f, "
                "lit mean ratio %.4f %.4f %.4f\n",
                ortho.relRmseLit, ortho.meanRatioLit[0], ortho.meanRatioLit[1], ortho.meanRatioLit[2],
                perspective.relRmseLit, perspective.meanRatioLit[0], perspective.meanRatioLit[1],
                perspective.meanRatioLit[2]);
    EXPECT_GT(ortho.litFraction, 0.9) << "the box fills the view";
    EXPECT_LT(ortho.relRmseLit, 1.5 * perspective.relRmseLit + 0.02);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(ortho.meanRatioLit[c], 1.0, 0.03) << "channel " << c;
    }
}

// The mean of each d x d block of pixels.
Image boxDown(const Image& image, uint32_t d) {
    Image out(image.width / d, image.height / d);
    for (uint32_t y = 0; y < out.height; ++y)
        for (uint32_t x = 0; x < out.width; ++x)
            for (uint32_t j = 0; j < d; ++j)
                for (uint32_t i = 0; i < d; ++i)
                    for (int c = 0; c < 4; ++c) out.pixel(x, y)[c] += image.pixel(x * d + i, y * d + j)[c] / float(d * d);
    return out;
}

// A rough metal floor under a point light, seen by an orthographic camera 45 degrees down: the
// highlight sits where the mirror direction of the light meets the camera's one direction of
// view, so it shows whether the shaders take the viewer to be at infinity along the camera's
// +Z. (Metal has no diffuse albedo: the light is the only VPL, and the image is the direct
// glossy reflection, which the path tracer resolves with few samples.) Measured on lavapipe:
// relRMSE_lit 0.17 (0.11 over 4 x 4 blocks; the same at 1024 spp, so it is the renderer's 16
// sub-pixel samples of a sharp highlight, not the reference's noise; the perspective camera
// at these settings gives 0.27), lit mean ratio 0.995. With the viewer taken at the camera's
// position instead, the highlight moves: relRMSE_lit 2.6, lit mean ratio 0.42.
TEST(OrthographicCamera, GlossyHighlightMatchesTheReference) {
    Scene scene;
    scene.source = "orthographic glossy floor";
    Primitive floor;
    floor.positions = {{-2, 0, 2}, {2, 0, 2}, {2, 0, -2}, {-2, 0, -2}};
    floor.normals.assign(4, Vec3{0, 1, 0});
    floor.indices = {0, 1, 2, 0, 2, 3};
    floor.material = 0;
    scene.meshes.push_back({{floor}, "floor"});
    scene.instances.push_back({});
    Material metal;
    metal.baseColor = {0.9f, 0.9f, 0.9f};
    metal.metallic = 1.0f;
    metal.roughness = 0.3f;
    scene.materials.push_back(metal);
    Light light;
    light.position = {0.2f, 1.0f, -0.5f};
    light.intensity = 2.0f;
    scene.lights.push_back(light);
    Camera camera;  // at (0, 2, 2), looking 45 degrees down at the origin
    const float c = 0.70710678f;
    camera.cameraToWorld.m = {1, 0, 0, 0, 0, c, -c, 0, 0, c, c, 0, 0, 2, 2, 1};
    camera.projection = Projection::Orthographic;
    camera.ymag = camera.xmag = 1.2f;
    scene.cameras.push_back(camera);

    RenderSettings s;
    s.width = s.height = 40;
    s.paths = 16;
    s.shadowResolution = 64;
    s.clamp = 0;
    Image image = test::renderOrFail(scene, s);
    ReferenceSettings rs;
    rs.width = rs.height = 40;
    rs.samplesPerPixel = 256;
    auto reference = renderReference(scene, rs);
    ASSERT_TRUE(reference.ok()) << reference.message();
    auto m = compareImages(image, *reference);
    ASSERT_TRUE(m.ok()) << m.message();
    auto b = compareImages(boxDown(image, 4), boxDown(*reference, 4));
    ASSERT_TRUE(b.ok()) << b.message();
    std::printf("orthographic glossy floor: relRMSE_lit %.4f, over 4 x 4 blocks %.4f, lit mean ratio %.4f\n",
                m->relRmseLit, b->relRmseLit, m->meanRatioLit[0]);
    EXPECT_LT(m->relRmseLit, 0.3);
    EXPECT_LT(b->relRmseLit, 0.2);
    EXPECT_NEAR(m->meanRatioLit[0], 1.0, 0.03);
}

}  // namespace
}  // namespace irad
