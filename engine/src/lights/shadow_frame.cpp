#include "lights/shadow_frame.h"

namespace irad {

ShadowFrame shadowFrameFor(glm::vec3 center, float radius) {
    ShadowFrame f;
    f.sceneCenter = center;
    f.sceneRadius = radius;
    f.invFar = 1.0f / (4.0f * radius * 1.01f);
    // Geometry nearer than this is clipped out of the cube maps, leaving a hole toward it; the
    // walk keeps VPLs at least 2 near from their triangles' edges (kEdgeDistance in
    // lights/light_sampler.h), so a neighbouring wall at a concave edge is never that close. It
    // cannot be much smaller: the VPL's own surface, edge-on in the side faces, rounds into
    // slivers that a smaller near lets through (1e-7 R moved shadows by 2 % relRMSE between
    // scene scales). Drawing the nearer geometry at the nearest depth instead (depth clamp)
    // blocks the horizon of every side face with those slivers: 5-9 % of the light lost on the
    // Cornell box.
    f.nearPlane = kShadowNear * radius;
    return f;
}

int shadowFacesOf(const Vpl& vpl) {
    if (vpl.kind == VplKind::Directional) return 1;
    return vpl.kind == VplKind::Surface && !vpl.doubleSided ? 5 : 6;
}

}  // namespace irad
