// The glTF metallic-roughness BRDF (scene/brdf.h, mirrored by shaders/shade.frag):
// - white furnace: the directional albedo E(wo) = integral of f cos over the hemisphere, by a
//   deterministic quadrature (the specular lobe over the GGX distribution's own CDF, so that
//   even alpha = 1e-3 is resolved; the diffuse lobe over the cosine's), for several roughness
//   values and view angles;
// - the visible-normal sampler the reference path tracer uses, against that quadrature;
// - reciprocity;
// - the GLSL BRDF (a render of a point-lit floor) against the C++ one at the same geometry.
//
// What to expect of the albedo (and why the tolerances are what they are): single-scattering
// GGX has no interreflection between microfacets, so it loses energy as roughness grows
// (Kulla & Conty 2017): a white metal (f0 = 1) reflects 100 % at alpha -> 0, 91.6 % at
// roughness 0.5 and 30.7 % (= 1 - ln 2, exactly) at roughness 1, at normal incidence. The glTF
// dielectric is not bounded by 1: its diffuse lobe is weighted by 1 - F(V.H), not by what the
// specular lobe actually reflects, so toward grazing views it gains energy (a white smooth
// dielectric reflects 154.7 % at view cosine 0.1); that is the specification's BRDF, kept as is.
// So the tests assert: the metal's E <= 1 everywhere and falls with roughness; E = 1 within 1 %
// for the smooth white metal at normal incidence; and every value agrees, within 0.005 (the
// quadrature's error at 256 points near grazing, where the horizon cuts the lobe), with values
// measured once with 4096 x 16384 points (kMeasured).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <random>
#include <vector>

#include "irad/renderer.h"
#include "irad/scene.h"
#include "scene/brdf.h"
#include "scene/brdf_model.h"
#include "scene/camera_rays.h"
#include "scene/camera_setup.h"
#include "render_helpers.h"
#include "lights/light_sampler.h"
#include "sampling/point_set.h"
#include "scene/scene_geometry.h"

namespace irad {
namespace {

constexpr double kPi = 3.14159265358979323846;

glm::vec3 viewAt(float cosTheta) { return {std::sqrt(std::max(0.0f, 1.0f - cosTheta * cosTheta)), 0.0f, cosTheta}; }

// Directional albedo (per channel) of the two lobes at view direction v, normal +Z.
// Specular: h drawn over D(h) cos(theta_h) by its inverse CDF, tan^2 theta_h = a^2 xi / (1 - xi),
// so that E_spec = E[F V (n.l) 4 (v.h) / cos theta_h] over (xi, phi). Diffuse: l over the cosine,
// E_diff = E[pi f_diff]. Midpoint rules with n x 4n points each.
struct Albedo {
    glm::dvec3 diffuse{0}, specular{0};
    glm::dvec3 total() const { return diffuse + specular; }
};

Albedo quadratureAlbedo(const brdf::Surface& s, glm::vec3 v, int n) {
    const glm::vec3 normal(0, 0, 1);
    Albedo out;
    const int nPhi = 4 * n;
    double a2 = double(s.alpha) * s.alpha;
    for (int i = 0; i < n; ++i) {
        double xi = (i + 0.5) / n;
        double tan2 = a2 * xi / (1.0 - xi);
        double cosH = 1.0 / std::sqrt(1.0 + tan2), sinH = std::sqrt(std::max(0.0, 1.0 - cosH * cosH));
        // Diffuse: cos^2 theta = 1 - u.
        double cosL = std::sqrt(1.0 - xi), sinL = std::sqrt(xi);
        for (int j = 0; j < nPhi; ++j) {
            double phi = 2.0 * kPi * (j + 0.5) / nPhi;
            glm::vec3 h(float(sinH * std::cos(phi)), float(sinH * std::sin(phi)), float(cosH));
            float vh = glm::dot(v, h);
            if (vh > 0) {
                glm::vec3 l = 2.0f * vh * h - v;
                if (l.z > 0) {
                    brdf::Lobes lobes = brdf::evaluateLobes(s, normal, v, l);
                    // f_spec includes D(h); the quadrature's measure is D(h) cos(theta_h) dw_h.
                    glm::vec3 c = glm::cross(normal, h);
                    double D = brdf::ggxD(h.z, glm::dot(c, c), s.alpha);
                    if (D > 0) out.specular += glm::dvec3(lobes.specular) * (double(l.z) * 4.0 * vh / (D * cosH));
                }
            }
            glm::vec3 l(float(sinL * std::cos(phi)), float(sinL * std::sin(phi)), float(cosL));
            out.diffuse += glm::dvec3(brdf::evaluateLobes(s, normal, v, l).diffuse) * kPi;
        }
    }
    double count = double(n) * nPhi;
    out.diffuse /= count;
    out.specular /= count;
    return out;
}

brdf::Surface whiteMetal(float roughness) { return brdf::surfaceFrom(glm::vec3(1.0f), 1.0f, roughness); }
brdf::Surface whiteDielectric(float roughness) { return brdf::surfaceFrom(glm::vec3(1.0f), 0.0f, roughness); }

TEST(BrdfFurnace, SmoothWhiteMetalReflectsEverythingAtNormalIncidence) {
    Albedo e = quadratureAlbedo(whiteMetal(0.0f), viewAt(1.0f), 256);
    EXPECT_NEAR(e.specular.x, 1.0, 0.01);
    EXPECT_EQ(e.diffuse.x, 0.0);
}

// Measured with quadratureAlbedo(..., 4096), view cosines 1, 0.5, 0.1.
struct Measured {
    float roughness;
    double metal[3];       // white metal, f0 = 1
    double dielectric[3];  // white dielectric, c_diff = 1, f0 = 0.04
};
constexpr Measured kMeasured[] = {
    {0.00f, {1.00000, 1.00000, 0.99992}, {0.99992, 1.02524, 1.54654}},
    {0.10f, {1.00000, 0.99974, 0.99388}, {0.99992, 1.02538, 1.53481}},
    {0.25f, {0.99570, 0.98836, 0.89689}, {0.99975, 1.02611, 1.35167}},
    {0.50f, {0.91581, 0.85726, 0.89156}, {0.99658, 1.01099, 1.10960}},
    {0.75f, {0.62689, 0.66318, 0.84835}, {0.98504, 0.98991, 1.02425}},
    {1.00f, {0.30685, 0.45069, 0.76021}, {0.97223, 0.97614, 0.99316}},
};

TEST(BrdfFurnace, AlbedoMatchesTheMeasuredValuesAndTheMetalNeverExceedsOne) {
    const float cosines[] = {1.0f, 0.5f, 0.1f};
    double previous[3] = {2, 2, 2};
    for (const Measured& m : kMeasured) {
        for (int c = 0; c < 3; ++c) {
            Albedo metal = quadratureAlbedo(whiteMetal(m.roughness), viewAt(cosines[c]), 256);
            Albedo dielectric = quadratureAlbedo(whiteDielectric(m.roughness), viewAt(cosines[c]), 256);
            std::printf("roughness %.2f  cos %.1f  metal %.4f  dielectric %.4f (diffuse %.4f + specular %.4f)\n",
                        m.roughness, cosines[c], metal.total().x, dielectric.total().x, dielectric.diffuse.x,
                        dielectric.specular.x);
            EXPECT_LE(metal.total().x, 1.0 + 1e-3) << "roughness " << m.roughness << ", cos " << cosines[c];
            EXPECT_LE(m.metal[c], 1.0);
            EXPECT_NEAR(metal.total().x, m.metal[c], 0.005) << "roughness " << m.roughness << ", cos " << cosines[c];
            EXPECT_NEAR(dielectric.total().x, m.dielectric[c], 0.005)
                << "roughness " << m.roughness << ", cos " << cosines[c];
            // The specular lobe alone (F <= 1) never reflects more than the metal does.
            EXPECT_LE(dielectric.specular.x, metal.total().x + 1e-3);
            // Single scattering loses more as roughness grows, at every view angle (to the
            // quadrature's accuracy: at view cosine 0.1, roughness 0.25 and 0.5 differ by 0.005).
            EXPECT_LE(metal.total().x, previous[c] + 0.005) << "roughness " << m.roughness << ", cos " << cosines[c];
            previous[c] = metal.total().x;
        }
    }
}

// The reference path tracer's sampler: a one-sample mixture of GGX visible normals and the
// cosine, weight f cos / pdf. Its mean must be the quadrature's albedo (an error in the pdf or
// in the sampled directions shows here), within 1 % with 2^18 samples.
TEST(BrdfFurnace, VisibleNormalSamplingMatchesTheQuadrature) {
    for (float r : {0.05f, 0.3f, 0.7f}) {
        for (float cosV : {0.9f, 0.4f}) {
            brdf::Surface s = brdf::surfaceFrom(glm::vec3(0.8f, 0.5f, 0.2f), 0.3f, r);
            glm::vec3 n(0, 0, 1), v = viewAt(cosV);
            float chance = brdf::specularSelection(s, cosV);
            Pcg32 rng(7, 11);
            glm::dvec3 sum(0);
            const int count = 1 << 18;
            for (int k = 0; k < count; ++k) {
                double pick = rng.nextDouble(), u0 = rng.nextDouble(), u1 = rng.nextDouble();
                glm::vec3 l;
                if (pick < chance) {
                    glm::vec3 h = brdf::sampleVisibleNormal(v, s.alpha, float(u0), float(u1));
                    l = glm::normalize(2.0f * glm::dot(v, h) * h - v);
                } else {
                    l = cosineDirection(n, u0, u1);
                }
                if (!(l.z > 0)) continue;
                float pdf = chance * brdf::visibleNormalPdf(s, n, v, l) + (1 - chance) * l.z / float(kPi);
                if (!(pdf > 0)) continue;
                sum += glm::dvec3(brdf::evaluate(s, n, v, l) * (l.z / pdf));
            }
            glm::dvec3 mc = sum / double(count);
            glm::dvec3 q = quadratureAlbedo(s, v, 256).total();
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(mc[c], q[c], 0.01 * q[c]) << "roughness " << r << ", cos " << cosV << ", channel " << c;
        }
    }
}

TEST(BrdfReciprocity, SwappingLightAndViewGivesTheSameValue) {
    std::mt19937 gen(3);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    auto randomUpper = [&] {
        float z = std::max(1e-3f, u(gen)), phi = 2.0f * float(kPi) * u(gen), s = std::sqrt(1 - z * z);
        return glm::vec3(s * std::cos(phi), s * std::sin(phi), z);
    };
    const glm::vec3 n(0, 0, 1);
    int checked = 0;
    for (int k = 0; k < 20000; ++k) {
        brdf::Surface s = brdf::surfaceFrom(glm::vec3(u(gen), u(gen), u(gen)), u(gen), u(gen));
        glm::vec3 a = randomUpper(), b = randomUpper();
        glm::vec3 fab = brdf::evaluate(s, n, a, b), fba = brdf::evaluate(s, n, b, a);
        for (int c = 0; c < 3; ++c) {
            ASSERT_TRUE(std::isfinite(fab[c]));
            ASSERT_NEAR(fab[c], fba[c], 1e-5f * std::max(1.0f, std::abs(fab[c])))
                << "alpha " << s.alpha << ", a.z " << a.z << ", b.z " << b.z;
        }
        ++checked;
    }
    EXPECT_EQ(checked, 20000);
}

TEST(BrdfModelChoice, AutoFollowsTheMaterials) {
    Scene scene = cornellBox();
    {
        SceneGeometry g(scene);
        EXPECT_FALSE(usesGltfBrdf(g, BrdfModel::Auto)) << "the Cornell box is purely diffuse";
        EXPECT_TRUE(usesGltfBrdf(g, BrdfModel::Gltf));
    }
    scene.materials[0].roughness = 0.9f;
    {
        SceneGeometry g(scene);
        EXPECT_TRUE(usesGltfBrdf(g, BrdfModel::Auto));
        EXPECT_FALSE(usesGltfBrdf(g, BrdfModel::Diffuse));
    }
    scene.materials[0].roughness = 1.0f;
    scene.materials[0].metallic = 0.01f;
    {
        SceneGeometry g(scene);
        EXPECT_TRUE(usesGltfBrdf(g, BrdfModel::Auto));
    }
    // A metallic-roughness texture that is all roughness 1, metallic 0 keeps a material diffuse.
    scene.materials[0].metallic = 1.0f;
    TextureImage image;
    image.width = image.height = 1;
    image.rgba = {0, 255, 0, 255};
    scene.images.push_back(image);
    scene.materials[0].metallicRoughnessTexture.image = int(scene.images.size()) - 1;
    EXPECT_TRUE(isPurelyDiffuse(scene, scene.materials[0]));
    scene.images.back().rgba = {0, 254, 0, 255};
    EXPECT_FALSE(isPurelyDiffuse(scene, scene.materials[0]));
    // Material{} is a white diffuse surface; glTF's default material (what loadGltf gives a
    // primitive without one) is a rough white metal.
    EXPECT_TRUE(isPurelyDiffuse(scene, Material{}));
    Material gltfDefault;
    gltfDefault.metallic = 1.0f;
    EXPECT_FALSE(isPurelyDiffuse(scene, gltfDefault));
}

// --- The GLSL BRDF against the C++ one ---------------------------------------------------------

Mat4 toMat(const glm::mat4& m) {
    Mat4 out;
    std::copy(glm::value_ptr(m), glm::value_ptr(m) + 16, out.m.begin());
    return out;
}

// A 4 x 4 floor at y = 0 facing +Y, one point light 1 above its centre, a camera looking down
// at it from the side so that the highlight is in view.
Scene pointLitFloor(const Material& material, glm::vec3 lightPosition, float intensity) {
    Scene scene;
    scene.source = "point-lit floor";
    Primitive p;
    float h = 2.0f;
    glm::vec3 corners[4] = {{-h, 0, h}, {h, 0, h}, {h, 0, -h}, {-h, 0, -h}};  // CCW seen from +Y
    for (glm::vec3 c : corners) {
        p.positions.push_back({c.x, c.y, c.z});
        p.normals.push_back({0, 1, 0});
    }
    p.indices = {0, 1, 2, 0, 2, 3};
    p.material = 0;
    Mesh mesh;
    mesh.primitives.push_back(p);
    scene.meshes.push_back(mesh);
    scene.instances.push_back({});
    scene.materials.push_back(material);
    Light light;
    light.type = LightType::Point;
    light.position = {lightPosition.x, lightPosition.y, lightPosition.z};
    light.intensity = intensity;
    scene.lights.push_back(light);
    Camera camera;
    camera.yfov = 0.9f;
    camera.cameraToWorld = toMat(glm::inverse(glm::lookAt(glm::vec3(0, 1.6f, 2.6f), glm::vec3(0, 0, -0.3f),
                                                          glm::vec3(0, 1, 0))));
    scene.cameras.push_back(camera);
    return scene;
}

struct GpuCpuAgreement {
    double maxRelative = 0;  // over pixels above 1 % of the brightest
    double meanRatio = 0;    // GPU mean / CPU mean
    double peak = 0;
};

// Renders with the glTF BRDF and evaluates brdf::evaluate at the floor point the GPU shades.
// A point light is one level-0 VPL of intensity I (the walk's paths from it only continue),
// so it sits in pass 0, which RenderSession renders first, through camera 0: jitter
// Halton(2, 3) point 1 minus one half = (0, -1/6), i.e. image point (x + 0.5, y + 0.5 + 1/6).
// (A metal floor has albedo 0: no bounce VPLs. A dielectric one has them, but in the floor's
// own plane, where they light nothing on it: cos = 0 at both ends.)
GpuCpuAgreement compareWithCpu(const Material& material) {
    const glm::vec3 lightPos(0.3f, 1.0f, -0.4f);
    const float intensity = 2.0f;
    Scene scene = pointLitFloor(material, lightPos, intensity);
    RenderSettings s;
    s.width = s.height = 48;
    s.paths = 16;
    s.shadowResolution = 64;
    s.clamp = 0;
    s.brdf = BrdfModel::Gltf;
    RenderStats stats;
    Image image = test::renderOrFail(scene, s, &stats);
    GpuCpuAgreement out;
    if (image.rgba.empty()) return out;
    SceneGeometry geometry(scene);
    auto camera = cameraFor(geometry, 0);
    EXPECT_TRUE(camera.ok());
    CameraRays rays(*camera, s.width, s.height);
    brdf::Surface surface = brdfSurfaceAt(geometry, 0, glm::vec2(0));
    const double jx = RadicalInverse(0, 1) - 0.5, jy = RadicalInverse(1, 1) - 0.5;
    std::vector<glm::dvec3> expected(size_t(s.width) * s.height, glm::dvec3(0));
    for (uint32_t y = 0; y < s.height; ++y)
        for (uint32_t x = 0; x < s.width; ++x) {
            const CameraRay ray = rays.through(x + 0.5 - jx, y + 0.5 - jy);
            const glm::vec3 d = ray.direction;
            if (!(d.y < 0)) continue;
            glm::vec3 hit = ray.origin + d * (-ray.origin.y / d.y);
            if (std::abs(hit.x) > 2.0f || std::abs(hit.z) > 2.0f) continue;
            glm::vec3 toLight = lightPos - hit;
            float d2 = glm::dot(toLight, toLight);
            glm::vec3 l = toLight / std::sqrt(d2);
            glm::vec3 f = brdf::evaluate(surface, glm::vec3(0, 1, 0), -d, l);
            expected[size_t(y) * s.width + x] = glm::dvec3(f * (intensity * l.y / d2));
        }
    double peak = 0, gpuSum = 0, cpuSum = 0;
    for (const glm::dvec3& e : expected) peak = std::max(peak, e.x);
    out.peak = peak;
    for (uint32_t i = 0; i < expected.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            double g = image.rgba[4 * i + c], e = expected[i][c];
            gpuSum += g;
            cpuSum += e;
            // Pixels on the floor's edge mix floor and background differently; skip them.
            if (e > 0.01 * peak && image.rgba[4 * i + 3] == 1.0f)
                out.maxRelative = std::max(out.maxRelative, std::abs(g - e) / e);
        }
    }
    out.meanRatio = cpuSum > 0 ? gpuSum / cpuSum : 0;
    return out;
}

// The G-buffer stores f0 and alpha in 16-bit floats (relative error up to 5e-4), the normal
// too; positions are 32-bit. Measured: at most 6.5e-4 per pixel, means within 4e-4. The test
// allows 2e-3 per pixel (over pixels above 1 % of the peak, fully covered) and 1e-3 on the mean.
TEST(BrdfGpu, PointLitMetalFloorMatchesTheCppBrdf) {
    Material m;
    m.baseColor = {0.9f, 0.6f, 0.3f};
    m.metallic = 1.0f;
    m.roughness = 0.5f;
    GpuCpuAgreement a = compareWithCpu(m);
    std::printf("metal, roughness 0.5: max relative error %.2e, mean ratio %.6f, peak %.4f\n", a.maxRelative,
                a.meanRatio, a.peak);
    EXPECT_GT(a.peak, 0.0);
    EXPECT_LT(a.maxRelative, 0.002);
    EXPECT_NEAR(a.meanRatio, 1.0, 0.001);
}

TEST(BrdfGpu, PointLitGlossyDielectricFloorMatchesTheCppBrdf) {
    Material m;
    m.baseColor = {0.2f, 0.5f, 0.8f};
    m.metallic = 0.0f;
    m.roughness = 0.3f;
    GpuCpuAgreement a = compareWithCpu(m);
    std::printf("dielectric, roughness 0.3: max relative error %.2e, mean ratio %.6f, peak %.4f\n", a.maxRelative,
                a.meanRatio, a.peak);
    EXPECT_GT(a.peak, 0.0);
    EXPECT_LT(a.maxRelative, 0.002);
    EXPECT_NEAR(a.meanRatio, 1.0, 0.001);
}

}  // namespace
}  // namespace irad
