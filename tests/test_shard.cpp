// Sharded rendering (irad/shard.h): K parts of one render, summed and resolved, are the unsharded
// render up to the order of float additions; parts are disjoint and cover every VPL and pass;
// part files keep their data exactly and are refused when they are not whole; a sum of parts
// refuses a duplicated, missing or foreign part.
#include <gtest/gtest.h>

#include <cstdio>
#include <unistd.h>
#include <string>
#include <vector>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>

#include "irad/compare.h"
#include "irad/image.h"
#include "irad/shard.h"
#include "render_helpers.h"
#include "test_support.h"

using namespace irad;

namespace {

struct Case {
    const char* name;
    Scene (*scene)();
    uint32_t shards;
    uint32_t interleave;
    VplPlacement placement;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

Scene cornell() { return cornellBox(); }
Scene pointLight() { return pointLightSphere(0.5f, 3.14159265f, 16); }
Scene punctualLights() {
    auto s = loadGltf(test::dataPath("gltf/valid/punctual_lights.gltf"));
    EXPECT_TRUE(s.ok()) << s.message();
    return s.ok() ? *s : cornellBox();
}

RenderSettings settingsFor(const Case& c) {
    RenderSettings s;
    s.width = 40;
    s.height = 32;  // not square: rows and columns are not interchangeable
    s.paths = 96;
    s.shadowResolution = 16;
    s.vplsPerBatch = 8;  // more passes than shards in most cases, some shards of unequal length
    s.interleave = c.interleave;
    s.placement = c.placement;
    return s;
}

std::vector<RenderPart> renderParts(const Scene& scene, const RenderSettings& s, uint32_t shards) {
    std::vector<RenderPart> parts;
    for (uint32_t k = 0; k < shards; ++k) {
        auto part = test::sharedRenderer().renderPart(scene, s, Shard{k, shards});
        EXPECT_TRUE(part.ok()) << part.message();
        if (!part) return {};
        parts.push_back(std::move(*part));
    }
    EXPECT_EQ(test::sharedRenderer().validationErrors(), 0u);
    return parts;
}

Result<RenderPart> sumOf(const std::vector<RenderPart>& parts) {
    PartSum sum;
    for (size_t i = 0; i < parts.size(); ++i)
        if (Status s = sum.add(parts[i], "part_" + std::to_string(i) + ".exr"); !s) return s;
    return sum.result();
}

class ShardedRender : public ::testing::TestWithParam<Case> {};

// The accumulation is a sum over passes; the parts split the passes, so their sum is the same
// sum in another order. Float32 rounding of a few dozen terms differs by ~1e-7 relative.
TEST_P(ShardedRender, PartsTileTheRenderAndMergeToIt) {
    const Case& c = GetParam();
    const Scene scene = c.scene();
    const RenderSettings s = settingsFor(c);
    RenderStats stats;
    const Image whole = test::renderOrFail(scene, s, &stats);
    std::vector<RenderPart> parts = renderParts(scene, s, c.shards);
    ASSERT_EQ(parts.size(), c.shards);
    auto sum = sumOf(parts);
    ASSERT_TRUE(sum.ok()) << sum.message();
    auto merged = test::sharedRenderer().resolvePart(*sum);
    ASSERT_TRUE(merged.ok()) << merged.message();
    EXPECT_EQ(test::sharedRenderer().validationErrors(), 0u);
    auto m = compareImages(*merged, whole);
    ASSERT_TRUE(m.ok()) << m.message();
    EXPECT_LE(m->relRmse, 1e-5) << c.name;
    EXPECT_GT(test::meanRadiance(whole), 0.0);
    // Alpha (coverage) is summed too.
    double alphaMerged = 0, alphaWhole = 0;
    for (size_t i = 3; i < whole.rgba.size(); i += 4) {
        alphaMerged += merged->rgba[i];
        alphaWhole += whole.rgba[i];
    }
    EXPECT_NEAR(alphaMerged, alphaWhole, 1e-4 * alphaWhole);
    EXPECT_EQ(sum->vplCount, stats.vplCount);

    // The parts are disjoint and cover the render: the pass ranges tile [0, P), the VPL counts
    // add up, every part knows the same totals, and a part's VPLs are the VPLs of its passes.
    const uint32_t passes = parts[0].passes;
    const uint64_t total = parts[0].totalVplCount;
    uint32_t nextPass = 0;
    uint64_t vpls = 0;
    for (const RenderPart& p : parts) {
        EXPECT_EQ(p.passes, passes);
        EXPECT_EQ(p.totalVplCount, total);
        EXPECT_EQ(p.vplSetHash, parts[0].vplSetHash);
        EXPECT_EQ(p.identity, parts[0].identity);
        EXPECT_EQ(p.firstPass, nextPass);
        nextPass += p.passCount;
        // VPL i is in pass i mod P: passes p < total mod P hold one more.
        uint64_t expected = 0;
        for (uint32_t q = p.firstPass; q < p.firstPass + p.passCount; ++q)
            expected += total / passes + (q < total % passes ? 1 : 0);
        EXPECT_EQ(p.vplCount, expected);
        vpls += p.vplCount;
    }
    EXPECT_EQ(nextPass, passes);
    EXPECT_EQ(vpls, total);
    size_t empty = 0;
    for (const RenderPart& p : parts) empty += p.passCount == 0 ? 1 : 0;
    EXPECT_EQ(empty, c.shards > passes ? c.shards - passes : 0u) << passes << " passes";
    // With interleaving exactly one part, the one that drew the render's last pass, carries the
    // G-buffer the resolve's filter reads.
    size_t carriers = 0;
    for (const RenderPart& p : parts) carriers += p.gbuffer.empty() ? 0 : 1;
    EXPECT_EQ(carriers, c.interleave > 1 ? 1u : 0u);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ShardedRender,
    ::testing::Values(Case{"cornell_3", cornell, 3, 1, VplPlacement::Light},
                      Case{"cornell_interleave4_5", cornell, 5, 4, VplPlacement::Light},
                      Case{"cornell_interleave2_2", cornell, 2, 2, VplPlacement::Light},
                      // More shards than passes: some parts are empty (zero) and still count.
                      Case{"cornell_more_shards_than_passes", cornell, 30, 1, VplPlacement::Light},
                      Case{"cornell_view_placement_4", cornell, 4, 1, VplPlacement::View},
                      Case{"point_light_3", pointLight, 3, 1, VplPlacement::Light},
                      Case{"punctual_gltf_4", punctualLights, 4, 1, VplPlacement::Light}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

TEST(Shard, ParsesKOfK) {
    auto s = parseShard("3/8");
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_EQ(s->index, 3u);
    EXPECT_EQ(s->count, 8u);
    for (const char* bad : {"8/8", "-1/8", "1/0", "1", "/8", "1/", "a/b", "1/8x", "1/2000000", " 1/8"})
        EXPECT_FALSE(parseShard(bad).ok()) << bad;
}

TEST(Shard, AShardOutsideItsCountIsRefused) {
    RenderSettings s;
    s.width = s.height = 8;
    s.paths = 8;
    s.shadowResolution = 8;
    auto part = test::sharedRenderer().renderPart(cornellBox(), s, Shard{4, 4});
    ASSERT_FALSE(part.ok());
    EXPECT_TRUE(test::contains(part.message(), "4/4")) << part.message();
}

// One shard's part alone is not the image: the test above would notice parts that each held the
// whole render, or a merge that resolved only one of them.
TEST(Shard, OnePartAloneHoldsOnlyItsShare) {
    Case c{"cornell", cornell, 4, 1, VplPlacement::Light};
    std::vector<RenderPart> parts = renderParts(c.scene(), settingsFor(c), 4);
    ASSERT_EQ(parts.size(), 4u);
    const double whole = [&] {
        auto sum = sumOf(parts);
        return sum.ok() ? test::meanRadiance(sum->accumulation) : 0.0;
    }();
    for (const RenderPart& p : parts) {
        const double share = test::meanRadiance(p.accumulation) / whole;
        EXPECT_GT(share, 0.1);
        EXPECT_LT(share, 0.45);
    }
}

class PartFiles : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        Case c{"cornell_interleave", cornell, 3, 2, VplPlacement::Light};
        parts_ = new std::vector<RenderPart>(renderParts(c.scene(), settingsFor(c), 3));
    }
    static void TearDownTestSuite() { delete parts_; }
    static const std::vector<RenderPart>& parts() { return *parts_; }
    static std::vector<RenderPart>* parts_;
};
std::vector<RenderPart>* PartFiles::parts_ = nullptr;

bool sameImage(const Image& a, const Image& b) {
    return a.width == b.width && a.height == b.height && a.rgba == b.rgba;
}

TEST_F(PartFiles, RoundTripKeepsEveryValueAndTheIdentity) {
    ASSERT_EQ(parts().size(), 3u);
    for (size_t i = 0; i < parts().size(); ++i) {
        const RenderPart& p = parts()[i];
        RenderPart withScene = p;
        withScene.identity["scene-hash"] = "0123456789abcdef";
        const std::string path = test::outputPath("shard_roundtrip_" + std::to_string(i) + ".exr");
        ASSERT_TRUE(writePart(withScene, path).ok());
        auto back = readPart(path);
        ASSERT_TRUE(back.ok()) << back.message();
        EXPECT_EQ(back->shard.index, p.shard.index);
        EXPECT_EQ(back->shard.count, p.shard.count);
        EXPECT_EQ(back->passes, p.passes);
        EXPECT_EQ(back->firstPass, p.firstPass);
        EXPECT_EQ(back->passCount, p.passCount);
        EXPECT_EQ(back->vplCount, p.vplCount);
        EXPECT_EQ(back->totalVplCount, p.totalVplCount);
        EXPECT_EQ(back->vplSetHash, p.vplSetHash);
        EXPECT_EQ(back->interleave, p.interleave);
        for (int c = 0; c < 3; ++c) EXPECT_EQ(back->cameraPosition[c], p.cameraPosition[c]);
        EXPECT_EQ(back->pixelAngle, p.pixelAngle);
        EXPECT_EQ(back->identity, withScene.identity);
        EXPECT_TRUE(sameImage(back->accumulation, p.accumulation));
        EXPECT_TRUE(sameImage(back->emission, p.emission));
        ASSERT_EQ(back->gbuffer.size(), p.gbuffer.size());
        for (size_t t = 0; t < p.gbuffer.size(); ++t) EXPECT_TRUE(sameImage(back->gbuffer[t], p.gbuffer[t]));
        // What the header must say for a person or a script looking at a part.
        for (const char* key : {"version", "settings", "settings-hash", "scene-hash", "vpl-set", "shards"})
            EXPECT_TRUE(back->identity.count(key)) << key;
        // The write leaves no temporary file behind.
        EXPECT_FALSE(test::fileExists(path + ".tmp-" + std::to_string(getpid())));
    }
}

// A file whose pixels were altered but which is still valid OpenEXR: only the data hash shows it.
TEST_F(PartFiles, AlteredPixelsAreRefusedByTheDataHash) {
    const std::string path = test::outputPath("shard_altered.exr");
    ASSERT_TRUE(writePart(parts()[0], path).ok());
    const std::string altered = test::outputPath("shard_altered_copy.exr");
    {
        Imf::InputFile in(path.c_str());
        const Imath::Box2i w = in.header().dataWindow();
        const int width = w.max.x - w.min.x + 1, height = w.max.y - w.min.y + 1;
        std::vector<std::vector<float>> channels;
        Imf::FrameBuffer fb;
        for (auto it = in.header().channels().begin(); it != in.header().channels().end(); ++it) {
            channels.emplace_back(size_t(width) * height);
            fb.insert(it.name(), Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(channels.back().data()),
                                            sizeof(float), sizeof(float) * width));
        }
        in.setFrameBuffer(fb);
        in.readPixels(w.min.y, w.max.y);
        channels[0][size_t(width) * (height / 2) + width / 2] += 0.25f;  // one value of one channel
        Imf::OutputFile out(altered.c_str(), in.header());
        out.setFrameBuffer(fb);
        out.writePixels(height);
    }
    auto back = readPart(altered);
    ASSERT_FALSE(back.ok());
    EXPECT_TRUE(test::contains(back.message(), altered)) << back.message();
    EXPECT_TRUE(test::contains(back.message(), "data hash")) << back.message();
}

TEST_F(PartFiles, TruncatedAndForeignFilesAreRefusedNamingThem) {
    const std::string path = test::outputPath("shard_whole.exr");
    ASSERT_TRUE(writePart(parts()[1], path).ok());
    const std::string truncated = test::outputPath("shard_truncated.exr");
    std::FILE* in = std::fopen(path.c_str(), "rb");
    ASSERT_TRUE(in);
    std::vector<char> bytes(1 << 20);
    bytes.resize(std::fread(bytes.data(), 1, bytes.size(), in));
    std::fclose(in);
    std::FILE* out = std::fopen(truncated.c_str(), "wb");
    ASSERT_TRUE(out);
    std::fwrite(bytes.data(), 1, bytes.size() * 2 / 3, out);
    std::fclose(out);
    auto t = readPart(truncated);
    ASSERT_FALSE(t.ok());
    EXPECT_TRUE(test::contains(t.message(), truncated)) << t.message();
    // An ordinary irad image is not a part.
    const std::string image = test::outputPath("shard_plain_image.exr");
    ASSERT_TRUE(writeExr(parts()[1].accumulation, image).ok());
    auto plain = readPart(image);
    ASSERT_FALSE(plain.ok());
    EXPECT_TRUE(test::contains(plain.message(), "not a part")) << plain.message();
    auto missing = readPart(test::outputPath("shard_no_such_file.exr"));
    ASSERT_FALSE(missing.ok());
    EXPECT_TRUE(test::contains(missing.message(), "no such file")) << missing.message();
}

TEST_F(PartFiles, SumRefusesDuplicatedMissingAndForeignParts) {
    const std::vector<RenderPart>& p = parts();
    ASSERT_EQ(p.size(), 3u);
    {
        PartSum sum;
        ASSERT_TRUE(sum.add(p[0], "a.exr").ok());
        ASSERT_TRUE(sum.add(p[2], "c.exr").ok());
        auto r = sum.result();
        ASSERT_FALSE(r.ok());
        EXPECT_TRUE(test::contains(r.message(), "a.exr: its render has 3 shards and 1 of them is missing (shard 1)"))
            << r.message();
    }
    {
        PartSum sum;
        ASSERT_TRUE(sum.add(p[1], "b.exr").ok());
        Status s = sum.add(p[1], "b_again.exr");
        ASSERT_FALSE(s.ok());
        EXPECT_TRUE(test::contains(s.message(), "b_again.exr: shard 1/3 again (also b.exr)")) << s.message();
    }
    {
        PartSum sum;
        ASSERT_TRUE(sum.add(p[0], "a.exr").ok());
        RenderPart other = p[1];
        other.identity["settings"] = "width=40 height=32 paths=97";
        Status s = sum.add(other, "other.exr");
        ASSERT_FALSE(s.ok());
        EXPECT_TRUE(test::contains(s.message(), "other.exr: not a part of the render a.exr belongs to"))
            << s.message();
        EXPECT_TRUE(test::contains(s.message(), "paths=97 here, paths=96 there")) << s.message();
    }
    {
        PartSum sum;
        ASSERT_TRUE(sum.add(p[0], "a.exr").ok());
        RenderPart other = p[1];
        other.identity["vpl-set"] = "0000000000000001";
        Status s = sum.add(other, "walk.exr");
        ASSERT_FALSE(s.ok());
        EXPECT_TRUE(test::contains(s.message(), "walk.exr: not a part of the render a.exr belongs to: another walk"))
            << s.message();
    }
    {
        PartSum sum;
        ASSERT_TRUE(sum.add(p[0], "a.exr").ok());
        RenderPart shifted = p[1];
        shifted.firstPass += 1;  // counts that do not fit its shard
        Status s = sum.add(shifted, "shifted.exr");
        ASSERT_FALSE(s.ok());
        EXPECT_TRUE(test::contains(s.message(), "shifted.exr: its passes")) << s.message();
    }
    {
        PartSum sum;
        auto r = sum.result();
        EXPECT_FALSE(r.ok());
    }
}

}  // namespace
