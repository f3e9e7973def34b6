// The CPU reference path tracer (conventions.md §3) against closed-form radiance: the furnace sphere,
// the point light at the centre of a sphere, a floor under a directional and a spot light,
// and the Cornell box's light seen directly; plus determinism across seeds and thread counts.
//
// The spheres are tessellated (64 segments): flat facets whose interpolated normals lean away
// from the face normals. The reference counts a direction under the geometric surface as
// carrying nothing (as the walk ends such light paths), and for a shading normal tilted by
// delta from the face normal the cosine lobe keeps the fraction (1 + cos delta) / 2 of its
// mass: an effective albedo rho k(x), k = (1 + ns.ng) / 2. The facets also come closer to the
// centre than the sphere, which brightens the point light's direct term. The expected values
// below integrate both effects over the actual triangles (first order in the facet size;
// what is left is second order, well under 0.05 %), so the 0.5 % tolerance is spent on the
// path tracer alone. Each Monte Carlo test also bounds its own noise: the standard error of
// the image mean, estimated from the spread of the pixels (which over-counts, as pixels also
// differ in expectation), must be below a tenth of the tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <thread>
#include <vector>

#include "irad/reference.h"
#include "irad/scene.h"
#include "scene/camera_rays.h"
#include "scene/camera_setup.h"
#include "scene/ray_scene.h"
#include "scene/scene_geometry.h"

namespace irad {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTolerance = 0.005;  // relative, on the image mean

Image renderOrFail(const Scene& scene, const ReferenceSettings& settings) {
    Result<Image> image = renderReference(scene, settings);
    EXPECT_TRUE(image.ok()) << image.message();
    return image.ok() ? std::move(*image) : Image(settings.width, settings.height);
}

double pixelMean(const Image& image, size_t pixel) {
    const float* p = &image.rgba[4 * pixel];
    return (double(p[0]) + p[1] + p[2]) / 3.0;
}

struct ImageMean {
    double mean = 0;
    double standardError = 0;  // of the mean, from the spread of the pixel means
};

ImageMean imageMean(const Image& image) {
    size_t n = size_t(image.width) * image.height;
    double sum = 0, sumSquares = 0;
    for (size_t i = 0; i < n; ++i) {
        double v = pixelMean(image, i);
        sum += v;
        sumSquares += v * v;
    }
    ImageMean m;
    m.mean = sum / double(n);
    double variance = (sumSquares - sum * m.mean) / double(n - 1);
    m.standardError = std::sqrt(std::max(0.0, variance) / double(n));
    return m;
}

void expectMeanNear(const Image& image, double expected) {
    ImageMean m = imageMean(image);
    EXPECT_NEAR(m.mean, expected, kTolerance * expected) << "standard error " << m.standardError;
    EXPECT_LT(m.standardError, 0.1 * kTolerance * expected) << "too few samples for the tolerance";
    std::printf("    mean %.5f, expected %.5f (%+.3f %%), standard error %.3f %%\n", m.mean, expected,
                100.0 * (m.mean / expected - 1.0), 100.0 * m.standardError / expected);
}

// What the tessellated sphere does to the closed forms, integrated over its triangles.
class TessellatedSphere {
public:
    TessellatedSphere(const Scene& scene, float rho, uint32_t width, uint32_t height)
        : geometry_(scene), rho_(rho), width_(width), height_(height) {}

    // k = (1 + ns.ng) / 2, the cosine lobe's share above the geometric surface.
    static double lobeAboveSurface(const SurfacePoint& sp) {
        return 0.5 * (1.0 + glm::dot(sp.shadingNormal, sp.geometricNormal));
    }
    // rho I cos / (pi d^2) from a point light at the centre (the normals point inward).
    double directFromCentre(const SurfacePoint& sp, double intensity) const {
        double d2 = glm::dot(sp.position, sp.position);
        double cosX = -glm::dot(sp.shadingNormal, sp.position) / std::sqrt(d2);
        return rho_ * intensity * std::max(0.0, cosX) / (kPi * d2);
    }

    // Area-weighted mean over the sphere: the midpoint rule on each triangle cut into n^2
    // congruent pieces (the upward and downward sub-triangles of a barycentric grid).
    template <class F>
    double areaMean(F f) const {
        const int n = 6;
        double sum = 0, area = 0;
        const PreparedInstance& inst = geometry_.instances()[0];
        const PreparedPrimitive& p = geometry_.meshes()[inst.mesh].primitives[0];
        for (uint32_t t = 0; t < p.triangleCount(); ++t) {
            glm::vec3 a = p.positions[p.indices[3 * t]], b = p.positions[p.indices[3 * t + 1]],
                      c = p.positions[p.indices[3 * t + 2]];
            double triangleArea = 0.5 * glm::length(glm::cross(b - a, c - a));
            double piece = 0;
            for (int i = 0; i < n; ++i)
                for (int j = 0; i + j < n; ++j) {
                    piece += f(geometry_.surfacePoint(0, 0, t, float((i + 1.0 / 3) / n), float((j + 1.0 / 3) / n)));
                    if (i + j < n - 1)
                        piece += f(geometry_.surfacePoint(0, 0, t, float((i + 2.0 / 3) / n), float((j + 2.0 / 3) / n)));
                }
            sum += triangleArea * piece / (n * n);
            area += triangleArea;
        }
        return sum / area;
    }

    // Mean over the image of f at what each pixel sees, on an 8 x 8 grid inside each pixel.
    template <class F>
    double imageMean(F f) const {
        const int n = 8;
        auto rays = RayScene::build(geometry_);
        auto camera = cameraFor(geometry_, 0);
        EXPECT_TRUE(rays.ok() && camera.ok());
        CameraRays cameraRays(*camera, width_, height_);
        double sum = 0;
        for (uint32_t y = 0; y < height_; ++y)
            for (uint32_t x = 0; x < width_; ++x)
                for (int i = 0; i < n * n; ++i) {
                    const CameraRay ray = cameraRays.through(x + (i % n + 0.5) / n, y + (i / n + 0.5) / n);
                    RayHit hit = (*rays)->intersect(ray.origin, ray.direction);
                    EXPECT_TRUE(hit.hit);
                    sum += f(geometry_.surfacePoint(hit.instance, hit.primitive, hit.triangle, hit.u, hit.v));
                }
        return sum / (double(width_) * height_ * n * n);
    }

private:
    SceneGeometry geometry_;
    double rho_;
    uint32_t width_, height_;
};

ReferenceSettings sphereSettings() {
    ReferenceSettings s;
    s.width = s.height = 16;
    s.seed = 3;
    s.threads = 2;
    return s;
}

// Furnace: L = Le + rho k(x) Lbar with Lbar = Le / (1 - rho kbar); on a true sphere, 5.
// With Russian roulette from the 16th reflection the tail (0.8^17 / 0.2 = 11 % of L) is carried
// by few paths: a standard deviation near 0.9 per sample (measured), so 16 x 16 pixels at
// 1024 spp give a standard error of the mean near 0.9 / sqrt(262144) / 5 = 0.035 %.
TEST(ReferenceFurnace, ClosedSphereGivesLeOverOneMinusRho) {
    const double rho = 0.8, le = 1.0;
    Scene scene = furnaceSphere(float(rho), float(le));
    ReferenceSettings s = sphereSettings();
    s.samplesPerPixel = 1024;
    TessellatedSphere sphere(scene, float(rho), s.width, s.height);
    double kbar = sphere.areaMean(TessellatedSphere::lobeAboveSurface);
    double kSeen = sphere.imageMean(TessellatedSphere::lobeAboveSurface);
    double expected = le + rho * kSeen * le / (1.0 - rho * kbar);
    EXPECT_NEAR(expected, 5.0, kTolerance * 5.0);
    expectMeanNear(renderOrFail(scene, s), expected);
}

// At most two reflections: Le (1 + rho k + (rho k)^2), 2.44 on a true sphere. No roulette, so
// the spread is small (about 0.04 per sample, measured): 128 spp give a standard error near
// 0.04 / sqrt(32768) / 2.44 = 0.01 %.
TEST(ReferenceFurnace, TwoReflectionsGiveOnePlusRhoPlusRhoSquared) {
    const double rho = 0.8, le = 1.0;
    Scene scene = furnaceSphere(float(rho), float(le));
    ReferenceSettings s = sphereSettings();
    s.samplesPerPixel = 128;
    s.maxDepth = 2;
    TessellatedSphere sphere(scene, float(rho), s.width, s.height);
    double kbar = sphere.areaMean(TessellatedSphere::lobeAboveSurface);
    double kSeen = sphere.imageMean(TessellatedSphere::lobeAboveSurface);
    double expected = le * (1.0 + rho * kSeen + rho * rho * kSeen * kbar);
    EXPECT_NEAR(expected, 2.44, kTolerance * 2.44);
    expectMeanNear(renderOrFail(scene, s), expected);
}

TEST(ReferenceFurnace, ZeroReflectionsShowOnlyTheEmitters) {
    ReferenceSettings s = sphereSettings();
    s.samplesPerPixel = 4;
    s.maxDepth = 0;
    Image image = renderOrFail(furnaceSphere(0.8f, 1.0f), s);
    for (size_t i = 0; i < image.rgba.size(); ++i) ASSERT_EQ(image.rgba[i], 1.0f) << "at " << i;
}

// pbrt-v4's point-light furnace: I = pi at the centre of a sphere R = 1 with rho = 0.5 gives
// L = rho I / (pi R^2) / (1 - rho) = 1. Tessellated: L(x) = L1(x) + rho k(x) L1bar / (1 - rho
// kbar), L1 the direct term on the facets, L1bar its area mean. The direct term is exact at
// every hit, so only the interreflection is noisy (about 0.01 per sample, measured): 64 spp
// give a standard error of the mean near 0.01 / sqrt(16384) = 0.01 %.
TEST(ReferencePointLight, CentredPointLightGivesAnalyticRadiance) {
    const double rho = 0.5, intensity = 3.14159265;
    Scene scene = pointLightSphere(float(rho), float(intensity));
    ReferenceSettings s = sphereSettings();
    s.samplesPerPixel = 64;
    TessellatedSphere sphere(scene, float(rho), s.width, s.height);
    auto direct = [&](const SurfacePoint& sp) { return sphere.directFromCentre(sp, intensity); };
    double kbar = sphere.areaMean(TessellatedSphere::lobeAboveSurface);
    double directMean = sphere.areaMean(direct);
    double expected = sphere.imageMean([&](const SurfacePoint& sp) {
        return direct(sp) + rho * TessellatedSphere::lobeAboveSurface(sp) * directMean / (1.0 - rho * kbar);
    });
    EXPECT_NEAR(expected, 1.0, kTolerance);
    expectMeanNear(renderOrFail(scene, s), expected);
}

TEST(ReferencePointLight, DirectLightOnlyIsExact) {
    const double rho = 0.5, intensity = 3.14159265;
    Scene scene = pointLightSphere(float(rho), float(intensity));
    ReferenceSettings s = sphereSettings();
    s.samplesPerPixel = 16;
    s.maxDepth = 1;
    TessellatedSphere sphere(scene, float(rho), s.width, s.height);
    double expected = sphere.imageMean([&](const SurfacePoint& sp) { return sphere.directFromCentre(sp, intensity); });
    EXPECT_NEAR(expected, 0.5, kTolerance * 0.5);
    expectMeanNear(renderOrFail(scene, s), expected);
}

// A square floor (rho = 0.5, facing +Y) seen from above by a narrow camera, lit by one
// punctual light and nothing else, so there is no interreflection.
Scene litFloor(const Light& light) {
    Scene scene;
    scene.source = "test floor";
    Material m;
    m.baseColor = {0.5f, 0.5f, 0.5f};
    m.metallic = 0.0f;
    scene.materials.push_back(m);
    Primitive floor;
    floor.positions = {{-10, 0, -10}, {-10, 0, 10}, {10, 0, 10}, {10, 0, -10}};
    floor.normals.assign(4, Vec3{0, 1, 0});
    floor.indices = {0, 1, 2, 0, 2, 3};
    floor.material = 0;
    scene.meshes.push_back(Mesh{{floor}, "floor"});
    scene.instances.push_back(Instance{0, Mat4{}, "floor"});
    Camera camera;
    camera.yfov = 0.2f;
    glm::mat4 toWorld = glm::translate(glm::mat4(1.0f), glm::vec3(0, 2, 0)) *
                        glm::rotate(glm::mat4(1.0f), -0.5f * float(kPi), glm::vec3(1, 0, 0));  // look down
    std::copy(glm::value_ptr(toWorld), glm::value_ptr(toWorld) + 16, camera.cameraToWorld.m.begin());
    scene.cameras.push_back(camera);
    scene.lights.push_back(light);
    return scene;
}

// E = pi from straight above: L = rho E / pi = 0.5 at every point, exactly.
TEST(ReferencePunctual, DirectionalLightGivesRhoEOverPi) {
    Light sun;
    sun.type = LightType::Directional;
    sun.intensity = float(kPi);
    sun.direction = {0, -1, 0};
    ReferenceSettings s;
    s.width = s.height = 8;
    s.samplesPerPixel = 2;
    Image image = renderOrFail(litFloor(sun), s);
    for (size_t i = 0; i < image.rgba.size(); i += 4) {
        EXPECT_NEAR(image.rgba[i], 0.5f, 1e-5f);
        EXPECT_EQ(image.rgba[i + 3], 1.0f);
    }
}

// A spot 1 above the floor, pointing down: rho I cos / (pi d^2) inside the inner cone (the
// image centre), nothing outside the outer cone (the corners, 0.25 from the axis).
TEST(ReferencePunctual, SpotLightFollowsItsCone) {
    Light spot;
    spot.type = LightType::Spot;
    spot.intensity = float(kPi);
    spot.position = {0, 1, 0};
    spot.direction = {0, -1, 0};
    spot.innerConeAngle = 0.05f;
    spot.outerConeAngle = 0.1f;
    ReferenceSettings s;
    s.width = s.height = 16;
    s.samplesPerPixel = 4;
    Image image = renderOrFail(litFloor(spot), s);
    // The centre pixels lie within 0.036 of the axis, inside the inner cone: cos^3 > 1 - 2e-3.
    for (uint32_t y : {7u, 8u})
        for (uint32_t x : {7u, 8u}) EXPECT_NEAR(image.pixel(x, y)[0], 0.5f, 1e-3f);
    for (uint32_t y : {0u, 15u})
        for (uint32_t x : {0u, 15u}) EXPECT_EQ(image.pixel(x, y)[0], 0.0f);
}

TEST(ReferenceDeterminism, SameSeedSameImageAnyThreadCount) {
    ReferenceSettings s;
    s.width = s.height = 12;
    s.samplesPerPixel = 8;
    s.seed = 11;
    s.threads = 1;
    Scene scene = cornellBox();
    Image one = renderOrFail(scene, s);
    s.threads = 2;
    Image two = renderOrFail(scene, s);
    Image again = renderOrFail(scene, s);
    EXPECT_EQ(one.rgba, two.rgba);
    EXPECT_EQ(two.rgba, again.rgba);
    s.seed = 12;
    EXPECT_NE(renderOrFail(scene, s).rgba, one.rgba);
}

// The Cornell box's light faces down, at the top centre of the image. With no reflections the
// pixels it covers entirely show exactly Le = (17, 12, 4); with all of them they add the light
// the light's own white (rho 0.78) face reflects, a little.
TEST(ReferenceCornellBox, TheLightIsSeenDirectly) {
    Scene scene = cornellBox();
    ReferenceSettings s;
    s.width = s.height = 32;
    s.samplesPerPixel = 16;
    s.maxDepth = 0;
    Image emitted = renderOrFail(scene, s);
    s.maxDepth = -1;
    Image full = renderOrFail(scene, s);

    int lightPixels = 0;
    for (uint32_t y = 0; y < s.height; ++y)
        for (uint32_t x = 0; x < s.width; ++x) {
            const float* e = emitted.pixel(x, y);
            const float* f = full.pixel(x, y);
            for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(f[c])) << x << ", " << y;
            // The box's open front fills the view to its edge pixels, which see past it too.
            bool inside = x > 0 && y > 0 && x + 1 < s.width && y + 1 < s.height;
            if (inside) {
                ASSERT_EQ(f[3], 1.0f) << "at " << x << ", " << y;
            }
            if (e[0] == 0.0f) continue;
            EXPECT_TRUE(y < s.height / 4 && x > s.width / 4 && x < 3 * s.width / 4) << x << ", " << y;
            if (e[0] != 17.0f) continue;  // an edge pixel, partly covered
            ++lightPixels;
            EXPECT_EQ(e[1], 12.0f);
            EXPECT_EQ(e[2], 4.0f);
            EXPECT_GE(f[0], 17.0f);
            EXPECT_LT(f[0], 17.0f * 1.05f);
            EXPECT_GE(f[1], 12.0f);
            EXPECT_GE(f[2], 4.0f);
        }
    EXPECT_GE(lightPixels, 2);
}

TEST(ReferenceErrors, SceneWithoutLightFails) {
    Result<Image> image = renderReference(furnaceSphere(0.8f, 0.0f), ReferenceSettings{});
    ASSERT_FALSE(image.ok());
    EXPECT_NE(image.message().find("no light"), std::string::npos) << image.message();
}

TEST(ReferenceErrors, MissingCameraFails) {
    ReferenceSettings s;
    s.camera = 3;
    Result<Image> image = renderReference(cornellBox(), s);
    ASSERT_FALSE(image.ok());
    EXPECT_NE(image.message().find("camera 3"), std::string::npos) << image.message();
}

TEST(ReferenceProgress, ReportsUpToOneFromTheCallingThread) {
    ReferenceSettings s;
    s.width = s.height = 8;
    s.samplesPerPixel = 1;
    s.threads = 2;
    std::vector<double> reported;
    std::thread::id caller = std::this_thread::get_id();
    bool sameThread = true;
    Result<Image> image = renderReference(cornellBox(), s, [&](double f) {
        sameThread &= std::this_thread::get_id() == caller;
        reported.push_back(f);
    });
    ASSERT_TRUE(image.ok()) << image.message();
    EXPECT_TRUE(sameThread);
    ASSERT_FALSE(reported.empty());
    EXPECT_EQ(reported.back(), 1.0);
    for (size_t i = 1; i < reported.size(); ++i) EXPECT_LE(reported[i - 1], reported[i]);
}

}  // namespace
}  // namespace irad
