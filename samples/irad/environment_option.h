// --environment FILE [--environment-strength S], shared by render, reference and animate: the
// options' declaration and the loading of the map into the scene.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "irad/scene.h"

namespace irad::cli {

struct EnvironmentOption {
    std::string file;  // empty: no environment
    float strength = 1.0f;
};

// Declares the two options on a subcommand.
void addEnvironmentOptions(CLI::App& command, EnvironmentOption& out);
// After parsing: the reason when the options do not go together, else empty.
std::string checkEnvironmentOptions(const CLI::App& command, const EnvironmentOption& option);

// Reads the map (when one was given) into scene.environment, printing its warnings on stderr.
// A failure is one line naming the file.
Status attachEnvironment(Scene& scene, const EnvironmentOption& option);

}  // namespace irad::cli
