// Float images and their files. An Image holds linear RGBA, row-major, top row first; RGB is
// radiance, A is the fraction of the pixel covered by geometry (conventions.md §1).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "irad/result.h"

namespace irad {

struct Image {
    uint32_t width = 0, height = 0;
    std::vector<float> rgba;  // width * height * 4

    Image() = default;
    Image(uint32_t w, uint32_t h) : width(w), height(h), rgba(size_t(w) * h * 4, 0.0f) {}
    float* pixel(uint32_t x, uint32_t y) { return &rgba[(size_t(y) * width + x) * 4]; }
    const float* pixel(uint32_t x, uint32_t y) const { return &rgba[(size_t(y) * width + x) * 4]; }
};

// OpenEXR, RGBA 32-bit float, ZIP (lossless). Writes to "<path>.tmp-<pid>" and renames, so a
// failed write never leaves a partial file behind. A `path` that is a symbolic link is written
// through: the file it names is replaced and the link kept (writePng does the same).
Status writeExr(const Image& image, const std::string& path);
// Named numbers kept in an EXR header beside the pixels, as double attributes (irad render
// stores its error estimate there: "irad_estimate.relRMSE_lit", "irad_estimate.replicates").
using ExrNumbers = std::map<std::string, double>;
Status writeExr(const Image& image, const std::string& path, const ExrNumbers& numbers);
// Every double attribute of the file's header.
Result<ExrNumbers> readExrNumbers(const std::string& path);
// Any scanline or tiled file with R, G and B channels of any pixel type; A is 1 when absent.
// The image covers the file's data window.
Result<Image> readExr(const std::string& path);

// 8-bit sRGB RGB preview, clamped to [0, 1] after multiplying by 2^exposure; NaN shows black.
Status writePng(const Image& image, const std::string& path, float exposure = 0.0f);

}  // namespace irad
