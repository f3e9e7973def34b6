#version 450
#extension GL_GOOGLE_include_directive : require
// The floor's light pass: Lambert, cos cos / d^2, one shadow-map lookup per light, looped over
// pc.count lights of a cube-map array; blended ONE/ONE into RGBA32F by the pipeline.
// Variants (specialisation constants), for the probes:
//   kLookup 0: texture() on the samplerCubeArray (what irad did before it picked the face
//           itself and gathered from a 2D array, docs/visibility.md);
//           1: the face and texel picked by hand, texelFetch() on the same image as a 2D array;
//           2: no lookup (everything visible): the pass without its shadow test.
//   kLinear false: the maps hold reversed-Z hardware depth near / ma (ma: distance along the
//           face's major axis), true: distance / far written by the shadow pass (irad's encoding).
// Where the lights come from, and how the loop runs (kFormulation; floor_shade.comp is the
// compute formulation), measured against each other by irad_bench_floor:
//   0 storage: a storage buffer, looped. lavapipe (Mesa 22.3) loads each component of a
//     storage buffer in a fragment shader lane by lane, in a loop with a branch per lane;
//   1 uniform: a uniform block, looped: each component is eight scalar loads, no branches;
//   2 lean: the uniform block, only position, normal and power read (9 of the 18 components
//     the light uses): the frame is rebuilt from the normal as the maps' was built (Duff et
//     al. 2017), the cube index is the light's, far and near are push constants. The floor;
//   3 unrolled: lean, with the pass's count a specialisation constant and the loop unrolled,
//     so that every light's offset is a constant;
//   4 rejection: lean; per pixel, a first loop marks the lights that face it (facing()), a
//     second evaluates only those; the eight pixels of a SIMD vector run as many iterations as
//     the busiest of them needs;
//   5 half: the uniform block with the light's frame and power in 16-bit floats (packed), the
//     position in 32-bit: fewer loads, and the error of half precision in the image.
layout(constant_id = 0) const int kLookup = 0;
layout(constant_id = 1) const bool kLinear = false;
layout(constant_id = 2) const int kFormulation = 2;
layout(constant_id = 3) const uint kCount = 1u;  // kFormulation 3: lights a pass

layout(set = 0, binding = 0) uniform sampler2D gPosition;
layout(set = 0, binding = 1) uniform sampler2D gNormal;
layout(set = 0, binding = 2) uniform sampler2D gAlbedo;
layout(set = 0, binding = 3) uniform samplerCubeArray shadows;
layout(set = 0, binding = 5) uniform sampler2DArray shadowLayers;
layout(push_constant) uniform Push { uint base; uint count; int resolution; float nearPlane; float invFar; } pc;
layout(location = 0) out vec4 outColor;

float cubeLookup(vec4 c) { return texture(shadows, c).r; }

#include "floor_light.glsl"

const uint kMaxLights = 64u;
layout(std430, set = 0, binding = 4) readonly buffer Lights { Light lights[]; };
layout(std140, set = 0, binding = 6) uniform UniformLights { Light ulights[kMaxLights]; };
// kFormulation 5: xyz, w 1/far; then half2 pairs (n.x n.y) (n.z cube) (t.x t.y) (t.z b.x) and
// (b.y b.z) (P.r P.g) (P.b 0).
struct PackedLight {
    vec4 position;
    uvec4 frame;
    uvec4 rest;
};
layout(std140, set = 0, binding = 7) uniform PackedLights { PackedLight plights[kMaxLights]; };

Light lightAt(uint k) {
    if (kFormulation == 0) return lights[pc.base + k];
    if (kFormulation == 1) return ulights[pc.base + k];
    if (kFormulation == 5) {
        PackedLight p = plights[pc.base + k];
        vec2 nxy = unpackHalf2x16(p.frame.x), nzc = unpackHalf2x16(p.frame.y);
        vec2 txy = unpackHalf2x16(p.frame.z), tzbx = unpackHalf2x16(p.frame.w);
        vec2 byz = unpackHalf2x16(p.rest.x), prg = unpackHalf2x16(p.rest.y), pb = unpackHalf2x16(p.rest.z);
        Light l;
        l.position = p.position;
        l.normal = vec4(nxy, nzc);
        l.tangent = vec4(txy, tzbx.x, pc.nearPlane);
        l.bitangent = vec4(tzbx.y, byz, 0.0);
        l.power = vec4(prg, pb.x, 0.0);
        return l;
    }
    Light l;
    l.position = vec4(ulights[pc.base + k].position.xyz, pc.invFar);
    vec3 n = ulights[pc.base + k].normal.xyz;
    l.normal = vec4(n, float(pc.base + k));
    float s = n.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (s + n.z);
    float c = n.x * n.y * a;
    l.tangent = vec4(1.0 + s * n.x * n.x * a, s * c, -s * n.x, pc.nearPlane);
    l.bitangent = vec4(c, s + n.y * n.y * a, -n.y, 0.0);
    l.power = vec4(ulights[pc.base + k].power.rgb, 0.0);
    return l;
}

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 x = texelFetch(gPosition, p, 0);
    if (x.w == 0.0) {
        outColor = vec4(0.0);
        return;
    }
    vec3 n = texelFetch(gNormal, p, 0).xyz;
    vec3 sum = vec3(0.0);
    if (kFormulation == 3) {
#define STEP(k) if (k < kCount) sum += lightFrom(lightAt(k), x.xyz, n);
#define STEP4(k) STEP(k) STEP(k + 1) STEP(k + 2) STEP(k + 3)
#define STEP16(k) STEP4(k) STEP4(k + 4) STEP4(k + 8) STEP4(k + 12)
        STEP16(0) STEP16(16) STEP16(32) STEP16(48)
    } else if (kFormulation == 4) {
        for (uint first = 0u; first < pc.count; first += 32u) {
            uint marked = 0u;
            for (uint j = 0u; j < 32u && first + j < pc.count; ++j)
                if (facing(lightAt(first + j), x.xyz, n)) marked |= 1u << j;
            while (marked != 0u) {
                uint j = uint(findLSB(marked));
                marked &= marked - 1u;
                sum += lightFrom(lightAt(first + j), x.xyz, n);
            }
        }
    } else {
        for (uint k = 0u; k < pc.count; ++k) sum += lightFrom(lightAt(k), x.xyz, n);
    }
    outColor = vec4(texelFetch(gAlbedo, p, 0).rgb * 0.318309886 * sum, 1.0);
}
