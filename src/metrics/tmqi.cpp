// TMQI (metrics/tmqi.h): Yeganeh & Wang 2013.
#include "metrics/tmqi.h"

#include "util/parallel.h"

#include <OpenImageIO/parallel.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace otm {

namespace {

constexpr int kRadius = kTmqiWindow / 2;
constexpr int kBandRows = 32;

// The window's 1D weights: exp(-x^2 / (2 sigma^2)), normalised to sum 1 (MATLAB fspecial's
// Gaussian is the outer product of these)
std::array<double, kTmqiWindow> window_1d()
{
    std::array<double, kTmqiWindow> g{};
    double sum = 0;
    for (int i = 0; i < kTmqiWindow; ++i) {
        const double x = i - kRadius;
        g[i] = std::exp(-x * x / (2 * kTmqiWindowSigma * kTmqiWindowSigma));
        sum += g[i];
    }
    for (double& v : g)
        v /= sum;
    return g;
}

// The Beta(a, b) density at x relative to its value at the mode: (x / mode)^(a-1) ((1-x) / (1-mode))^(b-1)
double beta_relative(double x, double a, double b)
{
    if (!(x > 0 && x < 1))
        return 0;
    const double mode = (a - 1) / (a + b - 2);
    return std::exp((a - 1) * std::log(x / mode) + (b - 1) * std::log((1 - x) / (1 - mode)));
}

double normal_cdf(double x, double mean, double sd) { return 0.5 * std::erfc(-(x - mean) / (sd * std::sqrt(2.0))); }

}  // namespace

double tmqi_csf(double f)
{
    // Mannos & Sakrison 1974, scaled by 100 as in the authors' code
    return 100 * 2.6 * (0.0192 + 0.114 * f) * std::exp(-std::pow(0.114 * f, 1.1));
}

double tmqi_sigma_map(double sigma, double f)
{
    const double u = 128 / (1.4 * tmqi_csf(f));  // the visibility threshold of the scale
    return normal_cdf(sigma, u, u / 3);
}

double tmqi_naturalness(const std::vector<double>& ldr, int w, int h, double* brightness, double* contrast)
{
    // Step 1: the mean brightness m, summed per row in order
    double m = 0;
    for (int y = 0; y < h; ++y) {
        double row = 0;
        for (int x = 0; x < w; ++x)
            row += ldr[size_t(y) * w + x];
        m += row;
    }
    m /= double(w) * double(h);
    // Step 2: the mean standard deviation of the 11 x 11 blocks, zero-padded at the edges
    const int bx = (w + kTmqiWindow - 1) / kTmqiWindow, by = (h + kTmqiWindow - 1) / kTmqiWindow;
    constexpr int n = kTmqiWindow * kTmqiWindow;
    double d = 0;
    for (int j = 0; j < by; ++j)
        for (int i = 0; i < bx; ++i) {
            double v[n];
            int k = 0;
            double mean = 0;
            for (int y = j * kTmqiWindow; y < (j + 1) * kTmqiWindow; ++y)
                for (int x = i * kTmqiWindow; x < (i + 1) * kTmqiWindow; ++x) {
                    v[k] = (x < w && y < h) ? ldr[size_t(y) * w + x] : 0.0;
                    mean += v[k++];
                }
            mean /= n;
            double ss = 0;
            for (double t : v)
                ss += (t - mean) * (t - mean);
            d += std::sqrt(ss / (n - 1));
        }
    d /= double(bx) * double(by);
    if (brightness)
        *brightness = m;
    if (contrast)
        *contrast = d;
    // Step 3: each model density relative to its mode
    const double pm = std::exp(-(m - kTmqiBrightnessMean) * (m - kTmqiBrightnessMean)
                               / (2 * kTmqiBrightnessSd * kTmqiBrightnessSd));
    const double pd = beta_relative(d / kTmqiContrastScale, kTmqiContrastA, kTmqiContrastB);
    return pm * pd;
}

double tmqi_local_fidelity(const std::vector<double>& hdr, const std::vector<double>& ldr, int w, int h, double f,
                           int nthreads)
{
    static const std::array<double, kTmqiWindow> g = window_1d();
    const int bands = (h + kBandRows - 1) / kBandRows;
    std::vector<double> band_sum(size_t(bands), 0.0);
    OIIO::parallel_for_range(
        int64_t(0), int64_t(bands),
        [&](int64_t b0, int64_t b1) {
            // Rows y0 - r .. y1 + r - 1 filtered across: the 5 moments x, y, x^2, y^2, xy
            std::vector<double> rows;
            for (int64_t b = b0; b < b1; ++b) {
                const int y0 = int(b) * kBandRows, y1 = std::min(h, y0 + kBandRows);
                const int r0 = y0 - kRadius, nr = (y1 - y0) + 2 * kRadius;
                rows.assign(size_t(nr) * w * 5, 0.0);
                // Step 1: horizontal pass, zero outside the image
                for (int ry = 0; ry < nr; ++ry) {
                    const int y = r0 + ry;
                    if (y < 0 || y >= h)
                        continue;
                    const double* a = &hdr[size_t(y) * w];
                    const double* c = &ldr[size_t(y) * w];
                    double* out = &rows[size_t(ry) * w * 5];
                    for (int x = 0; x < w; ++x) {
                        double m1 = 0, m2 = 0, m11 = 0, m22 = 0, m12 = 0;
                        const int k0 = std::max(-kRadius, -x), k1 = std::min(kRadius, w - 1 - x);
                        for (int k = k0; k <= k1; ++k) {
                            const double gk = g[k + kRadius], p = a[x + k], q = c[x + k];
                            m1 += gk * p;
                            m2 += gk * q;
                            m11 += gk * p * p;
                            m22 += gk * q * q;
                            m12 += gk * p * q;
                        }
                        double* o = out + size_t(x) * 5;
                        o[0] = m1, o[1] = m2, o[2] = m11, o[3] = m22, o[4] = m12;
                    }
                }
                // Step 2: vertical pass and the local fidelity, summed per row
                double sum = 0;
                for (int y = y0; y < y1; ++y) {
                    double row = 0;
                    for (int x = 0; x < w; ++x) {
                        double m[5] = { 0, 0, 0, 0, 0 };
                        for (int k = -kRadius; k <= kRadius; ++k) {
                            const double* o = &rows[(size_t(y - r0 + k) * w + x) * 5];
                            const double gk = g[k + kRadius];
                            for (int i = 0; i < 5; ++i)
                                m[i] += gk * o[i];
                        }
                        const double s1 = std::sqrt(std::max(0.0, m[2] - m[0] * m[0]));
                        const double s2 = std::sqrt(std::max(0.0, m[3] - m[1] * m[1]));
                        const double s12 = m[4] - m[0] * m[1];
                        const double p1 = tmqi_sigma_map(s1, f), p2 = tmqi_sigma_map(s2, f);
                        row += (2 * p1 * p2 + kTmqiC1) / (p1 * p1 + p2 * p2 + kTmqiC1) * (s12 + kTmqiC2)
                               / (s1 * s2 + kTmqiC2);
                    }
                    sum += row;
                }
                band_sum[size_t(b)] = sum;
            }
        },
        par(nthreads));
    double sum = 0;
    for (double s : band_sum)
        sum += s;
    return sum / (double(w) * double(h));
}

std::vector<double> tmqi_downsample(const std::vector<double>& plane, int w, int h)
{
    const int dw = (w + 1) / 2, dh = (h + 1) / 2;
    std::vector<double> out(size_t(dw) * dh);
    for (int y = 0; y < dh; ++y) {
        const int ya = 2 * y, yb = std::min(h - 1, 2 * y + 1);
        for (int x = 0; x < dw; ++x) {
            const int xa = 2 * x, xb = std::min(w - 1, 2 * x + 1);
            out[size_t(y) * dw + x] = (plane[size_t(ya) * w + xa] + plane[size_t(ya) * w + xb]
                                       + plane[size_t(yb) * w + xa] + plane[size_t(yb) * w + xb])
                                      / 4;
        }
    }
    return out;
}

TmqiResult tmqi_planes(const std::vector<double>& hdr_in, const std::vector<double>& ldr_in, int w, int h,
                       int nthreads)
{
    if (w < kTmqiWindow || h < kTmqiWindow)
        throw std::invalid_argument("TMQI needs at least " + std::to_string(kTmqiWindow) + " x "
                                    + std::to_string(kTmqiWindow) + " pixels (its window); the image is "
                                    + std::to_string(w) + " x " + std::to_string(h));
    const size_t n = size_t(w) * size_t(h);
    if (hdr_in.size() != n || ldr_in.size() != n)
        throw std::invalid_argument("tmqi_planes: the planes must hold w x h values each");
    TmqiResult r;
    r.width = w, r.height = h;
    // Step 1: the HDR plane onto [0, 2^32 - 1]
    const auto [lo, hi] = std::minmax_element(hdr_in.begin(), hdr_in.end());
    const double lmin = *lo, range = *hi - *lo;
    const double scale = range > 0 ? kTmqiHdrRange / range : 0.0;
    std::vector<double> hdr(n), ldr = ldr_in;
    for (size_t i = 0; i < n; ++i)
        hdr[i] = scale * (hdr_in[i] - lmin);
    // Step 2: the naturalness of the LDR plane
    r.n = tmqi_naturalness(ldr, w, h, &r.brightness, &r.contrast);
    // Step 3: structural fidelity at 5 scales, f = 16 .. 1 cycles/degree
    double f = 32;
    int cw = w, ch = h;
    r.s = 1;
    for (int l = 0; l < kTmqiScales; ++l) {
        f /= 2;
        r.s_local[l] = tmqi_local_fidelity(hdr, ldr, cw, ch, f, nthreads);
        r.s *= std::pow(std::max(0.0, r.s_local[l]), kTmqiScaleWeights[l]);
        if (l + 1 < kTmqiScales) {
            hdr = tmqi_downsample(hdr, cw, ch);
            ldr = tmqi_downsample(ldr, cw, ch);
            cw = (cw + 1) / 2, ch = (ch + 1) / 2;
        }
    }
    // Step 4: the index
    r.q = kTmqiA * std::pow(r.s, kTmqiAlpha) + (1 - kTmqiA) * std::pow(r.n, kTmqiBeta);
    return r;
}

namespace {

// One image's luminance plane under the input policy (tmqi.h); counts what it replaced
std::vector<double> policy_luminance(const Image& img, const Vec3& wts, double gain, int levels, uint64_t& nans,
                                     uint64_t& infs)
{
    const size_t n = img.pixel_count();
    std::vector<double> y(n);
    std::vector<size_t> inf_at;
    double ymax = 0;
    for (size_t i = 0; i < n; ++i) {
        const float* p = img.pixel(i);
        bool nan = false, inf = false;
        double c[3];
        for (int k = 0; k < 3; ++k) {
            const double v = p[k];
            if (std::isnan(v))
                nan = true;
            else if (v == std::numeric_limits<double>::infinity())
                inf = true;
            c[k] = std::isfinite(v) && v > 0 ? v : 0.0;
        }
        if (levels > 0)
            for (double& v : c)
                v = std::round(std::min(1.0, v) * levels) / levels;
        if (nan) {
            ++nans;
            y[i] = 0;
        } else if (inf) {
            ++infs;
            inf_at.push_back(i);
            y[i] = 0;
        } else {
            y[i] = gain * (wts[0] * c[0] + wts[1] * c[1] + wts[2] * c[2]);
            ymax = std::max(ymax, y[i]);
        }
    }
    for (size_t i : inf_at)
        y[i] = ymax;
    return y;
}

}  // namespace

TmqiResult tmqi(const Image& hdr, const Image& ldr, int ldr_levels, int nthreads)
{
    if (hdr.width != ldr.width || hdr.height != ldr.height)
        throw std::invalid_argument("TMQI compares images of one size; the HDR image is " + std::to_string(hdr.width)
                                    + " x " + std::to_string(hdr.height) + ", the tone-mapped one "
                                    + std::to_string(ldr.width) + " x " + std::to_string(ldr.height));
    uint64_t nans = 0, infs = 0;
    const std::vector<double> yh = policy_luminance(hdr, luminance_weights(hdr.chromaticities), 1.0, 0, nans, infs);
    // The sRGB display's luminance of the code values, 0..255 (tmqi.h)
    const std::vector<double> yl
        = policy_luminance(ldr, luminance_weights(rec709_chromaticities()), 255.0, ldr_levels, nans, infs);
    TmqiResult r = tmqi_planes(yh, yl, hdr.width, hdr.height, nthreads);
    r.nan_count = nans, r.inf_count = infs;
    return r;
}

}  // namespace otm
