#include "irad/result.h"

namespace irad {

const char* errorCodeName(ErrorCode code) {
    switch (code) {
    case ErrorCode::None: return "none";
    case ErrorCode::InvalidSettings: return "invalid settings";
    case ErrorCode::InvalidScene: return "invalid scene";
    case ErrorCode::File: return "file";
    case ErrorCode::Vulkan: return "vulkan";
    case ErrorCode::UnsupportedDevice: return "unsupported device";
    case ErrorCode::OutOfMemory: return "out of memory";
    case ErrorCode::Numerical: return "numerical";
    case ErrorCode::Internal: return "internal";
    case ErrorCode::Other: return "other";
    }
    return "unknown";
}

}  // namespace irad
