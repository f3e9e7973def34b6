// Data shared between the C++ side (render/gpu_types.h) and the shaders; std430 layouts.

const float kPi = 3.14159265358979323846;

// VPL kinds, as lights/vpl.h numbers them.
const uint kSurface = 0u;
const uint kPoint = 1u;
const uint kSpot = 2u;
const uint kDirectional = 3u;

struct GpuVpl {
    vec4 position;   // xyz; directional: the origin of its orthographic map
    vec4 axis;       // xyz: surface normal, spot or directional direction, point +Z
    vec4 tangent;    // xyz: frame of the shadow map; w: cos inner cone
    vec4 bitangent;  // xyz; w: cos outer cone
    vec4 power;      // rgb: P (surface), I (point, spot), E (directional)
    uvec4 info;      // kind, shadow slot, double-sided, unused
};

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
