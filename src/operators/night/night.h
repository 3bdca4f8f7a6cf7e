// Night rendering (the lecture's last topic), after Jensen, Premoze, Shirley, Thompson,
// Ferwerda and Stark 2000, "Night Rendering", and Thompson, Shirley and Ferwerda 2002, "A
// Spatial Post-Processing Algorithm for Images of Night Scenes".
//
// Per pixel, on scene-linear XYZ (relative units; La in cd/m^2 needs the calibration):
//   Scotopic luminance   V = Y [1.33 (1 + (Y + Z)/X) - 1.68]              (Larson, Rushmeier and
//                        Piatko 1997, eq. 3); V >= 0, 0 where X = 0
//   Blue shift           the scotopic percept is a desaturated blue: chromaticity
//                        (x, y) = (0.25, 0.25), luminance V                (Thompson et al. 2002)
//   Mesopic blend        C = w C_photopic + (1 - w) C_scotopic, with
//                        w = clamp((log10 La - log10 0.005) / (log10 5 - log10 0.005), 0, 1)
//   The mesopic range 0.005 to 5 cd/m^2 is CIE 191:2010's; interpolating linearly in
//   log10 La across it is our choice: continuous, w = 1 (the identity) for photopic La >= 5,
//   w = 0 (fully scotopic) below 0.005 cd/m^2.
// La is the adaptation luminance: the log-average photopic luminance in cd/m^2.
// Spatial part (operators/night/acuity.h, the operator's spatial_step): loss of acuity, a Gaussian blur of sigma
//   ppd / (2 pi acuity(La)) pixels, with the acuity of Larson et al. 1997 (after Shaler 1937),
//   acuity(La) = 17.25 atan(1.4 log10 La + 0.35) + 25.72 cycles/degree; and optional
//   seeded noise (off by default).
#pragma once

#include "core/color.h"
#include "core/vision.h"
#include "core/image.h"
#include "operators/operator.h"
#include "operators/reinhard/reinhard.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace otm {

constexpr double kScotopicX = 0.25, kScotopicY = 0.25;  // Thompson et al. 2002 blue shift

// LRP 1997 eq. 3. XYZ in any consistent units; returns V in the same units, >= 0.
inline double scotopic_luminance(double X, double Y, double Z)
{
    if (!(X > 0) || !(Y > 0))
        return 0.0;
    return std::max(0.0, Y * (1.33 * (1.0 + (Y + Z) / X) - 1.68));
}

// Photopic weight w of the mesopic blend for adaptation luminance La (cd/m^2), in [0, 1].
inline double mesopic_weight(double la_nits)
{
    if (!(la_nits > 0))
        return 0.0;
    const double t = (std::log10(la_nits) - std::log10(kMesopicLow)) / (std::log10(kMesopicHigh) - std::log10(kMesopicLow));
    return std::clamp(t, 0.0, 1.0);
}

// Larson et al. 1997 visual acuity, cycles per degree, for La in cd/m^2.
inline double visual_acuity(double la_nits)
{
    return 17.25 * std::atan(1.4 * std::log10(std::max(la_nits, 1e-12)) + 0.35) + 25.72;
}

// The per-pixel night map on working-space RGB with matrix to XYZ `m` and its inverse `inv`.
// Input channels must be finite and >= 0 (the engine's policy runs first).
inline void night_pixel(const Mat3& m, const Mat3& inv, double w, double rgb[3])
{
    if (w >= 1.0)
        return;  // photopic: the identity
    const Vec3 xyz = apply(m, { rgb[0], rgb[1], rgb[2] });
    const double V = scotopic_luminance(xyz[0], xyz[1], xyz[2]);
    // Scotopic colour: xyY (0.25, 0.25, V) -> XYZ (V, V, 2V)
    const Vec3 s = apply(inv, { V * kScotopicX / kScotopicY, V, V * (1 - kScotopicX - kScotopicY) / kScotopicY });
    for (int i = 0; i < 3; ++i)
        rgb[i] = w * rgb[i] + (1.0 - w) * s[i];
}

// Night: La (log-average photopic luminance, cd/m^2) and the mesopic weight w (or the
// --night-weight override).
// The operator's own options (Params::own<NightOptions>()); delta and fov are Params' (shared).
struct NightOptions {
    ReinhardOptions curve;            // the photographic curve after the night map (--key, --white, ...)
    std::optional<double> weight;     // --night-weight: photopic weight w in [0, 1]; default from La
    double noise = 0.0;               // --night-noise: std. dev. of seeded luminance noise, [0, 1]; 0 = off
    unsigned seed = 1;                // --seed
    bool acuity = true;               // the acuity blur (spatial); --no-acuity
};

struct NightAdaptation {
    double la_nits = 0, weight = 1;
};
NightAdaptation night_adaptation(const Params& p, const ImageStats& photopic, const Calibration& cal);
// A setup's viewer adaptation (ToneSetup::viewer) as adaptive values, for every operator that uses
// the night model: `la_stops` (log2 La, cd/m^2) and `night_weight` (w where the frame gave it;
// NaN otherwise) into v; and back into the setup (w only where the viewer is modelled), with a
// line for the log ("La 0.02 cd/m^2, w 0.5", "" when nothing was set)
void put_viewer_values(const ToneSetup& t, AdaptiveValues& v);
std::string set_viewer_values(ToneSetup& t, const AdaptiveValues& v);
// The per-pixel night map of every pixel (policy first: NaN/negatives as 0; +Inf kept).
Image night_map_image(const Image& in, double weight, int nthreads = 0);

}  // namespace otm
