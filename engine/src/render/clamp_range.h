// The range RenderSettings::clamp may take (irad/renderer.h, kMaxClamp), checked alike by the
// renderer and the clamp compensation.
#pragma once

#include "irad/renderer.h"

namespace irad {

// A failure naming RenderSettings::clamp when it is not a finite number in 0..kMaxClamp.
Status checkClamp(float clamp);

}  // namespace irad
