// Normalisation (the lecture, "Normalizing the Intensities"):
//     Ld = L / Lmax
// Lmax is a robust maximum, the 99.9th percentile of the positive luminances by default, so
// one hot pixel (a firefly) does not darken the frame; `--max-percentile 100` gives the true
// maximum. Only for scenes of low dynamic range: it keeps contrast ratios, so detail below
// Lmax / 255 is lost in 8 bits.
//   Units: relative; s = 1 / Lmax.  Valid Lmax: finite, > 0 (an all-black frame gives s = 1).
#pragma once

namespace otm {

constexpr double kDefaultMaxPercentile = 99.9;
// Auto policy: normalisation alone when the robust range p1..p99.9 spans at most this many
// orders of magnitude (an 8-bit display shows about 2.4, so normalisation keeps every level).
constexpr double kLdrOrders = 2.0;

// The operator's own options (Params::own<NormalizeOptions>())
struct NormalizeOptions {
    double max_percentile = kDefaultMaxPercentile;  // --max-percentile: Lmax percentile in (0, 100]; 100 = true maximum
};

inline double normalize_scale(double lmax) { return (lmax > 0 && lmax < 1e300) ? 1.0 / lmax : 1.0; }

}  // namespace otm
