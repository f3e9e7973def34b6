#version 450
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

// What the scene holds decides which light kinds this pipeline handles (nothing else is built).
layout(constant_id = 0) const bool kHasSurface = true;
layout(constant_id = 1) const bool kHasPunctual = false;     // point and spot lights
layout(constant_id = 2) const bool kHasDirectional = false;
// The receivers' BRDF: false, the Lambertian rho/pi of conventions.md §1; true, glTF's metallic-roughness BRDF
// (scene/brdf.h), which reads the G-buffer's fifth target and the camera position.
layout(constant_id = 3) const bool kSpecular = false;
// Records in a pass's window of the VPL buffer (the size of the uniform block below).
layout(constant_id = 4) const uint kPassStride = 1u;
// T: interleaved sampling over T x T pixel tiles; 1: off. A constant, so that the pixel's class
// costs no integer division per lane.
layout(constant_id = 5) const uint kInterleave = 1u;
// The shadow maps' texels per side. A cube face's resolution - 2 inner texels span its 90
// degrees and one more on each side reaches past its edge (cubeFaceSpan, render/shadow_pass.h).
layout(constant_id = 6) const uint kShadowResolution = 256u;
// The maps hold the seen surfaces' normals (RenderSettings::shadowNormals, shadow.frag).
layout(constant_id = 7) const bool kShadowNormals = true;

layout(set = 0, binding = 0) uniform sampler2D gPosition;
layout(set = 0, binding = 1) uniform sampler2D gNormal;
layout(set = 0, binding = 2) uniform sampler2D gAlbedo;
layout(set = 0, binding = 3) uniform sampler2D gEmission;
// Every shadow map face, layer 6 slot + face: a directional light's map in its slot's face 0.
layout(set = 0, binding = 4) uniform sampler2DArray shadowMaps;
layout(set = 0, binding = 9) uniform usampler2DArray shadowNormals;  // shadow.frag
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

// The cube face a lookup of r lands on: its layer within the slot (+X, -X, +Y, -Y, +Z, -Z) and
// the rows taking r to its (sc, tc, ma), as in the Vulkan spec's "Cube Map Face Selection" table
// and shadow.vert. Built from selects rather than indexed by face: llvmpipe turns a vector
// indexed per lane into a trip through memory for each lane, which costs more than the lighting.
struct CubeFace {
    float layer;
    vec3 sc, tc, ma;  // orthonormal rows; the face's coordinates of r are dot(row, r)
};

CubeFace cubeFaceOf(vec3 r) {
    vec3 m = abs(r);
    bool xMajor = m.x >= m.y && m.x >= m.z;
    bool yMajor = !xMajor && m.y >= m.z;
    float sx = r.x >= 0.0 ? 1.0 : -1.0;
    float sy = r.y >= 0.0 ? 1.0 : -1.0;
    float sz = r.z >= 0.0 ? 1.0 : -1.0;
    CubeFace f;
    f.layer = xMajor ? (r.x >= 0.0 ? 0.0 : 1.0) : yMajor ? (r.y >= 0.0 ? 2.0 : 3.0) : (r.z >= 0.0 ? 4.0 : 5.0);
    f.sc = xMajor ? vec3(0.0, 0.0, -sx) : yMajor ? vec3(1.0, 0.0, 0.0) : vec3(sz, 0.0, 0.0);
    f.tc = yMajor ? vec3(0.0, 0.0, sy) : vec3(0.0, -1.0, 0.0);
    f.ma = xMajor ? vec3(sx, 0.0, 0.0) : yMajor ? vec3(0.0, sy, 0.0) : vec3(0.0, 0.0, sz);
    return f;
}

// Shadow test against the VPL's cube map, in the map's own frame. The map stores S = near / ma
// of the nearest occluder (ma: distance along the face's major axis; 0 where nothing was drawn,
// shadow.vert), which is affine in the face's coordinates for a plane, so the bilinear blend of
// the four texels around the receiver's direction (one textureGather: each face reaches a texel
// past its edge, so they are always on the face the direction selects) is exactly the depth of
// a planar occluder along that direction. The receiver is lit when that blend is no nearer than
// the receiver itself, raised one texel footprint along its normal (which absorbs curvature,
// facets and shading normals within a texel). There is no depth slack: any slack lets light
// through an occluder closer to the receiver than it, such as a zero-thickness wall standing on
// a floor that runs on beneath it into the dark room. There every texel around the receiver's
// direction sees the wall, or the near side's floor in front of it, so the blend is at least as
// near as the wall along the receiver's ray and the receiver stays dark however close to the
// wall it lies.
float cubeVisibility(GpuVpl v, vec3 x, vec3 n) {
    const float res = float(kShadowResolution);
    const float span = res / (res - 2.0);        // the face's half-width in its coordinates
    const float texelAngle = 2.0 / (res - 2.0);  // a texel's footprint at unit distance
    float footprint = distance(x, v.position.xyz) * texelAngle;
    vec3 d = x + n * footprint - v.position.xyz;
    vec3 local = vec3(dot(d, v.tangent.xyz), dot(d, v.bitangent.xyz), dot(d, v.axis.xyz));
    CubeFace face = cubeFaceOf(local);
    float ma = dot(face.ma, local);
    vec2 st = vec2(dot(face.sc, local), dot(face.tc, local)) / (ma * span);
    vec2 texel = (st * 0.5 + 0.5) * res - 0.5;
    vec2 corner = floor(texel);  // within [0, res - 2] for |st| <= 1 / span
    vec2 w = texel - corner;     // the bilinear weights within the footprint
    // The gather's centre is the corner texels' shared vertex, so it picks exactly these four,
    // in its order (i0, j1), (i1, j1), (i1, j0), (i0, j0).
    vec4 stored = textureGather(shadowMaps, vec3((corner + 1.0) / res, 6.0 * float(v.info.y) + face.layer));
    float occluder = mix(mix(stored.w, stored.z, w.x), mix(stored.x, stored.y, w.x), w.y);
    bool behindBlend = occluder * ma > pc.nearPlane * (1.0 + 1e-5);
    // An occluder that ends within a texel of the receiver's ray (a wall that meets another
    // only along a corner line) blends with what lies past its end. A texel that sees something
    // in front of the receiver's plane, nearer than the receiver, and with the receiver behind it
    // shadows it. In front: nearer than where the texel's ray meets the plane (planeOffset /
    // toward), or the ray never meets it (toward >= 0). Behind: on the far side of the plane of
    // the surface the texel sees (its point near / stored along the texel's ray, its normal from
    // shadow.frag, toward the VPL), or less than a twentieth of a footprint in front of it. A
    // wall across a concave edge from the receiver has the receiver in front of it, and so lets
    // its light through; a receiver at a corner line, raised onto the plane of the wall beyond
    // it, stays dark. Without the normals (RenderSettings::shadowNormals false, a specialisation
    // constant) every texel in front and nearer shadows, and so does that wall.
    // The four texels at once, without a loop or a run-time branch.
    vec3 normal = vec3(dot(n, v.tangent.xyz), dot(n, v.bitangent.xyz), dot(n, v.axis.xyz));
    vec3 faceNormal = vec3(dot(face.sc, normal), dot(face.tc, normal), dot(face.ma, normal));
    float planeOffset = dot(local, normal);  // < 0: the VPL is on the plane's front side
    vec4 rayS = (((corner.x + vec4(0, 1, 1, 0) + 0.5) / res) * 2.0 - 1.0) * span;
    vec4 rayT = (((corner.y + vec4(1, 1, 0, 0) + 0.5) / res) * 2.0 - 1.0) * span;
    vec4 toward = rayS * faceNormal.x + rayT * faceNormal.y + faceNormal.z;
    bvec4 nearer = greaterThan(stored * ma, vec4(pc.nearPlane));
    bvec4 inFront = bvec4(uvec4(greaterThanEqual(toward, vec4(0.0))) |
                          uvec4(greaterThan(pc.nearPlane * toward, stored * planeOffset)));
    bvec4 shadows = bvec4(uvec4(nearer) & uvec4(inFront));
    if (kShadowNormals) {
        uvec4 packedNormals = textureGather(shadowNormals, vec3((corner + 1.0) / res, 6.0 * float(v.info.y) + face.layer));
        ivec4 bits = ivec4(packedNormals);
        vec4 mx = vec4(bitfieldExtract(bits, 0, 10)), my = vec4(bitfieldExtract(bits, 10, 10));
        vec4 mz = vec4(bitfieldExtract(bits, 20, 10));
        // (receiver - seen point) . m, times stored: stored (local . m) - near (ray . m).
        vec4 side = stored * (dot(face.sc, local) * mx + dot(face.tc, local) * my + ma * mz) -
                    pc.nearPlane * (rayS * mx + rayT * my + mz);
        bvec4 behind = lessThan(side, (0.05 * kNormalScale) * footprint * stored);
        shadows = bvec4(uvec4(shadows) & uvec4(behind));
    }
    return behindBlend || any(shadows) ? 0.0 : 1.0;
}

float directionalVisibility(GpuVpl v, vec3 x, vec3 n) {
    float footprint = pc.mapRadius * 2.0 / float(kShadowResolution);  // a texel of the map's 2R
    vec3 p = x + n * (1.5 * footprint);
    vec3 c = p - pc.sceneCenter.xyz;
    vec2 uv = vec2(dot(c, v.tangent.xyz), dot(c, v.bitangent.xyz)) / pc.mapRadius * 0.5 + 0.5;
    float stored = texture(shadowMaps, vec3(uv, float(6u * v.info.y))).r;  // 1 - depth / far
    float depth = dot(p - v.position.xyz, v.axis.xyz) - footprint;
    return stored <= 1.0 - depth * pc.invFar ? 1.0 : 0.0;
}

float spotFalloff(float cosAngle, float cosInner, float cosOuter) {
    float a = clamp((cosAngle - cosOuter) / max(0.001, cosInner - cosOuter), 0.0, 1.0);
    return a * a;
}

// The part of the contribution (conventions.md §2) after f_x: power * G * V; l: the unit direction to the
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

// glTF 2.0's metallic-roughness BRDF; the C++ mirror is brdf::evaluate (scene/brdf.h): the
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
    // Within the G-buffer's precision of a T-junction, its depth test can keep a fragment of the
    // surface just behind the one the camera sees: the floor running on beneath a zero-thickness
    // wall into the next room. Moved 10 near (1e-4 R, far more than that precision and far less
    // than a shadow texel) toward the viewer, the receiver is on the seen side again
    // (docs/visibility.md).
    vec3 toViewer = normalize(cameras[0].position.xyz - position.xyz);
    vec3 x = position.xyz + toViewer * (10.0 * pc.nearPlane);
    vec3 n = texelFetch(gNormal, pixel, 0).xyz;
    vec3 rho = texelFetch(gAlbedo, pixel, 0).rgb;
    vec3 le = texelFetch(gEmission, pixel, 0).rgb;
    vec3 sum = vec3(0.0);
    if (kSpecular) {
        vec4 specular = texelFetch(gSpecular, pixel, 0);
        vec3 ns = normalize(n);
        vec3 v = toViewer;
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
