#version 450
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

// Per-light bookkeeping on the GPU: from the walk's compact VPL records, the frame each
// shadow map is rendered and looked up in (shadowBasis, common.glsl), and the record layout
// the shadow and shading passes read, pass by pass.
layout(local_size_x = 64) in;

layout(std430, set = 0, binding = 0) readonly buffer Inputs { VplInput inputs[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Outputs { GpuVpl outputs[]; };

layout(push_constant) uniform Push {
    uint count;          // records in this window; inputs and outputs are bound from its first
    uint firstRecord;    // record index of the window's first (a whole number of passes)
    uint passStride;     // records between the starts of two passes
    float mapRadius;
    vec4 sceneCenter;
} pc;

// Inputs arrive in record order: record r = pass * passStride + slot holds VPL slot * passes +
// pass (VPL i in pass i % passes, slot i / passes, interleaved); padding has position.w < 0.
void main() {
    uint l = gl_GlobalInvocationID.x;
    if (l >= pc.count) return;
    VplInput v = inputs[l];
    if (v.position.w < 0.0) return;
    uint kind = uint(v.position.w);
    vec3 n = kind == kPoint ? vec3(0.0, 0.0, 1.0) : normalize(v.axis.xyz);
    vec3 t, bt;
    shadowBasis(n, t, bt);
    uint slot = (pc.firstRecord + l) % pc.passStride;
    GpuVpl g;
    g.position = vec4(v.position.xyz, 0.0);
    // A directional light's map looks down the light from outside the bounding sphere.
    if (kind == kDirectional) g.position = vec4(pc.sceneCenter.xyz - n * (2.0 * pc.mapRadius), 0.0);
    g.axis = vec4(n, 0.0);
    g.tangent = vec4(t, v.cone.x);
    g.bitangent = vec4(bt, v.cone.y);
    g.power = vec4(v.power.rgb, 0.0);
    g.info = uvec4(kind, slot, v.axis.w > 0.5 ? 1u : 0u, 0u);
    outputs[l] = g;
}
