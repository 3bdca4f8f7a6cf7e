// Fattal, Lischinski and Werman 2002, "Gradient domain high dynamic range compression" (ACM
// SIGGRAPH, TOG 21(3)), the lecture's "gradient compression" ("More Tone Mapping"): large
// gradients of the log luminance are attenuated, small ones kept, and the image is integrated
// back from the attenuated field.
//   H        = ln(100 (Y - Ymin) / (Ymax - Ymin) + 1e-4)   the log luminance (as pfstmo_fattal02;
//                                                          the paper: H = ln L)
//   H_k      Gaussian pyramid: H_0 = H; H_k+1 = the 2x2 mean of [1 2 1]/4-blurred H_k, down
//            to the last level whose smaller side is at least kFattalMinSize
//   |grad H_k| by central differences over 2^(k+1)          (sec. 4, "divided by 2^(k+1)")
//   phi_k    = (a_k / (|grad H_k| + n)) ((|grad H_k| + n) / a_k)^beta,  a_k = alpha mean|grad H_k|
//                                                          (eq. 4 with pfstmo's noise term n;
//                                                          1 where |grad H_k| <= 1e-4)
//   Phi      = Phi_0, Phi_d-1 = L(Phi_d) phi_d-1 from the coarsest level d - 1 = 0 .. to the
//            finest, L the linear interpolation onto the next finer grid (eq. 5); levels finer
//            than the detail level D are not attenuated (phi_k = 1 for k < D, pfstmo's
//            --detail-level)
//   G        = Phi grad H, on forward differences, Phi at the midpoints    (eq. 3)
//   lap I    = div G, backward differences, the Neumann boundary, solved exactly by the DCT
//            (filters/poisson.h)                           (sec. 5)
//   Lout     = exp(gamma I), then normalised between its black- and white-point percentiles:
//   Ld       = (Lout - Lout_b) / (Lout_w - Lout_b), at least 0          (pfstmo_fattal02)
//   Cd       = (C / Y)^s Ld                                (sec. 5, colour)
// Defaults are pfstmo_fattal02's (pfstools 2.2, man page), which its users know; the paper's
// beside them:
//   alpha 1 (the paper 0.1): with pfstmo a_k = alpha mean|grad H_k|, and alpha other than 1
//     only acts as a global gamma alpha^(levels (1 - beta)) (pfstmo's man page)
//   beta 0.9 (the paper 0.8 .. 0.9); gamma 0.8 (the paper none, i.e. 1); saturation 0.8 (the
//     paper 0.4 .. 0.6); detail level 3 (the paper 0); black point 0.1 %, white point 0.5 %
//     (the paper none)
//   noise 0.002 (the paper none): pfstmo's man page says 0.001 alpha, but pfstmo_fattal02 -v
//     reports a floor of 0.002 for every alpha, and its output matches that value
//   kFattalMinSize 8: pfstmo's with its FFT solver (the paper's pyramid stops at 32 px)
// Where this differs from pfstmo_fattal02 (tests/test_fattal.cpp measures the difference):
//   - the boundary: pfstmo's FFT solver reflects about the edge pixel (U(-1) = U(1)) and adjusts
//     the right-hand side; here the gradient field is zero across the border and the solve is
//     the exact Neumann problem of that field (U(-1) = U(0)), so `--beta 1` returns H exactly
//   - pfstmo subtracts 1e-4 from exp(gamma I), whose scale its solver fixes arbitrarily; here
//     Lout = exp(gamma I), normalised in a form that cannot overflow (fattal_compress), and
//     black is 0 (pfstmo writes 1e-4)
//   - the white point 0 is the maximum (pfstmo aborts)
// pfstmo's upsampling (nearest neighbour, then the [1 2 1]/4 blur) is the linear interpolation of
// eq. 5 on grids whose pixel centres align at half a coarse pixel, so the two agree there.
//
// The global form. Without its spatial step (the OCIO look, `--global`, and `analyze`'s curve),
// the operator is its beta = 1 case: no gradient is attenuated, I = H, and for a frame with a
// black pixel (Ymin = 0) Ld = ((Y + e)^gamma - e^gamma) / ((Yw + e)^gamma - e^gamma), e = 1e-4 Ymax/100:
// the curve f(L) = L^gamma on L = s Y, s = 1 / Yw, Yw the white point's percentile (exactly so
// for gamma = 1; for gamma < 1 within the offset e near black). The gradient step (engine/local.h)
// writes each pixel so that the global setup gives the gradient-domain Ld, as the local
// variants of Reinhard and Ward do; since the step normalises its own result, the setup it
// runs with is s = 1 / Ymax and f the identity (no percentile of the input, no power twice).
// The saturation exponent, which OCIO's xyY step cannot express, is 1 in the look.
//
#pragma once

#include "operators/operator.h"

#include <cmath>
#include <optional>
#include <vector>

namespace otm {

constexpr double kFattalAlpha = 1.0;        // pfstmo_fattal02 --alpha (the paper: 0.1)
constexpr double kFattalBeta = 0.9;         // pfstmo_fattal02 --beta (the paper: 0.8 .. 0.9)
constexpr double kFattalGamma = 0.8;        // pfstmo_fattal02 --gamma
constexpr double kFattalSaturation = 0.8;   // pfstmo_fattal02 --saturation (the paper: 0.4 .. 0.6)
constexpr double kFattalNoise = 2e-3;       // pfstmo_fattal02's noise floor, whatever alpha (-v reports it)
constexpr int kFattalDetailLevel = 3;       // pfstmo_fattal02 --detail-level with its FFT solver
constexpr double kFattalBlackPoint = 0.1;   // pfstmo_fattal02 --black-point, % of pixels
constexpr double kFattalWhitePoint = 0.5;   // pfstmo_fattal02 --white-point, % of pixels
constexpr int kFattalMinSize = 8;           // pfstmo_fattal02's MSIZE with its FFT solver
constexpr double kFattalGradFloor = 1e-4;   // pfstmo_fattal02: no attenuation at or below
constexpr double kFattalLogOffset = 1e-4;   // pfstmo_fattal02: H = ln(100 Y' + 1e-4)

// The operator's own options (Params::own<FattalOptions>())
struct FattalOptions {
    double alpha = kFattalAlpha;            // --alpha: a_k = alpha mean|grad H_k|, (0, 10]
    double beta = kFattalBeta;              // --beta, (0, 2]
    double gamma = kFattalGamma;            // --lgamma: Lout = exp(I)^gamma, (0, 3]
    double saturation = kFattalSaturation;  // --saturation: Cd = (C/Y)^s Ld, [0, 2]
    double noise = kFattalNoise;            // --noise: n of phi_k, [0, 10]
    int detail_level = kFattalDetailLevel;  // --detail-level: finest attenuated level, [0, 16]
    double black_point = kFattalBlackPoint;  // --black-point: % of pixels at black, [0, 50)
    double white_point = kFattalWhitePoint;  // --white-point: % of pixels at or above white, [0, 50)
};

// A level of the pyramid: w x h values, row-major
struct FattalLevel {
    int w = 0, h = 0;
    std::vector<double> v;
};

// The number of levels for a w x h frame: halve min(w, h) while it is at least kFattalMinSize
// (at least 1)
int fattal_levels(int w, int h);
// The [1 2 1]/4 blur in x then y, the edge repeated (in place)
void fattal_blur(FattalLevel& l);
// The Gaussian pyramid of H (its level 0 is H itself)
std::vector<FattalLevel> fattal_pyramid(const FattalLevel& H, int levels);
// |grad H_k| by central differences over 2^(k+1) (the edge repeated), and its mean
double fattal_gradient(const FattalLevel& Hk, int k, FattalLevel& grad);
// phi_k of one gradient magnitude
inline double fattal_phi(double grad, double a, double beta, double noise)
{
    if (!(grad > kFattalGradFloor) || !(a > 0))
        return 1.0;
    const double g = grad + noise;
    return a / g * std::pow(g / a, beta);
}
// The attenuation Phi at level 0 (size of pyramid[0]) from the pyramid of H
void fattal_attenuation(const std::vector<FattalLevel>& pyramid, const FattalOptions& o, FattalLevel& phi);

// Phi at level 0 row by row, without its full plane (what fattal_compress uses; equal to
// fattal_attenuation's plane, tested): the levels from 1 on are reduced from H by rows, their
// attenuation is done once, then row(y) interpolates level 1 onto row y of level 0 (and
// attenuates it there when the detail level is 0). `H` must outlive it.
class FattalPhi {
public:
    FattalPhi(const FattalLevel& H, const FattalOptions& o, int levels, int nthreads = 0);
    // Row y of Phi at level 0 (H.w values)
    void row(int y, double* out) const;

private:
    const FattalLevel& H_;
    FattalOptions o_;
    int levels_;
    FattalLevel coarse_;    // Phi at level 1 (levels >= 2), else unused
    double a0_ = 0;         // alpha mean|grad H_0|, where level 0 is attenuated
    bool attenuate0_ = false;
};

// Level k + 1 of the pyramid from level k: the [1 2 1]/4 blur, then the 2x2 mean, by rows
FattalLevel fattal_reduce(const FattalLevel& fine, int nthreads = 0);

// The whole operator on a luminance plane (w x h, finite, >= 0): Ld display-linear, >= 0 (above
// 1 for the white point's pixels). Returns the line for the log.
std::string fattal_compress(const std::vector<double>& Y, int w, int h, const FattalOptions& o,
                            std::vector<double>& Ld, int nthreads = 0);

const Operator& fattal_operator();

}  // namespace otm
