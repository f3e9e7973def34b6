// --environment FILE [--environment-strength S], shared by render, reference and animate: the
// options' parsing and the loading of the map into the scene.
#pragma once

#include <map>
#include <string>

#include "arg_parsing.h"
#include "irad/scene.h"

namespace irad::cli {

struct EnvironmentOption {
    std::string file;  // empty: no environment
    float strength = 1.0f;
    bool strengthGiven = false;
};

// Adds the two options to a subcommand's table.
void addEnvironmentOptions(std::map<std::string, Handler>& options, EnvironmentOption& out);
// After parsing: the reason when the options do not go together, else empty.
std::string checkEnvironmentOption(const EnvironmentOption& option);

// Reads the map (when one was given) into scene.environment, printing its warnings on stderr.
// A failure is one line naming the file.
Status attachEnvironment(Scene& scene, const EnvironmentOption& option);

// The options' lines of the usage texts, concatenated into each subcommand's.
#define IRAD_ENVIRONMENT_USAGE                                                                          \
    "  --environment FILE  light the scene with an equirectangular radiance map (OpenEXR or Radiance\n" \
    "                      .hdr, +Y up, -Z at the map's centre; docs/environment.md); the camera sees\n" \
    "                      it where no geometry is hit (alpha 0 there)\n"                              \
    "  --environment-strength S  scale the map's radiance by S >= 0 (default 1)\n"

}  // namespace irad::cli
