// Sampling the glossy receivers' BRDF, shared by the reference path tracer and the clamp
// compensation's gather paths: a one-sample mixture of GGX's visible normals (chosen with
// probability specularChance) and the cosine lobe, and the mixture's density, so that the
// weight f cos / pdf balances the two lobes rather than the chosen one's ratio alone.
#pragma once

#include <glm/glm.hpp>

#include "sampling/point_set.h"
#include "scene/brdf.h"

namespace irad {

// A direction wi about the shading normal n, seen from v (toward the viewer). Draws pick, u0
// and u1 from rng in that order whichever lobe is picked; false where the reflection about the
// sampled normal degenerates.
bool sampleGlossyMixture(const brdf::Surface& surface, glm::vec3 n, glm::vec3 v, float specularChance, Pcg32& rng,
                         glm::vec3& wi);

// The mixture's solid-angle density of wi, cosX = n . wi.
float glossyMixturePdf(const brdf::Surface& surface, glm::vec3 n, glm::vec3 v, float specularChance, glm::vec3 wi,
                       float cosX);

}  // namespace irad
