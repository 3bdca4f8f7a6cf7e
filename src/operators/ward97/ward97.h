// Ward Larson, Rushmeier and Piatko 1997, "A Visibility Matching Tone Reproduction Operator for
// High Dynamic Range Scenes" (IEEE TVCG 3(4)): histogram adjustment, the lecture's "More Tone
// Mapping" histogram technique. One monotone curve per image, from the histogram of its
// brightness B = ln Lw (Lw in cd/m^2) over foveal samples:
//   P(b)  = sum of the counts of the bins below b / T                 the cumulative distribution
//   Bd    = ln Ldmin + (ln Ldmax - ln Ldmin) P(Bw)                     display brightness
//   Ld    = exp(Bd), shown as (Ld - Ldmin) / (Ldmax - Ldmin)           display-linear [0, 1]
// Plain histogram equalisation exaggerates contrast where the histogram peaks. The paper caps
// every bin at a ceiling so that no display contrast exceeds the scene's, dLd/dLw <= Ld/Lw
// (linear ceiling), or that no contrast invisible in the scene becomes visible on the display,
// dLd/dLw <= dLt(Ld)/dLt(Lw) with dLt Ferwerda 1996's threshold (core/vision.h; human ceiling):
//   f(b_i) <= T db / (ln Ldmax - ln Ldmin)                             linear ceiling
//   f(b_i) <= T db / (ln Ldmax - ln Ldmin) * (dLt(Ld) / dLt(Lw)) (Lw / Ld)   human ceiling
// T, the total count, changes as bins are cut, so the cut repeats until what it trims is under
// the tolerance (2.5 % of T). Where the scene's brightness range fits the display's, or T falls
// under 2.5 % of the count it started from, the curve is a linear scale instead, shown as
// Ld / Ldmax as pcond shows it (not from Ldmin): Ld = k Lw with
// k = Ld_mid / Lwa (linear ceiling) or dLt(Ld_mid) / dLt(Lwa) (human ceiling; Ward 1994's idea),
// Ld_mid = sqrt(Ldmin Ldmax) and Lwa = exp(mean B) the samples' log-average.
//
// What the paper leaves open follows the authors' own code, Radiance's pcond (src/px/pcond*.c,
// NREL/Radiance, Radiance licence): 100 bins (HISTRES); the bins span [min, 1.01 max] of the
// samples, clamped to [1e-7, 1e7] cd/m^2 (LMIN, LMAX); where the minimum is above 1e-7 one extra
// bin is added below it ("duplicate bottom bin") and half the lowest filled bin's count moved into
// it; the foveal image averages the frame in boxes of one degree (FOVDIA) across the horizontal
// field of view, 2 tan(fov/2) / (pi/180) boxes wide (pcond's pfilt -1 -b); 16 point samples per
// box join the histogram with the boxes' total weight; the cumulative distribution is linear
// between bin edges; the trim loop and its tolerance (CVRATIO = 0.025) are pcond's mkbrmap, whose
// curve is the distribution the last pass cut against (it leaves the loop without mkcumf).
// Where we differ from pcond, and why:
//   - the point samples lie on a regular grid (every k-th pixel in x and y), not at random
//     positions (frandom), so that a frame gives one curve, run to run and on a farm;
//   - the bin limits compare exactly (pcond adds FTINY = 1e-6 cd/m^2, which drops every sample of
//     a scene darker than 1e-6 cd/m^2);
//   - NaN and Inf pixels are counted out of every box and sample, never summed;
//   - the added bottom bin takes half the lowest bin whenever it is added (pcond also asks that its
//     bottom be above LMIN + FTINY);
//   - with no sample in [1e-7, 1e7] cd/m^2 the linear scale takes Lwa from every finite sample
//     above 0 (pcond divides by zero there).
// The paper's loss of colour and of acuity in dim light are our night model's, which cites the same
// paper for both (operators/night/night.h: scotopic V, LRP 1997 eq. 3; acuity after Shaler 1937):
// --mesopic blends toward the scotopic percept with night's weight w(La), --acuity blurs with
// night's sigma(La), both at La = Lwa, the samples' log-average in cd/m^2. pcond weighs the
// scotopic share per pixel by the pixel's own luminance and its acuity by the local foveal
// adaptation; our night model, and so this operator, takes one adaptation for the frame. The
// paper's veiling glare is not modelled.
//
// Defaults and their reasons:
//   --ceiling human: the paper's visibility-matching operator (pcond -s); linear keeps only the
//     contrast ceiling.
//   --ldmax 100 cd/m^2, --ldrange 100: pcond's LDMAX and LDDYN, a CRT-era monitor the paper assumes
//     (ranges: 1e-6 to 1e6 cd/m^2, pcond refusing ldmax <= FTINY; 2 to 1e6).
//   --fov 60 degrees (shared with night's acuity): the foveal grid, 66 boxes across.
//
// In the operator model: L = s Y with s = nits_per_unit / Lwa, so that the curve is of L = Lw/Lwa;
// the setup's nodes are the curve's range [b_lo, b_hi] in ln L, its black weight (Ward97Curve)
// and P at its 101 bin edges; adaptive values: `range_lo_stops`, `range_hi_stops` (log2 L at
// the ends), `black_weight` and the curve
// `brightness` (P at the edges), which temporal adaptation smooths node by node (a mean of
// monotone curves is monotone), so that a shot crossing between the histogram and the linear
// scale blends the two.
#pragma once

#include "operators/operator.h"

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace otm {

constexpr int kWard97Bins = 100;                 // pcond.h HISTRES
constexpr double kWard97Tolerance = 0.025;       // pcond3.c CVRATIO: trimmed fraction of T, and T's floor
constexpr double kWard97LMin = 1e-7;             // pcond.h LMIN, cd/m^2
constexpr double kWard97LMax = 1e7;              // pcond.h LMAX, cd/m^2
constexpr double kWard97FovealDegrees = 1.0;     // pcond.h FOVDIA: the foveal box
constexpr int kWard97PointsPerBox = 16;          // pcond3.c comphist: nlumsamp = fvxr fvyr 16
constexpr double kWard97LdMax = 100.0;           // pcond.c LDMAX, cd/m^2
constexpr double kWard97LdRange = 100.0;         // pcond.c LDDYN

enum class Ward97Ceiling { Human, Linear };
const Names<Ward97Ceiling>& ward97_ceiling_names();  // human, linear (--ceiling)

// The operator's own options (Params::own<Ward97Options>()); the field of view is Params'.
struct Ward97Options {
    Ward97Ceiling ceiling = Ward97Ceiling::Human;  // --ceiling
    double ld_max = kWard97LdMax;                  // --ldmax: the display's maximum, cd/m^2
    double ld_range = kWard97LdRange;              // --ldrange: Ldmax / Ldmin
    bool mesopic = false;                          // --mesopic: night's scotopic blend at La = Lwa
    bool acuity = false;                           // --acuity: night's acuity blur at La = Lwa
};

// The foveal sampling of a frame: box means and point samples of Lw (cd/m^2), finite only.
struct Ward97Samples {
    int boxes_x = 0, boxes_y = 0;  // the foveal grid
    int point_stride = 1;          // the point grid: every k-th pixel in x and y
    std::vector<double> boxes;     // the mean Lw of each box with a finite pixel
    std::vector<double> points;    // Lw of each finite point sample
};
// The foveal grid of a width x height frame at `fov_degrees` across, and its samples of Y
// times nits_per_unit (Y = w . max(RGB, 0); a box's non-finite pixels left out, an empty box
// dropped); the same samples for any thread count (0: all cores)
Ward97Samples ward97_samples(const Image& img, const Vec3& weights, double nits_per_unit, double fov_degrees,
                             int nthreads = 0);

// The brightness histogram (pcond3.c comphist)
struct Ward97Histogram {
    double b_min = 0, b_max = 0;  // ln cd/m^2: the bins' span
    std::array<double, kWard97Bins> counts{};
    double total = 0;             // T before trimming
    double b_mean = 0;            // mean B of the samples counted: ln Lwa
    // Mean B of every finite sample with Lw > 0, in the bins' span or not (NaN without one): the
    // linear scale's Lwa where no sample is in [1e-7, 1e7] cd/m^2 (pcond has none there)
    double b_mean_all = std::numeric_limits<double>::quiet_NaN();
    bool bottom_duplicated = false;
    int samples = 0;              // boxes and points counted (in the bins' span)
};
// The histogram of the boxes (weight 1) and the points (weight: the boxes' total over the points'
// count, so that both halves weigh alike); an empty histogram (no sample in [1e-7, 1e7] cd/m^2)
// has total 0
Ward97Histogram ward97_histogram(const std::vector<double>& boxes, const std::vector<double>& points);

// The display: Ldmax and Ldmin = Ldmax / range, cd/m^2
struct Ward97Display {
    double ld_max = kWard97LdMax, ld_range = kWard97LdRange;
    double bd_min() const;  // ln Ldmin
    double bd_max() const;  // ln Ldmax
};

// A curve as its display value reads it: the range [b_lo, b_hi] (ln cd/m^2, or ln L in a
// setup), the black weight and P at the kWard97Bins + 1 edges, viewed where they are held (a
// Ward97Curve, a setup's nodes), so that a pixel reads the curve without copying it
struct Ward97CurveView {
    double b_lo = 0, b_hi = 0, black = 1;
    const double* P = nullptr;
};

// The adjusted curve (pcond3.c mkbrmap, or the linear fallback of pcond.c mapimage)
struct Ward97Curve {
    bool linear = false;            // the linear scale k, not the histogram
    std::string why;                // one line: what decided it, with numbers
    double b_lo = 0, b_hi = 0;      // ln cd/m^2: P = 0 at or below b_lo, 1 at or above b_hi
    // Ld = exp(Bd) is shown as (Ld - black Ldmin) / (Ldmax - black Ldmin): the histogram's black 1
    // (Ldmin is black; below b_lo Ld = Ldmin), the linear scale's 0 (Ld / Ldmax, as pcond shows it;
    // below b_lo Ld = k Lw continues down to black)
    double black = 1;
    std::array<double, kWard97Bins + 1> P{};  // P at the bin edges b_lo + i (b_hi - b_lo) / 100
    std::array<double, kWard97Bins> counts{};  // the trimmed histogram (the input's for linear)
    int iterations = 0;             // passes of the trim loop
    double k = 0;                   // linear: Ld / Lw
    double b_avg = 0;               // ln Lwa (cd/m^2) the curve is relative to
    Ward97CurveView view() const { return { b_lo, b_hi, black, P.data() }; }
};
Ward97Curve ward97_adjust(const Ward97Histogram& h, const Ward97Display& d, Ward97Ceiling ceiling);

// The display-linear value (Ld - Ldmin) / (Ldmax - Ldmin) of brightness b = ln Lw (cd/m^2) on the
// curve, P linear between edges; NaN gives 0
double ward97_display_value(const Ward97CurveView& c, const Ward97Display& d, double b);
inline double ward97_display_value(const Ward97Curve& c, const Ward97Display& d, double b)
{
    return ward97_display_value(c.view(), d, b);
}

// The ceiling of bin i's count for a total T: T db / (Bdmax - Bdmin) times, for the human
// ceiling, (dLt(Ld) / dLt(Lw)) (Lw / Ld) at the bin's centre under the curve P (pcond3.c clampf)
double ward97_ceiling(const Ward97Curve& c, const Ward97Display& d, Ward97Ceiling ceiling, int i, double T);

const Operator& ward97_operator();

}  // namespace otm
