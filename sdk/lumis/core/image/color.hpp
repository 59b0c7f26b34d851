#pragma once
// Colour conversions shared by every layer. Linear Rec.709 RGB is the working space.
#include <cmath>

namespace lumis::color {

// Rec.709 / sRGB luminance weights for linear RGB.
inline constexpr float kLumaR = 0.2126f;
inline constexpr float kLumaG = 0.7152f;
inline constexpr float kLumaB = 0.0722f;

inline float luminance(float r, float g, float b) { return kLumaR * r + kLumaG * g + kLumaB * b; }

// IEC 61966-2-1 transfer functions on [0, 1].
inline float srgbToLinear(float c)
{
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}
inline float linearToSrgb(float c)
{
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

} // namespace lumis::color
