// The glTF 2.0 metallic-roughness BRDF (glTF 2.0 specification, appendix B.3.5, the "final BRDF"
// that shares c_diff, f0 and alpha between the metal and the dielectric):
//
//   c_diff = baseColor (1 - metallic)          (the rho of conventions.md §1)
//   f0     = mix(0.04, baseColor, metallic)
//   alpha  = roughness^2
//   F      = f0 + (1 - f0) (1 - |V.H|)^5       (Schlick)
//   f      = (1 - F) c_diff / pi  +  F D V
//
// with D the Trowbridge-Reitz/GGX distribution and V = G2 / (4 |N.L| |N.V|) Smith's
// *height-correlated* masking-shadowing (Heitz 2014, the form the Khronos sample renderer uses;
// the appendix writes the separable G1(L) G1(V): the same at normal incidence, darker toward
// grazing views, by 4 % at roughness 0.5 and 27 % at roughness 1 for view cosine 0.1).
//
// This is the C++ mirror of gltfBrdf() in shaders/shade.frag: the same operations in the same
// order, in float, so that the renderer (GLSL), the reference path tracer and the tests evaluate
// one function. Keep both in step.
//
// Domain: reflection only. The specular lobe needs both N.L > 0 and N.V > 0; the diffuse lobe
// needs N.L > 0 only, as the renderer's Lambertian shading always has (a view below the shading
// normal, possible at silhouettes of smooth-shaded meshes, keeps its diffuse shading).
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>

namespace irad::brdf {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInvPi = 0.318309886183790671538f;
constexpr float kDielectricF0 = 0.04f;
// alpha is floored here (and in shaders/gbuffer.frag.glsl): GGX at alpha -> 0 is a mirror, which
// point sources (VPLs, punctual lights) can never light and whose D overflows float. 1e-3 is
// roughness 0.032, a polished surface; the reference path tracer uses the same floor, so both
// render the same surface.
constexpr float kMinAlpha = 1e-3f;

// What the BRDF needs at one surface point.
struct Surface {
    glm::vec3 diffuse{0};  // c_diff
    glm::vec3 f0{kDielectricF0};
    float alpha = 1.0f;    // roughness^2, floored at kMinAlpha
};

// Clamps metallic and roughness to [0, 1] (as SceneGeometry::albedo clamps metallic).
inline Surface surfaceFrom(glm::vec3 baseColor, float metallic, float roughness) {
    metallic = std::clamp(metallic, 0.0f, 1.0f);
    roughness = std::clamp(roughness, 0.0f, 1.0f);
    Surface s;
    s.diffuse = baseColor * (1.0f - metallic);
    s.f0 = glm::mix(glm::vec3(kDielectricF0), baseColor, metallic);
    s.alpha = std::max(roughness * roughness, kMinAlpha);
    return s;
}

// GGX D(h) with sin2 = 1 - (N.H)^2 passed in (computed as |N x H|^2: no cancellation near the peak).
inline float ggxD(float nh, float sin2, float alpha) {
    if (nh <= 0.0f) return 0.0f;
    float a2 = alpha * alpha;
    float d = nh * nh * a2 + sin2;
    return a2 / (kPi * d * d);
}

// Height-correlated Smith visibility V = G2 / (4 N.L N.V), for N.L, N.V > 0.
inline float smithVisibility(float nl, float nv, float alpha) {
    float a2 = alpha * alpha;
    float gv = nl * std::sqrt(nv * nv * (1.0f - a2) + a2);
    float gl = nv * std::sqrt(nl * nl * (1.0f - a2) + a2);
    return 0.5f / (gv + gl);
}

// Smith's G1 for GGX (the masking of one direction), for the VNDF density.
inline float smithG1(float nv, float alpha) {
    float a2 = alpha * alpha;
    return 2.0f * nv / (nv + std::sqrt(a2 + (1.0f - a2) * nv * nv));
}

inline glm::vec3 schlick(glm::vec3 f0, float vh) {
    float m = 1.0f - std::clamp(vh, 0.0f, 1.0f);
    float m2 = m * m;
    return f0 + (glm::vec3(1.0f) - f0) * (m2 * m2 * m);
}

// The two lobes apart; f = diffuse + specular.
struct Lobes {
    glm::vec3 diffuse{0}, specular{0};
};

// n, v (toward the viewer) and l (toward the light) unit vectors.
inline Lobes evaluateLobes(const Surface& s, glm::vec3 n, glm::vec3 v, glm::vec3 l) {
    Lobes out;
    float nl = glm::dot(n, l);
    if (!(nl > 0.0f)) return out;
    float nv = glm::dot(n, v);
    glm::vec3 hs = v + l;
    float hlen2 = glm::dot(hs, hs);
    // v = -l: no half vector; only the diffuse lobe (with F at grazing, vh = 0) is defined.
    glm::vec3 h = hlen2 > 0.0f ? hs / std::sqrt(hlen2) : n;
    float vh = hlen2 > 0.0f ? glm::dot(v, h) : 0.0f;
    glm::vec3 F = schlick(s.f0, vh);
    out.diffuse = (glm::vec3(1.0f) - F) * s.diffuse * kInvPi;
    if (nv > 0.0f && hlen2 > 0.0f) {
        glm::vec3 c = glm::cross(n, h);
        float D = ggxD(glm::dot(n, h), glm::dot(c, c), s.alpha);
        out.specular = F * (D * smithVisibility(nl, nv, s.alpha));
    }
    return out;
}

inline glm::vec3 evaluate(const Surface& s, glm::vec3 n, glm::vec3 v, glm::vec3 l) {
    Lobes lobes = evaluateLobes(s, n, v, l);
    return lobes.diffuse + lobes.specular;
}

// --- Sampling (the reference path tracer) ---------------------------------------------------

// An orthonormal frame around a unit normal (Duff et al. 2017, as vpl_setup.comp builds it).
struct Frame {
    glm::vec3 t, b, n;
    explicit Frame(glm::vec3 normal) : n(normal) {
        float sign = normal.z >= 0.0f ? 1.0f : -1.0f;
        float a = -1.0f / (sign + normal.z);
        float bb = normal.x * normal.y * a;
        t = glm::vec3(1.0f + sign * normal.x * normal.x * a, sign * bb, -sign * normal.x);
        b = glm::vec3(bb, sign + normal.y * normal.y * a, -normal.y);
    }
    glm::vec3 toLocal(glm::vec3 w) const { return {glm::dot(w, t), glm::dot(w, b), glm::dot(w, n)}; }
    glm::vec3 toWorld(glm::vec3 w) const { return w.x * t + w.y * b + w.z * n; }
};

// A visible normal of GGX for the local view direction ve (z up, ve.z > 0): Heitz 2018,
// "Sampling the GGX Distribution of Visible Normals". Density of the returned h:
// G1(ve) max(0, ve.h) D(h) / ve.z.
inline glm::vec3 sampleVisibleNormal(glm::vec3 ve, float alpha, float u0, float u1) {
    glm::vec3 vh = glm::normalize(glm::vec3(alpha * ve.x, alpha * ve.y, ve.z));
    float lensq = vh.x * vh.x + vh.y * vh.y;
    glm::vec3 t1 = lensq > 0.0f ? glm::vec3(-vh.y, vh.x, 0.0f) / std::sqrt(lensq) : glm::vec3(1, 0, 0);
    glm::vec3 t2 = glm::cross(vh, t1);
    float r = std::sqrt(u0);
    float phi = 2.0f * kPi * u1;
    float p1 = r * std::cos(phi), p2 = r * std::sin(phi);
    float s = 0.5f * (1.0f + vh.z);
    p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * p2;
    glm::vec3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2)) * vh;
    return glm::normalize(glm::vec3(alpha * nh.x, alpha * nh.y, std::max(0.0f, nh.z)));
}

// Solid-angle density of l = reflect(-v, h) with h from sampleVisibleNormal:
// G1(v) D(h) / (4 N.V). Zero when l or v is below the surface.
inline float visibleNormalPdf(const Surface& s, glm::vec3 n, glm::vec3 v, glm::vec3 l) {
    float nv = glm::dot(n, v), nl = glm::dot(n, l);
    if (!(nv > 0.0f) || !(nl > 0.0f)) return 0.0f;
    glm::vec3 hs = v + l;
    float hlen2 = glm::dot(hs, hs);
    if (!(hlen2 > 0.0f)) return 0.0f;
    glm::vec3 h = hs / std::sqrt(hlen2);
    glm::vec3 c = glm::cross(n, h);
    float D = ggxD(glm::dot(n, h), glm::dot(c, c), s.alpha);
    return smithG1(nv, s.alpha) * D / (4.0f * nv);
}

// The probability with which the reference picks the specular lobe (else cosine sampling) at
// this surface for this view: the lobes' rough weights, luminance of F(N.V) against that of the
// diffuse lobe, with at least 1/4 for the specular lobe whenever both exist (a glossy
// reflection of a bright wall is otherwise found too rarely). Any value in (0, 1] stays unbiased.
inline float specularSelection(const Surface& s, float nv) {
    if (!(nv > 0.0f)) return 0.0f;
    auto lum = [](glm::vec3 c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; };
    glm::vec3 F = schlick(s.f0, nv);
    float spec = lum(F), diff = lum((glm::vec3(1.0f) - F) * s.diffuse);
    if (!(diff > 0.0f)) return 1.0f;
    if (!(spec > 0.0f)) return 0.0f;
    return std::max(0.25f, spec / (spec + diff));
}

}  // namespace irad::brdf
