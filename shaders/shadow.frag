#version 450
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

// Beside each cube-map texel's depth, the normal of the surface it sees, turned toward the VPL,
// in the face's coordinates (sc, tc, ma): shade.frag's corner-line test asks whether the
// receiver lies behind that surface, which the depths alone cannot tell from a wall meeting the
// receiver's surface at a concave edge (docs/visibility.md). The position is affine on the
// triangle, so its screen derivatives span the triangle's plane, also at the quad's helper
// pixels past its edges.
layout(early_fragment_tests) in;  // only fragments nearer than what the texel holds run
layout(location = 0) in vec3 inFacePosition;
layout(location = 0) out uint outNormal;

void main() {
    vec3 n = cross(dFdx(inFacePosition), dFdy(inFacePosition));
    if (dot(n, inFacePosition) > 0.0) n = -n;  // toward the VPL, at the face's origin
    outNormal = packNormal(n);
}
