#include "render/shadow_lod.h"

#include <meshoptimizer.h>

#include <algorithm>

namespace irad {
namespace {

// meshopt_simplify's error is a quadric estimate, not a bound: on a tessellated sphere its
// levels' centroids sank up to 1.7x deeper below the exact surface than it said
// (ShadowLod.LevelsShrinkAndChunksTileTheMesh), so the levels carry it with this margin.
constexpr float kErrorMargin = 2.0f;
// Each level halves the one before: a VPL picks the coarsest level within its error, so with
// halving steps it draws at most about twice the triangles its texels need (quartering steps
// measured 1.5x more triangles a VPL on the sphere box at the same error). A level stops being
// worth a draw of its own once simplification no longer removes a quarter of the triangles
// (the locked borders are all that is left) or it is this small.
constexpr size_t kCoarsestTriangles = 32;

// Each index replaced by the first vertex at its position: shadows see positions only.
std::vector<uint32_t> weldedByPosition(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices) {
    std::vector<uint32_t> unique(positions.size());
    meshopt_generateVertexRemap(unique.data(), indices.data(), indices.size(), positions.data(), positions.size(),
                                sizeof(glm::vec3));
    std::vector<uint32_t> firstOf(positions.size(), ~0u);
    for (uint32_t v = 0; v < positions.size(); ++v)
        if (unique[v] != ~0u && firstOf[unique[v]] == ~0u) firstOf[unique[v]] = v;
    std::vector<uint32_t> out(indices.size());
    for (size_t i = 0; i < indices.size(); ++i) out[i] = firstOf[unique[indices[i]]];
    return out;
}

// The vertices a run of indices uses, renumbered from 0, so that simplifying a chunk costs its
// own size and not the whole mesh's (meshopt_simplify allocates per vertex it is given).
struct LocalMesh {
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> indices;  // into positions
    std::vector<uint32_t> global;   // local vertex -> the primitive's vertex
};

LocalMesh localMesh(const std::vector<glm::vec3>& positions, const uint32_t* indices, size_t count) {
    LocalMesh m;
    std::vector<uint32_t> sorted(indices, indices + count);
    std::sort(sorted.begin(), sorted.end());
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    m.global = sorted;
    m.positions.reserve(sorted.size());
    for (uint32_t v : sorted) m.positions.push_back(positions[v]);
    m.indices.resize(count);
    for (size_t i = 0; i < count; ++i)
        m.indices[i] = uint32_t(std::lower_bound(sorted.begin(), sorted.end(), indices[i]) - sorted.begin());
    return m;
}

void bound(ShadowCluster& c, const std::vector<glm::vec3>& positions) {
    glm::vec3 lo(positions.front()), hi(positions.front());
    for (const glm::vec3& p : positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    c.center = 0.5f * (lo + hi);
    c.radius = 0;
    for (const glm::vec3& p : positions) c.radius = std::max(c.radius, glm::length(p - c.center));
}

// Appends coarser levels of c's exact level (already in out.indices) until simplification
// stops paying. Each level simplifies the exact level itself, so that its error is meshopt's
// for that one step (relative to the mesh's extent, times that extent) rather than a sum over
// a chain of steps, which overstated it (and so picked finer levels than needed).
void appendCoarserLevels(ShadowMesh& out, ShadowCluster& c, const std::vector<glm::vec3>& positions) {
    const ShadowLevel exact = c.levels.front();
    LocalMesh local = localMesh(positions, out.indices.data() + exact.firstIndex, exact.indexCount);
    bound(c, local.positions);
    const float scale = meshopt_simplifyScale(&local.positions[0].x, local.positions.size(), sizeof(glm::vec3));
    std::vector<uint32_t> level(local.indices.size());
    size_t previous = local.indices.size();
    float previousError = 0;
    while (previous / 3 > kCoarsestTriangles) {
        float error = 0;
        const size_t target = std::max<size_t>(previous / 2 / 3 * 3, 3 * kCoarsestTriangles);
        const size_t n = meshopt_simplify(level.data(), local.indices.data(), local.indices.size(),
                                          &local.positions[0].x, local.positions.size(), sizeof(glm::vec3), target,
                                          1.0f, meshopt_SimplifyLockBorder, &error);
        if (n == 0 || n > previous * 3 / 4) break;
        // Levels are kept in order of growing error (shadow_lod_choice.cpp picks the last within
        // bounds); meshopt's estimate can dip for a coarser level.
        previousError = std::max(previousError, kErrorMargin * error * scale);
        c.levels.push_back({uint32_t(out.indices.size()), uint32_t(n), previousError});
        for (size_t i = 0; i < n; ++i) out.indices.push_back(local.global[level[i]]);
        previous = n;
    }
}

}  // namespace

ShadowMesh buildShadowMesh(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices) {
    ShadowMesh mesh;
    const size_t triangles = indices.size() / 3;
    if (triangles < kShadowLodMinTriangles) {
        mesh.indices = indices;
        mesh.whole.levels.push_back({0, uint32_t(indices.size()), 0.0f});
        bound(mesh.whole, positions);
        return mesh;
    }
    const std::vector<uint32_t> welded = weldedByPosition(positions, indices);
    // Spatially sorted, consecutive triangles form compact chunks.
    mesh.indices.resize(welded.size());
    meshopt_spatialSortTriangles(mesh.indices.data(), welded.data(), welded.size(), &positions[0].x, positions.size(),
                                 sizeof(glm::vec3));
    mesh.whole.levels.push_back({0, uint32_t(welded.size()), 0.0f});
    const size_t chunkCount = triangles >= 2 * kShadowChunkTriangles ? triangles / kShadowChunkTriangles : 0;
    for (size_t k = 0; k < chunkCount; ++k) {
        const size_t begin = triangles * k / chunkCount, end = triangles * (k + 1) / chunkCount;
        ShadowCluster chunk;
        chunk.levels.push_back({uint32_t(3 * begin), uint32_t(3 * (end - begin)), 0.0f});
        mesh.chunks.push_back(chunk);
    }
    appendCoarserLevels(mesh, mesh.whole, positions);
    for (ShadowCluster& chunk : mesh.chunks) appendCoarserLevels(mesh, chunk, positions);
    return mesh;
}

}  // namespace irad
