// The sRGB transfer function (IEC 61966-2-1): encoding for PNG previews, decoding for 8-bit
// textures (conventions.md §1: base colour and emission textures are sRGB-decoded).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace irad {

// Encoded value in [0, 1] to linear. The piecewise curve, not gamma 2.2: the two differ by up
// to a few 8-bit steps, which would bias albedo and emission.
inline float srgbToLinear(float encoded) {
    if (encoded <= 0.04045f) return encoded / 12.92f;
    return std::pow((encoded + 0.055f) / 1.055f, 2.4f);
}

// Linear value in [0, 1] to encoded; 0.0031308 is where the linear toe meets the power curve.
inline float linearToSrgb(float linear) {
    if (linear <= 0.0031308f) return linear * 12.92f;
    return 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

// Linear to an 8-bit code, clamped to [0, 1] and rounded to nearest; NaN becomes 0 so that a
// broken pixel shows black in a preview instead of an arbitrary byte.
inline uint8_t linearToSrgb8(float linear) {
    if (!(linear > 0.0f)) return 0;  // also catches NaN
    if (linear >= 1.0f) return 255;
    return static_cast<uint8_t>(linearToSrgb(linear) * 255.0f + 0.5f);
}

// Linear value of each 8-bit code: textures decode through this table instead of a pow per
// texel.
inline const float* srgbDecodeTable() {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i) t[i] = srgbToLinear(float(i) / 255.0f);
        return t;
    }();
    return table.data();
}

}  // namespace irad
