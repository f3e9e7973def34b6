#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_shader_viewport_layer_array : require
#include "common.glsl"

layout(location = 0) in vec3 inPosition;
// The vertex in the face's own coordinates (sc, tc, ma): shadow.frag's normal is taken there.
layout(location = 0) out vec3 outFacePosition;

// Records in a pass's window of the VPL buffer. A uniform block, not a storage buffer: llvmpipe
// turns each storage-buffer component a vertex reads into a branchy loop over the lanes, a
// uniform-block component into eight scalar loads (docs/performance-shading.md), and every
// vertex of every face reads its VPL's frame.
layout(constant_id = 0) const uint kPassStride = 1u;
layout(std140, set = 0, binding = 0) uniform Vpls { GpuVpl vpls[kPassStride]; };
layout(push_constant) uniform Push {
    mat4 model;
    float nearPlane;
    float invFar;
    float mapRadius;
    uint firstSlot;  // the render pass's framebuffer starts at this slot's face 0
    vec4 sceneCenter;
    float guardScale;  // 1 / the face's half-width: each face one texel wider than 90 degrees
} pc;

// Cube face f of a map sees local direction r as x = sc, y = tc, w = |ma| (the Vulkan spec's
// "Cube Map Face Selection" table), scaled by guardScale so that the face reaches one texel past
// its edge (cubeFaceSpan, render/shadow_pass.h); shade.frag's lookup inverts both.
// Axes and signs of (sc, tc, ma) for +X, -X, +Y, -Y, +Z, -Z:
const ivec3 kFaceAxes[6] = ivec3[](ivec3(2, 1, 0), ivec3(2, 1, 0), ivec3(0, 2, 1), ivec3(0, 2, 1), ivec3(0, 1, 2),
                                   ivec3(0, 1, 2));
const vec3 kFaceSigns[6] = vec3[](vec3(-1, -1, 1), vec3(1, -1, -1), vec3(1, 1, 1), vec3(1, -1, -1), vec3(1, -1, 1),
                                  vec3(-1, -1, -1));

// Instance 6 slot + face draws one face of the VPL in `slot`, into its own 6-layer framebuffer:
// gl_Layer sends it to the face (multiview renders wrong cube maps on lavapipe, see
// shared/LAVAPIPE.md). Faces a VPL does not need are culled here: every vertex behind w = 0
// clips the whole triangle, which costs ~20 ns a triangle.
//
// The depth is the rasteriser's own, stored so that nearer is larger (the pass tests GREATER against a clear of 0):
// cube faces hold reversed-Z near / ma, ma the distance along the face's major axis, which
// float resolves to the same relative precision at every distance; directional maps hold
// 1 - (distance along the light) / far. shade.frag decodes both.
void main() {
    uint slot = uint(gl_InstanceIndex) / 6u;
    int face = gl_InstanceIndex % 6;
    GpuVpl v = vpls[slot];
    vec4 world = pc.model * vec4(inPosition, 1.0);
    gl_Layer = int(slot - pc.firstSlot) * 6 + face;
    uint kind = v.info.x;
    bool needed = kind == kDirectional ? face == 0 : !(kind == kSurface && v.info.z == 0u && face == 5);
    outFacePosition = vec3(0.0);
    if (!needed) {
        gl_Position = vec4(0.0, 0.0, 0.0, -1.0);
        return;
    }
    if (kind == kDirectional) {
        // Orthographic over the bounding sphere's disk, depth along the light.
        vec3 c = world.xyz - pc.sceneCenter.xyz;
        gl_Position = vec4(dot(c, v.tangent.xyz) / pc.mapRadius, dot(c, v.bitangent.xyz) / pc.mapRadius,
                           1.0 - dot(world.xyz - v.position.xyz, v.axis.xyz) * pc.invFar, 1.0);
        return;
    }
    vec3 d = world.xyz - v.position.xyz;
    vec3 r = vec3(dot(d, v.tangent.xyz), dot(d, v.bitangent.xyz), dot(d, v.axis.xyz));
    ivec3 a = kFaceAxes[face];
    vec3 s = kFaceSigns[face];
    float ma = s.z * r[a.z];
    outFacePosition = vec3(s.x * r[a.x], s.y * r[a.y], ma);
    // z / w = near / ma, and nothing is clipped far away. Nearer than the near plane z / w > 1,
    // which the pipeline's depth clamp draws at 1, the nearest depth, instead of clipping it
    // away (which would open a hole in the map toward a wall closer than near).
    gl_Position = vec4(pc.guardScale * s.x * r[a.x], pc.guardScale * s.y * r[a.y], pc.nearPlane, ma);
}
