#include "environment_option.h"

#include <cstdio>

#include "irad/environment.h"

namespace irad::cli {

void addEnvironmentOptions(std::map<std::string, Handler>& options, EnvironmentOption& out) {
    options["--environment"] = [&out](const std::string& v) {
        if (v.empty()) return std::string("--environment expects a file name");
        out.file = v;
        return std::string();
    };
    options["--environment-strength"] = [&out](const std::string& v) {
        float s;
        if (!parseFloat(v, s) || s < 0) return "--environment-strength expects a number >= 0, got '" + v + "'";
        out.strength = s;
        out.strengthGiven = true;
        return std::string();
    };
}

std::string checkEnvironmentOption(const EnvironmentOption& option) {
    if (option.strengthGiven && option.file.empty()) return "--environment-strength needs --environment FILE";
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
