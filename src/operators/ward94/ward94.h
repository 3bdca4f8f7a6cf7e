// Ward 1994, "A contrast-based scalefactor for luminance display" (Graphics Gems IV), as in the
// lecture ("Contrast Based Scale Factor"):
//   Blackwell's threshold (CIE 1981):  dL(La) = 0.0594 (1.219 + La^0.4)^2.5       cd/m^2
//   Ward asks dL(Lda) = m dL(Lwa), so that a just-visible step in the world is just visible on
//   the display, and normalises by the display maximum:
//       m = (1 / Ld_max) * ((1.219 + Lda^0.4) / (1.219 + Lwa^0.4))^2.5              (Ward 1994, eq. 6)
//       Ld = m * Lw     (Lw in cd/m^2, Ld display-linear in [0, 1])
//   with Lda = Ld_max / 2 (Ward's choice) and Lwa the log-average world luminance in cd/m^2.
//   Defaults: Ld_max = 100 cd/m^2, the SDR reference display peak (ITU-R BT.1886 practice).
//
// Absolute luminance. Ward's m is not scale-invariant, so the world luminance must be in
// cd/m^2: Lw = nits_per_unit * Y. The lecture's 683 lm/W is the peak luminous efficacy of
// monochromatic 555 nm light: it converts spectral radiance (W/(sr m^2 nm), weighted by V)
// into cd/m^2. RGB renders are not spectral, so files say what 1.0 means instead:
//   1. the OpenEXR `whiteLuminance` attribute (cd/m^2 of RGB 1,1,1);
//   2. Radiance .hdr files: 179 lm/W, Radiance's white efficacy (WHTEFFICACY, Ward 1994 "The
//      RADIANCE lighting simulation system"): 179 * Y gives cd/m^2;
//   3. otherwise `--nits-per-unit`, default 100 cd/m^2 per unit (1.0 = SDR reference white).
//   An explicit `--nits-per-unit` overrides 1 and 2.
//   Valid input: Lwa > 0 (clamped to 1e-10 cd/m^2), Ld_max in (0, 1e4].
#pragma once

#include "core/units.h"
#include "operators/operator.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace otm {

// Ward 1994 local: the contrast-based scale factor m (Ward 1994, eq. 6) with the world
// adaptation luminance Lwa replaced at each pixel by a local one,
//   Lwa(x, y) = exp( G_sigma conv log(delta + Lw) ) - no delta subtracted, as the global
//   log-average of core/stats.h; Ld = m(Lwa(x, y)) Lw,
// a Gaussian-weighted log-average (the lecture: "can be made local by computing a local
// adaptation radiance"). sigma = --adapt-radius, in pixels ("16", "16px") or degrees of the
// horizontal field of view ("0.5deg", with --fov, default 60). Default 0.5 degree: the 1-degree
// foveal field over which Ward Larson, Rushmeier and Piatko 1997 ("A visibility matching tone
// reproduction operator", sec. 4) compute adaptation luminances, as +-1 sigma.
//
constexpr double kAdaptRadiusDegrees = 0.5;           // Ward Larson et al. 1997: 1-degree fovea

// Ward's local adaptation luminance (relative units): exp(G_sigma conv log(delta + Y)).
void local_log_average(const std::vector<double>& Y, int w, int h, double sigma_px, double delta,
                       std::vector<double>& out, int nthreads = 0);

constexpr double kDefaultLdMax = 100.0;          // cd/m^2

// Blackwell 1981 threshold as used by Ward 1994, eq. 2. La in cd/m^2, result in cd/m^2.
// The operator's own options (Params::own<Ward94Options>()); nits_per_unit and fov are Params' (shared).
struct Ward94Options {
    double ld_max = kDefaultLdMax;            // --ld-max: display maximum luminance, cd/m^2, (0, 1e4]
    // --local: Ward's adaptation luminance per pixel (engine/local.h; local_log_average above)
    double adapt_radius = kAdaptRadiusDegrees;  // --adapt-radius: the Gaussian's sigma
    bool adapt_radius_degrees = true;           // in degrees of the Params::fov_degrees field, else pixels
};

// Parses --adapt-radius: "R" or "Rpx" (pixels) or "Rdeg" (degrees of field), R > 0; throws
// otm::Error in the one-line form otherwise.
void parse_adapt_radius(const std::string& text, Ward94Options& o);
// The local Gaussian's sigma in pixels for an image `width` px wide (degrees of p.fov_degrees).
double adapt_radius_px(const Params& p, int width);

inline double blackwell_threshold(double la) { return 0.0594 * std::pow(1.219 + std::pow(la, 0.4), 2.5); }

// Ward 1994 eq. 6 with the lecture's 1/Ld_max. lwa_nits, ld_max in cd/m^2. Returns m in 1/(cd/m^2).
inline double ward94_scale_factor(double lwa_nits, double ld_max)
{
    const double lwa = std::max(lwa_nits, 1e-10);
    const double lda = ld_max / 2.0;
    return (1.0 / ld_max) * std::pow((1.219 + std::pow(lda, 0.4)) / (1.219 + std::pow(lwa, 0.4)), 2.5);
}

}  // namespace otm
