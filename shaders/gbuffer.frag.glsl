// The G-buffer: what the camera sees through this pass's jittered pixel centre. Both faces
// reflect; only the front face (or a double-sided material) emits (conventions.md §1).
#include "common.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Materials { MaterialData materials[]; };
#ifdef IRAD_TEXTURES
layout(set = 1, binding = 0) uniform sampler2D baseColorTexture;
layout(set = 1, binding = 1) uniform sampler2D metallicRoughnessTexture;
layout(set = 1, binding = 2) uniform sampler2D emissiveTexture;
#endif
layout(push_constant) uniform Push {
    mat4 model;
    vec4 normalMatrix[3];
    uint material;
    uint mirrored;
    uint camera;
} pc;

layout(location = 0) in vec3 worldPosition;
layout(location = 1) in vec3 worldNormal;
layout(location = 2) in vec2 uv;

layout(location = 0) out vec4 outPosition;  // xyz, 1 = covered
layout(location = 1) out vec4 outNormal;    // shading normal on the side the camera sees
layout(location = 2) out vec4 outAlbedo;    // rho
layout(location = 3) out vec4 outEmission;  // Le towards the camera
#ifdef IRAD_SPECULAR
// The glTF BRDF's extra target (scene/brdf.h): f0 = mix(0.04, baseColor, metallic) and
// alpha = roughness^2, floored as brdf::kMinAlpha floors it.
layout(location = 4) out vec4 outSpecular;
const float kMinAlpha = 1e-3;
#endif

void main() {
    // The rasteriser's winding is flipped for mirrored instances (glTF's determinant rule).
    bool front = gl_FrontFacing != (pc.mirrored != 0u);
    MaterialData m = materials[pc.material];
    vec3 n;
    if (dot(worldNormal, worldNormal) > 1e-30) {
        n = normalize(worldNormal);
        if (!front) n = -n;
    } else {
        // No shading normal: vertex normals that cancel (n and -n) or a transform that
        // flattens them. The face's own normal, on the camera's side (screen x right, y down:
        // dFdx x dFdy points away from the camera), instead of normalize(0) = NaN.
        n = -normalize(cross(dFdx(worldPosition), dFdy(worldPosition)));
    }
    vec3 base = m.baseColor.rgb;
    float metallic = m.baseColor.a;
    vec3 le = m.emissive.rgb;
#ifdef IRAD_TEXTURES
    if (m.textures.x != 0u) base *= texture(baseColorTexture, uv).rgb;
    if (m.textures.y != 0u) metallic *= texture(metallicRoughnessTexture, uv).b;
    if (m.textures.z != 0u) le *= texture(emissiveTexture, uv).rgb;
#endif
    outPosition = vec4(worldPosition, 1.0);
    outNormal = vec4(n, 0.0);
    outAlbedo = vec4(base * (1.0 - clamp(metallic, 0.0, 1.0)), 0.0);
    outEmission = vec4((front || m.emissive.a > 0.0) ? le : vec3(0.0), 0.0);
#ifdef IRAD_SPECULAR
    float roughness = m.specular.x;
#ifdef IRAD_TEXTURES
    if (m.textures.y != 0u) roughness *= texture(metallicRoughnessTexture, uv).g;
#endif
    roughness = clamp(roughness, 0.0, 1.0);
    outSpecular = vec4(mix(vec3(0.04), base, clamp(metallic, 0.0, 1.0)), max(roughness * roughness, kMinAlpha));
#endif
}
