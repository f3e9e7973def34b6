// What the camera sees of the environment where no geometry is hit (docs/conventions.md,
// "Environment maps"). The rasteriser's passes leave such samples empty and count them in the
// pixel's alpha (the fraction of the pixel's jittered samples that hit geometry); the background
// is then added on the host: (1 - alpha) times the mean of the environment over the same
// jittered sample positions. Where the whole pixel sees the sky this is exactly the box-filtered
// estimate the passes would have made; on a silhouette it takes the sky's mean over the pixel for
// its mean over the uncovered part, which differs only where the sky changes within a pixel.
// At most the first kMaxBackgroundJitters jitters are used.
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "environment/environment_light.h"
#include "irad/image.h"
#include "scene/camera_setup.h"

namespace irad {

inline constexpr size_t kMaxBackgroundJitters = 64;

// jitters: the passes' sub-pixel jitters as jitteredClipFromWorld takes them (pixels, -0.5 .. 0.5):
// a pass with jitter j samples the pixel at its centre minus j.
void addEnvironmentBackground(Image& image, const EnvironmentLight& environment, const CameraSetup& camera,
                              const std::vector<glm::vec2>& jitters);

}  // namespace irad
