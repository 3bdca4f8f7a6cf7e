// The Gaussian bank by DCT (filters/gaussian.h): pocketfft, double.
#include "filters/gaussian.h"

#include "filters/dct.h"

#include "core/image.h"
#include "util/parallel.h"

#include <OpenImageIO/parallel.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <functional>

namespace otm {

namespace {

double sinc(double x) { return x == 0.0 ? 1.0 : std::sin(M_PI * x) / (M_PI * x); }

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
                            acc += k[size_t(d + R)] * in[reflect(x + d, w)];
                    out[x] = acc;
                }
            }
        }, par(nthreads));
        OIIO::parallel_for_range(int64_t(0), dct_bands(h, kDctRowBand), [&](int64_t b0, int64_t b1) {
            for (int64_t b = b0; b < b1; ++b) {
                const int y0 = int(b) * kDctRowBand, y1 = std::min(h, int(b + 1) * kDctRowBand);
                for (int y = y0; y < y1; ++y) {
                    double* out = o + size_t(y) * w;
                    std::fill(out, out + w, 0.0);
                    for (int d = -R; d <= R; ++d) {
                        const double kd = k[size_t(d + R)];
                        const double* in = tmp.data() + size_t(reflect(y + d, h)) * w;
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
        OIIO::parallel_for_range(int64_t(0), dct_bands(std::min(kx, w), kDctColBand), [&](int64_t b0, int64_t b1) {
            for (int64_t b = b0; b < b1; ++b)
                dct_cols(o, w, h, int(b) * kDctColBand, std::min(w, int(b + 1) * kDctColBand), 3);
        }, par(nthreads));
        OIIO::parallel_for_range(int64_t(0), dct_bands(h, kDctRowBand), [&](int64_t b0, int64_t b1) {
            for (int64_t b = b0; b < b1; ++b) {
                const int y0 = int(b) * kDctRowBand, y1 = std::min(h, int(b + 1) * kDctRowBand);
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
    dct_2d(impl_->spec.data(), w, h, 2, nthreads);
}

GaussianBank::~GaussianBank() { delete impl_; }

void GaussianBank::convolve(double sigma_p, std::vector<double>& out) const
{
    out.resize(size_t(impl_->w) * size_t(impl_->h));
    impl_->inverse(sigma_p, out.data(), {});
}

void GaussianBank::convolve_rows(double sigma_p, double* out, const std::function<void(int, int)>& rows) const
{
    impl_->inverse(sigma_p, out, rows);
}

}  // namespace otm
