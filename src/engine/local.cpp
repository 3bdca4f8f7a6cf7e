// Local adaptation's pipeline step and the auto policy's advice (engine/local.h)
#include "engine/local.h"

#include "core/color.h"
#include "core/encoding.h"
#include "operators/registry.h"
#include "util/format.h"
#include "util/parallel.h"

#include <OpenImageIO/parallel.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace otm {

namespace {

// A pixel's luminance under the input policy: negative channels count as 0; nullopt for a
// non-finite pixel, which is counted out, never summed
std::optional<double> pixel_luminance(const float* c, const Vec3& wt)
{
    if (!(std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2])))
        return std::nullopt;
    return wt[0] * std::max(0.0f, c[0]) + wt[1] * std::max(0.0f, c[1]) + wt[2] * std::max(0.0f, c[2]);
}

// The outer band of sRGB display codes an encoded value falls in: -1 bottom, +1 top, 0 neither
int code_band(double code) { return code < kLocalCodeBand ? -1 : code > 1.0 - kLocalCodeBand ? 1 : 0; }

}  // namespace

// ---- The pipeline step ---------------------------------------------------------------------

LocalReport local_adapt(Image& img, const ToneSetup& t, const Params& p, const ImageStats& stats,
                        const Calibration& cal, int nthreads, bool want_scale_map)
{
    Params q = p;
    q.local = true;
    validate(q);
    LocalReport rep;
    const int w = img.width, h = img.height;
    const size_t n = img.pixel_count();
    const Vec3 wt = luminance_weights(img.chromaticities);
    // Luminance of the finite pixels (negative channels as 0), scaled as the operator's local
    // variant takes it; non-finite pixels as 0
    const Operator& op = operator_info(p.op);
    const double ys = op.local_luminance_scale(t);
    std::vector<double> Y(n);
    std::vector<uint8_t> finite(n);
    OIIO::parallel_for_range(int64_t(0), int64_t(n), [&](int64_t i0, int64_t i1) {
        for (int64_t i = i0; i < i1; ++i) {
            const std::optional<double> y = pixel_luminance(img.pixel(size_t(i)), wt);
            finite[size_t(i)] = y.has_value();
            Y[size_t(i)] = y ? ys * *y : 0.0;
        }
    }, par(nthreads));
    // The local display luminance Ld per pixel
    std::vector<double> Ld;
    rep.reason = "local: " + op.local_luminance(p, t, stats, cal, Y, w, h, Ld, want_scale_map ? &rep.scale_map : nullptr,
                                                nthreads);
    // Hand Ld to the global setup: Y' = f^-1(Ld) / s, C' = C Y' / Y
    const double l_white = t.inverse_curve(1.0);
    const double l_top = std::isfinite(l_white) ? l_white : t.inverse_curve(1.0 - 1e-9);
    const double s = t.scale > 0 ? t.scale : 1.0;
    OIIO::parallel_for_range(int64_t(0), int64_t(n), [&](int64_t i0, int64_t i1) {
        for (int64_t ii = i0; ii < i1; ++ii) {
            const size_t i = size_t(ii);
            if (!finite[i] || !(Y[i] > 0))
                continue;
            const double lp = Ld[i] >= 1.0 ? l_top : std::min(t.inverse_curve(Ld[i]), l_top);
            const double g = (lp / s) / (Y[i] / ys);
            float* c = img.pixel(i);
            for (int ch = 0; ch < 3; ++ch)
                c[ch] = float(std::min(double(c[ch]) * g, 3.0e38));
        }
    }, par(nthreads));
    rep.applied = true;
    return rep;
}

// ---- Advice --------------------------------------------------------------------------------

LocalAdvice advise_local(const Image& img, const ToneSetup& t, const ImageStats& stats, int nthreads)
{
    LocalAdvice a;
    a.range_stops = stats.robust_range_stops();
    const Vec3 wt = luminance_weights(img.chromaticities);
    const size_t n = img.pixel_count();
    const int64_t nb = std::max<int64_t>(1, std::min<int64_t>(img.height, 64));
    std::vector<uint64_t> lo(size_t(nb), 0), hi(size_t(nb), 0), cnt(size_t(nb), 0);
    // Achromatic: the curve on luminance alone (what the global operator does to grey)
    OIIO::parallel_for(int64_t(0), nb, [&](int64_t b) {
        const size_t i0 = n * size_t(b) / size_t(nb), i1 = n * size_t(b + 1) / size_t(nb);
        for (size_t i = i0; i < i1; ++i) {
            const std::optional<double> Y = pixel_luminance(img.pixel(i), wt);
            if (!Y)
                continue;
            const int band = code_band(srgb_encode(t.curve(t.scale * *Y)));
            ++cnt[size_t(b)];
            lo[size_t(b)] += band < 0;
            hi[size_t(b)] += band > 0;
        }
    }, par(nthreads));
    uint64_t L = 0, H = 0, N = 0;
    for (int64_t b = 0; b < nb; ++b)
        L += lo[size_t(b)], H += hi[size_t(b)], N += cnt[size_t(b)];
    if (N > 0) {
        a.crushed_low = double(L) / double(N);
        a.crushed_high = double(H) / double(N);
        a.crushed = a.crushed_low + a.crushed_high;
    }
    a.recommended = a.range_stops >= kLocalRangeStops && a.crushed >= kLocalCrushed;
    a.reason = "p1..p99 range " + fmt_num(a.range_stops) + " stops" + (a.range_stops >= kLocalRangeStops ? " >= " : " < ")
               + fmt_num(kLocalRangeStops) + "; the global curve puts " + fmt_num(100 * a.crushed) + " % of the frame ("
               + fmt_num(100 * a.crushed_low) + " % low, " + fmt_num(100 * a.crushed_high) + " % high) in the outer "
               + fmt_num(100 * kLocalCodeBand) + " % of display codes" + (a.crushed >= kLocalCrushed ? " >= " : " < ")
               + fmt_num(100 * kLocalCrushed) + " %";
    return a;
}

GradientAdvice advise_gradient(const Image& img, const ToneSetup& t, double reach_px, int nthreads)
{
    GradientAdvice a;
    const int w = img.width, h = img.height;
    // Cells of the local variant's reach (one cell when it spans the frame)
    const double side = double(std::max(w, h));
    const int B = int(std::max(1.0, std::ceil(std::min(std::isfinite(reach_px) ? reach_px : side, side))));
    a.reach_px = reach_px;
    a.cells_x = (w + B - 1) / B;
    a.cells_y = (h + B - 1) / B;
    const size_t gx = size_t(a.cells_x);
    const Vec3 wt = luminance_weights(img.chromaticities);
    std::vector<double> sum(gx * size_t(a.cells_y), 0.0);
    std::vector<uint64_t> cnt(sum.size(), 0);
    // Sum the finite pixels' luminance per cell, one row of cells per task
    OIIO::parallel_for(int64_t(0), int64_t(a.cells_y), [&](int64_t cy) {
        double* cs = sum.data() + size_t(cy) * gx;
        uint64_t* cc = cnt.data() + size_t(cy) * gx;
        const int y1 = std::min(h, int(cy + 1) * B);
        for (int y = int(cy) * B; y < y1; ++y)
            for (int x = 0; x < w; ++x) {
                const std::optional<double> Y = pixel_luminance(img.pixel(size_t(y) * size_t(w) + size_t(x)), wt);
                if (!Y)
                    continue;
                cs[x / B] += *Y;
                ++cc[x / B];
            }
    }, par(nthreads));
    // The global curve on each cell's mean, weighted by its pixels
    uint64_t L = 0, H = 0, N = 0;
    for (size_t i = 0; i < sum.size(); ++i) {
        if (cnt[i] == 0)
            continue;
        const int band = code_band(srgb_encode(t.curve(t.scale * (sum[i] / double(cnt[i])))));
        N += cnt[i];
        L += band < 0 ? cnt[i] : 0;
        H += band > 0 ? cnt[i] : 0;
    }
    if (N > 0) {
        a.wide_crushed_low = double(L) / double(N);
        a.wide_crushed_high = double(H) / double(N);
        a.wide_crushed = a.wide_crushed_low + a.wide_crushed_high;
    }
    a.recommended = a.wide_crushed >= kGradientWideCrushed;
    a.reason = "averaged over " + fmt_num(a.cells_x) + " x " + fmt_num(a.cells_y) + " cells of " + fmt_num(B)
               + " px (the local variant's widest neighbourhood), the global curve puts " + fmt_num(100 * a.wide_crushed)
               + " % of the frame (" + fmt_num(100 * a.wide_crushed_low) + " % low, " + fmt_num(100 * a.wide_crushed_high)
               + " % high) in the outer " + fmt_num(100 * kLocalCodeBand) + " % of display codes"
               + (a.recommended ? " >= " : " < ") + fmt_num(100 * kGradientWideCrushed) + " %";
    return a;
}

}  // namespace otm
