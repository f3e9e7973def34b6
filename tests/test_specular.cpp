// Specular receivers: what RenderSettings::brdf builds, that the diffuse path is
// untouched by it, and irad against the reference path tracer on a glossy Cornell box, the
// reference modelling exactly the same thing (glTF BRDF at the camera-visible surface, the
// diffuse walk beyond it).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "glossy_cornell_box.h"
#include "irad/compare.h"
#include "irad/reference.h"
#include "irad/renderer.h"
#include "irad/scene.h"
#include "render_helpers.h"
#include "test_support.h"

namespace irad {
namespace {

using test::glossyCornellBox;

bool logHas(const RenderStats& stats, const std::string& text) {
    for (const std::string& line : stats.log.lines)
        if (line.find(text) != std::string::npos) return true;
    return false;
}

RenderSettings small(uint32_t size, uint32_t paths) {
    RenderSettings s;
    s.width = s.height = size;
    s.paths = paths;
    s.shadowResolution = 64;
    return s;
}

TEST(Specular, ADiffuseSceneBuildsNoSpecularPipeline) {
    RenderStats stats;
    test::renderOrFail(cornellBox(), small(16, 16), &stats);
    EXPECT_TRUE(logHas(stats, "diffuse receivers (no specular pipeline, from the materials)"));
    RenderSettings s = small(16, 16);
    s.brdf = BrdfModel::Gltf;
    test::renderOrFail(cornellBox(), s, &stats);
    EXPECT_TRUE(logHas(stats, "glTF BRDF at the receivers (specular target and shading variant, RenderSettings::brdf gltf)"));
    test::renderOrFail(glossyCornellBox(), small(16, 16), &stats);
    EXPECT_TRUE(logHas(stats, "glTF BRDF at the receivers (specular target and shading variant, from the materials)"));
}

// Auto on a purely diffuse scene and --brdf diffuse run the same pipeline: bit-identical. (That
// this pipeline is the one from before the glTF BRDF existed is tests/test_golden.cpp's job.)
TEST(Specular, DiffuseIsAutoOnADiffuseScene) {
    RenderSettings s = small(32, 64);
    Image automatic = test::renderOrFail(cornellBox(), s);
    s.brdf = BrdfModel::Diffuse;
    Image diffuse = test::renderOrFail(cornellBox(), s);
    EXPECT_EQ(automatic.rgba, diffuse.rgba);
}

// Forcing the glTF BRDF on the diffuse Cornell box (roughness 1 dielectrics) changes little:
// the diffuse lobe loses 1 - F(V.H) and a broad 4 % specular lobe comes back (white furnace,
// tests/test_brdf.cpp: E = 0.97 at normal incidence, above 1 toward grazing). Measured lit mean
// ratios to Lambert: 0.993 / 0.997 / 1.008; bound: 3 %.
TEST(Specular, GltfOnTheRoughCornellBoxStaysCloseToLambert) {
    RenderSettings s = small(32, 64);
    Image diffuse = test::renderOrFail(cornellBox(), s);
    s.brdf = BrdfModel::Gltf;
    Image gltf = test::renderOrFail(cornellBox(), s);
    auto m = compareImages(gltf, diffuse);
    ASSERT_TRUE(m.ok()) << m.message();
    std::printf("gltf / diffuse on the Cornell box: mean ratio lit %.4f %.4f %.4f\n", m->meanRatioLit[0],
                m->meanRatioLit[1], m->meanRatioLit[2]);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m->meanRatioLit[c], 1.0, 0.03) << "channel " << c;
    EXPECT_GT(m->relRmse, 0.0) << "the glTF BRDF did not change the image";
}

// Box-filters k x k pixel blocks: the comparison then sees energy where it lands, not the
// per-pixel noise of either estimator.
Image downsample(const Image& image, uint32_t k) {
    Image out(image.width / k, image.height / k);
    for (uint32_t y = 0; y < out.height; ++y)
        for (uint32_t x = 0; x < out.width; ++x)
            for (int c = 0; c < 4; ++c) {
                double sum = 0;
                for (uint32_t j = 0; j < k; ++j)
                    for (uint32_t i = 0; i < k; ++i) sum += image.pixel(x * k + i, y * k + j)[c];
                out.pixel(x, y)[c] = float(sum / (k * k));
            }
    return out;
}

struct Agreement {
    ErrorMetrics full, blocks;  // per pixel, and over 4 x 4 blocks
};

Agreement agreement(const Image& image, const Image& reference) {
    auto full = compareImages(image, reference);
    auto blocks = compareImages(downsample(image, 4), downsample(reference, 4));
    EXPECT_TRUE(full.ok() && blocks.ok());
    return {full.ok() ? *full : ErrorMetrics{}, blocks.ok() ? *blocks : ErrorMetrics{}};
}

void print(const char* what, const Agreement& a) {
    std::printf("%s: relRMSE %.4f, lit %.4f; 4x4 blocks: lit %.4f; mean ratio lit %.4f %.4f %.4f\n", what,
                a.full.relRmse, a.full.relRmseLit, a.blocks.relRmseLit, a.full.meanRatioLit[0], a.full.meanRatioLit[1],
                a.full.meanRatioLit[2]);
}

// irad (N = 2048, no clamp) against the reference (1024 spp) at 32 x 32, both deterministic.
// Measured (lavapipe): relRMSE_lit 0.28 per pixel, 0.084 over 4 x 4 blocks, lit mean ratios
// 0.973 / 0.989 / 0.998; the diffuse renderer on the same scene: 0.21 over blocks, lit mean
// ratios 0.89 / 0.90 / 0.89 (it misses the highlights and the glossy reflections). The bounds
// sit between the two: 0.13 over blocks, 4 % on the lit mean. (Most of the per-pixel figure is
// the reference's own noise, ~0.17 at 1024 spp against another seed, and the VPL splotches on
// the glossy blocks; the blocks decide.)
TEST(Specular, GlossyCornellBoxMatchesTheReference) {
    Scene scene = glossyCornellBox();
    RenderSettings s = small(32, 2048);
    s.shadowResolution = 256;
    s.clamp = 0;
    Image image = test::renderOrFail(scene, s);
    ReferenceSettings r;
    r.width = r.height = 32;
    r.samplesPerPixel = 1024;
    auto reference = renderReference(scene, r);
    ASSERT_TRUE(reference.ok()) << reference.message();
    Agreement a = agreement(image, *reference);
    print("glossy Cornell box, irad vs reference", a);
    s.brdf = BrdfModel::Diffuse;
    Agreement d = agreement(test::renderOrFail(scene, s), *reference);
    print("glossy Cornell box, irad --brdf diffuse vs reference", d);
    EXPECT_LT(a.blocks.relRmseLit, 0.13);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.full.meanRatioLit[c], 1.0, 0.04) << "channel " << c;
    EXPECT_GT(d.blocks.relRmseLit, 0.13) << "the test no longer tells the diffuse renderer apart";
}

}  // namespace
}  // namespace irad
