// The spatial half of night rendering (operators/night/night.h has the per-pixel half):
//   loss of acuity: Gaussian blur, sigma = ppd / (2 pi acuity(La)) pixels, so the blur's MTF is
//     exp(-1/2) at the acuity limit; ppd = width / fov (pixels per degree, --fov, default 60);
//     acuity(La) from Larson, Rushmeier and Piatko 1997 (night.h). Skipped when sigma < 0.3 px
//     (photopic vision resolves every pixel).
//   noise (off by default): C *= max(0, 1 + n N(0, 1)) per pixel, from std::mt19937_64 seeded by
//     (seed, row), so the output is identical for any thread count (Thompson et al. 2002 add
//     noise to night images for the same reason: rod vision is noisy).
#pragma once

#include "core/image.h"

#include <string>

namespace otm {

struct NightSpatialOptions {
    double la_nits = 1.0;       // adaptation luminance, cd/m^2
    double fov_degrees = 60.0;  // horizontal field of view
    bool acuity = true;
    double noise = 0.0;         // relative std. dev., [0, 1]
    unsigned seed = 1;
    int nthreads = 0;
};

struct NightSpatialReport {
    double acuity_cpd = 0, sigma_px = 0;
    bool blurred = false, noisy = false;
    std::string reason;  // one line
};

// Acuity blur sigma in pixels for an image `width` px wide (pure).
double acuity_sigma_px(double la_nits, int width, double fov_degrees);

// Applies the acuity blur and the noise to the RGB of scene-linear `img` in place.
NightSpatialReport night_spatial(Image& img, const NightSpatialOptions& o);

}  // namespace otm
