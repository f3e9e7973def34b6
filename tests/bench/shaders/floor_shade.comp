#version 450
#extension GL_GOOGLE_include_directive : require
// The floor's light pass as a compute shader: a workgroup shades an 8x8 tile, its 64
// invocations first copy the pass's lights from the storage buffer into shared memory (once
// per tile instead of once per pixel), then each loops over them for its pixel and adds the
// sum into the accumulation image (read, add, write: compute has no blending).
layout(local_size_x = 8, local_size_y = 8) in;

const int kLookup = 0;
const bool kLinear = false;

layout(set = 0, binding = 0) uniform sampler2D gPosition;
layout(set = 0, binding = 1) uniform sampler2D gNormal;
layout(set = 0, binding = 2) uniform sampler2D gAlbedo;
layout(set = 0, binding = 3) uniform samplerCubeArray shadows;
layout(set = 0, binding = 5) uniform sampler2DArray shadowLayers;
layout(set = 0, binding = 8, rgba32f) uniform image2D accumulation;
layout(push_constant) uniform Push { uint base; uint count; int resolution; float nearPlane; float invFar; } pc;

float cubeLookup(vec4 c) { return textureLod(shadows, c, 0.0).r; }

#include "floor_light.glsl"

layout(std430, set = 0, binding = 4) readonly buffer Lights { Light lights[]; };

const uint kMaxLights = 64u;
shared Light staged[kMaxLights];

void main() {
    uint i = gl_LocalInvocationIndex;
    if (i < pc.count) staged[i] = lights[pc.base + i];
    barrier();
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, imageSize(accumulation)))) return;
    vec4 x = texelFetch(gPosition, p, 0);
    if (x.w == 0.0) return;
    vec3 n = texelFetch(gNormal, p, 0).xyz;
    vec3 sum = vec3(0.0);
    for (uint k = 0u; k < pc.count; ++k) sum += lightFrom(staged[k], x.xyz, n);
    vec4 light = vec4(texelFetch(gAlbedo, p, 0).rgb * 0.318309886 * sum, 1.0);
    imageStore(accumulation, p, imageLoad(accumulation, p) + light);
}
