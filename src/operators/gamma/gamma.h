// Gamma correction (the lecture, "Gamma Correction"):
//     Ld = L^(1/g),   g in [1.0, 3.0], default 2.2.
// Not tone mapping: it compensates for the display's power-law response (CRT gamma ~2.2;
// the lecture gives g = 1.7 to 2.2). As an operator it leaves the scene values unscaled
// (s = 1, f = identity, so values above 1 clip) and encodes with g. It is also the
// `--display gamma` encoding applied after any other operator.
//   Input: display-linear L, any float; negative and NaN map to 0, +Inf to 1.
//   Output: encoded value in [0, 1] for L in [0, 1]; L > 1 gives > 1 (clipped by the writer).
#pragma once

#include <cmath>

namespace otm {

constexpr double kDefaultGamma = 2.2;  // typical display (lecture; sRGB's effective exponent)
constexpr double kMinGamma = 1.0;
constexpr double kMaxGamma = 3.0;

inline double gamma_encode(double linear, double g)
{
    if (!(linear > 0))  // also NaN
        return 0.0;
    if (std::isinf(linear))
        return 1.0;
    return std::pow(linear, 1.0 / g);
}

// sRGB encoding, IEC 61966-2-1:1999 eq. 5: 12.92 L for L <= 0.0031308, else 1.055 L^(1/2.4) - 0.055.
inline double srgb_encode(double linear)
{
    if (!(linear > 0))
        return 0.0;
    if (std::isinf(linear))
        return 1.0;
    return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

inline double srgb_decode(double encoded)
{
    if (!(encoded > 0))
        return 0.0;
    return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

}  // namespace otm
