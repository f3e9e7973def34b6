#version 450
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

// What the scene holds decides which light kinds this pipeline handles (nothing else is built).
layout(constant_id = 0) const bool kHasSurface = true;
layout(constant_id = 1) const bool kHasPunctual = false;     // point and spot lights
layout(constant_id = 2) const bool kHasDirectional = false;
// The receivers' BRDF: false, SPEC §1's Lambertian rho/pi; true, glTF's metallic-roughness BRDF
// (render/brdf.h), which reads the G-buffer's fifth target and the camera position.
layout(constant_id = 3) const bool kSpecular = false;
// Records in a pass's window of the VPL buffer (the size of the uniform block below).
layout(constant_id = 4) const uint kPassStride = 1u;
// T: interleaved sampling over T x T pixel tiles; 1: off. A constant, so that the pixel's class
// costs no integer division per lane.
layout(constant_id = 5) const uint kInterleave = 1u;

layout(set = 0, binding = 0) uniform sampler2D gPosition;
layout(set = 0, binding = 1) uniform sampler2D gNormal;
layout(set = 0, binding = 2) uniform sampler2D gAlbedo;
layout(set = 0, binding = 3) uniform sampler2D gEmission;
layout(set = 0, binding = 4) uniform samplerCubeArray shadowCubes;
layout(set = 0, binding = 5) uniform sampler2DArray shadowLayers;
// The pass's VPLs. A uniform block, not a storage buffer: lavapipe turns each component of a
// storage-buffer load in a fragment shader into a branchy loop over the eight lanes, and each
// uniform-block component into eight scalar loads (docs/performance-shading.md).
layout(std140, set = 0, binding = 6) uniform Vpls { GpuVpl vpls[kPassStride]; };
layout(set = 0, binding = 7) uniform sampler2D gSpecular;  // f0, alpha (the albedo target when !kSpecular)
layout(std430, set = 0, binding = 8) readonly buffer Cameras { CameraData cameras[]; };

layout(push_constant) uniform Push {
    vec4 sceneCenter;
    uint vplCount;
    float emissionWeight;  // 1 / passes: the directly seen emission is averaged over the jitter
    float texelAngle;      // 2 / shadow resolution: a cube texel's footprint at unit distance
    float invFar;          // 1 / the depth range the shadow maps store
    float maxGeometryTerm; // the clamp on cos cos / d^2; 0: no clamp
    float mapRadius;       // half-width of a directional light's orthographic map
    float minDistance2;    // the distance clamp: d^2 >= this in G; 0: off
    float nearPlane;       // the cube maps' near plane
    uint classOffset;      // rotates which pixels shade which of the pass's VPLs, pass by pass
} pc;

layout(location = 0) out vec4 outColor;
// With interleaved sampling the directly seen emission and the coverage go to their own
// accumulation, which the resolve's filter leaves alone; otherwise into outColor with the rest.
layout(location = 1) out vec4 outEmission;

void writeOutputs(vec3 vplLight, vec3 le) {
    vec4 emission = vec4(pc.emissionWeight * le, pc.emissionWeight);
    bool separate = kInterleave > 1u;
    outColor = vec4(vplLight, 0.0) + (separate ? vec4(0.0) : emission);
    outEmission = separate ? emission : vec4(0.0);
}

// Shadow test against the VPL's cube map, in the map's own frame. The receiver is pushed off
// its surface by 1.5 texel footprints at that distance (normal offset), and the comparison
// allows one more, so the bias scales with the scene and with the shadow resolution.
// The map stores near / ma of the nearest occluder (ma: distance along the face's major axis;
// 0 where nothing was drawn, shadow.vert). The slack of one footprint along the ray is
// footprint * ma / |d| along the major axis, so the test is the radial one
// |d| - footprint <= occluder distance, written without a division.
float cubeVisibility(GpuVpl v, vec3 x, vec3 n) {
    float footprint = distance(x, v.position.xyz) * pc.texelAngle;
    vec3 d = x + n * (1.5 * footprint) - v.position.xyz;
    vec3 local = vec3(dot(d, v.tangent.xyz), dot(d, v.bitangent.xyz), dot(d, v.axis.xyz));
    float stored = texture(shadowCubes, vec4(local, float(v.info.y))).r;
    vec3 a = abs(local);
    float ma = max(max(a.x, a.y), a.z);
    return ma * (1.0 - footprint / length(d)) * stored <= pc.nearPlane ? 1.0 : 0.0;
}

float directionalVisibility(GpuVpl v, vec3 x, vec3 n) {
    float footprint = 2.0 * pc.mapRadius * pc.texelAngle * 0.5;
    vec3 p = x + n * (1.5 * footprint);
    vec3 c = p - pc.sceneCenter.xyz;
    vec2 uv = vec2(dot(c, v.tangent.xyz), dot(c, v.bitangent.xyz)) / pc.mapRadius * 0.5 + 0.5;
    float stored = texture(shadowLayers, vec3(uv, float(6u * v.info.y))).r;  // 1 - depth / far
    float depth = dot(p - v.position.xyz, v.axis.xyz) - footprint;
    return stored <= 1.0 - depth * pc.invFar ? 1.0 : 0.0;
}

float spotFalloff(float cosAngle, float cosInner, float cosOuter) {
    float a = clamp((cosAngle - cosOuter) / max(0.001, cosInner - cosOuter), 0.0, 1.0);
    return a * a;
}

// The part of SPEC §2's contribution after f_x: power * G * V; l: the unit direction to the
// light (0 where the contribution is 0).
vec3 vplIrradiance(GpuVpl v, vec3 x, vec3 n, out vec3 l) {
    uint kind = v.info.x;
    l = vec3(0.0);
    if (kHasDirectional && kind == kDirectional) {
        l = -v.axis.xyz;
        float cosX = dot(n, -v.axis.xyz);
        if (cosX <= 0.0) return vec3(0.0);
        return v.power.rgb * cosX * directionalVisibility(v, x, n);
    }
    vec3 toLight = v.position.xyz - x;
    float d2 = dot(toLight, toLight);
    vec3 w = toLight * inversesqrt(d2);
    float cosX = dot(n, w);
    if (cosX <= 0.0 || !(d2 > 0.0)) return vec3(0.0);
    l = w;
    float g;
    if (kHasSurface && kind == kSurface) {
        float cosY = dot(v.axis.xyz, -w);
        if (v.info.z != 0u) cosY = abs(cosY);
        if (cosY <= 0.0) return vec3(0.0);
        g = cosX * cosY / d2;
        if (pc.maxGeometryTerm > 0.0) g = min(g, pc.maxGeometryTerm);
        else if (pc.minDistance2 > 0.0) g = cosX * cosY / max(d2, pc.minDistance2);
    } else if (kHasPunctual) {
        g = cosX / d2;
        if (kind == kSpot) g *= spotFalloff(dot(v.axis.xyz, -w), v.tangent.w, v.bitangent.w);
        if (g <= 0.0) return vec3(0.0);
    } else {
        return vec3(0.0);
    }
    return v.power.rgb * g * cubeVisibility(v, x, n);
}

// glTF 2.0's metallic-roughness BRDF; the C++ mirror is brdf::evaluate (render/brdf.h): the
// same operations in the same order. n, v (to the viewer), l (to the light) unit vectors.
vec3 schlick(vec3 f0, float vh) {
    float m = 1.0 - clamp(vh, 0.0, 1.0);
    float m2 = m * m;
    return f0 + (vec3(1.0) - f0) * (m2 * m2 * m);
}

vec3 gltfBrdf(vec3 cdiff, vec3 f0, float alpha, vec3 n, vec3 v, vec3 l) {
    float nl = dot(n, l);
    if (!(nl > 0.0)) return vec3(0.0);
    float nv = dot(n, v);
    vec3 hs = v + l;
    float hlen2 = dot(hs, hs);
    vec3 h = hlen2 > 0.0 ? hs * inversesqrt(hlen2) : n;
    float vh = hlen2 > 0.0 ? dot(v, h) : 0.0;
    vec3 F = schlick(f0, vh);
    vec3 f = (vec3(1.0) - F) * cdiff * (1.0 / kPi);
    if (nv > 0.0 && hlen2 > 0.0) {
        vec3 c = cross(n, h);
        float nh = dot(n, h);
        float a2 = alpha * alpha;
        float d = nh * nh * a2 + dot(c, c);
        float D = nh > 0.0 ? a2 / (kPi * d * d) : 0.0;  // GGX
        float gv = nl * sqrt(nv * nv * (1.0 - a2) + a2);
        float gl = nv * sqrt(nl * nl * (1.0 - a2) + a2);
        f += F * (D * (0.5 / (gv + gl)));  // height-correlated Smith visibility
    }
    return f;
}

// Interleaved sampling (Keller & Heidrich 2001): the pixels of class c = (x mod T) + T (y mod T)
// shade only the pass's VPLs k with (k + classOffset) mod T^2 = c, weighted T^2, so each VPL
// reaches 1/T^2 of the pixels with T^2 its weight and every image region keeps its mean; the
// resolve's filter (resolve.comp) gives each pixel the other classes back from its neighbours.
// T = 1: every pixel, every VPL, weight 1.
uint firstVplOfPixel(ivec2 pixel, uint classes) {
    uint c = uint(pixel.x) % kInterleave + kInterleave * (uint(pixel.y) % kInterleave);
    return (c + classes - pc.classOffset % classes) % classes;
}

// The pass's VPL k as vplIrradiance and the visibility tests read it. Only what the record alone
// knows comes from the buffer (each component read is eight loads): the shadow-map frame is
// rebuilt from the axis as vpl_setup.comp built it, the shadow slot is k itself, and the kind,
// the flags and the spot cone are read only when the scene has lights that need them.
GpuVpl vplAt(uint k) {
    const bool onlySurface = kHasSurface && !kHasPunctual && !kHasDirectional;
    const bool onlyDirectional = kHasDirectional && !kHasSurface && !kHasPunctual;
    GpuVpl v;
    v.position = vec4(vpls[k].position.xyz, 0.0);
    v.axis = vec4(vpls[k].axis.xyz, 0.0);
    vec3 t, b;
    shadowBasis(v.axis.xyz, t, b);
    v.tangent = vec4(t, kHasPunctual ? vpls[k].tangent.w : 0.0);
    v.bitangent = vec4(b, kHasPunctual ? vpls[k].bitangent.w : 0.0);
    v.power = vec4(vpls[k].power.rgb, 0.0);
    uint kind = onlySurface ? kSurface : onlyDirectional ? kDirectional : vpls[k].info.x;
    v.info = uvec4(kind, k, kHasSurface ? vpls[k].info.z : 0u, 0u);
    return v;
}

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    const uint classes = kInterleave * kInterleave;
    const uint first = firstVplOfPixel(pixel, classes);
    const float weight = float(classes);
    vec4 position = texelFetch(gPosition, pixel, 0);
    if (position.w == 0.0) {
        outColor = outEmission = vec4(0.0);
        return;
    }
    vec3 x = position.xyz;
    vec3 n = texelFetch(gNormal, pixel, 0).xyz;
    vec3 rho = texelFetch(gAlbedo, pixel, 0).rgb;
    vec3 le = texelFetch(gEmission, pixel, 0).rgb;
    vec3 sum = vec3(0.0);
    if (kSpecular) {
        vec4 specular = texelFetch(gSpecular, pixel, 0);
        vec3 ns = normalize(n);
        vec3 v = normalize(cameras[0].position.xyz - x);
        for (uint k = first; k < pc.vplCount; k += classes) {
            vec3 l;
            vec3 e = vplIrradiance(vplAt(k), x, n, l);
            sum += gltfBrdf(rho, specular.rgb, specular.a, ns, v, l) * e;
        }
        writeOutputs(weight * sum, le);
        return;
    }
    vec3 l;
    for (uint k = first; k < pc.vplCount; k += classes) sum += vplIrradiance(vplAt(k), x, n, l);
    writeOutputs(weight * (rho / kPi * sum), le);
}
