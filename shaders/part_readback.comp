#version 450
// Copies one of the images a shard's part is made of into the linear buffer the host reads,
// as it is: the accumulation, the emission accumulated apart (interleaved sampling), or one of
// the G-buffer targets the resolve's filter reads (irad/shard.h).
layout(local_size_x = 8, local_size_y = 8) in;

layout(set = 0, binding = 0, rgba32f) uniform readonly image2D accumulation;
layout(set = 0, binding = 1, rgba32f) uniform readonly image2D emissionAccumulation;
layout(set = 0, binding = 2) uniform sampler2D gPosition;
layout(set = 0, binding = 3) uniform sampler2D gNormal;
layout(set = 0, binding = 4) uniform sampler2D gAlbedo;
layout(set = 0, binding = 5) uniform sampler2D gEmission;
layout(std430, set = 0, binding = 6) writeonly buffer Pixels { vec4 pixels[]; };

layout(push_constant) uniform Push {
    uint width;
    uint height;
    uint source;  // 0 accumulation, 1 emission, 2 .. 5 the G-buffer targets in binding order
} pc;

void main() {
    uvec2 p = gl_GlobalInvocationID.xy;
    if (p.x >= pc.width || p.y >= pc.height) return;
    ivec2 q = ivec2(p);
    vec4 v;
    // No dynamic indexing of sampler arrays on lavapipe: one binding per target.
    if (pc.source == 0u) v = imageLoad(accumulation, q);
    else if (pc.source == 1u) v = imageLoad(emissionAccumulation, q);
    else if (pc.source == 2u) v = texelFetch(gPosition, q, 0);
    else if (pc.source == 3u) v = texelFetch(gNormal, q, 0);
    else if (pc.source == 4u) v = texelFetch(gAlbedo, q, 0);
    else v = texelFetch(gEmission, q, 0);
    pixels[p.y * pc.width + p.x] = v;
}
