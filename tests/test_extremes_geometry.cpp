// Geometry at the extremes: scene scale, singular VPL-receiver configurations,
// degenerate meshes (zero-area triangles, duplicate vertices, non-finite data, missing and
// non-unit normals, huge index counts) and mirrored instance transforms.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "extreme_scenes.h"
#include "irad/compare.h"
#include "irad/scene.h"
#include "render_helpers.h"

using namespace irad;
using namespace irad::test;

namespace {

// Unclamped unless a test says otherwise: the extremes must hold for the unbiased estimator,
// whose 1 / d^2 singularity the default clamp would hide.
RenderSettings small(uint32_t size, uint32_t paths, uint32_t shadowRes = 64) {
    RenderSettings s;
    s.clamp = 0;
    s.width = s.height = size;
    s.paths = paths;
    s.shadowResolution = shadowRes;
    return s;
}

double relRmse(const Image& image, const Image& reference) {
    auto m = compareImages(image, reference);
    EXPECT_TRUE(m.ok()) << m.message();
    return m.ok() ? m->relRmse : INFINITY;
}

// Box filter by an integer factor: sub-pixel jitter differences at edges average out.
Image downsample(const Image& a, uint32_t f) {
    Image out(a.width / f, a.height / f);
    for (uint32_t y = 0; y < out.height * f; ++y)
        for (uint32_t x = 0; x < out.width * f; ++x)
            for (int c = 0; c < 4; ++c) out.pixel(x / f, y / f)[c] += a.pixel(x, y)[c] / float(f * f);
    return out;
}

Image flippedHorizontally(const Image& a) {
    Image out(a.width, a.height);
    for (uint32_t y = 0; y < a.height; ++y)
        for (uint32_t x = 0; x < a.width; ++x)
            for (int c = 0; c < 4; ++c) out.pixel(x, y)[c] = a.pixel(a.width - 1 - x, y)[c];
    return out;
}

Status renderStatus(const Scene& scene, const RenderSettings& settings) {
    auto image = sharedRenderer().render(scene, settings);
    return image.ok() ? Status{} : image.status();
}

// ---------------------------------------------------------------------------------------------
// Scene scale. Every length irad derives (shadow near/far planes and bias, camera near plane,
// ray offsets, the clamp) is relative to the scene radius, and radiance does not depend on
// units, so scaling the instance and the camera by s renders the same image: the walk makes
// the same choices from the same points, and what differs is float rounding of positions
// (measured relRMSE <= 1.2e-6 for every factor). The bound is 1 %; 1e-3 here still
// leaves three orders of magnitude for rounding, and would catch any absolute epsilon.

class ScaledCornellBox : public ::testing::TestWithParam<float> {};

TEST_P(ScaledCornellBox, RendersTheSameImage) {
    for (float clamp : {0.0f, 0.5f}) {
        RenderSettings s = small(32, 64);
        s.clamp = clamp;
        Image base = renderOrFail(cornellBox(), s);
        Image image = renderOrFail(scaled(cornellBox(), GetParam()), s);
        ASSERT_FALSE(image.rgba.empty());
        EXPECT_LE(relRmse(image, base), 1e-3) << "scale " << GetParam() << ", clamp " << clamp;
    }
}

std::string scaleName(const ::testing::TestParamInfo<float>& info) {
    if (info.param < 1e-3f) return "Scale1em4";
    if (info.param < 1.0f) return "Scale1em2";
    if (info.param < 1e3f) return "Scale1e2";
    return "Scale1e4";
}

INSTANTIATE_TEST_SUITE_P(Factors, ScaledCornellBox, ::testing::Values(1e-4f, 1e-2f, 1e2f, 1e4f), scaleName);

// The clamp binds (G <= 1 / (clamp R)^2 removes energy near corners, never adds any) and is
// scale-free (covered above with clamp 0.5).
TEST(Clamp, OnlyRemovesEnergyAndBinds) {
    RenderSettings s = small(32, 64);
    Image unclamped = renderOrFail(cornellBox(), s);
    s.clamp = 0.5f;
    Image clamped = renderOrFail(cornellBox(), s);
    ASSERT_EQ(clamped.rgba.size(), unclamped.rgba.size());
    double removed = 0;
    for (size_t i = 0; i < clamped.rgba.size(); ++i) {
        if (i % 4 == 3) continue;
        EXPECT_LE(clamped.rgba[i], unclamped.rgba[i] * (1 + 1e-5f) + 1e-7f) << "pixel " << i / 4;
        removed += unclamped.rgba[i] - clamped.rgba[i];
    }
    EXPECT_GT(removed, 0.0) << "clamp 0.5 should bind near the box's edges";
}

// ---------------------------------------------------------------------------------------------
// Singularities, all with --clamp 0: the renderer fails a render whose resolve finds any
// non-finite pixel, so a successful render is the finiteness check.

// A camera looking into a corner of a closed cube: VPLs land on the edges and in the corner,
// receivers sit at distance -> 0 from them on the neighbouring walls.
TEST(Singularity, VplsInACornerStayFinite) {
    Scene scene = closedCube(0.9f, 1.0f);
    glm::mat4 look = glm::inverse(glm::lookAt(glm::vec3(0), glm::vec3(-1, -1, -1), glm::vec3(0, 1, 0)));
    scene.cameras[0].cameraToWorld = toMat(look);
    RenderSettings s = small(32, 256, 32);
    Image image = renderOrFail(scene, s);
    ASSERT_TRUE(allFinite(image));
    for (float v : image.rgba) ASSERT_GE(v, 0.0f);
}

// A point light exactly on a wall, in a corner and a hair off it: cos / d^2 with d -> 0.
TEST(Singularity, PointLightOnTheSurfaceStaysFinite) {
    for (glm::vec3 at : {glm::vec3(-1, -1, -1), glm::vec3(-1, 0, 0), glm::vec3(-1 + 1e-7f, -1 + 1e-7f, -0.5f),
                         glm::vec3(0, -1 + 1e-6f, 0)}) {
        Scene scene = closedCube(0.5f, 0.0f);
        Light light;
        light.intensity = 1.0f;
        light.position = toVec(at);
        scene.lights.push_back(light);
        glm::mat4 look = glm::inverse(glm::lookAt(glm::vec3(0), at, glm::abs(at.y) > 0.9f ? glm::vec3(0, 0, 1)
                                                                                       : glm::vec3(0, 1, 0)));
        scene.cameras[0].cameraToWorld = toMat(look);
        Image image = renderOrFail(scene, small(16, 64, 32));
        ASSERT_TRUE(allFinite(image)) << at.x << " " << at.y << " " << at.z;
    }
}

// An emitter standing on the floor at a right angle: level-0 VPLs at the junction light floor
// receivers at distance -> 0 with both cosines ~ 1/sqrt(2) (the worst case of the kernel).
TEST(Singularity, EmitterTouchingAReceiverStaysFinite) {
    Scene scene;
    scene.source = "lamp on a floor";
    scene.materials = {diffuseMaterial(0.8f), diffuseMaterial(0.5f, 5.0f, "lamp")};
    Mesh mesh;
    Primitive floor, lamp;
    addQuad(floor, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}, {-1, 0, -1});
    floor.material = 0;
    addQuad(lamp, {-0.5f, 0, 0}, {0.5f, 0, 0}, {0.5f, 0.5f, 0}, {-0.5f, 0.5f, 0});  // faces +z
    lamp.material = 1;
    mesh.primitives = {floor, lamp};
    scene.meshes.push_back(mesh);
    scene.instances.push_back({0, Mat4{}, "lamp"});
    Camera camera;
    camera.cameraToWorld = toMat(glm::inverse(glm::lookAt(glm::vec3(0, 0.4f, 0.6f), glm::vec3(0, 0, 0), glm::vec3(0, 1, 0))));
    scene.cameras.push_back(camera);
    RenderSettings s = small(32, 1024, 32);
    Image image = renderOrFail(scene, s);
    ASSERT_TRUE(allFinite(image));
    EXPECT_GT(meanRadiance(image), 0.0);
}

// Grazing: a directional light 1e-4 rad above the horizon, and a camera skimming the floor.
TEST(Singularity, GrazingLightAndViewStayFinite) {
    Scene scene = directionalFloor(1, 0.8f, 1.0f, 1.5707f);
    Image image = renderOrFail(scene, small(16, 1, 16));
    ASSERT_TRUE(allFinite(image));
    scene.cameras[0].cameraToWorld =
        toMat(glm::inverse(glm::lookAt(glm::vec3(0, 1e-4f, 1.0f), glm::vec3(0, 0, -1), glm::vec3(0, 1, 0))));
    Image skim = renderOrFail(scene, small(16, 1, 16));
    ASSERT_TRUE(allFinite(skim));
    // The light exactly in the floor's plane gives cos = 0: nothing, but no NaN.
    Scene parallel = directionalFloor(1, 0.8f, 1.0f, 1.57079637f);
    Image dark = renderOrFail(parallel, small(16, 1, 16));
    ASSERT_TRUE(allFinite(dark));
}

// ---------------------------------------------------------------------------------------------
// Degenerate geometry.

// The Cornell box with extra triangles that have no area (collinear, repeated vertex, a point)
// in its white and light primitives: they are never hit, never sampled (zero power), never
// rasterised, and rho-bar weighs them by their zero area; the image is the same up to float
// rounding. But they count as triangles, and the walk takes its hits from per-triangle records
// only while its rays per thread reach the triangle count (WalkSurfaces::pay): here the box
// walks with records and the padded box through walkHitPoint, which round the hit points
// differently, and a shadow test that is a near tie (a receiver at a concave edge, where the
// slack-free lookup decides by a texel) can go either way for one VPL in a pixel. Measured: one
// pixel of 1024 differs, by one VPL's share (1.3 % of it), which is relRMSE 3.3e-4; every other
// pixel agrees to 1e-6. So: at most 2 pixels apart by more than 1e-5 relative, relRMSE <= 1e-3,
// still far below any real effect of a degenerate triangle (a VPL on one, a NaN: 1e-2 and more
// over many pixels) and the estimator's own noise (~0.2).
TEST(DegenerateGeometry, ZeroAreaTrianglesChangeNothing) {
    RenderSettings s = small(32, 64);
    Image base = renderOrFail(cornellBox(), s);
    Scene scene = cornellBox();
    for (Primitive& p : scene.meshes[0].primitives) {
        uint32_t n = uint32_t(p.positions.size());
        Vec3 a = p.positions[0], b = p.positions[1];
        Vec3 mid{(a.x + b.x) / 2, (a.y + b.y) / 2, (a.z + b.z) / 2};
        p.positions.push_back(mid);
        p.normals.push_back(p.normals[0]);
        p.indices.insert(p.indices.end(), {0, 1, n, 0, 0, 1, 2, 2, 2});
    }
    ASSERT_TRUE(validateScene(scene).ok());
    Image image = renderOrFail(scene, s);
    EXPECT_LE(relRmse(image, base), 1e-3);
    int apart = 0;
    for (size_t i = 0; i < image.rgba.size(); ++i)
        apart += std::fabs(image.rgba[i] - base.rgba[i]) > 1e-5f * (std::fabs(base.rgba[i]) + 1e-3f);
    EXPECT_LE(apart, 2 * 4) << "channels of more than two pixels differ";
}

// Every vertex duplicated (no index shared between triangles) versus shared vertices.
TEST(DegenerateGeometry, DuplicateVerticesChangeNothing) {
    RenderSettings s = small(32, 64);
    Image base = renderOrFail(cornellBox(), s);
    Scene scene = cornellBox();
    for (Primitive& p : scene.meshes[0].primitives) {
        Primitive q;
        q.material = p.material;
        for (uint32_t i : p.indices) {
            q.indices.push_back(uint32_t(q.positions.size()));
            q.positions.push_back(p.positions[i]);
            q.normals.push_back(p.normals[i]);
        }
        p = q;
    }
    Image image = renderOrFail(scene, s);
    EXPECT_LE(relRmse(image, base), 1e-5);
}

// The scene with every triangle given its own vertices and its face normal.
Scene withFaceNormals(Scene scene) {
    for (Mesh& mesh : scene.meshes)
        for (Primitive& p : mesh.primitives) {
            Primitive q;
            q.material = p.material;
            for (size_t t = 0; t + 2 < p.indices.size(); t += 3) {
                glm::vec3 v[3];
                for (int k = 0; k < 3; ++k) {
                    const Vec3& a = p.positions[p.indices[t + k]];
                    v[k] = {a.x, a.y, a.z};
                }
                glm::vec3 n = glm::normalize(glm::cross(v[1] - v[0], v[2] - v[0]));
                for (int k = 0; k < 3; ++k) {
                    q.indices.push_back(uint32_t(q.positions.size()));
                    q.positions.push_back(toVec(v[k]));
                    q.normals.push_back(toVec(n));
                }
            }
            p = q;
        }
    return scene;
}

// Missing normals are computed from the faces (flat shading: the box's red and green walls
// are not planar quads, so that differs from the box's per-quad normals); non-unit and zero
// normals are normalised or replaced by the face normal.
TEST(DegenerateGeometry, MissingNonUnitAndZeroNormalsAreRepaired) {
    RenderSettings s = small(32, 64);
    Image base = renderOrFail(cornellBox(), s);

    Scene missing = cornellBox();
    for (Primitive& p : missing.meshes[0].primitives) p.normals.clear();
    Image faceNormals = renderOrFail(withFaceNormals(cornellBox()), s);
    EXPECT_LE(relRmse(renderOrFail(missing, s), faceNormals), 1e-5) << "missing normals";

    Scene nonUnit = cornellBox();
    float k = 0;
    for (Primitive& p : nonUnit.meshes[0].primitives)
        for (Vec3& n : p.normals) {
            float f = (k += 1.0f) < 10 ? 1e-3f : 37.0f;  // short and long
            n = {n.x * f, n.y * f, n.z * f};
        }
    EXPECT_LE(relRmse(renderOrFail(nonUnit, s), base), 1e-5) << "non-unit normals";

    Scene zero = cornellBox();
    for (Vec3& n : zero.meshes[0].primitives[0].normals) n = {0, 0, 0};
    EXPECT_LE(relRmse(renderOrFail(zero, s), base), 1e-5) << "zero normals";
}

// Non-finite positions, normals, texture coordinates, transforms, light data: a clear error
// from validateScene (and so from render), naming the object.
TEST(DegenerateGeometry, NonFiniteDataIsAClearError) {
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    struct Case {
        const char* phrase;
        void (*spoil)(Scene&, float);
    };
    const Case cases[] = {
        {"vertex 3 has a non-finite position", [](Scene& s, float v) { s.meshes[0].primitives[0].positions[3].y = v; }},
        {"vertex 2 has a non-finite normal", [](Scene& s, float v) { s.meshes[0].primitives[1].normals[2].x = v; }},
        {"vertex 0 has a non-finite texture coordinate",
         [](Scene& s, float v) {
             Primitive& p = s.meshes[0].primitives[2];
             p.uvs.assign(p.positions.size(), Vec2{0.5f, 0.5f});
             p.uvs[0].x = v;
         }},
        {"instance 0 ('cornell') has a non-finite transform", [](Scene& s, float v) { s.instances[0].transform.m[13] = v; }},
        {"material 3 ('light') has a non-finite factor", [](Scene& s, float v) { s.materials[3].emissive.y = v; }},
        {"camera 0 ('cornell camera') has a non-finite transform",
         [](Scene& s, float v) { s.cameras[0].cameraToWorld.m[0] = v; }},
        {"light 0 has a non-finite value",
         [](Scene& s, float v) {
             s.lights.push_back(Light{});
             s.lights[0].position.z = v;
         }},
    };
    for (const Case& c : cases)
        for (float bad : {nan, inf, -inf}) {
            Scene scene = cornellBox();
            c.spoil(scene, bad);
            Status valid = validateScene(scene);
            ASSERT_FALSE(valid.ok()) << c.phrase << " with " << bad;
            EXPECT_NE(valid.message().find(c.phrase), std::string::npos) << valid.message();
            EXPECT_EQ(valid.message().rfind("built-in Cornell box: ", 0), 0u) << valid.message();
            Status rendered = renderStatus(scene, small(8, 4, 16));
            EXPECT_FALSE(rendered.ok());
            EXPECT_EQ(rendered.message(), valid.message());
        }
}

// 3 million indices (a million triangles, all but the box's degenerate): index buffers,
// Embree's build and the rasteriser take them; degenerate triangles cost the clipper ~20 ns
// each (LAVAPIPE.md) per cube face drawn, so few VPLs keep the render quick. The image is the
// box's.
TEST(DegenerateGeometry, HugeIndexCountRenders) {
    RenderSettings s = small(16, 4, 16);
    Image base = renderOrFail(cornellBox(), s);
    Scene scene = cornellBox();
    Primitive& white = scene.meshes[0].primitives[0];
    white.indices.resize(white.indices.size() + 3'000'000, 0u);
    Image image = renderOrFail(scene, s);
    EXPECT_LE(relRmse(image, base), 1e-5);
}

// A zero scale in an instance transform (legal in glTF: it hides a node) flattens the mesh;
// the horizontal faces keep their area, the light among them. Normals used to come from the
// inverse transform (Inf/NaN for a singular one) and the walk's NaN rays tripped an Embree
// assertion (abort). Now it renders, and correctly black: the flattened light still faces
// down, away from everything, and lies in the plane of the floor (cos = 0), so nothing is lit,
// while the camera, 17 cm above the plane, sees it as a band at the bottom of the image
// (measured: alpha sums to 25 of 256 pixels at 16^2).
TEST(DegenerateGeometry, SingularInstanceTransformRenders) {
    Scene scene = cornellBox();
    scene.instances[0].transform =
        toMat(glm::translate(glm::mat4(1), glm::vec3(0, 0.1f, 0)) * glm::scale(glm::mat4(1), glm::vec3(1, 0, 1)));
    ASSERT_TRUE(validateScene(scene).ok());
    Image image = renderOrFail(scene, small(16, 64, 16));
    ASSERT_FALSE(image.rgba.empty());
    EXPECT_TRUE(allFinite(image));
    double radiance = 0, covered = 0;
    for (size_t i = 0; i < image.rgba.size(); i += 4) {
        radiance += image.rgba[i] + image.rgba[i + 1] + image.rgba[i + 2];
        covered += image.rgba[i + 3];
    }
    EXPECT_LT(radiance, 1e-6);
    EXPECT_GT(covered, 0.05 * image.width * image.height) << "the flattened box should cover the image's bottom";
}

// ---------------------------------------------------------------------------------------------
// Mirrored instances: a negative-determinant transform flips the winding (glTF), so the
// mirrored light still emits downward. Mirrored about the camera's plane x = 0.278 the box
// renders as the original's mirror image. With B = 1 the level-0 VPLs of the two renders are
// mirror images of each other (the same light samples), so the images differ only where
// the sub-pixel jitter (not mirror-symmetric) meets an edge and in shadow-map texels;
// 4 x 4 box filtering averages the jitter (measured relRMSE_lit 0.017 at 64^2, N = 256, and
// 0.012 between two independent seeds), so 0.03 and 0.5 % in the mean.
TEST(MirroredInstance, RendersTheMirrorImage) {
    RenderSettings s = small(64, 256);
    s.maxBounces = 1;
    Image base = renderOrFail(cornellBox(), s);
    Scene scene = cornellBox();
    glm::mat4 mirror = glm::translate(glm::mat4(1), glm::vec3(0.278f, 0, 0)) * glm::scale(glm::mat4(1), glm::vec3(-1, 1, 1)) *
                       glm::translate(glm::mat4(1), glm::vec3(-0.278f, 0, 0));
    for (Instance& i : scene.instances) i.transform = toMat(mirror * fromMat(i.transform));
    Image image = renderOrFail(scene, s);
    ASSERT_FALSE(image.rgba.empty());
    auto m = compareImages(downsample(flippedHorizontally(image), 4), downsample(base, 4));
    ASSERT_TRUE(m.ok()) << m.message();
    EXPECT_LE(m->relRmseLit, 0.03);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m->meanRatio[c], 1.0, 0.005) << "channel " << c;
    // And the red wall (x = 0.55 m) now shows on the right: compare the halves' red/green.
    auto redness = [](const Image& im, bool left) {
        double r = 0, g = 0;
        for (uint32_t y = 0; y < im.height; ++y)
            for (uint32_t x = left ? 0 : im.width / 2; x < (left ? im.width / 2 : im.width); ++x) {
                r += im.pixel(x, y)[0];
                g += im.pixel(x, y)[1];
            }
        return r / g;
    };
    EXPECT_GT(redness(base, true), redness(base, false));
    EXPECT_GT(redness(image, false), redness(image, true));
}

}  // namespace
