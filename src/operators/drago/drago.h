// Drago, Myszkowski, Annen and Chiba 2003, "Adaptive Logarithmic Mapping For Displaying High
// Contrast Scenes" (Eurographics, Computer Graphics Forum 22(3)), one of the lecture's "More Tone
// Mapping" operators:
//   Lw    = Yw / Lwa                            world luminance relative to the world adaptation
//                                               luminance Lwa, the log-average exp(mean ln(delta + Yw))
//   Ld    = (Ldmax 0.01 / log10(Lwmax + 1)) ln(Lw + 1) / ln(2 + 8 (Lw / Lwmax)^(ln b / ln 0.5))    (eq. 4)
// The logarithm's base moves from 2 in the shadows to 10 at the maximum Lwmax, along Perlin and
// Hoffert's (1989) bias function t^(ln b / ln 0.5) (the paper's sec. 3.1). At Lw = Lwmax both
// logarithms are ln(Lwmax + 1) and ln 10, so Ld = Ldmax 0.01: display white.
// Defaults and their reasons:
//   b = 0.85: the bias the paper recommends (sec. 4: values 0.7 to 0.9 are useful, 0.85 gave the
//     best results in its study); the peer pfstmo_drago03 and Luminance HDR default to it.
//   Lwmax: the frame's maximum luminance over Lwa (`max`), as the paper and pfstmo_drago03; an
//     adaptive value ("lwmax_stops", temporal adaptation smooths it) beside the scale 1 / Lwa.
//   Ldmax = 100 cd/m^2, the paper's reference display, for which Ldmax 0.01 = 1: display-linear
//     output in [0, 1] whatever the display (encodings and gamut policy as every operator's).
//   delta = 1e-4 (relative units) in the log-average: Drago's own code, as pfstmo_drago03 keeps it
//     (`log(Y + 1e-4)`); the project's other operators use pfstools' Reinhard 1e-5.
// Beyond Lwmax (a given --lwmax below the frame's maximum) eq. 4 is outside its domain: it rises
// slowly above 1, then bends back below it for large Lw. The curve holds display white there:
// f(L) = 1 for L >= Lwmax (continuous, since eq. 4 gives 1 at Lwmax), so that pixels above Lwmax
// show the chromaticity of display white's luminance whatever their level, in the engine and in
// the OCIO look alike (whose LUT ends at half's 65504). Eq. 4 itself can exceed 1 before Lwmax
// for b < 0.85 (the colour step and the display clip as for any channel above 1); min(f, 1) is
// monotone on [0, +Inf) for every b in (0, 1] (tests/test_drago.cpp).
// pfstmo_drago03 has a FAST variant (Pade approximations of ln(x + 1) over 3x3 blocks) compiled
// out by default; we compute eq. 4 exactly.
#pragma once

#include "operators/operator.h"

#include <algorithm>
#include <cmath>

namespace otm {

constexpr double kDragoBias = 0.85;     // Drago 2003 sec. 4
constexpr double kDragoDelta = 1e-4;    // Drago's code (pfstmo_drago03 calculateLuminance)

// The operator's own options (Params::own<DragoOptions>()); delta is Params' (shared).
struct DragoOptions {
    double bias = kDragoBias;          // --bias: b in (0, 1]
    bool lwmax_from_frame = true;      // --lwmax max: the frame's maximum over Lwa
    double lwmax = kInf;               // --lwmax W: Lwmax in units of Lwa, > 0
};

// Perlin and Hoffert's bias exponent ln b / ln 0.5 of eq. 4 (0 for b = 1: the base-10 logarithm)
inline double drago_bias_exponent(double bias) { return std::log(bias) / std::log(0.5); }

// Eq. 4 for Ldmax = 100 cd/m^2 on L = Lw / Lwa with white W = Lwmax (scaled, > 0, finite) and
// bias exponent p, display white from W on (see above). L <= 0 or NaN gives 0; +Inf 1.
inline double drago_curve(double L, double W, double p)
{
    if (!(L > 0))
        return 0.0;
    if (!(L < W))
        return 1.0;
    // log10(W + 1) as log1p(W) / ln 10: exact for small W too, so that f(W) = 1
    const double f = std::log1p(L) / std::log(2.0 + 8.0 * std::pow(L / W, p)) * (std::log(10.0) / std::log1p(W));
    return f;
}

// The smallest L with min(f(L), 1) >= Ld for Ld in [0, 1] (bisection, to double precision);
// 0 for Ld <= 0, +Inf for Ld > 1.
double drago_inverse_curve(double Ld, double W, double p);

const Operator& drago_operator();

}  // namespace otm
