// Local adaptation (ocio_tonemap/local.h): the Gaussian bank by DCT (pocketfft, double),
// Reinhard 2002 dodging-and-burning and Ward 1994's local adaptation luminance (each operator's
// local_luminance calls its own), the step that hands the operator's local result to the
// global engine, and the auto policy's advice.
#include "ocio_tonemap/local.h"

#include "ocio_tonemap/color.h"
#include "ocio_tonemap/encoding.h"
#include "ocio_tonemap/registry.h"
#include "util/format.h"
#include "util/parallel.h"

#include <OpenImageIO/parallel.h>

// The same configuration as bloom_pocketfft.cpp (one definition of pocketfft's inline code in
// the library): a shared plan cache, no thread pool of its own (OIIO's parallel_for instead)
#define POCKETFFT_CACHE_SIZE 16
#define POCKETFFT_NO_MULTITHREADING
#include <pocketfft_hdronly.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <functional>

namespace otm {

namespace {

constexpr int kRowBand = 16;  // rows per transform call (pocketfft runs them in its SIMD lanes)
constexpr int kColBand = 16;  // columns per transform call

int64_t bands(int n, int band) { return (int64_t(n) + band - 1) / band; }

double sinc(double x) { return x == 0.0 ? 1.0 : std::sin(M_PI * x) / (M_PI * x); }

// 1D DCT (type 2 forward, 3 inverse) along rows (axis 1) of rows [y0, y1) of a w-wide plane
void dct_rows(double* p, int w, int y0, int y1, int type)
{
    const ptrdiff_t s = ptrdiff_t(sizeof(double));
    pocketfft::dct<double>({ size_t(y1 - y0), size_t(w) }, { ptrdiff_t(w) * s, s }, { ptrdiff_t(w) * s, s }, { 1 },
                           type, p + size_t(y0) * w, p + size_t(y0) * w, 1.0, false, 1);
}

// 1D DCT along columns (axis 0) of columns [x0, x1) of a w x h plane
void dct_cols(double* p, int w, int h, int x0, int x1, int type)
{
    const ptrdiff_t s = ptrdiff_t(sizeof(double));
    pocketfft::dct<double>({ size_t(h), size_t(x1 - x0) }, { ptrdiff_t(w) * s, s }, { ptrdiff_t(w) * s, s }, { 0 },
                           type, p + x0, p + x0, 1.0, false, 1);
}

}  // namespace

// ---- Kernels -------------------------------------------------------------------------------

std::vector<double> local_kernel_1d(double sigma_p, int radius)
{
    std::vector<double> k(size_t(2 * radius + 1));
    for (int n = -radius; n <= radius; ++n)
        k[size_t(n + radius)] = 0.5 * (std::erf((n + 0.5) / sigma_p) - std::erf((n - 0.5) / sigma_p));
    return k;
}

// The DTFT of the pixel-integrated samples of G(t) = exp(-t^2/sigma_p^2)/(sqrt(pi) sigma_p)
// is, by Poisson summation, sum_m F(nu + m) with F the Fourier transform of (box * G):
// F(nu) = sinc(nu) exp(-(pi sigma_p nu)^2). The reflected kernel of length 2N has the DFT
// of the samples wrapped onto 2N, i.e. that DTFT at nu = k / (2N). Terms with
// (pi sigma_p (|m| - 1/2))^2 > 45 are below 1e-19 and left out.
std::vector<double> local_transfer(double sigma_p, int n)
{
    const int M = 1 + int(std::ceil(std::sqrt(45.0) / (M_PI * sigma_p) + 0.5));
    std::vector<double> H(size_t(std::max(n, 0)));
    for (int k = 0; k < n; ++k) {
        const double nu = double(k) / (2.0 * n);
        double acc = 0.0;
        for (int m = -M; m <= M; ++m) {
            const double f = nu + m, e = M_PI * sigma_p * f;
            acc += sinc(f) * std::exp(-e * e);
        }
        H[size_t(k)] = acc;
    }
    return H;
}

// ---- The bank ------------------------------------------------------------------------------

using Plane = std::vector<double, DefaultInitAllocator<double>>;  // huge pages from 4 MiB

// Transfer values below this (relative to H(0) = 1) are dropped, with the columns of the
// spectrum they multiply: their terms are below 1e-30 of the frame's mean, under double rounding
constexpr double kTransferFloor = 1e-30;

// Widths up to this (s = 1, 1.6, 2.56 for alpha_1) go by the direct separable sum instead of
// the transforms: their kernels have at most 2 * 9 + 1 taps with a weight above
// kTransferFloor, and the two passes cost less than one inverse transform (so no scale costs
// more than one transform; ocio-tonemap-bench local times each)
constexpr double kDirectMaxWidth = 0.91;

// Half-width of the taps of width sigma_p whose weight can exceed kTransferFloor:
// w(n) < erfc((n - 1/2)/sigma_p) / 2 < 1e-30 for (n - 1/2)/sigma_p > 8.3
int direct_radius(double sigma_p) { return int(std::ceil(8.3 * sigma_p + 0.5)); }

struct GaussianBank::Impl {
    int w, h, nthreads;
    Plane spec;          // 2D DCT-II of the plane
    const double* src;   // the plane itself (the caller's), for the direct sums
    mutable Plane tmp;   // the direct sums' row pass

    // The direct separable sum with symmetric reflection, in double: rows into tmp, then
    // columns (vectorised along the rows) into o
    void direct(double sigma_p, double* o, const std::function<void(int, int)>& rows) const
    {
        const int R = direct_radius(sigma_p);
        const std::vector<double> k = local_kernel_1d(sigma_p, R);
        tmp.resize(size_t(w) * size_t(h));
        auto refl = [](int i, int n) {
            const int p = 2 * n;
            i %= p;
            if (i < 0)
                i += p;
            return i < n ? i : p - 1 - i;
        };
        OIIO::parallel_for_range(int64_t(0), int64_t(h), [&](int64_t y0, int64_t y1) {
            for (int64_t y = y0; y < y1; ++y) {
                const double* in = src + size_t(y) * w;
                double* out = tmp.data() + size_t(y) * w;
                for (int x = 0; x < w; ++x) {
                    double acc = 0;
                    if (x >= R && x + R < w)
                        for (int d = -R; d <= R; ++d)
                            acc += k[size_t(d + R)] * in[x + d];
                    else
                        for (int d = -R; d <= R; ++d)
                            acc += k[size_t(d + R)] * in[refl(x + d, w)];
                    out[x] = acc;
                }
            }
        }, par(nthreads));
        OIIO::parallel_for_range(int64_t(0), bands(h, kRowBand), [&](int64_t b0, int64_t b1) {
            for (int64_t b = b0; b < b1; ++b) {
                const int y0 = int(b) * kRowBand, y1 = std::min(h, int(b + 1) * kRowBand);
                for (int y = y0; y < y1; ++y) {
                    double* out = o + size_t(y) * w;
                    std::fill(out, out + w, 0.0);
                    for (int d = -R; d <= R; ++d) {
                        const double kd = k[size_t(d + R)];
                        const double* in = tmp.data() + size_t(refl(y + d, h)) * w;
                        for (int x = 0; x < w; ++x)
                            out[x] += kd * in[x];
                    }
                }
                if (rows)
                    rows(y0, y1);
            }
        }, par(nthreads));
    }

    // out := the plane convolved with the width-sigma_p profile; rows(y0, y1) is called on a
    // worker once rows [y0, y1) of out are final (while they are in cache)
    void inverse(double sigma_p, double* o, const std::function<void(int, int)>& rows) const
    {
        if (sigma_p <= kDirectMaxWidth)
            return direct(sigma_p, o, rows);
        const std::vector<double> hx = local_transfer(sigma_p, w), hy = local_transfer(sigma_p, h);
        // Unnormalised DCT-III after DCT-II gives 2N times the input along each axis
        const double norm = 1.0 / (4.0 * double(w) * double(h));
        // H falls with frequency: columns from kx on (and rows from ky on) multiply by ~0
        int kx = w, ky = h;
        while (kx > 1 && std::fabs(hx[size_t(kx - 1)]) < kTransferFloor)
            --kx;
        while (ky > 1 && std::fabs(hy[size_t(ky - 1)]) < kTransferFloor)
            --ky;
        const double* s = spec.data();
        // The spectrum times H, row by row (contiguous; the columns' strided access is left to
        // the transforms), then the columns that can be non-zero back
        std::vector<double> hxn(size_t(w), 0.0);
        for (int x = 0; x < kx; ++x)
            hxn[size_t(x)] = hx[size_t(x)] * norm;
        OIIO::parallel_for_range(int64_t(0), int64_t(h), [&](int64_t y0, int64_t y1) {
            for (int64_t y = y0; y < y1; ++y) {
                double* oi = o + size_t(y) * w;
                if (y >= ky) {
                    std::fill(oi, oi + w, 0.0);
                    continue;
                }
                const double k = hy[size_t(y)];
                const double* si = s + size_t(y) * w;
                for (int x = 0; x < w; ++x)
                    oi[x] = si[x] * (k * hxn[size_t(x)]);
            }
        }, par(nthreads));
        OIIO::parallel_for_range(int64_t(0), bands(std::min(kx, w), kColBand), [&](int64_t b0, int64_t b1) {
            for (int64_t b = b0; b < b1; ++b)
                dct_cols(o, w, h, int(b) * kColBand, std::min(w, int(b + 1) * kColBand), 3);
        }, par(nthreads));
        OIIO::parallel_for_range(int64_t(0), bands(h, kRowBand), [&](int64_t b0, int64_t b1) {
            for (int64_t b = b0; b < b1; ++b) {
                const int y0 = int(b) * kRowBand, y1 = std::min(h, int(b + 1) * kRowBand);
                dct_rows(o, w, y0, y1, 3);
                if (rows)
                    rows(y0, y1);
            }
        }, par(nthreads));
    }
};

GaussianBank::GaussianBank(const std::vector<double>& plane, int w, int h, int nthreads)
    : impl_(new Impl{ w, h, nthreads, Plane(plane.begin(), plane.end()), plane.data(), {} })
{
    if (plane.size() != size_t(w) * size_t(h))
        throw Error("internal: GaussianBank plane of " + std::to_string(plane.size()) + " values for " + std::to_string(w)
                    + " x " + std::to_string(h));
    double* p = impl_->spec.data();
    OIIO::parallel_for_range(int64_t(0), bands(h, kRowBand), [&](int64_t b0, int64_t b1) {
        for (int64_t b = b0; b < b1; ++b)
            dct_rows(p, w, int(b) * kRowBand, std::min(h, int(b + 1) * kRowBand), 2);
    }, par(nthreads));
    OIIO::parallel_for_range(int64_t(0), bands(w, kColBand), [&](int64_t b0, int64_t b1) {
        for (int64_t b = b0; b < b1; ++b)
            dct_cols(p, w, h, int(b) * kColBand, std::min(w, int(b + 1) * kColBand), 2);
    }, par(nthreads));
}

GaussianBank::~GaussianBank() { delete impl_; }

void GaussianBank::convolve(double sigma_p, std::vector<double>& out) const
{
    out.resize(size_t(impl_->w) * size_t(impl_->h));
    impl_->inverse(sigma_p, out.data(), {});
}

// ---- Reinhard 2002 dodging-and-burning -------------------------------------------------------

void dodge_and_burn(const std::vector<double>& L, int w, int h, const DodgeBurnOptions& o, std::vector<double>& Ld,
                    std::vector<uint8_t>* scale_map)
{
    const size_t n = size_t(w) * size_t(h);
    Ld.resize(n);
    if (scale_map)
        scale_map->resize(n);
    if (n == 0)
        return;
    const GaussianBank bank(L, w, h, o.nthreads);
    const GaussianBank::Impl& b = bank.impl();
    // prev: V_1 at s_i; cur: V_1 at s_{i+1}; result: V_1 at the last scale that passed; state:
    // that scale's index, +128 once the pixel has stopped
    Plane prev(n), cur(n), result(n);
    std::vector<uint8_t, DefaultInitAllocator<uint8_t>> state(n);
    b.inverse(kLocalAlpha1, prev.data(), [&](int y0, int y1) {  // V_1 at s_0 = 1
        const size_t j0 = size_t(y0) * w, j1 = size_t(y1) * w;
        std::copy(prev.begin() + j0, prev.begin() + j1, result.begin() + j0);
        std::fill(state.begin() + j0, state.begin() + j1, uint8_t(0));
    });
    const double two_phi_a = std::pow(2.0, o.phi) * o.key;
    for (int i = 0; i < o.scales; ++i) {
        const double s = std::pow(kLocalScaleRatio, i);
        const double c = two_phi_a / (s * s);
        const bool last = i + 1 == o.scales;
        std::atomic<bool> scanning{ false };
        // V_2(s_i) = V_1(s_{i+1}): alpha_2 s_i = alpha_1 s_{i+1}
        b.inverse(kLocalAlpha1 * std::pow(kLocalScaleRatio, i + 1), cur.data(), [&](int y0, int y1) {
            bool any = false;
            for (size_t j = size_t(y0) * w; j < size_t(y1) * w; ++j) {
                if (state[j] & 128)
                    continue;
                const double v1 = prev[j], v = (v1 - cur[j]) / (c + v1);  // eq. 7
                if (std::fabs(v) >= o.epsilon) {
                    state[j] |= 128;  // s_m stays the scale before (eq. 8)
                } else {
                    result[j] = v1;
                    state[j] = uint8_t(i);
                    any = true;
                }
            }
            if (last)  // eq. 9; V_1 is an average of L >= 0, so >= 0 but for the transforms'
                       // rounding (relative to the frame's peak) far below the peak
                for (size_t j = size_t(y0) * w; j < size_t(y1) * w; ++j) {
                    Ld[j] = L[j] / (1.0 + std::max(result[j], 0.0));
                    if (scale_map)
                        (*scale_map)[j] = uint8_t(state[j] & 127);
                }
            if (any)
                scanning = true;
        });
        prev.swap(cur);
        if (!scanning && !last) {  // every pixel has stopped: the larger scales cannot change s_m
            OIIO::parallel_for_range(int64_t(0), int64_t(n), [&](int64_t j0, int64_t j1) {
                for (int64_t j = j0; j < j1; ++j) {
                    Ld[size_t(j)] = L[size_t(j)] / (1.0 + std::max(result[size_t(j)], 0.0));
                    if (scale_map)
                        (*scale_map)[size_t(j)] = uint8_t(state[size_t(j)] & 127);
                }
            }, par(o.nthreads));
            break;
        }
    }
}

// ---- Ward 1994 local -----------------------------------------------------------------------

void local_log_average(const std::vector<double>& Y, int w, int h, double sigma_px, double delta,
                       std::vector<double>& out, int nthreads)
{
    std::vector<double> lg(Y.size());
    OIIO::parallel_for_range(int64_t(0), int64_t(Y.size()), [&](int64_t j0, int64_t j1) {
        for (int64_t j = j0; j < j1; ++j)
            lg[size_t(j)] = std::log(delta + std::max(Y[size_t(j)], 0.0));
    }, par(nthreads));
    // G_sigma (standard deviation sigma) is the profile exp(-x^2/sigma_p^2) with sigma_p = sqrt(2) sigma
    const GaussianBank bank(lg, w, h, nthreads);
    bank.convolve(std::sqrt(2.0) * sigma_px, out);
    OIIO::parallel_for_range(int64_t(0), int64_t(out.size()), [&](int64_t j0, int64_t j1) {
        for (int64_t j = j0; j < j1; ++j)
            out[size_t(j)] = std::exp(out[size_t(j)]);
    }, par(nthreads));
}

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
            const float* c = img.pixel(size_t(i));
            const bool ok = std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2]);
            finite[size_t(i)] = ok;
            Y[size_t(i)] = ok ? ys * (wt[0] * std::max(0.0f, c[0]) + wt[1] * std::max(0.0f, c[1])
                                      + wt[2] * std::max(0.0f, c[2]))
                              : 0.0;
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
            const float* c = img.pixel(i);
            if (!(std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2])))
                continue;
            const double Y = wt[0] * std::max(0.0f, c[0]) + wt[1] * std::max(0.0f, c[1]) + wt[2] * std::max(0.0f, c[2]);
            const double code = srgb_encode(t.curve(t.scale * Y));
            ++cnt[size_t(b)];
            if (code < kLocalCodeBand)
                ++lo[size_t(b)];
            else if (code > 1.0 - kLocalCodeBand)
                ++hi[size_t(b)];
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

}  // namespace otm
