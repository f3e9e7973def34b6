// irad's own error estimate (irad/estimate.h, irad/replicated_render.h): the replicate
// statistics exactly, the estimate's agreement with compare's figure, and on the GPU that the
// estimate brackets the error it estimates.
//
// Why the brackets hold: with K replicates the estimated variance of a pixel is its true
// variance times chi-square(K - 1) / (K - 1); summed over the lit pixels the estimate's
// relative spread is at most 1 / sqrt(2 (K - 1)) (all pixels moving together, one splotch
// dominating) and far less when the pixels' errors are independent. At K = 16 that worst case is
// 0.18, so [0.67, 1.5] (the ratio true / estimated the estimate promises) is more than two
// standard deviations wide on either side even before the pixels average it down.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "irad/compare.h"
#include "irad/estimate.h"
#include "irad/reference.h"
#include "irad/replicated_render.h"
#include "irad/scene.h"
#include "render_helpers.h"

namespace irad {
namespace {

using test::sharedRenderer;

constexpr double kLowestRatio = 0.67, kHighestRatio = 1.5;

Image constantImage(uint32_t w, uint32_t h, float value) {
    Image image(w, h);
    for (size_t i = 0; i < image.rgba.size(); ++i) image.rgba[i] = i % 4 == 3 ? 1.0f : value;
    return image;
}

TEST(ReplicateStatistics, MeanAndStandardErrorOfKnownReplicates) {
    ReplicateStatistics s;
    for (float v : {1.0f, 2.0f, 3.0f, 4.0f}) ASSERT_TRUE(s.add(constantImage(3, 2, v)).ok());
    EXPECT_EQ(s.count(), 4u);
    // Mean 2.5; sample variance ((1.5^2 + 0.5^2) * 2) / 3 = 5/3; standard error sqrt(5/3 / 4).
    EXPECT_FLOAT_EQ(s.mean().pixel(2, 1)[0], 2.5f);
    EXPECT_FLOAT_EQ(s.standardError().pixel(1, 0)[2], float(std::sqrt(5.0 / 12.0)));
    EXPECT_FLOAT_EQ(s.standardError().pixel(1, 0)[3], 1.0f);
    EXPECT_FALSE(s.add(constantImage(2, 2, 1.0f)).ok());  // another size
}

TEST(ReplicateStatistics, NoEstimateFromOneReplicate) {
    ReplicateStatistics s;
    ASSERT_TRUE(s.add(constantImage(4, 4, 1.0f)).ok());
    EXPECT_FALSE(estimateRelRmseLit(s).ok());
    ASSERT_TRUE(s.add(constantImage(4, 4, 3.0f)).ok());
    auto e = estimateRelRmseLit(s);
    ASSERT_TRUE(e.ok()) << e.message();
    // Mean 2, standard error sqrt(2 / 2) = 1 in every pixel and channel: relRMSE_lit 1 / 2.
    EXPECT_NEAR(*e, 0.5, 1e-6);
}

// A camera that sees no light (the sealed rooms' dark side) renders black replicates: the
// estimate is 0, not an error.
TEST(ReplicateStatistics, BlackReplicatesEstimateZero) {
    ReplicateStatistics s;
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(s.add(constantImage(4, 4, 0.0f)).ok());
    auto e = estimateRelRmseLit(s);
    ASSERT_TRUE(e.ok()) << e.message();
    EXPECT_EQ(*e, 0.0);
}

// The estimate is compare's relRMSE_lit of an image that is off by exactly the standard error:
// one definition of the figure and of its lit set, not a copy.
TEST(ReplicateStatistics, EstimateIsComparesFigureOfAnImageOffByTheStandardError) {
    ReplicateStatistics s;
    for (int k = 0; k < 5; ++k) {
        Image r(16, 16);
        for (uint32_t y = 0; y < 16; ++y)
            for (uint32_t x = 0; x < 16; ++x) {
                float* p = r.pixel(x, y);
                // A bright "emitter" block the lit set leaves out, and a varying lit field.
                const float base = (x < 3 && y < 3) ? 100.0f : 0.2f + 0.05f * float(x);
                for (int c = 0; c < 3; ++c) p[c] = base * (1.0f + 0.1f * float((k * 7 + x + 3 * y + c) % 5) - 0.2f);
                p[3] = 1;
            }
        ASSERT_TRUE(s.add(r).ok());
    }
    Image shifted = s.mean(), error = s.standardError();
    for (size_t i = 0; i < shifted.rgba.size(); ++i)
        if (i % 4 != 3) shifted.rgba[i] += error.rgba[i];
    auto viaCompare = compareImages(shifted, s.mean());
    auto e = estimateRelRmseLit(s);
    ASSERT_TRUE(viaCompare.ok() && e.ok());
    EXPECT_NEAR(*e, viaCompare->relRmseLit, 1e-5 * viaCompare->relRmseLit);
    EXPECT_LT(viaCompare->litFraction, 1.0);  // the emitter block was left out
}

RenderSettings smallBox(uint32_t paths) {
    RenderSettings s;
    s.width = s.height = 32;
    s.paths = paths;
    s.shadowResolution = 64;
    return s;
}

std::unique_ptr<ReplicatedRender> replicated(const RenderSettings& s, uint32_t k) {
    auto r = sharedRenderer().beginReplicated(cornellBox(), s);
    EXPECT_TRUE(r.ok()) << r.message();
    if (!r) return nullptr;
    for (uint32_t i = 0; i < k; ++i) {
        Status st = (*r)->addReplicate();
        EXPECT_TRUE(st.ok()) << st.message();
    }
    EXPECT_EQ(sharedRenderer().validationErrors(), 0u);
    return std::move(*r);
}

// No reference needed: two independent replicated renders A and B differ by a field whose
// variance is the sum of their estimated variances, so relRMSE_lit(A, B)^2 must be close to
// E_A^2 + E_B^2. Replicates that shared their points (one seed for all) would estimate 0.
TEST(ReplicatedRender, TwoIndependentRendersDifferByTheirEstimates) {
    constexpr uint32_t kReplicates = 16;
    RenderSettings a = smallBox(32), b = smallBox(32);
    b.seed = 1;  // the other render's replicates get other seeds
    auto ra = replicated(a, kReplicates), rb = replicated(b, kReplicates);
    ASSERT_TRUE(ra && rb);
    auto ea = ra->estimate(), eb = rb->estimate();
    ASSERT_TRUE(ea.ok() && eb.ok());
    auto ia = ra->image(), ib = rb->image();
    auto diff = compareImages(*ia, *ib);
    ASSERT_TRUE(diff.ok()) << diff.message();
    const double predicted = std::sqrt(*ea * *ea + *eb * *eb);
    ASSERT_GT(predicted, 0);
    const double ratio = diff->relRmseLit / predicted;
    std::printf("observed %.4g, estimated %.4g, ratio %.3f\n", diff->relRmseLit, predicted, ratio);
    EXPECT_GE(ratio, kLowestRatio) << "observed " << diff->relRmseLit << ", estimated " << predicted;
    EXPECT_LE(ratio, kHighestRatio) << "observed " << diff->relRmseLit << ", estimated " << predicted;
    EXPECT_EQ(ra->replicates(), kReplicates);
    EXPECT_EQ(ra->stats().pathCount, uint64_t(kReplicates) * 32);
}

// Against the path tracer: the estimate of a fixed-N Halton render (K replicates of N / K
// paths, as irad render makes it) brackets that render's true error. At N = 128 the error is
// ~0.3, where the clamp's bias (~1 %, which no replicate sees) and the 4096-spp reference's
// own noise (~0.03 at 32^2) are below a tenth of it.
TEST(ReplicatedRender, EstimateBracketsTheTrueErrorOfAFixedRender) {
    constexpr uint32_t kPaths = 128, kReplicates = 16;
    RenderSettings s = smallBox(kPaths);
    Image fixed = test::renderOrFail(cornellBox(), s);
    ReferenceSettings r;
    r.width = r.height = 32;
    r.samplesPerPixel = 4096;
    r.seed = 3;
    auto reference = renderReference(cornellBox(), r);
    ASSERT_TRUE(reference.ok()) << reference.message();
    auto truth = compareImages(fixed, *reference);
    ASSERT_TRUE(truth.ok());
    RenderSettings each = s;
    each.paths = kPaths / kReplicates;
    auto rr = replicated(each, kReplicates);
    ASSERT_TRUE(rr);
    auto e = rr->estimate();
    ASSERT_TRUE(e.ok()) << e.message();
    const double ratio = truth->relRmseLit / *e;
    std::printf("true %.4g, estimated %.4g, ratio %.3f\n", truth->relRmseLit, *e, ratio);
    EXPECT_GE(ratio, kLowestRatio) << "true " << truth->relRmseLit << ", estimated " << *e;
    EXPECT_LE(ratio, kHighestRatio) << "true " << truth->relRmseLit << ", estimated " << *e;
}

// Replicates are whole renders of independent walks: replicate 0 of a replicated render is the
// plain render of replicateSettings(settings, 0), bit for bit, where both have the same passes
// (one VPL a pass: more passes than either minimum) and replicate 0 takes its jitters from the
// start of the sequence, as a plain render does.
TEST(ReplicatedRender, FirstReplicateIsThePlainRenderOfItsSettings) {
    RenderSettings s = smallBox(16);
    s.vplsPerBatch = 1;
    auto rr = replicated(s, 1);
    ASSERT_TRUE(rr);
    Image plain = test::renderOrFail(cornellBox(), ReplicatedRender::replicateSettings(s, 0));
    auto mean = rr->image();
    ASSERT_TRUE(mean.ok());
    EXPECT_EQ(mean->rgba, plain.rgba);
    EXPECT_EQ(ReplicatedRender::replicateSettings(s, 0).sampler, SamplerKind::Scrambled);
    EXPECT_NE(ReplicatedRender::replicateSettings(s, 0).seed, ReplicatedRender::replicateSettings(s, 1).seed);
    s.sampler = SamplerKind::Random;
    EXPECT_EQ(ReplicatedRender::replicateSettings(s, 3).sampler, SamplerKind::Random);
}

// The walk of n paths makes the levels with floor(rho-bar^j n) >= 1: pathsForTruncation gives
// the fewest paths whose missing series rho-bar^L is within a bound, checked against the
// schedule a replicate really made (the furnace: rho = 0.8 exactly, every path continues).
TEST(ReplicatedRender, PathsForTruncationBoundTheLevelsLeftOut) {
    constexpr double kBound = 0.02;
    const uint32_t paths = ReplicatedRender::pathsForTruncation(0.8, kBound);
    for (uint32_t n : {paths, paths - 1}) {
        RenderSettings s;
        s.width = s.height = 8;
        s.shadowResolution = 8;
        s.paths = n;
        auto r = sharedRenderer().beginReplicated(furnaceSphere(0.8f, 1.0f, 8), s);
        ASSERT_TRUE(r.ok()) << r.message();
        ASSERT_TRUE((*r)->addReplicate().ok());
        EXPECT_NEAR((*r)->meanAlbedo(), 0.8, 1e-4);
        if (n == paths) EXPECT_LE((*r)->truncatedLightFraction(), kBound) << n << " paths";
        else EXPECT_GT((*r)->truncatedLightFraction(), kBound) << n << " paths";
    }
}

}  // namespace
}  // namespace irad
