// Image statistics that drive the adaptive operators, gathered in one pass.
//
// Luminance Y = w . max(RGB, 0) with w from the image's primaries (core/color.h):
// negative channels count as 0, as the engine and the looks' clamp take them.
// NaN/Inf policy (also used by the engine, see engine/tonemap.h):
//   - a pixel with a NaN channel, or an infinite channel, is counted (nan_count, inf_count) and
//     left out of every sum, minimum, maximum and percentile;
//   - the log-average takes every finite pixel, with Y <= 0 treated as 0, so that
//     log(delta + Y) stays finite (Reinhard 2002, eq. 1); with no finite pixel it is delta;
//   - min, max and percentiles are over finite pixels with Y > 0.
// Precision: by default luminance and delta + Y are computed in float, in vectorised blocks of
// 256 pixels, and their logarithms exactly (mantissa products and exponent sums, see stats.cpp),
// summed in double; the log-average is then within kStatsFloatRel of the double formula
// (tests/test_core.cpp, on 1e-30..1e30 data) at about 3x the speed (docs/benchmarks.md).
// StatsOptions::precise computes every pixel in double instead.
// Reduction order: the frame is cut into fixed 64-row bands whatever the thread count; each
// band's partial sums (double) are merged in band order, so the result is identical run to run
// and for any nthreads.
#pragma once

#include "core/color.h"
#include "core/image.h"

#include <cstdint>
#include <memory>

namespace otm {

struct ImageStats {
    int width = 0, height = 0;
    uint64_t pixel_count = 0;
    uint64_t finite_count = 0;       // pixels with all channels finite
    uint64_t nan_count = 0;          // pixels with any NaN channel
    uint64_t inf_count = 0;          // pixels with any +-Inf channel (and no NaN)
    uint64_t nonpositive_count = 0;  // finite pixels with Y <= 0
    uint64_t negative_channel_count = 0;  // finite pixels with some channel < 0
    uint64_t positive_count = 0;     // finite pixels with Y > 0
    double delta = 0;                // the delta used for log_average
    double log_average = 0;          // exp(mean(log(delta + max(Y,0)))), relative units
    double min = 0, max = 0;         // over finite Y > 0; 0 when there is none
    double p1 = 0, p50 = 0, p99 = 0, p999 = 0;  // percentiles of finite Y > 0 (linear interpolation)
    // Whether p1..p99.9 and robust_max were computed (StatsOptions::percentiles): where not, they
    // are 0 here and null in the statistics JSON
    bool has_percentiles = true;
    double robust_max_percentile = 99.9;
    double robust_max = 0;           // percentile `robust_max_percentile` of finite Y > 0
    double mean = 0;                 // arithmetic mean of finite Y (Y<=0 as 0)
    double dynamic_range_stops() const;   // log2(max/min), 0 without two positive values
    double dynamic_range_orders() const;  // log10(max/min)
    double robust_range_stops() const;    // log2(p99/p1)
    double robust_range_orders() const;   // log10(p99.9/p1), 0 without two positive percentiles
};

// Default delta (Reinhard 2002, eq. 1 "a small value"); 1e-5 as pfstools 2.2 pfstmo_reinhard02.
constexpr double kDefaultDelta = 1e-5;

struct StatsOptions {
    double delta = kDefaultDelta;
    double robust_max_percentile = 99.9;  // in (0, 100]
    int stride = 1;     // > 1: every stride-th pixel in x and y (the speed/accuracy trade)
    int nthreads = 0;   // 0: all cores (OIIO's pool)
    bool percentiles = true;  // false: skip p1..p99.9 and robust_max (left 0), the costly part
    bool precise = false;     // true: double luminance and log for every pixel (see above)
};

// Relative bound of the float path's log-average, mean, min and max against the double formula,
// for non-negative RGB (a negative channel can cancel Y in any precision): at most 6 float
// roundings (2^-24 each) per pixel in w . RGB and delta + Y; the logs of those floats are exact
// to double rounding. Measured: 2.4e-9 on random data, 2.5e-8 on a constant frame.
constexpr double kStatsFloatRel = 1e-6;

ImageStats compute_stats(const Image& img, const Vec3& weights, const StatsOptions& options = {});

// The rows of one reduction band (see "Reduction order" above).
constexpr int kStatsBandRows = 64;

// compute_stats of a frame given in bands of rows, top to bottom, for frames that do not fit in
// memory at once: add_rows(rows, y0) takes rows y0 .. y0 + rows.height - 1 of a width x height
// frame, y0 and rows.height multiples of kStatsBandRows (but the last call's height) and each
// call starting where the last ended; finish()
// after the last row gives the result compute_stats gives for the whole frame, bit for bit
// (the same bands, merged in the same order). Holds one partial sum per band, and with
// options.percentiles every finite Y > 0 (4 bytes each). Out-of-order rows: std::logic_error.
class StatsAccumulator {
public:
    StatsAccumulator(int width, int height, const Vec3& weights, const StatsOptions& options = {});
    ~StatsAccumulator();
    StatsAccumulator(StatsAccumulator&&) noexcept;
    StatsAccumulator& operator=(StatsAccumulator&&) noexcept;
    void add_rows(const Image& rows, int y0);
    int next_row() const;
    ImageStats finish();

private:
    struct State;
    std::unique_ptr<State> s_;
};

// Linear-interpolation percentile (numpy's default, "type 7") of q in [0,100]; sorts `v` partly.
double percentile(std::vector<float>& v, double q);

}  // namespace otm
