// Reading environment maps: OpenEXR through readExr, Radiance .hdr through stb_image. Every
// failure is one line naming the file, so that `irad` can print it as it is.
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <string>

#include <stb_image.h>

#include "irad/environment.h"
#include "irad/image.h"

namespace irad {
namespace {

bool endsWith(const std::string& s, const std::string& tail) {
    if (s.size() < tail.size()) return false;
    for (size_t i = 0; i < tail.size(); ++i)
        if (std::tolower(static_cast<unsigned char>(s[s.size() - tail.size() + i])) != tail[i]) return false;
    return true;
}

Status fileFailure(const std::string& path, const std::string& what) { return Status::failure(ErrorCode::File, path + ": " + what); }

Result<EnvironmentMap> readExrMap(const std::string& path) {
    auto image = readExr(path);
    if (!image) return image.status();
    EnvironmentMap map;
    map.width = image->width;
    map.height = image->height;
    map.rgb.resize(size_t(map.width) * map.height * 3);
    for (size_t i = 0, n = size_t(map.width) * map.height; i < n; ++i)
        for (size_t c = 0; c < 3; ++c) map.rgb[3 * i + c] = image->rgba[4 * i + c];
    return map;
}

// stb_image reads through these callbacks so that a truncated file can be told from a whole
// one: stb asks for bytes past the end only when the file ends before its pixels do (its own
// reader would hand it zeros instead, and a cut-off map would load as a dark one).
struct HdrReader {
    std::FILE* file = nullptr;
    bool readPastEnd = false;
};

int readBytes(void* user, char* data, int size) {
    auto* r = static_cast<HdrReader*>(user);
    size_t n = std::fread(data, 1, size_t(size), r->file);
    if (n == 0 && size > 0) r->readPastEnd = true;
    return int(n);
}
void skipBytes(void* user, int n) { std::fseek(static_cast<HdrReader*>(user)->file, n, SEEK_CUR); }
int atEnd(void* user) { return std::feof(static_cast<HdrReader*>(user)->file); }

Result<EnvironmentMap> readHdrMap(const std::string& path) {
    HdrReader reader{std::fopen(path.c_str(), "rb")};
    if (!reader.file) return fileFailure(path, errno == ENOENT ? "no such file" : "cannot open file");
    stbi_io_callbacks callbacks{readBytes, skipBytes, atEnd};
    int w = 0, h = 0, channels = 0;
    float* pixels = stbi_loadf_from_callbacks(&callbacks, &reader, &w, &h, &channels, 3);
    std::fclose(reader.file);
    if (!pixels) return fileFailure(path, std::string("not a readable Radiance HDR file (") + stbi_failure_reason() + ")");
    EnvironmentMap map;
    map.width = uint32_t(w);
    map.height = uint32_t(h);
    map.rgb.assign(pixels, pixels + size_t(w) * size_t(h) * 3);
    stbi_image_free(pixels);
    if (reader.readPastEnd) return fileFailure(path, "truncated: the file ends before its pixels do");
    return map;
}

std::string describeTexel(size_t index, uint32_t width) {
    return "(" + std::to_string(index % width) + ", " + std::to_string(index / width) + ")";
}

}  // namespace

Status checkEnvironmentMap(const EnvironmentMap& map) {
    const std::string& who = map.source.empty() ? std::string("environment map") : map.source;
    if (!map.present() || map.rgb.size() != size_t(map.width) * map.height * 3)
        return fileFailure(who, "the map is empty or its texel storage does not match its size");
    if (!std::isfinite(map.strength) || map.strength < 0)
        return fileFailure(who, "strength " + std::to_string(map.strength) + " is not a finite number >= 0");
    double sum = 0;
    for (size_t i = 0; i < map.rgb.size(); ++i) {
        const float v = map.rgb[i];
        if (!std::isfinite(v)) return fileFailure(who, "texel " + describeTexel(i / 3, map.width) + " is not finite");
        if (v < 0) return fileFailure(who, "texel " + describeTexel(i / 3, map.width) + " is negative");
        sum += v;
    }
    if (!(sum * map.strength > 0)) return fileFailure(who, "the map emits nothing (its texel sum is zero)");
    if (!std::isfinite(sum * map.strength)) return fileFailure(who, "the map's texel sum overflows");
    return {};
}

Result<LoadedEnvironment> loadEnvironmentMap(const std::string& path) {
    Result<EnvironmentMap> read = endsWith(path, ".hdr") ? readHdrMap(path) : readExrMap(path);
    if (!read) return read.status();
    LoadedEnvironment loaded;
    loaded.map = std::move(*read);
    loaded.map.source = path;
    if (Status s = checkEnvironmentMap(loaded.map); !s) return s;
    if (loaded.map.width != 2 * loaded.map.height)
        loaded.warnings.push_back(path + ": the map is " + std::to_string(loaded.map.width) + " x " +
                                  std::to_string(loaded.map.height) +
                                  ", not 2:1; it is stretched over the sphere as if it were");
    return loaded;
}

}  // namespace irad
