// 8-bit sRGB PNG previews (conventions.md §1): RGB only, since a preview is shown opaque; the EXR beside
// it keeps the coverage in A.
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <unistd.h>
#include <vector>

#include <stb_image_write.h>

#include "image/srgb.h"
#include "image/write_target.h"
#include "irad/image.h"

namespace irad {
namespace {

constexpr int kPreviewChannels = 3;

Status fileFailure(const std::string& path, const std::string& what) {
    return Status::failure(ErrorCode::File, path + ": " + what);
}

std::vector<uint8_t> previewPixels(const Image& image, float exposure) {
    const float scale = std::exp2(exposure);
    const size_t pixelCount = size_t(image.width) * image.height;
    std::vector<uint8_t> pixels(pixelCount * kPreviewChannels);
    for (size_t p = 0; p < pixelCount; ++p)
        for (int c = 0; c < kPreviewChannels; ++c)
            pixels[p * kPreviewChannels + c] = linearToSrgb8(image.rgba[p * 4 + c] * scale);
    return pixels;
}

void appendBytes(void* context, void* data, int size) {
    auto* bytes = static_cast<std::vector<uint8_t>*>(context);
    const auto* begin = static_cast<const uint8_t*>(data);
    bytes->insert(bytes->end(), begin, begin + size);
}

// Encodes in memory, so that file errors come from our own writes and carry errno.
std::vector<uint8_t> encodePng(const Image& image, float exposure) {
    const std::vector<uint8_t> pixels = previewPixels(image, exposure);
    std::vector<uint8_t> png;
    const int rowBytes = int(image.width) * kPreviewChannels;
    if (!stbi_write_png_to_func(appendBytes, &png, int(image.width), int(image.height),
                                kPreviewChannels, pixels.data(), rowBytes))
        png.clear();
    return png;
}

bool isWellFormed(const Image& image) {
    return image.width > 0 && image.height > 0 &&
           image.rgba.size() == size_t(image.width) * image.height * 4;
}

// Writes all of `bytes` to a temporary file and renames it over `path` (through a symbolic
// link, the file it names); on any failure the temporary file is removed and `path` is untouched.
Status replaceFile(const std::string& path, const std::vector<uint8_t>& bytes) {
    const std::string target = writeTarget(path);
    const std::string temporary = temporaryFor(target);
    FILE* file = std::fopen(temporary.c_str(), "wb");
    if (!file) return fileFailure(path, std::string("cannot create file: ") + std::strerror(errno));
    const bool written = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
    const int writeErrno = errno;
    const bool closed = std::fclose(file) == 0;  // flushes: a full disk may show up only here
    if (!written || !closed) {
        const int error = written ? errno : writeErrno;
        std::remove(temporary.c_str());
        return fileFailure(path, std::string("cannot write file: ") + std::strerror(error));
    }
    if (std::rename(temporary.c_str(), target.c_str()) != 0) {
        const int error = errno;
        std::remove(temporary.c_str());
        return fileFailure(path, std::string("cannot replace file: ") + std::strerror(error));
    }
    return {};
}

}  // namespace

Status writePng(const Image& image, const std::string& path, float exposure) {
    if (!isWellFormed(image))
        return fileFailure(path, "image is empty or its pixel storage does not match its size");
    // stb's int arithmetic bounds the size it can encode.
    if (uint64_t(image.width) * kPreviewChannels * image.height > uint64_t(INT32_MAX))
        return fileFailure(path, "image is too large for a PNG preview");
    const std::vector<uint8_t> png = encodePng(image, exposure);
    if (png.empty()) return fileFailure(path, "PNG encoding failed");
    return replaceFile(path, png);
}

}  // namespace irad
