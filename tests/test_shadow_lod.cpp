// Shadow-only levels of detail (render/shadow_lod.h, shadow_lod_choice.h): what the levels and
// chunks of a mesh are, that mixing them leaves no gap, and which of them a VPL draws.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "irad/scene.h"
#include "render/shadow_lod.h"
#include "render/shadow_lod_choice.h"

namespace irad {
namespace {

struct TestMesh {
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> indices;
};

TestMesh unitSphere(int segments) {
    const Scene scene = cornellSpheres(segments);
    const Primitive& p = scene.meshes.back().primitives.front();
    TestMesh m;
    for (const Vec3& v : p.positions) m.positions.push_back({v.x, v.y, v.z});
    m.indices = p.indices;
    return m;
}

// An n x n grid of quads on z = 0, x and y in [0, 1]: an open sheet with a border.
TestMesh sheet(int n) {
    TestMesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) m.positions.push_back({float(i) / n, float(j) / n, 0.0f});
    auto at = [&](int i, int j) { return uint32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1),
                                               at(i, j + 1)});
    return m;
}

// Edges used by exactly one triangle of the ranges, as (smaller, larger) vertex index.
std::set<std::pair<uint32_t, uint32_t>> borderEdges(const std::vector<uint32_t>& indices,
                                                    const std::vector<ShadowRange>& ranges) {
    std::map<std::pair<uint32_t, uint32_t>, int> uses;
    for (const ShadowRange& r : ranges)
        for (uint32_t t = r.firstIndex; t < r.firstIndex + r.indexCount; t += 3)
            for (int e = 0; e < 3; ++e) {
                uint32_t a = indices[t + e], b = indices[t + (e + 1) % 3];
                ++uses[{std::min(a, b), std::max(a, b)}];
            }
    std::set<std::pair<uint32_t, uint32_t>> out;
    for (const auto& [edge, n] : uses)
        if (n == 1) out.insert(edge);
    return out;
}

// How far below the unit sphere the deepest centroid of a level's triangles lies.
float deepestCentroid(const ShadowMesh& s, const ShadowLevel& level, const std::vector<glm::vec3>& positions) {
    float deepest = 0;
    for (uint32_t t = level.firstIndex; t < level.firstIndex + level.indexCount; t += 3) {
        glm::vec3 c = (positions[s.indices[t]] + positions[s.indices[t + 1]] + positions[s.indices[t + 2]]) / 3.0f;
        deepest = std::max(deepest, 1.0f - glm::length(c));
    }
    return deepest;
}

ShadowView viewAt(glm::vec3 position, glm::vec3 normal, bool hemisphere) {
    ShadowView v;
    v.position = position;
    v.normal = normal;
    v.hemisphere = hemisphere;
    v.texelAngle = 2.0f / 254.0f;
    return v;
}

TEST(ShadowLod, SmallMeshesAreDrawnExactly) {
    const TestMesh m = sheet(11);  // 242 triangles
    const ShadowMesh s = buildShadowMesh(m.positions, m.indices);
    EXPECT_FALSE(s.simplified());
    ASSERT_EQ(s.whole.levels.size(), 1u);
    EXPECT_EQ(s.whole.levels[0].indexCount, m.indices.size());
    EXPECT_EQ(s.indices, m.indices);
}

// Levels shrink by at least a quarter each with growing error, and the chunks' exact levels
// are the exact mesh, triangle for triangle.
TEST(ShadowLod, LevelsShrinkAndChunksTileTheMesh) {
    const TestMesh m = unitSphere(128);  // 16 128 triangles
    const ShadowMesh s = buildShadowMesh(m.positions, m.indices);
    ASSERT_TRUE(s.simplified());
    ASSERT_GE(s.whole.levels.size(), 4u);
    EXPECT_EQ(s.whole.levels[0].indexCount, m.indices.size());
    for (size_t i = 1; i < s.whole.levels.size(); ++i) {
        EXPECT_LE(s.whole.levels[i].indexCount, s.whole.levels[i - 1].indexCount * 3 / 4);
        EXPECT_GE(s.whole.levels[i].error, s.whole.levels[i - 1].error);
        EXPECT_GT(s.whole.levels[i].error, 0.0f);
        // The level's vertices are the sphere's own, its triangles' centroids sink below it:
        // the error the choice relies on must cover that true deviation.
        EXPECT_GE(s.whole.levels[i].error, deepestCentroid(s, s.whole.levels[i], m.positions)) << "level " << i;
    }
    EXPECT_NEAR(s.whole.radius, 1.0f, 1e-3f);
    ASSERT_EQ(s.chunks.size(), 16128u / kShadowChunkTriangles);  // the last chunk takes the rest
    uint32_t next = 0;
    for (const ShadowCluster& c : s.chunks) {
        EXPECT_EQ(c.levels[0].firstIndex, next);
        next += c.levels[0].indexCount;
    }
    EXPECT_EQ(next, s.whole.levels[0].indexCount);
    std::multiset<std::vector<uint32_t>> exact, given;
    auto sortedTriangle = [](const uint32_t* t) {
        std::vector<uint32_t> v(t, t + 3);
        std::rotate(v.begin(), std::min_element(v.begin(), v.end()), v.end());  // keeps the winding
        return v;
    };
    for (size_t t = 0; t < m.indices.size(); t += 3) exact.insert(sortedTriangle(&m.indices[t]));
    for (uint32_t t = 0; t < next; t += 3) given.insert(sortedTriangle(&s.indices[t]));
    EXPECT_EQ(exact, given);
}

// However a VPL mixes chunks of different levels, the sheet keeps its own border and no other:
// the chunks' shared borders are locked, so no level opens a gap between them.
TEST(ShadowLod, MixedChunkLevelsLeaveNoGap) {
    const TestMesh m = sheet(96);  // 18 432 triangles, 4 chunks
    const ShadowMesh s = buildShadowMesh(m.positions, m.indices);
    ASSERT_GE(s.chunks.size(), 4u);
    const auto exactBorder = borderEdges(s.indices, {{0, s.whole.levels[0].indexCount}});
    EXPECT_EQ(exactBorder.size(), 4u * 96u);
    bool someCoarse = false;
    std::vector<ShadowRange> mixed;
    for (size_t k = 0; k < s.chunks.size(); ++k) {
        const ShadowCluster& c = s.chunks[k];
        const ShadowLevel& l = k % 2 ? c.levels.back() : c.levels.front();
        someCoarse = someCoarse || (k % 2 == 1 && c.levels.size() > 1);
        mixed.push_back({l.firstIndex, l.indexCount});
    }
    EXPECT_TRUE(someCoarse);
    EXPECT_EQ(borderEdges(s.indices, mixed), exactBorder);
    // A plane simplifies without error.
    for (const ShadowLevel& l : s.whole.levels) EXPECT_LT(l.error, 1e-4f);
}

// Far from a VPL the whole sphere is one coarse draw; touching it, the chunks near the VPL are
// exact and the far ones coarse; wholly behind a one-sided VPL nothing is drawn.
TEST(ShadowLod, TheChoiceFollowsTheTexelFootprint) {
    const TestMesh m = unitSphere(256);  // 65 024 triangles
    const ShadowMesh s = buildShadowMesh(m.positions, m.indices);
    const glm::mat4 model(1.0f);
    std::vector<ShadowRange> far, touching, behind, scaledFar;
    chooseShadowRanges(s, model, viewAt({0, 0, 40}, {0, 0, -1}, true), far);
    ASSERT_EQ(far.size(), 1u);
    EXPECT_LT(far[0].indexCount, m.indices.size() / 20);
    // A VPL on the sphere's top, facing along it (as one on the floor beside it would): the
    // chunks near it exact, the far ones coarser, the ones behind its plane (x < 0) dropped.
    chooseShadowRanges(s, model, viewAt({0, 0, 1.001f}, {1, 0, 0}, true), touching);
    uint32_t touchingIndices = 0;
    bool someExact = false;
    for (const ShadowRange& r : touching) {
        touchingIndices += r.indexCount;
        someExact = someExact || r.firstIndex < s.whole.levels[0].indexCount;
    }
    EXPECT_TRUE(someExact);
    EXPECT_GT(touchingIndices, 0u);
    EXPECT_LT(touchingIndices, m.indices.size() / 2);
    // Chunks are compact: their bounds much smaller than the sphere, so that they can be dropped.
    float meanRadius = 0;
    for (const ShadowCluster& c : s.chunks) meanRadius += c.radius / float(s.chunks.size());
    EXPECT_LT(meanRadius, 0.6f);
    // Facing away from the sphere on its top, the whole sphere lies behind the VPL's plane.
    chooseShadowRanges(s, model, viewAt({0, 0, 1.001f}, {0, 0, 1}, true), behind);
    EXPECT_TRUE(behind.empty());
    // A two-sided VPL sees both ways: nothing is dropped for lying behind it.
    std::vector<ShadowRange> twoSided;
    chooseShadowRanges(s, model, viewAt({0, 0, 1.5f}, {0, 0, 1}, false), twoSided);
    EXPECT_FALSE(twoSided.empty());
    // The instance's scale counts: a sphere 10x larger at 10x the distance draws the same level.
    const glm::mat4 scaled = glm::mat4(glm::mat3(10.0f));
    chooseShadowRanges(s, scaled, viewAt({0, 0, 400}, {0, 0, -1}, true), scaledFar);
    ASSERT_EQ(scaledFar.size(), 1u);
    EXPECT_EQ(scaledFar[0].firstIndex, far[0].firstIndex);
}

}  // namespace
}  // namespace irad
