// The sRGB transfer functions (IEC 61966-2-1): the exact piecewise curve, not a 2.2 gamma,
// so that 8-bit files round-trip with what other tools write and read.
#pragma once

#include <cmath>

namespace clshade {

// Linear [0, 1] -> encoded [0, 1] (the OETF).
inline float srgb_encode(float linear) {
    if (linear <= 0.0031308f) return 12.92f * linear;
    return 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

// Encoded [0, 1] -> linear [0, 1] (its inverse).
inline float srgb_decode(float encoded) {
    if (encoded <= 0.04045f) return encoded / 12.92f;
    return std::pow((encoded + 0.055f) / 1.055f, 2.4f);
}

}  // namespace clshade
