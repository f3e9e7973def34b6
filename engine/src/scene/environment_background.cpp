#include "scene/environment_background.h"

#include <algorithm>

#include "scene/camera_rays.h"

namespace irad {

void addEnvironmentBackground(Image& image, const EnvironmentLight& environment, const CameraSetup& camera,
                              const std::vector<glm::vec2>& jitters) {
    if (jitters.empty()) return;
    const CameraRays rays(camera, image.width, image.height);
    // The passes' jitters are a Halton (2, 3) sequence: its first kMaxBackgroundJitters points
    // already cover the pixel evenly, and a render of thousands of passes would otherwise look
    // the sky up thousands of times per pixel.
    const size_t used = std::min(jitters.size(), kMaxBackgroundJitters);
    const float share = 1.0f / float(used);
    for (uint32_t y = 0; y < image.height; ++y)
        for (uint32_t x = 0; x < image.width; ++x) {
            float* p = image.pixel(x, y);
            const float uncovered = 1.0f - p[3];
            if (!(uncovered > 0)) continue;
            glm::vec3 sum(0);
            for (size_t k = 0; k < used; ++k)
                sum += environment.radiance(rays.through(x + 0.5 - jitters[k].x, y + 0.5 - jitters[k].y).direction);
            const glm::vec3 sky = sum * (share * uncovered);
            p[0] += sky.x;
            p[1] += sky.y;
            p[2] += sky.z;
        }
}

}  // namespace irad
