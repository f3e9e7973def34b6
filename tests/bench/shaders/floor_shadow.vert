#version 450
#extension GL_ARB_shader_viewport_layer_array : require
// The floor's cube-face vertex shader: one instance per (cube, face), gl_Layer picks the face,
// the face's clip matrix comes precomputed from a buffer (no per-vertex frame maths).
layout(constant_id = 0) const int kFaces = 6;          // instances per cube: 6, or 5 (face 5 never drawn)
layout(constant_id = 1) const bool kCullLast = false;  // irad's way: instance face 5, then clip it (w < 0)

layout(location = 0) in vec3 inPosition;
layout(std430, set = 0, binding = 0) readonly buffer Faces { mat4 clipFromWorld[]; };
// baseCube: the first cube drawn; layerCube: the cube whose face 0 is layer 0 of the framebuffer.
layout(push_constant) uniform Push { uint baseCube; uint layerCube; } pc;

layout(location = 0) out vec3 worldPosition;
layout(location = 1) flat out uint cube;

void main() {
    uint c = pc.baseCube + uint(gl_InstanceIndex) / uint(kFaces);
    int face = gl_InstanceIndex % kFaces;
    gl_Layer = int(c - pc.layerCube) * 6 + face;
    worldPosition = inPosition;
    cube = c;
    if (kCullLast && face == 5) {
        gl_Position = vec4(0.0, 0.0, 0.0, -1.0);
        return;
    }
    gl_Position = clipFromWorld[c * 6u + uint(face)] * vec4(inPosition, 1.0);
}
