// The records the CPU uploads and the shaders read, written once for both languages: GLSL
// includes this file through shaders/common.glsl (glslang's include path has engine/src/render),
// C++ through render/gpu_types.h, which supplies vec4, uvec4 and mat4 as glm types. Members are
// vec4-sized, so std430 and std140 lay them out as C++ does (gpu_types.h checks the sizes).

struct GpuVpl {
    vec4 position;   // xyz; directional: the origin of its orthographic map
    vec4 axis;       // xyz: surface normal, spot or directional direction, point +Z
    vec4 tangent;    // xyz: frame of the shadow map; w: cos inner cone
    vec4 bitangent;  // xyz; w: cos outer cone
    vec4 power;      // rgb: P (surface), I (point, spot), E (directional)
    uvec4 info;      // kind, shadow slot, double-sided, unused
};

// The walk's VPL as uploaded; vpl_setup.comp expands it into a GpuVpl.
struct VplInput {
    vec4 position;  // xyz; w: kind
    vec4 axis;      // xyz: normal or light direction; w: 1 if double-sided
    vec4 power;     // rgb
    vec4 cone;      // x: cos inner, y: cos outer
};

struct CameraData {
    mat4 clipFromWorld;  // with this pass's sub-pixel jitter
    vec4 position;
};

struct MaterialData {
    vec4 baseColor;  // rgb; a: metallic
    vec4 emissive;   // rgb: emissive * strength; a: 1 if double-sided
    uvec4 textures;  // base colour, metallic-roughness, emissive present (0/1)
    vec4 specular;   // x: roughness factor (read by the glTF BRDF's G-buffer only)
};
