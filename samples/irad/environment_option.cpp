#include "environment_option.h"

#include <cstdio>

#include "command_line.h"
#include "irad/environment.h"

namespace irad::cli {

void addEnvironmentOptions(CLI::App& command, EnvironmentOption& out) {
    command
        .add_option("--environment", out.file,
                    "light the scene with an equirectangular radiance map (OpenEXR or\n"
                    "Radiance .hdr, +Y up, -Z at the map's centre; docs/environment.md);\n"
                    "the camera sees it where no geometry is hit (alpha 0 there)")
        ->type_name("FILE")
        ->check(satisfying([](const std::string& v) { return !v.empty(); }, "a file name"));
    command.add_option("--environment-strength", out.strength, "scale the map's radiance by S")
        ->type_name("S")
        ->check(numberAtLeast(0))
        ->capture_default_str();
}

std::string checkEnvironmentOptions(const CLI::App& command, const EnvironmentOption& option) {
    if (command.count("--environment-strength") && option.file.empty()) return "--environment-strength needs --environment FILE";
    return {};
}

Status attachEnvironment(Scene& scene, const EnvironmentOption& option) {
    if (option.file.empty()) return {};
    auto loaded = loadEnvironmentMap(option.file);
    if (!loaded) return loaded.status();
    for (const std::string& w : loaded->warnings) std::fprintf(stderr, "irad: warning: %s\n", w.c_str());
    scene.environment = std::move(loaded->map);
    scene.environment.strength = option.strength;
    // A strength of 0 leaves nothing that emits: checked as the loaded map was.
    return checkEnvironmentMap(scene.environment);
}

}  // namespace irad::cli
