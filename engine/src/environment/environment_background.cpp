#include "environment/environment_background.h"

#include "reference/camera_rays.h"

namespace irad {

void addEnvironmentBackground(Image& image, const EnvironmentLight& environment, const CameraSetup& camera,
                              const std::vector<glm::vec2>& jitters) {
    if (jitters.empty()) return;
    const CameraRays rays(camera, image.width, image.height);
    const float share = 1.0f / float(jitters.size());
    for (uint32_t y = 0; y < image.height; ++y)
        for (uint32_t x = 0; x < image.width; ++x) {
            float* p = image.pixel(x, y);
            const float uncovered = 1.0f - p[3];
            if (!(uncovered > 0)) continue;
            glm::vec3 sum(0);
            for (glm::vec2 j : jitters)
                sum += environment.radiance(rays.through(x + 0.5 - j.x, y + 0.5 - j.y).direction);
            const glm::vec3 sky = sum * (share * uncovered);
            p[0] += sky.x;
            p[1] += sky.y;
            p[2] += sky.z;
        }
}

}  // namespace irad
