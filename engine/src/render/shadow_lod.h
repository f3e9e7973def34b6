// Shadow-only levels of detail of one mesh primitive. A cube face of R x R texels cannot show
// detail finer than a texel, so a mesh far from a VPL (in texels of that VPL's maps) is drawn
// into them simplified, and a large mesh near a VPL is drawn in spatial chunks, each simplified
// by its own distance and dropped when it lies behind the VPL's hemisphere
// (docs/large-scenes.md). The camera's G-buffer always draws the exact mesh.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace irad {

// A run of indices of ShadowMesh::indices and how far (object space, an upper estimate) its
// surface lies from the exact mesh's.
struct ShadowLevel {
    uint32_t firstIndex = 0, indexCount = 0;
    float error = 0;
};

// Part of a mesh with its bounding sphere and its levels, exact first, coarser ones after with
// growing error.
struct ShadowCluster {
    glm::vec3 center{0};
    float radius = 0;
    std::vector<ShadowLevel> levels;
};

struct ShadowMesh {
    // Every level of `whole` and of every chunk, indexing the primitive's own vertices. The
    // chunks' exact levels come first, in order, and together are whole's exact level, so
    // neighbouring exact chunks are drawn with one draw.
    std::vector<uint32_t> indices;
    ShadowCluster whole;
    std::vector<ShadowCluster> chunks;  // empty for meshes too small to split
    bool simplified() const { return whole.levels.size() > 1 || !chunks.empty(); }
};

// Meshes below this many triangles are drawn exactly, in one draw for all of a render pass's
// VPLs: a simplified mesh is one draw per VPL, which on lavapipe costs about what 50 drawn
// triangles do (docs/large-scenes.md).
inline constexpr size_t kShadowLodMinTriangles = 256;
// Triangles a chunk holds at least (a mesh of n triangles is cut into n / this equal chunks).
inline constexpr size_t kShadowChunkTriangles = 1024;

// Levels for the primitive `positions` / `indices` (triangle list). Vertices that share a
// position are welded first (shadows see positions only, and a seam of duplicated vertices
// would otherwise be a border); the mesh's true borders and the chunks' borders stay locked,
// so no level opens a gap where the mesh meets another surface or another chunk.
ShadowMesh buildShadowMesh(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices);

}  // namespace irad
