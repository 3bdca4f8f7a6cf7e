// Local adaptation, a spatial step of the pipeline (ocio_tonemap/pipeline.h) between bloom and
// the tone map, for two operators:
//
// Reinhard, Stark, Shirley, Ferwerda 2002, sec. 3.2, "dodging-and-burning" (eq. 5-9):
//   R_i(x, y, s) = 1/(pi (alpha_i s)^2) exp(-(x^2 + y^2)/(alpha_i s)^2)                   (eq. 5)
//   alpha_1 = 1/(2 sqrt 2), alpha_2 = 1.6 alpha_1                                     (sec. 3.2)
//   V_i(x, y, s) = L conv R_i                                                            (eq. 6)
//   V(x, y, s) = (V_1 - V_2) / (2^phi a / s^2 + V_1)                                     (eq. 7)
//   scales s_i = 1.6^i, i = 0 .. n - 1 (n = --scales, 8); phi = 8, epsilon = 0.05     (sec. 3.2)
//   s_m: scanning i from the smallest scale, the last scale before the first with |V| >= eps
//        (the smallest if even that one fails; the largest if none fails)                (eq. 8)
//   L_d(x, y) = L(x, y) / (1 + V_1(x, y, s_m))                                           (eq. 9)
// L is the scaled luminance of eq. 2 (a / L~w Lw, the key and log-average of the global
// operator). Eq. 9 has no white point: Lwhite (eq. 4) is not used, as in Reinhard's own code.
// Because alpha_2 s_i = alpha_1 s_{i+1}, V_2 at scale i is V_1 at scale i + 1: n scales need
// n + 1 Gaussians.
//
// Ward 1994 local: the contrast-based scale factor m (Ward 1994, eq. 6) with the world
// adaptation luminance Lwa replaced at each pixel by a local one,
//   Lwa(x, y) = exp( G_sigma conv log(delta + Lw) ) - no delta subtracted, as the global
//   log-average of ocio_tonemap/stats.h; Ld = m(Lwa(x, y)) Lw,
// a Gaussian-weighted log-average (the lecture: "can be made local by computing a local
// adaptation radiance"). sigma = --adapt-radius, in pixels ("16", "16px") or degrees of the
// horizontal field of view ("0.5deg", with --fov, default 60). Default 0.5 degree: the 1-degree
// foveal field over which Ward Larson, Rushmeier and Piatko 1997 ("A visibility matching tone
// reproduction operator", sec. 4) compute adaptation luminances, as +-1 sigma.
//
// The Gaussians, exact: each kernel weight is the integral of the profile over the pixel's
// square, a product of erf differences in x and y (as Reinhard's code does), so every kernel
// sums to 1, even at s = 1 where alpha s = 0.35 px. Borders reflect symmetrically (the edge
// pixel repeated: ... c b a | a b c ...). Convolution with an even kernel under that reflection
// is diagonal in the DCT-II basis, so one forward 2D DCT-II of the plane (pocketfft, double)
// serves every scale: per scale, the spectrum times the kernel's transfer function, then one
// inverse 2D DCT (type III). The transfer function of the sampled, pixel-integrated and
// reflected kernel is exact by Poisson summation:
//   H(k) = sum_m sinc(nu + m) exp(-(pi sigma_p (nu + m))^2), nu = k / (2N),
// so the cost per scale is that of one transform whatever the scale, and the result is the
// direct double-precision convolution up to rounding (tests/test_local.cpp: 1e-4 relative).
// The three smallest kernels (at most 19 taps above 1e-30) are direct separable sums in
// double instead, exact too and cheaper than a transform.
//
// Colour and the rest of the pipeline. The step rewrites each pixel's RGB by one factor, so
// that the global setup's own curve f and scale s, applied per pixel by the engine, give the
// local result: Y' = f^-1(Ld) / s, C' = C Y'/Y (chromaticity kept, the saturation exponent and
// the gamut policy as the global operator). Ld at or above f's display white is mapped to
// f^-1(1) (display white; +Inf for eq. 3, then f^-1(1 - 1e-9)). A host that applies the config's
// look on the GPU or the CPU does the same: measure the look (plugin::LookProcessor::adapt),
// local_adapt() with that setup, then LookProcessor::apply.
// NaN/Inf policy: non-finite pixels neither spread nor are rewritten (0 in the blur input; the
// engine then applies its own policy to them); negative channels count as 0 in Y.
#pragma once

#include "ocio_tonemap/image.h"
#include "ocio_tonemap/operator.h"

#include <cstdint>
#include <string>
#include <vector>

namespace otm {

constexpr double kLocalAlpha1 = 0.35355339059327373;  // 1/(2 sqrt 2), Reinhard 2002 sec. 3.2
constexpr double kLocalAlpha2 = 1.6 * kLocalAlpha1;   // Reinhard 2002 sec. 3.2
constexpr double kLocalScaleRatio = 1.6;              // s_i = 1.6^i, Reinhard 2002 sec. 3.2
constexpr int kLocalScales = 8;                       // Reinhard 2002 sec. 3.2 (pfstools: 8)
constexpr double kLocalPhi = 8.0;                     // Reinhard 2002 sec. 3.2 (pfstools: 1)
constexpr double kLocalEpsilon = 0.05;                // Reinhard 2002 sec. 3.2
constexpr double kAdaptRadiusDegrees = 0.5;           // Ward Larson et al. 1997: 1-degree fovea

// Options: Params::local switches the step on, for an operator with Operator::has_local();
// the operator's own options carry its parameters (Reinhard: --scales, --phi, --epsilon;
// Ward 1994: --adapt-radius), and validate (ocio_tonemap/registry.h) checks them.

// Pixel-integrated 1D weights of the profile exp(-x^2 / sigma_p^2) / (sqrt(pi) sigma_p):
// w(n) = (erf((n + 1/2)/sigma_p) - erf((n - 1/2)/sigma_p)) / 2, for n = -radius .. radius.
std::vector<double> local_kernel_1d(double sigma_p, int radius);
// The kernel's transfer function for the DCT of length n: H(k), k = 0 .. n - 1 (see above).
std::vector<double> local_transfer(double sigma_p, int n);

// The plane (w x h, row-major, finite) convolved with the 2D profile R of width sigma_p (alpha
// s, in pixels; the product of local_kernel_1d in x and y), with symmetric borders: the forward
// transform once (the constructor), then one inverse per width (convolve). Widths up to 0.91 px
// (s <= 1.6^2 for alpha_1) take the direct separable sum instead, exact as well and cheaper than
// a transform. `plane` must outlive the bank; one convolve at a time per bank (it reuses a
// buffer), each convolve itself runs on nthreads.
class GaussianBank {
public:
    GaussianBank(const std::vector<double>& plane, int w, int h, int nthreads = 0);
    ~GaussianBank();
    GaussianBank(const GaussianBank&) = delete;
    GaussianBank& operator=(const GaussianBank&) = delete;
    // Writes the convolution with width sigma_p into `out` (resized to w x h).
    void convolve(double sigma_p, std::vector<double>& out) const;

    struct Impl;  // local.cpp
    const Impl& impl() const { return *impl_; }

private:
    Impl* impl_;
};

// Reinhard 2002 eq. 5-9 on the scaled luminance L (w x h, finite, >= 0) with key a: Ld per
// pixel; scale_map (if given) receives the index m of s_m per pixel.
struct DodgeBurnOptions {
    double key = 0.18;
    int scales = kLocalScales;
    double phi = kLocalPhi;
    double epsilon = kLocalEpsilon;
    int nthreads = 0;
};
void dodge_and_burn(const std::vector<double>& L, int w, int h, const DodgeBurnOptions& o, std::vector<double>& Ld,
                    std::vector<uint8_t>* scale_map = nullptr);

// Ward's local adaptation luminance (relative units): exp(G_sigma conv log(delta + Y)).
void local_log_average(const std::vector<double>& Y, int w, int h, double sigma_px, double delta,
                       std::vector<double>& out, int nthreads = 0);

struct LocalReport {
    bool applied = false;
    std::string reason;              // one line
    std::vector<uint8_t> scale_map;  // Reinhard: m per pixel (w x h), when asked for
};

// The spatial step: rewrites the RGB of scene-linear `img` so that the global setup `t`
// (resolved for p.op from `stats` and `cal` of the same image) gives the local operator's
// result (see above). p.op must have a local variant (Operator::has_local).
LocalReport local_adapt(Image& img, const ToneSetup& t, const Params& p, const ImageStats& stats,
                        const Calibration& cal, int nthreads = 0, bool want_scale_map = false);

// When a scene calls for local adaptation, from its statistics and the global setup's curve.
//   range_stops:  log2(p99 / p1), the scene's dynamic range without its outliers
//   crushed:      the fraction of finite pixels that the global curve puts in the bottom or
//                 top 5 % of sRGB display codes (Ld encoded below 0.05 or above 0.95)
// Recommended when range_stops >= kLocalRangeStops and crushed >= kLocalCrushed. Tuned on the
// built-in sunlit interior and the OpenEXR sample images (docs/local.md lists what it chose on
// each): 12 stops is where the global curve starts to lose a room's shadows or a window's
// highlights (Desk 15.0, Tree 13.1, interior 16.8 stops pass; Bonita 11.6, MtTamNorth 10.4 do not);
// 10 % of the frame in the outer codes separates those scenes (12.5 %, 15.5 %, 24 %) from
// wide-range frames where only a light source or a shadow corner is crushed (StageEnvLatLong:
// 13.8 stops, 7 %).
constexpr double kLocalRangeStops = 12.0;
constexpr double kLocalCrushed = 0.10;
constexpr double kLocalCodeBand = 0.05;
struct LocalAdvice {
    bool recommended = false;
    double range_stops = 0, crushed = 0, crushed_low = 0, crushed_high = 0;
    std::string reason;  // one line, with the numbers and the thresholds
};
LocalAdvice advise_local(const Image& img, const ToneSetup& t, const ImageStats& stats, int nthreads = 0);

}  // namespace otm
