// Which indices of a shadow mesh one VPL's cube map draws: the coarsest level whose error stays
// within a texel footprint at the mesh's (or chunk's) nearest distance to the VPL, and nothing
// of what lies wholly behind a one-sided VPL's surface (its maps are looked up only in front of
// it, cos theta_y > 0). shade.frag raises each receiver one texel footprint at its own distance
// along its normal, at least the footprint at the nearest distance, so a level cannot shadow
// its own exact surface (docs/large-scenes.md).
#pragma once

#include <vector>

#include "lights/vpl.h"
#include "render/shadow_lod.h"

namespace irad {

// What the choice needs of a VPL and its maps.
struct ShadowView {
    glm::vec3 position{0}, normal{0, 0, 1};
    bool hemisphere = false;     // a one-sided surface VPL: nothing behind its plane is looked up
    bool orthographic = false;   // a directional light's map: texels of a fixed world size
    float texelAngle = 0;        // a cube face's texel at unit distance (shade.frag's footprint)
    float orthographicTexel = 0; // a directional map's texel, world units
};

ShadowView shadowViewOf(const Vpl& vpl, uint32_t resolution, float mapRadius);

struct ShadowRange {
    uint32_t firstIndex = 0, indexCount = 0;
};

// Largest error, in texel footprints at the nearest distance, a level drawn for a VPL may have.
// docs/large-scenes.md measures the triangles and the error of 0.5 to 4 footprints.
inline constexpr float kShadowErrorTexels = 1.0f;

// Appends the ranges of `mesh` (instanced by `model`) that `view` draws to `out`, joining runs
// that follow each other in the index buffer into one range (one draw).
void chooseShadowRanges(const ShadowMesh& mesh, const glm::mat4& model, const ShadowView& view,
                        std::vector<ShadowRange>& out);

}  // namespace irad
