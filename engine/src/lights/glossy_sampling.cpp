#include "lights/glossy_sampling.h"

#include <algorithm>

#include "lights/light_sampler.h"

namespace irad {

bool sampleGlossyMixture(const brdf::Surface& surface, glm::vec3 n, glm::vec3 v, float specularChance, Pcg32& rng,
                         glm::vec3& wi) {
    double pick = rng.nextDouble(), u0 = rng.nextDouble(), u1 = rng.nextDouble();
    if (!(pick < specularChance)) {
        wi = cosineDirection(n, u0, u1);
        return true;
    }
    brdf::Frame frame(n);
    glm::vec3 h = frame.toWorld(brdf::sampleVisibleNormal(frame.toLocal(v), surface.alpha, float(u0), float(u1)));
    wi = 2.0f * glm::dot(v, h) * h - v;
    float len = glm::length(wi);
    if (!(len > 0)) return false;
    wi /= len;
    return true;
}

float glossyMixturePdf(const brdf::Surface& surface, glm::vec3 n, glm::vec3 v, float specularChance, glm::vec3 wi,
                       float cosX) {
    float pdf = (1.0f - specularChance) * std::max(0.0f, cosX) * brdf::kInvPi;
    if (specularChance > 0) pdf += specularChance * brdf::visibleNormalPdf(surface, n, v, wi);
    return pdf;
}

}  // namespace irad
