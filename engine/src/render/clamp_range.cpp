#include "render/clamp_range.h"

#include <cmath>
#include <sstream>

namespace irad {

Status checkClamp(float clamp) {
    if (clamp >= 0 && clamp <= kMaxClamp) return {};
    std::ostringstream s;
    s << "RenderSettings::clamp " << clamp << " is outside 0.." << kMaxClamp
      << " (a clamp distance clamp * R beyond the scene's diameter 2 R leaves no pair of points farther apart "
         "than it: every pair would be clamped)";
    return Status::failure(ErrorCode::InvalidSettings, s.str());
}

}  // namespace irad
