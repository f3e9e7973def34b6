// The Cornell box's golden image, compared statistically with the committed EXR by
// golden_check.h (Filament's and Mitsuba's practice), never byte for byte; a failing test
// writes the image, the golden and a false-colour diff to the build's tests/output.
// `IRAD_UPDATE_GOLDENS=1 ctest -R Golden` rewrites the goldens; that is legitimate only when a
// change is meant to alter the image, and the new images were looked at.
// tests/test_golden_scenes.cpp holds the other scenes'.
#include <gtest/gtest.h>

#include "golden_check.h"

using namespace irad;

namespace {

// The render is deterministic for one driver (Halton points, fixed jitter); the tolerance
// absorbs what another rasteriser or LLVM version may move: shadow-map texels at edges and
// the order of float additions. 2 % relRMSE and 0.5 % per channel's mean are ~10x below what
// one VPL more or less changes at this N (measured: halving N moves relRMSE by ~0.2); up to 2 %
// of the pixels (the edge pixels where a shadow texel flips) may differ by more than 10 % of
// their value (the rule of test_golden_scenes.cpp).
const test::GoldenTolerance kTolerance{0.02, 0.005, 0.1, 0.02};

TEST(Golden, CornellBox) {
    RenderSettings s;
    s.width = s.height = 64;
    s.paths = 128;
    s.shadowResolution = 64;
    test::checkGolden("cornell_64", cornellBox(), s, kTolerance);
}

}  // namespace
