// The floor's light: Lambert, cos cos / d^2, one shadow-map lookup with irad's bias; shared by
// the fragment (floor_shade.frag) and compute (floor_shade.comp) formulations of the light pass.
// The includer declares pc (resolution), shadowLayers, kLookup, kLinear and cubeLookup (the
// samplerCubeArray lookup: implicit LOD in the fragment shader, as irad's, level 0 in compute).

struct Light {
    vec4 position;   // w: 1/far
    vec4 normal;     // w: cube index
    vec4 tangent;    // w: near plane
    vec4 bitangent;
    vec4 power;
};

// The cube face and texel a direction r (in the map's frame) lands on, by the Vulkan spec's
// face-selection table (+X, -X, +Y, -Y, +Z, -Z; sc, tc, ma), nearest texel.
float fetchFace(vec3 r, int cube) {
    vec3 a = abs(r);
    int face;
    vec3 stm;  // sc, tc, |ma|
    if (a.x >= a.y && a.x >= a.z) {
        face = r.x >= 0.0 ? 0 : 1;
        stm = vec3(r.x >= 0.0 ? -r.z : r.z, -r.y, a.x);
    } else if (a.y >= a.z) {
        face = r.y >= 0.0 ? 2 : 3;
        stm = vec3(r.x, r.y >= 0.0 ? r.z : -r.z, a.y);
    } else {
        face = r.z >= 0.0 ? 4 : 5;
        stm = vec3(r.z >= 0.0 ? r.x : -r.x, -r.y, a.z);
    }
    vec2 uv = 0.5 * (stm.xy / stm.z + 1.0);
    ivec2 texel = clamp(ivec2(uv * float(pc.resolution)), ivec2(0), ivec2(pc.resolution - 1));
    return texelFetch(shadowLayers, ivec3(texel, cube * 6 + face), 0).r;
}

// Whether light l can reach x at all: false where the receiver or the light faces away, which
// is where lightFrom is exactly zero (the same operations decide it).
bool facing(Light l, vec3 x, vec3 n) {
    vec3 d = x - l.position.xyz;
    vec3 w = d * inversesqrt(dot(d, d));
    return dot(n, -w) > 0.0 && dot(l.normal.xyz, w) > 0.0;
}

vec3 lightFrom(Light l, vec3 x, vec3 n) {
    vec3 d = x - l.position.xyz;
    float d2 = dot(d, d);
    vec3 w = d * inversesqrt(d2);
    float g = max(dot(n, -w), 0.0) * max(dot(l.normal.xyz, w), 0.0) / d2;
    // irad's bias: the receiver pushed off its surface by 1.5 texel footprints, one more of slack.
    float footprint = sqrt(d2) * 2.0 / float(pc.resolution);
    vec3 o = d + n * (1.5 * footprint);
    vec3 local = vec3(dot(o, l.tangent.xyz), dot(o, l.bitangent.xyz), dot(o, l.normal.xyz));
    float stored = kLinear ? 1.0 : 0.0;
    if (kLookup == 0) stored = cubeLookup(vec4(local, l.normal.w));
    else if (kLookup == 1) stored = fetchFace(local, int(l.normal.w));
    float visible;
    if (kLinear) {
        visible = (length(o) - footprint) * l.position.w <= stored ? 1.0 : 0.0;
    } else {
        // Visible if the receiver's ma is not beyond the occluder's, near / stored.
        float ma = max(max(abs(local.x), abs(local.y)), abs(local.z));
        visible = l.tangent.w >= stored * (ma - footprint) ? 1.0 : 0.0;
    }
    return l.power.rgb * (g * visible);
}
