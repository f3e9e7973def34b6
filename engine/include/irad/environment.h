// An environment map: radiance arriving from infinitely far away, stored as an equirectangular
// image, +Y up (docs/conventions.md, "Environment maps"). A world direction d = (x, y, z) looks
// up u = 0.5 + atan2(x, -z) / (2 pi), v = acos(y) / pi, texel (0, 0) at the top-left corner,
// u to the right, v downward; the map is sampled bilinearly, wrapping in u. It lights the scene
// as an emitter of its own and the camera sees it where no geometry is hit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "irad/result.h"

namespace irad {

struct EnvironmentMap {
    uint32_t width = 0, height = 0;  // 0 x 0: no environment
    std::vector<float> rgb;  // linear radiance, three floats per texel, row-major from the top row
    float strength = 1.0f;   // scales every texel (--environment-strength)
    std::string source;      // file name, used in messages

    bool present() const { return width > 0 && height > 0; }
};

struct LoadedEnvironment {
    EnvironmentMap map;
    std::vector<std::string> warnings;  // one line each, naming the file (a map that is not 2:1)
};

// Reads an equirectangular map from an OpenEXR file (or a Radiance .hdr file) and checks it with
// checkEnvironmentMap. Failures are one line, "<file>: <what>".
Result<LoadedEnvironment> loadEnvironmentMap(const std::string& path);

// What a map must be to light a scene: storage matching its size, finite texels, a finite
// strength >= 0, and a texel sum (over channels and texels) that is positive. Negative texels
// are refused too: radiance is never negative.
Status checkEnvironmentMap(const EnvironmentMap& map);

}  // namespace irad
