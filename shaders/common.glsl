// What the shaders share: constants, the records of render/gpu_structs.h (written once for C++
// and GLSL), and the shadow maps' frame.

const float kPi = 3.14159265358979323846;

// VPL kinds, as lights/vpl.h numbers them.
const uint kSurface = 0u;
const uint kPoint = 1u;
const uint kSpot = 2u;
const uint kDirectional = 3u;

#include "gpu_structs.h"

// The frame a VPL's shadow map is rendered and looked up in: an orthonormal basis t, b around
// the unit axis n (Duff et al. 2017, "Building an Orthonormal Basis, Revisited"). vpl_setup.comp
// stores it and shade.frag rebuilds it from the stored axis, with these same operations.
void shadowBasis(vec3 n, out vec3 t, out vec3 b) {
    float s = n.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (s + n.z);
    float c = n.x * n.y * a;
    t = vec3(1.0 + s * n.x * n.x * a, s * c, -s * n.x);
    b = vec3(c, s + n.y * n.y * a, -n.y);
}


// A direction in 32 bits for the corner-line test (shadow.frag writes it, shade.frag reads it):
// x, y, z as 10-bit signed integers, scaled so that the largest is 511. Decoded with three
// bitfield extracts per component of a gather, cheaper on lavapipe than an octahedral map, and
// only the signs of dot products with it matter.
const float kNormalScale = 511.0;

uint packNormal(vec3 n) {
    float m = max(abs(n.x), max(abs(n.y), abs(n.z)));
    if (!(m > 0.0)) return 0u;
    ivec3 q = ivec3(round(n * (kNormalScale / m)));
    return uint(q.x & 1023) | (uint(q.y & 1023) << 10) | (uint(q.z & 1023) << 20);
}
