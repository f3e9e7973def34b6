#include "setting_names.h"

#include <cctype>
#include <map>

namespace irad::cli {
namespace {

// Each settings member that an option of render, reference, animate or bench sets.
const std::map<std::string, std::string>& optionForSetting() {
    static const std::map<std::string, std::string> table{
        {"RenderSettings::width", "--width"},
        {"RenderSettings::height", "--height"},
        {"RenderSettings::paths", "--paths"},
        {"RenderSettings::sampler", "--sampler"},
        {"RenderSettings::seed", "--seed"},
        {"RenderSettings::maxBounces", "--max-bounces"},
        {"RenderSettings::maxVpls", "--max-vpls"},
        {"RenderSettings::clamp", "--clamp"},
        {"RenderSettings::clampKind", "--clamp-kind"},
        {"RenderSettings::shadowResolution", "--shadow-res"},
        {"RenderSettings::shadowNormals", "--shadow-normals"},
        {"RenderSettings::camera", "--camera"},
        {"RenderSettings::vplsPerBatch", "--batch"},
        {"RenderSettings::interleave", "--interleave"},
        {"RenderSettings::placement", "--vpl-placement"},
        {"RenderSettings::brdf", "--brdf"},
        {"DynamicSettings::pathsPerFrame", "--paths-per-frame"},
        {"DynamicSettings::framesOfHistory", "--history"},
        {"ReferenceSettings::width", "--width"},
        {"ReferenceSettings::height", "--height"},
        {"ReferenceSettings::samplesPerPixel", "--spp"},
        {"ReferenceSettings::maxDepth", "--max-bounces"},
        {"ReferenceSettings::camera", "--camera"},
        {"ReferenceSettings::seed", "--seed"},
        {"ReferenceSettings::threads", "--threads"},
        {"ReferenceSettings::brdf", "--brdf"},
        {"CompensationSettings::samplesPerPixel", "--compensate"},
        {"Scene::environment", "--environment FILE"},
    };
    return table;
}

bool isIdentifierChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

}  // namespace

std::string inCliTerms(const std::string& message) {
    std::string out;
    size_t i = 0;
    while (i < message.size()) {
        // A qualified name "Struct::member": take it whole, so that clamp never matches clampKind.
        size_t colons = message.find("::", i);
        if (colons == std::string::npos) break;
        size_t begin = colons;
        while (begin > i && isIdentifierChar(message[begin - 1])) --begin;
        size_t end = colons + 2;
        while (end < message.size() && isIdentifierChar(message[end])) ++end;
        auto found = optionForSetting().find(message.substr(begin, end - begin));
        out += message.substr(i, begin - i);
        out += found != optionForSetting().end() ? found->second : message.substr(begin, end - begin);
        i = end;
    }
    return out + message.substr(std::min(i, message.size()));
}

}  // namespace irad::cli
