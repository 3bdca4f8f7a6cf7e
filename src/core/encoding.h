// Display encodings and colour-difference maths, for the engine, the benchmarks and the tests.
//   gamma    V = L^(1/g) (the lecture's "Gamma Correction"; pure power law)
//   sRGB     IEC 61966-2-1:1999 eq. 5, piecewise: 12.92 L for L <= 0.0031308, else
//            1.055 L^(1/2.4) - 0.055
//   PQ       SMPTE ST 2084 inverse EOTF, for Delta E ITP
//   dE ITP   ITU-R BT.2124 from display-linear Rec.709 at a 100 cd/m^2 white
// Ranges: linear input any double; negative and NaN encode to 0, +Inf to 1.
#pragma once

#include "core/color.h"

#include <algorithm>
#include <cmath>

namespace otm {

// The display exponent g of `--display gamma` and of the gamma operator: 2.2 a typical display
// (the lecture; sRGB's effective exponent), [1, 3] (the lecture gives 1.7 to 2.2)
constexpr double kDefaultGamma = 2.2;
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

// SMPTE ST 2084 inverse EOTF, y = L / 10000 cd/m^2, in [0, 1]
inline double pq_encode(double y)
{
    const double m1 = 2610.0 / 16384, m2 = 2523.0 / 4096 * 128, c1 = 3424.0 / 4096, c2 = 2413.0 / 4096 * 32,
                 c3 = 2392.0 / 4096 * 32;
    const double ym = std::pow(std::max(y, 0.0), m1);
    return std::pow((c1 + c2 * ym) / (1 + c3 * ym), m2);
}

// ITU-R BT.2124 Delta E ITP between two display-linear Rec.709 colours (white = 100 cd/m^2)
double delta_e_itp(const double a_rec709[3], const double b_rec709[3]);

}  // namespace otm
