// The library names its settings in messages and logs (RenderSettings::interleave); the command
// line shows its users the option that sets each (--interleave).
#pragma once

#include <string>

namespace irad::cli {

// `message` with every "RenderSettings::member" (and the other settings structs' members) that
// an irad option sets replaced by that option; everything else is left as it is.
std::string inCliTerms(const std::string& message);

}  // namespace irad::cli
