// The visibility oracle: a session's own image with every VPL's visibility ray-traced instead
// of looked up in its shadow map. Same VPLs, same clamp, same BRDF, same passes and sub-pixel
// jitters, evaluated on the CPU against Embree with one shadow ray per pixel, pass and VPL, so
// that compareImages(session image, oracle image) measures the shadow maps' error alone, free of
// the estimator's noise (which both share exactly).
//
// Interleaved sampling is not reproduced: the oracle shades every VPL at every pixel, as
// RenderSettings::interleave = 1 does; against an interleaved render it measures the shadow
// maps and the interleave filter together.
#pragma once

#include <functional>

#include "irad/image.h"
#include "irad/result.h"

namespace irad {

class RenderSession;

struct OracleSettings {
    unsigned threads = 0;  // 0: every core
};

// Independent of how many of the session's passes were rendered: the oracle is always the
// complete image.
Result<Image> renderVisibilityOracle(const RenderSession& session, const OracleSettings& settings = {},
                                     const std::function<void(double fraction)>& progress = {});

}  // namespace irad
