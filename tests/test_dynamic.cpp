// Dynamic environments (irad/dynamic.h, walk/fixed_length_walk.h): the fixed-length walk's
// levels and powers, the generation history and its weights, Embree instance updates against
// a rebuild, and on the renderer: a static scene in dynamic mode against the static render, a
// light that jumps, and a moving instance.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numeric>

#include "irad/animation.h"
#include "irad/compare.h"
#include "irad/dynamic.h"
#include "render_helpers.h"
#include "lights/light_sampler.h"
#include "scene/ray_scene.h"
#include "scene/scene_geometry.h"
#include "walk/fixed_length_walk.h"

using namespace irad;

namespace {

// The animated Cornell box with only a light that jumps: 15 cm left of the centre until
// t = 1 s, then 15 cm right (STEP); the block stays.
Scene jumpingLightBox() {
    Scene scene = animatedCornellBox();
    scene.source = "Cornell box, jumping light";
    AnimationChannel jump;
    jump.node = 1;
    jump.path = AnimationPath::Translation;
    jump.interpolation = Interpolation::Step;
    jump.times = {0.0f, 1.0f};
    const Vec3 c = scene.nodes[1].translation;
    jump.values = {c.x - 0.15f, c.y, c.z, c.x + 0.15f, c.y, c.z};
    scene.animations[0].channels = {jump};
    return scene;
}

// Only the short block moves (the built-in slide and turn).
Scene movingBlockBox() {
    Scene scene = animatedCornellBox();
    scene.source = "Cornell box, moving block";
    auto& channels = scene.animations[0].channels;
    channels.erase(channels.begin());  // the light's swing
    return scene;
}

Scene posedAt(Scene scene, double t) {
    EXPECT_TRUE(poseScene(scene, t).ok());
    scene.animations.clear();
    scene.nodes.clear();
    return scene;
}

DynamicSettings smallDynamic(uint32_t pathsPerFrame = 16) {
    DynamicSettings s;
    s.render.width = s.render.height = 32;
    s.render.shadowResolution = 32;
    s.pathsPerFrame = pathsPerFrame;
    return s;
}

std::unique_ptr<DynamicRenderer> beginOrFail(const Scene& scene, const DynamicSettings& s) {
    auto dyn = test::sharedRenderer().beginDynamic(scene, s);
    EXPECT_TRUE(dyn.ok()) << dyn.message();
    return dyn.ok() ? std::move(*dyn) : nullptr;
}

Image frameOrFail(DynamicRenderer& dyn, double t, FrameStats* stats = nullptr) {
    auto image = dyn.renderFrame(t, stats);
    EXPECT_TRUE(image.ok()) << image.message();
    EXPECT_EQ(test::sharedRenderer().validationErrors(), 0u);
    return image.ok() ? *image : Image();
}

ErrorMetrics compareOrFail(const Image& image, const Image& reference) {
    auto e = compareImages(image, reference);
    EXPECT_TRUE(e.ok()) << e.message();
    return e.ok() ? *e : ErrorMetrics{};
}

}  // namespace

TEST(FixedLengthWalk, MaxLevelIsKellersFormula) {
    EXPECT_EQ(fixedWalkMaxLevel(256, 0.5), 8) << "0.5^8 = 1/256 exactly";
    EXPECT_EQ(fixedWalkMaxLevel(257, 0.5), 9);
    EXPECT_EQ(fixedWalkMaxLevel(1000, 0.6), 14) << "ceil(6.908 / 0.511) = ceil(13.52)";
    EXPECT_EQ(fixedWalkMaxLevel(1, 0.6), 0);
    EXPECT_EQ(fixedWalkMaxLevel(1000, 0.0), 0) << "black scene: direct light only";
    EXPECT_EQ(fixedWalkMaxLevel(1000, 1.0), kMaxFixedLevel) << "rho-bar clamped below 1, then capped";
}

// In the closed furnace sphere no path escapes and every surface has the same albedo, so each
// of the M paths leaves exactly one VPL per level and level j carries Le A rho^j in total.
TEST(FixedLengthWalk, EveryPathMakesExactlyLmaxReflections) {
    const float rho = 0.5f, le = 1.0f;
    Scene scene = furnaceSphere(rho, le, 32);
    SceneGeometry geometry(scene);
    auto rays = RayScene::build(geometry);
    ASSERT_TRUE(rays.ok()) << rays.message();
    LightSampler lights(geometry);
    FixedWalkSettings s;
    s.firstPath = 64;  // a window of the sequence, as a later generation reads it
    s.paths = 64;
    s.maxLevel = fixedWalkMaxLevel(s.paths * 8, geometry.meanAlbedo());
    ASSERT_EQ(s.maxLevel, 9);
    WalkResult walk = fixedLengthWalk(geometry, **rays, lights, s);
    ASSERT_EQ(walk.vplsAtLevel.size(), size_t(s.maxLevel + 1));
    EXPECT_EQ(walk.vpls.size(), s.paths * size_t(s.maxLevel + 1));
    const double area = geometry.surfaceArea();
    for (int j = 0; j <= s.maxLevel; ++j) {
        EXPECT_EQ(walk.vplsAtLevel[size_t(j)], s.paths) << "level " << j;
        EXPECT_NEAR(walk.powerAtLevel[size_t(j)].x / (le * area * std::pow(rho, j)), 1.0, 1e-4) << "level " << j;
    }
    EXPECT_EQ(walk.raysTraced, s.paths * uint64_t(s.maxLevel));
}

TEST(DynamicWalk, WeightsSumToOneAndGenerationsSlide) {
    Scene scene = cornellBox();
    DynamicWalkSettings s;
    s.pathsPerFrame = 8;
    auto walk = DynamicWalk::create(scene, s);
    ASSERT_TRUE(walk.ok()) << walk.message();
    DynamicWalk& w = **walk;
    const uint32_t f = w.framesOfHistory();
    EXPECT_EQ(int(f), w.maxLevel()) << "default F = l_max";
    EXPECT_EQ(w.maxLevel(), fixedWalkMaxLevel(8 * f, w.meanAlbedo())) << "l_max for N = M F";
    for (uint32_t k = 0; k < f + 3; ++k) {
        ASSERT_TRUE(w.advance(scene, 0.1 * k).ok());
        const auto weights = w.weights();
        EXPECT_EQ(weights.size(), std::min(k + 1, f));
        EXPECT_NEAR(std::accumulate(weights.begin(), weights.end(), 0.0), 1.0, 1e-12) << "frame " << k;
        for (double x : weights) EXPECT_DOUBLE_EQ(x, weights[0]);
        EXPECT_EQ(w.generations().back().firstPath, 8u * k) << "consecutive windows of the sequence";
        EXPECT_EQ(w.generations().front().frame, k + 1 > f ? k + 1 - f : 0u);
        for (const Generation& g : w.generations())
            for (const Vpl& v : g.vpls) ASSERT_LE(v.level, uint32_t(w.maxLevel()));
    }
    EXPECT_GT(w.vplsDropped(), 0u) << "the oldest generation left";
    EXPECT_TRUE(w.movedInstances().empty());
}

TEST(DynamicWalk, HammersleyIsRefused) {
    DynamicWalkSettings s;
    s.sampler = SamplerKind::Hammersley;
    auto walk = DynamicWalk::create(cornellBox(), s);
    ASSERT_FALSE(walk.ok());
    EXPECT_NE(walk.message().find("sequence"), std::string::npos) << walk.message();
}

// The light jumps 30 cm at t = 1 s. Every frame traces one generation in the state of its
// time; a frame's history reaches back F - 1 frames, so once l_max = F frames have been traced
// after the jump no VPL of a path that started at the old position is left, and F - 1 frames
// after it one generation (the last one before the jump) still is.
TEST(DynamicWalk, AfterLmaxFramesNoVplFromTheOldLightPositionRemains) {
    Scene scene = jumpingLightBox();
    DynamicWalkSettings s;
    s.pathsPerFrame = 16;
    Scene first = posedAt(scene, 0.0);
    auto walk = DynamicWalk::create(first, s);
    ASSERT_TRUE(walk.ok()) << walk.message();
    DynamicWalk& w = **walk;
    const uint32_t lmax = uint32_t(w.maxLevel());
    ASSERT_EQ(w.framesOfHistory(), lmax);
    const float oldX = 0.278f - 0.15f, newX = 0.278f + 0.15f, halfWidth = 0.065f + 1e-4f;
    auto level0OnOldLight = [&] {
        uint64_t n = 0;
        for (const Generation& g : w.generations())
            for (const Vpl& v : g.vpls)
                if (v.level == 0 && std::abs(v.position.x - oldX) <= halfWidth) ++n;
        return n;
    };
    auto generationsBeforeJump = [&] {
        uint32_t n = 0;
        for (const Generation& g : w.generations()) n += g.time < 1.0 ? 1 : 0;
        return n;
    };
    // Warm up with a full history at the old position: frames at t = 0, 0.05, ... < 1.
    const double dt = 1.0 / 20.0;
    uint32_t frame = 0;
    for (; frame < 20; ++frame) ASSERT_TRUE(w.advance(posedAt(scene, frame * dt), frame * dt).ok());
    ASSERT_EQ(generationsBeforeJump(), lmax);
    ASSERT_GT(level0OnOldLight(), 0u);
    for (uint32_t k = 1; k <= lmax; ++k, ++frame) {
        const double t = frame * dt;  // >= 1: the light is at its new position
        ASSERT_TRUE(w.advance(posedAt(scene, t), t).ok());
        EXPECT_EQ(generationsBeforeJump(), lmax - k) << k << " frames after the jump";
        if (k < lmax) {
            EXPECT_GT(level0OnOldLight(), 0u) << k << " frames after the jump";
        }
    }
    EXPECT_EQ(level0OnOldLight(), 0u) << "l_max frames after the jump";
    uint64_t onNew = 0, level0 = 0;
    for (const Generation& g : w.generations())
        for (const Vpl& v : g.vpls)
            if (v.level == 0) {
                ++level0;
                onNew += std::abs(v.position.x - newX) <= halfWidth ? 1 : 0;
            }
    EXPECT_EQ(onNew, level0) << "every direct-light VPL lies on the light where it is now";
}

// Embree's instances moved in place must answer every ray as a ray scene built from scratch
// in the new state does, including an instance flattened to zero scale and restored.
TEST(RaySceneUpdate, MovedInstancesMatchARebuild) {
    Scene animatedBox = animatedCornellBox();
    Scene at0 = posedAt(animatedBox, 0.0), at2 = posedAt(animatedBox, 2.0);
    SceneGeometry g0(at0), g2(at2);
    auto moved = RayScene::build(g0, RayScene::Motion::Movable);
    auto fresh = RayScene::build(g2);
    ASSERT_TRUE(moved.ok() && fresh.ok());
    ASSERT_TRUE((*moved)->updateInstanceTransforms(g2, {1, 2}).ok());
    auto compare = [](const RayScene& a, const RayScene& b, glm::vec3 centre) {
        int hits = 0, mismatches = 0;
        for (int i = 0; i < 4096; ++i) {
            // Rays from a point inside the box in a spiral of directions.
            double z = 1.0 - 2.0 * (i + 0.5) / 4096.0, phi = i * 2.399963229728653;
            double r = std::sqrt(1 - z * z);
            glm::vec3 d(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
            RayHit ha = a.intersect(centre, d), hb = b.intersect(centre, d);
            hits += ha.hit;
            if (ha.hit != hb.hit || ha.instance != hb.instance || ha.primitive != hb.primitive ||
                ha.triangle != hb.triangle || std::abs(ha.t - hb.t) > 1e-5f)
                ++mismatches;
        }
        EXPECT_GT(hits, 3000);
        return mismatches;
    };
    const glm::vec3 centre(0.2f, 0.3f, 0.3f);
    EXPECT_EQ(compare(**moved, **fresh, centre), 0);

    Scene flat = at2;
    flat.instances[2].transform.m[5] = 0.0f;  // the block squashed to zero height
    SceneGeometry gFlat(flat);
    ASSERT_TRUE((*moved)->updateInstanceTransforms(gFlat, {2}).ok());
    // Movable like `moved`: the squashed block's top and bottom coincide, and which of two
    // faces at one distance a ray reports depends on how the BVH was built.
    auto freshFlat = RayScene::build(gFlat, RayScene::Motion::Movable);
    ASSERT_TRUE(freshFlat.ok());
    EXPECT_EQ(compare(**moved, **freshFlat, centre), 0);
    ASSERT_TRUE((*moved)->updateInstanceTransforms(g2, {2}).ok());
    EXPECT_EQ(compare(**moved, **fresh, centre), 0);
}

// A static ray scene copies the meshes of one instance into world space; it answers as the
// instanced (movable) one does, and refuses to move.
TEST(RaySceneUpdate, StaticSceneAnswersAsMovableAndRefusesToMove) {
    Scene box = posedAt(animatedCornellBox(), 1.0);
    SceneGeometry g(box);
    auto movable = RayScene::build(g, RayScene::Motion::Movable);
    auto fixed = RayScene::build(g);
    ASSERT_TRUE(movable.ok() && fixed.ok());
    std::vector<glm::vec3> origins, directions;
    for (int i = 0; i < 1000; ++i) {
        double z = 1.0 - 2.0 * (i + 0.5) / 1000.0, phi = i * 2.399963229728653, r = std::sqrt(1 - z * z);
        origins.push_back(glm::vec3(0.25f, 0.3f, 0.3f));
        directions.push_back(glm::vec3(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z)));
    }
    std::vector<RayHit> packets(origins.size());
    (*fixed)->intersect(origins.data(), directions.data(), origins.size(), packets.data());
    int hits = 0;
    for (size_t i = 0; i < origins.size(); ++i) {
        RayHit a = (*movable)->intersect(origins[i], directions[i]), b = (*fixed)->intersect(origins[i], directions[i]);
        const RayHit& c = packets[i];
        hits += a.hit;
        ASSERT_EQ(a.hit, b.hit);
        ASSERT_EQ(a.hit, c.hit);
        if (!a.hit) continue;
        EXPECT_EQ(a.instance, b.instance);
        EXPECT_EQ(a.primitive, b.primitive);
        EXPECT_EQ(a.triangle, b.triangle);
        EXPECT_NEAR(a.t, b.t, 1e-5f);
        EXPECT_EQ(c.instance, b.instance);
        EXPECT_EQ(c.primitive, b.primitive);
        EXPECT_EQ(c.triangle, b.triangle);
        EXPECT_NEAR(c.t, b.t, 1e-5f);
    }
    EXPECT_GT(hits, 700);  // the box is open at the front
    Status moved = (*fixed)->updateInstanceTransforms(g, {1});
    EXPECT_FALSE(moved.ok());
}

TEST(FramePath, FormatsOneIntegerConversion) {
    EXPECT_EQ(framePath("out_%04d.exr", 7).value(), "out_0007.exr");
    EXPECT_EQ(framePath("f%d.exr", 12345).value(), "f12345.exr");
    EXPECT_EQ(framePath("100%%_%3d.png", 5).value(), "100%_  5.png");
    EXPECT_FALSE(framePath("out.exr", 1).ok());
    EXPECT_FALSE(framePath("%d_%d.exr", 1).ok());
    EXPECT_FALSE(framePath("out_%s.exr", 1).ok());
}

// A converged render of a static scene to measure against: the renderer's own estimate with
// 2048 paths (14 times the dynamic tests' N = 144).
Image convergedRender(const Scene& scene, const DynamicSettings& s) {
    RenderSettings rs = s.render;
    rs.paths = 2048;
    return test::renderOrFail(scene, rs);
}

// The furnace: inside a closed sphere of albedo rho and emission Le every VPL lights every
// point alike, so each generation alone (1/M normalisation) and every superposition of them
// must give Le (1 + rho + ... + rho^(l_max + 1)) everywhere, as exactly as the static render
// gives its furnace value (test_session: 1 %). Measured: within 0.6 % in every frame.
TEST(DynamicRender, FurnaceFramesCarryTheExactEnergy) {
    const float rho = 0.5f;
    DynamicSettings s = smallDynamic();
    s.render.width = s.render.height = 24;
    auto dyn = beginOrFail(furnaceSphere(rho, 1.0f, 32), s);
    ASSERT_TRUE(dyn);
    const int lmax = dyn->maxLevel();
    EXPECT_EQ(lmax, 7) << "rho-bar 0.5, M = 16: F = l_max = 7, N = 112";
    const double expected = (1.0 - std::pow(double(rho), lmax + 2)) / (1.0 - rho);
    for (uint32_t k = 0; k < dyn->framesOfHistory() + 1; ++k) {
        Image image = frameOrFail(*dyn, 0.0);
        EXPECT_NEAR(test::meanRadiance(image) / expected, 1.0, 0.01) << "frame " << k;
    }
}

// A static scene in dynamic mode: after F frames the superposition is the fixed-length
// estimate with N = M F paths (M = 16, F = l_max = 9, N = 144), which estimates the image
// `render` estimates with N paths. Both are measured against a 2048-path render. At 32x32
// their error is VPL noise plus edge aliasing: the static render has 16 jittered passes, the
// superposed frames 9 x 16 different ones. Measured: relRMSE_lit 0.13 (dynamic; 0.15 and 0.16
// with two scrambled seeds) against 0.41 (static), lit mean ratio 0.99. Bounds: relRMSE_lit
// below 0.25, no more than the static render's own, lit mean within 3 %.
TEST(DynamicRender, StaticSceneConvergesToTheStaticRender) {
    Scene scene = cornellBox();
    DynamicSettings s = smallDynamic();
    auto dyn = beginOrFail(scene, s);
    ASSERT_TRUE(dyn);
    const uint32_t f = dyn->framesOfHistory();
    EXPECT_EQ(f, 9u);
    Image image;
    for (uint32_t k = 0; k < f; ++k) {
        image = frameOrFail(*dyn, k / 24.0);
        const auto& w = dyn->frameWeights();
        EXPECT_EQ(w.size(), k + 1);
        EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.0), 1.0, 1e-12) << "frame weights sum to 1";
    }
    RenderSettings rs = s.render;
    rs.paths = s.pathsPerFrame * f;
    Image staticImage = test::renderOrFail(scene, rs);
    Image converged = convergedRender(scene, s);
    ErrorMetrics e = compareOrFail(image, converged);
    const double staticError = compareOrFail(staticImage, converged).relRmseLit;
    EXPECT_LT(e.relRmseLit, 0.25);
    EXPECT_LE(e.relRmseLit, staticError);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(e.meanRatioLit[size_t(c)], 1.0, 0.03) << "channel " << c;
    // One more frame slides the window by M paths: the same estimate, within the same bound.
    Image next = frameOrFail(*dyn, f / 24.0);
    EXPECT_LT(compareOrFail(next, converged).relRmseLit, 0.25);
    EXPECT_EQ(dyn->frameWeights().size(), f);
}

// The first frame shows just one generation: the superposition of one frame is that frame.
TEST(DynamicRender, FirstFrameIsOneGenerationAlone) {
    DynamicSettings s = smallDynamic(4);
    s.framesOfHistory = 3;
    auto dyn = beginOrFail(cornellBox(), s);
    ASSERT_TRUE(dyn);
    EXPECT_EQ(dyn->framesOfHistory(), 3u);
    FrameStats stats;
    Image first = frameOrFail(*dyn, 0.0, &stats);
    EXPECT_EQ(stats.frame, 0u);
    EXPECT_EQ(stats.framesSuperposed, 1u);
    EXPECT_EQ(stats.vplsInHistory, stats.vplsReplaced);
    EXPECT_GT(stats.vplsReplaced, 0u);
    EXPECT_LE(stats.vplsReplaced, 4u * uint64_t(dyn->maxLevel() + 1));
    ASSERT_EQ(dyn->frameWeights().size(), 1u);
    EXPECT_DOUBLE_EQ(dyn->frameWeights()[0], 1.0);
    EXPECT_TRUE(test::allFinite(first));
    for (int k = 1; k < 5; ++k) frameOrFail(*dyn, 0.0, &stats);
    EXPECT_EQ(stats.framesSuperposed, 3u);
    EXPECT_GT(stats.vplsDropped, 0u);
}

// The rendered side of the jump: l_max frames after it the image is as close to a converged
// render of the new state as a static scene's dynamic image is to its own (measured 0.21;
// bound 0.30), while the first frame after it, 8/9 of whose weight still shows the old light
// (seen directly, too), is far off (measured 13.7).
TEST(DynamicRender, LightJumpIsForgottenAfterLmaxFrames) {
    Scene scene = jumpingLightBox();
    DynamicSettings s = smallDynamic();
    auto dyn = beginOrFail(scene, s);
    ASSERT_TRUE(dyn);
    const uint32_t f = dyn->framesOfHistory();
    Image after = convergedRender(posedAt(scene, 2.0), s);
    const double dt = 1.0 / 24.0;
    uint32_t frame = 0;
    for (; frame * dt < 1.0; ++frame) frameOrFail(*dyn, frame * dt);
    Image firstAfter = frameOrFail(*dyn, frame++ * dt);
    const double errorFirst = compareOrFail(firstAfter, after).relRmseLit;
    Image image;
    for (uint32_t k = 1; k < f; ++k) image = frameOrFail(*dyn, frame++ * dt);
    const double errorLast = compareOrFail(image, after).relRmseLit;
    EXPECT_LT(errorLast, 0.30);
    EXPECT_GT(errorFirst, 4.0 * errorLast) << "last " << errorLast;
}

// A moving instance: with F = 1 the frame is the posed scene alone, so the Vulkan draws and
// Embree must both be where the animation put the block: the frame is closer to a converged
// render of that pose than to one of the rest pose (measured relRMSE_lit 0.24 against 0.57;
// a block left at rest in either would make it the other way round).
TEST(DynamicRender, MovingInstanceIsDrawnWhereTheAnimationPutsIt) {
    Scene scene = movingBlockBox();
    DynamicSettings s = smallDynamic(64);
    s.framesOfHistory = 1;
    auto dyn = beginOrFail(scene, s);
    ASSERT_TRUE(dyn);
    FrameStats stats;
    frameOrFail(*dyn, 0.0, &stats);
    EXPECT_EQ(stats.instancesMoved, 0u);
    Image moved = frameOrFail(*dyn, 2.0, &stats);
    EXPECT_EQ(stats.instancesMoved, 1u);
    Image posed = convergedRender(posedAt(scene, 2.0), s);
    Image rest = convergedRender(posedAt(scene, 0.0), s);
    const double toPosed = compareOrFail(moved, posed).relRmseLit, toRest = compareOrFail(moved, rest).relRmseLit;
    EXPECT_LT(toPosed, 0.6 * toRest) << "posed " << toPosed << ", rest " << toRest;
}
