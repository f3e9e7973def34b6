#version 450
// Resolves the accumulation image into the linear buffer the host reads, counting any
// non-finite value (which the renderer reports as an error instead of writing it).
//
// With interleaved sampling (T > 1, shade.frag) each pixel holds T^2 times the light of one class
// of the VPLs; the filter gives it the others back from the W x W window centred on it (W the
// odd number T + 1 or T + 2, so that every class has two or more pixels in it to choose from
// at edges): the mean over the classes present of each
// class's mean radiance, so that with every class present the pixel sees every VPL once. A
// neighbour counts only where it shows the same surface: covered, normal within ~25 degrees, on
// the pixel's tangent plane to two pixel footprints, the same albedo and emission (the G-buffer
// of the last pass); a class with no such neighbour takes the window's other pixels of that
// class. The directly seen emission and the coverage were accumulated apart and are added
// unfiltered.
layout(local_size_x = 8, local_size_y = 8) in;

layout(set = 0, binding = 0, rgba32f) uniform readonly image2D accumulation;
layout(std430, set = 0, binding = 1) writeonly buffer Pixels { vec4 pixels[]; };
layout(std430, set = 0, binding = 2) buffer Counters { uint nonFinite; };
layout(set = 0, binding = 3) uniform sampler2D gPosition;
layout(set = 0, binding = 4) uniform sampler2D gNormal;
layout(set = 0, binding = 5) uniform sampler2D gAlbedo;
layout(set = 0, binding = 6) uniform sampler2D gEmission;
layout(set = 0, binding = 7, rgba32f) uniform readonly image2D emissionAccumulation;  // T > 1

layout(push_constant) uniform Push {
    uint width;
    uint height;
    float scale;       // passes / passes done: the running estimate of a partial accumulation
    uint interleave;   // T; 1: no filter
    vec4 camera;       // xyz: the camera position; w: a pixel's angular size (2 tan(yfov/2) / height)
} pc;

const uint kMaxClasses = 16u;  // T <= 4

bool sameSurface(ivec2 p, ivec2 q, vec4 positionP, vec3 normalP, vec3 albedoP, vec3 emissionP, float footprint) {
    vec4 positionQ = texelFetch(gPosition, q, 0);
    if (positionQ.w == 0.0) return false;
    vec3 normalQ = texelFetch(gNormal, q, 0).xyz;
    if (dot(normalP, normalQ) < 0.9 * length(normalP) * length(normalQ)) return false;
    vec3 offset = positionQ.xyz - positionP.xyz;
    if (abs(dot(normalize(normalP), offset)) > 2.0 * footprint) return false;
    vec3 albedoQ = texelFetch(gAlbedo, q, 0).rgb;
    vec3 emissionQ = texelFetch(gEmission, q, 0).rgb;
    return all(lessThanEqual(abs(albedoQ - albedoP), vec3(0.02))) &&
           all(lessThanEqual(abs(emissionQ - emissionP), 1e-3 * (emissionP + emissionQ) + 1e-12));
}

vec3 interleavedEstimate(ivec2 p, vec3 own) {
    vec4 positionP = texelFetch(gPosition, p, 0);
    if (positionP.w == 0.0) return own;
    vec3 normalP = texelFetch(gNormal, p, 0).xyz;
    vec3 albedoP = texelFetch(gAlbedo, p, 0).rgb;
    vec3 emissionP = texelFetch(gEmission, p, 0).rgb;
    float footprint = distance(positionP.xyz, pc.camera.xyz) * pc.camera.w;
    // Per class: the same-surface neighbours, and the others as a fallback for a class that has
    // no same-surface pixel in the window (at edges), so that every pixel sees every VPL.
    vec3 sums[kMaxClasses], others[kMaxClasses];
    uint counts[kMaxClasses], otherCounts[kMaxClasses];
    uint classes = pc.interleave * pc.interleave;
    for (uint c = 0u; c < classes; ++c) {
        sums[c] = others[c] = vec3(0.0);
        counts[c] = otherCounts[c] = 0u;
    }
    int window = int(pc.interleave) + 1 + int(pc.interleave % 2u);
    int lo = -(window / 2);
    for (int dy = lo; dy < lo + window; ++dy)
        for (int dx = lo; dx < lo + window; ++dx) {
            ivec2 q = p + ivec2(dx, dy);
            if (q.x < 0 || q.y < 0 || q.x >= int(pc.width) || q.y >= int(pc.height)) continue;
            uint c = uint(q.x) % pc.interleave + pc.interleave * (uint(q.y) % pc.interleave);
            vec3 value = imageLoad(accumulation, q).rgb;
            if (dx == 0 && dy == 0 || sameSurface(p, q, positionP, normalP, albedoP, emissionP, footprint)) {
                sums[c] += value;
                counts[c] += 1u;
            } else {
                others[c] += value;
                otherCounts[c] += 1u;
            }
        }
    vec3 estimate = vec3(0.0);
    uint present = 0u;
    for (uint c = 0u; c < classes; ++c) {
        if (counts[c] > 0u) estimate += sums[c] / float(counts[c]);
        else if (otherCounts[c] > 0u) estimate += others[c] / float(otherCounts[c]);
        else continue;  // outside the image
        present += 1u;
    }
    return estimate / float(present);  // present >= 1: the pixel's own class
}

void main() {
    uvec2 p = gl_GlobalInvocationID.xy;
    if (p.x >= pc.width || p.y >= pc.height) return;
    vec4 v = imageLoad(accumulation, ivec2(p));
    if (pc.interleave > 1u) {
        vec4 emission = imageLoad(emissionAccumulation, ivec2(p));
        v = vec4(interleavedEstimate(ivec2(p), v.rgb) + emission.rgb, emission.a);
    }
    if (any(isnan(v)) || any(isinf(v))) {
        atomicAdd(nonFinite, 1u);
        v = vec4(0.0);
    }
    pixels[p.y * pc.width + p.x] = v * pc.scale;
}
