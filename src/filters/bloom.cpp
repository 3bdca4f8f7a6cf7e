#include "filters/bloom.h"

#include "filters/bloom_detail.h"
#include "util/bits.h"
#include "util/format.h"
#include "util/parallel.h"

#include <OpenImageIO/parallel.h>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>

namespace otm {

const Names<BloomMethod>& bloom_method_names()
{
    static const Names<BloomMethod> names{ { BloomMethod::Direct, "direct" }, { BloomMethod::FFT, "fft" },
                                           { BloomMethod::Fast, "fast" } };
    return names;
}

std::optional<BloomMethod> parse_bloom_method(const std::string& n) { return bloom_method_names().parse(n); }

const char* bloom_method_name(BloomMethod m) { return bloom_method_names().name(m); }

double bloom_kernel(double d, double r)
{
    if (!(d < r))
        return 0.0;
    const double t = 1.0 - d / r;
    return t * t * t * t;
}

void validate(const BloomOptions& o)
{
    if (!(o.radius >= 0 && o.radius <= 4096))
        throw Error("--radius: " + fmt_num(o.radius) + " is out of range; expected 0 <= radius <= 4096 pixels");
    if (!(o.mix >= 0 && o.mix <= 1))
        throw Error("--mix: " + fmt_num(o.mix) + " is out of range; expected 0 <= mix <= 1");
    if (o.threshold && !(*o.threshold > 0 && std::isfinite(*o.threshold)))
        throw Error("--threshold: " + fmt_num(*o.threshold) + " is out of range; expected threshold > 0 (x display white)");
}

namespace detail {

KernelRows kernel_rows(double r)
{
    KernelRows k;
    k.K = std::max(0, int(std::ceil(r)) - 1);
    while (k.K > 0 && !(double(k.K) < r))
        --k.K;
    for (int dy = -k.K; dy <= k.K; ++dy) {
        int s = -1;
        for (int dx = 0; dx <= k.K; ++dx)
            if (std::sqrt(double(dx * dx + dy * dy)) < r)
                s = dx;
        std::vector<double> row, pre(1, 0.0);
        for (int dx = -s; dx <= s; ++dx) {
            row.push_back(bloom_kernel(std::sqrt(double(dx * dx + dy * dy)), r));
            pre.push_back(pre.back() + row.back());
        }
        k.span.push_back(s);
        k.w.push_back(row);
        k.prefix.push_back(pre);
    }
    return k;
}

// 1 / W(x, y) exactly and without a transform: in column x the in-frame part of kernel row dy
// is one span, whose sum C_x(dy) comes from that row's prefix sums; W is the sum of C_x(dy)
// over the dy that keep y + dy in the frame, a difference of prefix sums Q over dy.
// O(w (2K + min(h, 2K))).
FrameWeights frame_weights(const KernelRows& k, int w, int h, int nthreads)
{
    FrameWeights fw;
    const int K = k.K;
    fw.w = w;
    fw.top = std::min(K, h);
    fw.bottom = std::max(fw.top, h - K);
    fw.rows.resize(size_t(fw.top + 1 + (h - fw.bottom)) * size_t(w));
    OIIO::parallel_for_range(int64_t(0), int64_t(w), [&](int64_t x0, int64_t x1) {
        std::vector<double> Q(size_t(2 * K + 2), 0.0);
        for (int64_t xx = x0; xx < x1; ++xx) {
            const int x = int(xx);
            for (int dy = -K; dy <= K; ++dy) {
                const int s = k.span[dy + K];
                const int lo = std::max(-s, -x), hi = std::min(s, w - 1 - x);
                const double c = (s >= 0 && lo <= hi) ? k.prefix[dy + K][hi + s + 1] - k.prefix[dy + K][lo + s] : 0.0;
                Q[size_t(dy + K + 1)] = Q[size_t(dy + K)] + c;
            }
            auto at = [&](int y) {
                const int a = std::max(-K, -y), b = std::min(K, h - 1 - y);
                return 1.0 / (Q[size_t(b + K + 1)] - Q[size_t(a + K)]);
            };
            auto set = [&](int y, double v) { fw.rows[fw.offset(y) + size_t(x)] = v; };
            for (int y = 0; y < fw.top; ++y)
                set(y, at(y));
            for (int y = fw.bottom; y < h; ++y)
                set(y, at(y));
            if (fw.top < fw.bottom)
                set(fw.top, at(fw.top));
        }
    }, par(nthreads));
    return fw;
}

}  // namespace detail

namespace {

using detail::KernelRows;
using detail::Plane;
using detail::Progress;
using detail::kernel_rows;

void direct(std::vector<Plane>& planes, int w, int h, double r, int nthreads, Progress& prog, int y0 = 0,
            int y1 = -1)
{
    const KernelRows k = kernel_rows(r);
    const size_t nc = planes.size();
    if (y1 < 0)
        y1 = h;
    // Output rows [y0, y1) only; written back once every row has gathered from the input
    std::vector<Plane> out(nc, Plane(size_t(w) * size_t(std::max(0, y1 - y0)), 0.0));
    OIIO::parallel_for(int64_t(y0), int64_t(y1), [&](int64_t y) {
        std::vector<double> acc(static_cast<size_t>(w) * nc, 0.0), wsum(static_cast<size_t>(w), 0.0);
        for (int dy = -k.K; dy <= k.K; ++dy) {
            const int sy = int(y) + dy;
            const int s = k.span[dy + k.K];
            if (sy < 0 || sy >= h || s < 0)
                continue;
            const double* kw = k.w[dy + k.K].data();
            const double* pre = k.prefix[dy + k.K].data();
            for (int x = 0; x < w; ++x) {
                const int lo = std::max(-s, -x), hi = std::min(s, w - 1 - x);
                wsum[x] += pre[hi + s + 1] - pre[lo + s];
                for (size_t c = 0; c < nc; ++c) {
                    const double* src = planes[c].data() + size_t(sy) * w + x;
                    double a = 0;
                    for (int dx = lo; dx <= hi; ++dx)
                        a += kw[dx + s] * src[dx];
                    acc[x * nc + c] += a;
                }
            }
        }
        for (int x = 0; x < w; ++x)
            for (size_t c = 0; c < nc; ++c)
                out[c][size_t(y - y0) * w + x] = acc[x * nc + c] / wsum[x];
        prog.add(1);
    }, par(nthreads));
    for (size_t c = 0; c < nc; ++c)
        std::copy(out[c].begin(), out[c].end(), planes[c].begin() + size_t(y0) * w);
}


// How one Gaussian is realised: the exact sampled kernel for small sigma, else box passes
// whose variances sum to about sigma^2 (Kovesi 2010); `sigma` is then the cascade's actual
// standard deviation, sqrt(sum (w^2 - 1) / 12), which the weight fit uses.
struct BlurPlan {
    double sigma;
    std::vector<double> g;  // exact peak-1 kernel, or empty
    std::vector<int> boxes;
    std::vector<double> kernel1d;  // what the passes compute along one axis, centred
};

// The 1D kernel that the box passes realise: the boxes convolved together
std::vector<double> cascade_kernel(const std::vector<int>& boxes)
{
    std::vector<double> k(1, 1.0);
    for (int bw : boxes) {
        std::vector<double> out(k.size() + size_t(bw) - 1, 0.0);
        for (size_t i = 0; i < k.size(); ++i)
            for (int j = 0; j < bw; ++j)
                out[i + size_t(j)] += k[i] / bw;
        k.swap(out);
    }
    return k;
}

BlurPlan blur_plan(double sigma)
{
    BlurPlan b{ sigma, {}, {}, {} };
    if (sigma < 3.0) {
        const int R = std::max(1, int(std::ceil(3.5 * sigma)));
        for (int j = -R; j <= R; ++j)
            b.g.push_back(std::exp(-0.5 * j * j / (sigma * sigma)));
        b.kernel1d = b.g;
        return b;
    }
    const int n = 4;
    const double wideal = std::sqrt(12.0 * sigma * sigma / n + 1.0);
    int wl = int(std::floor(wideal));
    if (wl % 2 == 0)
        --wl;
    const int wu = wl + 2;
    const int m = int(std::lround((12.0 * sigma * sigma - n * wl * wl - 4.0 * n * wl - 3.0 * n) / (-4.0 * wl - 4.0)));
    double var = 0;
    for (int i = 0; i < n; ++i) {
        b.boxes.push_back(i < m ? wl : wu);
        var += (double(b.boxes.back()) * b.boxes.back() - 1.0) / 12.0;
    }
    b.sigma = std::sqrt(var);
    b.kernel1d = cascade_kernel(b.boxes);
    return b;
}

// Half-width of zero padding that a plan's passes need: a later box pass must see what an
// earlier one spread beyond the frame, or borders lose energy
int blur_pad(const BlurPlan& plan)
{
    int pad = 0;
    for (int bw : plan.boxes)
        pad += bw / 2;
    return pad;
}

// Runs the plan along axis 0 of an n x kLanes array (lanes contiguous: v[i * kLanes + l]),
// which holds each line padded by blur_pad(plan) zeros at both ends; the kLanes independent
// lines vectorise. Returns the buffer that holds the result (a or b).
constexpr int kLanes = 8;
double* cascade_lanes(double* a, double* b, int n, const BlurPlan& plan)
{
    if (!plan.g.empty()) {
        const int R = int(plan.g.size()) / 2;
        for (int i = 0; i < n; ++i) {
            double acc[kLanes] = {};
            for (int j = std::max(-R, -i); j <= std::min(R, n - 1 - i); ++j) {
                const double g = plan.g[size_t(j + R)];
                const double* in = a + size_t(i + j) * kLanes;
                for (int l = 0; l < kLanes; ++l)
                    acc[l] += g * in[l];
            }
            std::copy(acc, acc + kLanes, b + size_t(i) * kLanes);
        }
        return b;
    }
    for (int bw : plan.boxes) {
        // Running sums (double) along the line, one per lane
        const int hr = bw / 2;
        const double inv = 1.0 / bw;
        double sum[kLanes] = {};
        for (int j = 0; j <= std::min(hr, n - 1); ++j)
            for (int l = 0; l < kLanes; ++l)
                sum[l] += a[size_t(j) * kLanes + l];
        for (int i = 0; i < n; ++i) {
            double* out = b + size_t(i) * kLanes;
            for (int l = 0; l < kLanes; ++l)
                out[l] = sum[l] * inv;
            if (i + hr + 1 < n) {
                const double* add = a + size_t(i + hr + 1) * kLanes;
                for (int l = 0; l < kLanes; ++l)
                    sum[l] += add[l];
            }
            if (i - hr >= 0) {
                const double* rem = a + size_t(i - hr) * kLanes;
                for (int l = 0; l < kLanes; ++l)
                    sum[l] -= rem[l];
            }
        }
        std::swap(a, b);
    }
    return a;
}

// The plan applied to a line of n ones: the blur of the frame's indicator along one axis. The
// blur of the 2D indicator is the product of the x and y ones (the filter is separable).
std::vector<double> blurred_ones(int n, const BlurPlan& plan)
{
    // Lane 0 of the lane kernel, so that it is the same arithmetic as the planes' passes
    const int pad = blur_pad(plan), m = n + 2 * pad;
    std::vector<double> a(size_t(m) * kLanes, 0.0), b(a.size());
    for (int i = 0; i < n; ++i)
        a[size_t(i + pad) * kLanes] = 1.0;
    const double* res = cascade_lanes(a.data(), b.data(), m, plan);
    std::vector<double> v(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i)
        v[size_t(i)] = res[size_t(i + pad) * kLanes];
    return v;
}

// Each plane p := G(p) / G(1), G the separable blur by `plan` with zero outside the frame, so
// the denominator (the blurred frame indicator) is a product of 1D blurs of ones. Rows go
// first, kLanes rows at a time transposed into lanes, into a float buffer (rounding 2^-24);
// the columns then run in strips of kLanes columns and write the plane back once.
void normalized_blur(std::vector<Plane>& planes, int w, int h, const BlurPlan& plan, int nthreads)
{
    const int pad = blur_pad(plan);
    const std::vector<double> nx = blurred_ones(w, plan), ny = blurred_ones(h, plan);
    std::vector<float> T(size_t(w) * h);
    const int64_t bands = (h + kLanes - 1) / kLanes, strips = (w + kLanes - 1) / kLanes;
    for (Plane& p : planes) {
        // Rows
        OIIO::parallel_for_range(int64_t(0), bands, [&](int64_t b0, int64_t b1) {
            const int m = w + 2 * pad;
            const size_t n = size_t(m) * kLanes;
            std::vector<double> A(n), B(n);
            for (int64_t band = b0; band < b1; ++band) {
                const int y0 = int(band) * kLanes, ny_ = std::min(kLanes, h - y0);
                std::fill(A.begin(), A.end(), 0.0);
                for (int x = 0; x < w; ++x)
                    for (int l = 0; l < ny_; ++l)
                        A[size_t(x + pad) * kLanes + l] = p[size_t(y0 + l) * w + x];
                const double* res = cascade_lanes(A.data(), B.data(), m, plan);
                for (int l = 0; l < ny_; ++l) {
                    float* out = &T[size_t(y0 + l) * w];
                    const double* in = res + size_t(pad) * kLanes + l;
                    for (int x = 0; x < w; ++x)
                        out[x] = float(in[size_t(x) * kLanes]);
                }
            }
        }, par(nthreads));
        // Columns, then normalised
        OIIO::parallel_for_range(int64_t(0), strips, [&](int64_t s0, int64_t s1) {
            const int m = h + 2 * pad;
            const size_t n = size_t(m) * kLanes;
            std::vector<double> A(n), B(n);
            for (int64_t st = s0; st < s1; ++st) {
                const int x0 = int(st) * kLanes, nx_ = std::min(kLanes, w - x0);
                std::fill(A.begin(), A.begin() + size_t(pad) * kLanes, 0.0);
                std::fill(A.begin() + size_t(h + pad) * kLanes, A.end(), 0.0);
                for (int y = 0; y < h; ++y) {
                    const float* in = &T[size_t(y) * w + x0];
                    double* a = &A[size_t(y + pad) * kLanes];
                    for (int l = 0; l < kLanes; ++l)
                        a[l] = l < nx_ ? double(in[l]) : 0.0;
                }
                const double* res = cascade_lanes(A.data(), B.data(), m, plan);
                for (int y = 0; y < h; ++y)
                    for (int l = 0; l < nx_; ++l) {
                        const double norm = nx[size_t(x0 + l)] * ny[size_t(y)];
                        double& v = p[size_t(y) * w + x0 + l];
                        v = norm > 0 ? res[size_t(y + pad) * kLanes + l] / norm : v;
                    }
            }
        }, par(nthreads));
    }
}

}  // namespace

namespace {

// The transforms' error is spread over the whole frame and scales with the largest value they
// carry: eps x peak, where a pixel far from the peak may hold 1e-40 of it (a 3e38 pixel among
// 0.01 .. 2 made negative pixels in double; a 1e8 sun on 1e-3 was off 66x in float). So each
// plane is split by magnitude into bands of kBandOctaves[prec] octaves, each band is convolved
// alone, and its result is kept only where the band has a pixel within the kernel's reach
// (exactly zero elsewhere) and clamped to >= 0 where the band has no negative value. The error
// at a pixel is then bounded by its neighbourhood's own largest value M(x) (the maximum over the
// (2K + 1)^2 square around it): |fft - direct| <= 1e-9 M(x), |fast - direct| <= 1e-4 M(x)
// (kFftLocalBound and kFastLocalBound in tests/test_bloom.cpp, measured up to FLT_MAX).
// A band whose pixels are few (its scatter, pixels x kernel taps, costs at most kSparseTaps per
// frame pixel, less than a transform) is convolved directly instead: exact, so a few very
// bright pixels (a sun, a 3e38 speck) leave nothing outside the kernel's disc, and the pixels
// near them keep the error of their own band (tests/test_bloom.cpp, BloomBound.SparseBright*).
constexpr int kBandOctavesDouble = 24;  // band peak / band floor = 2^24: 2^24 x ~1e-16 x the sums' growth
constexpr int kBandOctavesFloat = 12;   // 2^12 x ~2e-7 (float rounding grown by the transform length)
constexpr double kSparseTaps = 16.0;    // multiply-adds per frame pixel, below a band's transform cost

// acc += (the band's pixels `pts`, by row, scattered through the kernel) x 1 / W: the direct
// method's sum for the band alone, normalised as the transforms' output is
void scatter_band(const std::vector<std::vector<std::pair<int, double>>>& pts, const detail::KernelRows& k,
                  const detail::FrameWeights& inv_wsum, int w, int h, std::vector<double>& acc, int nthreads)
{
    OIIO::parallel_for(int64_t(0), int64_t(h), [&](int64_t y) {
        std::vector<double> row;
        for (int dy = -k.K; dy <= k.K; ++dy) {
            const int sy = int(y) - dy;
            const int s = k.span[dy + k.K];
            if (sy < 0 || sy >= h || s < 0 || pts[size_t(sy)].empty())
                continue;
            if (row.empty())
                row.assign(size_t(w), 0.0);
            const double* kw = k.w[dy + k.K].data();
            for (const auto& [x, v] : pts[size_t(sy)])
                for (int dx = std::max(-s, -x); dx <= std::min(s, w - 1 - x); ++dx)
                    row[size_t(x + dx)] += kw[dx + s] * v;
        }
        if (row.empty())
            return;
        const double* inv = inv_wsum.row(int(y));
        double* out = acc.data() + size_t(y) * w;
        for (int x = 0; x < w; ++x)
            out[x] += row[size_t(x)] * inv[x];
    }, par(nthreads));
}

int biased_exponent(double v) { return int((double_bits(v) >> 52) & 0x7ff); }

// 1 where `in` (w x h) is non-zero within the (2K + 1)^2 square around a pixel, else 0
void support(const std::vector<uint8_t>& in, std::vector<uint8_t>& out, int w, int h, int K, int nthreads)
{
    std::vector<uint8_t> rows(in.size());
    OIIO::parallel_for(int64_t(0), int64_t(h), [&](int64_t y) {
        const uint8_t* a = in.data() + size_t(y) * w;
        uint8_t* b = rows.data() + size_t(y) * w;
        int cnt = 0;
        for (int x = 0; x <= std::min(K, w - 1); ++x)
            cnt += a[x];
        for (int x = 0; x < w; ++x) {
            b[x] = cnt > 0;
            if (x + K + 1 < w)
                cnt += a[x + K + 1];
            if (x - K >= 0)
                cnt -= a[x - K];
        }
    }, par(nthreads));
    const int strip = 64;
    OIIO::parallel_for(int64_t(0), int64_t((w + strip - 1) / strip), [&](int64_t s) {
        const int x0 = int(s) * strip, x1 = std::min(w, x0 + strip);
        std::vector<int> cnt(size_t(x1 - x0), 0);
        for (int y = 0; y <= std::min(K, h - 1); ++y)
            for (int x = x0; x < x1; ++x)
                cnt[size_t(x - x0)] += rows[size_t(y) * w + x];
        for (int y = 0; y < h; ++y) {
            for (int x = x0; x < x1; ++x)
                out[size_t(y) * w + x] = cnt[size_t(x - x0)] > 0;
            if (y + K + 1 < h)
                for (int x = x0; x < x1; ++x)
                    cnt[size_t(x - x0)] += rows[size_t(y + K + 1) * w + x];
            if (y - K >= 0)
                for (int x = x0; x < x1; ++x)
                    cnt[size_t(x - x0)] -= rows[size_t(y - K) * w + x];
        }
    }, par(nthreads));
}

}  // namespace

void detail::fft_bloom(FftPrecision prec, std::vector<Plane>& planes, int w, int h, double r, int nthreads,
                       const std::function<void(double)>& progress)
{
    if (r <= 1.0 || w <= 0 || h <= 0)
        return;
    const KernelRows k = kernel_rows(r);
    const int B = prec == FftPrecision::Double ? kBandOctavesDouble : kBandOctavesFloat;
    const size_t n = size_t(w) * size_t(h);
    // Per plane: its top exponent and the bands present (a plane with a non-finite value goes
    // through as one band, as before: Inf and NaN spread as the transform spreads them)
    struct Bands {
        int top = 0;
        bool whole = false;
        std::vector<int> present;
        std::vector<char> sparse;  // per present band: scattered directly, not transformed
    };
    std::vector<Bands> bands(planes.size());
    int total = 0;  // transformed bands
    double taps = 0;
    for (int dy = 0; dy <= 2 * k.K; ++dy)
        taps += k.span[size_t(dy)] >= 0 ? 2.0 * k.span[size_t(dy)] + 1.0 : 0.0;
    for (size_t c = 0; c < planes.size(); ++c) {
        Bands& b = bands[c];
        for (double v : planes[c]) {
            if (!std::isfinite(v))
                b.whole = true;
            else if (v != 0)
                b.top = std::max(b.top, biased_exponent(v));
        }
        if (b.whole) {
            b.present = { 0 };
            b.sparse = { 0 };
        } else {
            std::vector<size_t> seen(size_t(2048 / B + 2), 0);
            for (double v : planes[c])
                if (v != 0)
                    ++seen[size_t((b.top - biased_exponent(v)) / B)];
            for (size_t j = 0; j < seen.size(); ++j)
                if (seen[j]) {
                    b.present.push_back(int(j));
                    b.sparse.push_back(double(seen[j]) * taps <= kSparseTaps * double(n));
                }
        }
        for (char sp : b.sparse)
            total += !sp;
    }
    Progress prog(progress, pocket::progress_units(prec, k, w, h, std::max(total, 1)));
    const FrameWeights inv_wsum = frame_weights(k, w, h, nthreads);
    Plane acc;
    std::vector<uint8_t> ind(n), sup(n);
    size_t c = 0, bi = 0;
    bool nonneg = true;
    auto skip_empty = [&] {
        while (c < planes.size() && bi >= bands[c].present.size()) {
            ++c;
            bi = 0;
        }
    };
    // The band's pixels: (in, value) at each index
    auto band_member = [&](const Bands& b, int j, double v) { return v != 0 && (b.top - biased_exponent(v)) / B == j; };
    // After a band of plane c: the plane is done after its last
    auto band_done = [&] {
        if (bi + 1 == bands[c].present.size())
            planes[c].swap(acc);
        ++bi;
    };
    // Sparse bands directly, up to the next band to transform
    auto scatter_sparse = [&] {
        for (skip_empty(); c < planes.size() && !bands[c].whole && bands[c].sparse[bi]; skip_empty()) {
            const Bands& b = bands[c];
            if (bi == 0)
                acc.assign(n, 0.0);
            std::vector<std::vector<std::pair<int, double>>> pts{ size_t(h) };
            for (size_t i = 0; i < n; ++i)
                if (const double v = planes[c][i]; band_member(b, b.present[bi], v))
                    pts[i / size_t(w)].emplace_back(int(i % size_t(w)), v);
            scatter_band(pts, k, inv_wsum, w, h, acc, nthreads);
            band_done();
        }
    };
    if (total == 0) {  // nothing to transform: no kernel spectrum, no padded planes
        scatter_sparse();
        if (progress)
            progress(1.0);
        return;
    }
    pocket::convolve_stream(
        prec, w, h, k, inv_wsum, nthreads, prog,
        [&](Plane& p) {
            scatter_sparse();
            if (c == planes.size())
                return false;
            const Bands& b = bands[c];
            p.resize(n);
            if (b.whole) {
                p = planes[c];
                return true;
            }
            const int j = b.present[bi];
            bool neg = false;
            for (size_t i = 0; i < n; ++i) {
                const double v = planes[c][i];
                const bool in = band_member(b, j, v);
                p[i] = in ? v : 0.0;
                ind[i] = in;
                neg = neg || (in && v < 0);
            }
            nonneg = !neg;
            support(ind, sup, w, h, k.K, nthreads);
            return true;
        },
        [&](Plane& p) {
            Bands& b = bands[c];
            if (b.whole) {
                planes[c].swap(p);
            } else {
                if (bi == 0)
                    acc.assign(n, 0.0);
                for (size_t i = 0; i < n; ++i)
                    if (sup[i])
                        acc[i] += nonneg ? std::max(p[i], 0.0) : p[i];
                band_done();
                return;
            }
            ++bi;
        });
}

void blur_planes_gaussian(std::vector<Plane>& planes, int w, int h, double sigma, int nthreads)
{
    if (!(sigma > 0) || w <= 0 || h <= 0)
        return;
    normalized_blur(planes, w, h, blur_plan(sigma), nthreads);
}

void bloom_direct_rows(std::vector<Plane>& planes, int w, int h, double r, int y0, int y1, int nthreads)
{
    if (r <= 1.0)
        return;
    Progress p({}, 1);
    direct(planes, w, h, r, nthreads, p, std::clamp(y0, 0, h), std::clamp(y1, 0, h));
}

void bloom_planes(std::vector<Plane>& planes, int w, int h, double r, BloomMethod m, int nthreads,
                  const std::function<void(double)>& progress)
{
    if (r <= 1.0 || w <= 0 || h <= 0)  // only the centre pixel has d < r: the identity
        return;
    if (m == BloomMethod::Direct) {
        Progress p(progress, h);
        direct(planes, w, h, r, nthreads, p);
    } else {  // fft in double, fast in float
        detail::fft_bloom(m == BloomMethod::FFT ? detail::FftPrecision::Double : detail::FftPrecision::Single, planes,
                          w, h, r, nthreads, progress);
    }
    if (progress)
        progress(1.0);
}

bool bloom(Image& dst, const Image& src, const BloomOptions& o, const DisplayToScene& to_scene, BloomReport* report)
{
    validate(o);
    BloomReport rep;
    if (&dst != &src)
        dst = src;
    const int w = src.width, h = src.height;
    const size_t n = src.pixel_count();
    const Vec3 wt = luminance_weights(src.chromaticities);

    // Bright pass
    double yt = 0.0;
    if (o.threshold) {
        if (!to_scene)
            throw Error("--threshold: needs a tone-mapping operator to define display white");
        yt = to_scene(*o.threshold);
        rep.scene_threshold = yt;
    }
    std::vector<Plane> bright(3, Plane(n, 0.0));
    for (size_t i = 0; i < n; ++i) {
        const float* p = src.pixel(i);
        if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])))
            continue;
        const double c[3] = { std::max(0.0f, p[0]), std::max(0.0f, p[1]), std::max(0.0f, p[2]) };
        const double Y = wt[0] * c[0] + wt[1] * c[1] + wt[2] * c[2];
        if (!(Y > yt))
            continue;
        const double k = o.threshold ? (Y - yt) / Y : 1.0;
        for (int ch = 0; ch < 3; ++ch)
            bright[ch][i] = c[ch] * k;
        ++rep.bright_pixels;
    }
    if (o.threshold && rep.bright_pixels == 0) {
        rep.skipped = true;
        rep.reason = "bloom skipped: no pixel above " + fmt_num(*o.threshold) + " x display white (scene luminance "
                     + fmt_num(yt) + ")";
        if (report)
            *report = rep;
        return false;
    }
    if (o.mix == 0.0 || o.radius <= 1.0) {
        rep.skipped = true;
        rep.reason = o.mix == 0.0 ? "bloom skipped: --mix 0" : "bloom skipped: radius <= 1 px is the identity";
        if (report)
            *report = rep;
        return false;
    }
    std::vector<Plane> spread = bright;
    bloom_planes(spread, w, h, o.radius, o.method, o.nthreads, o.progress);

    // out = I - a bright + a bloom(bright); non-finite pixels pass through
    for (size_t i = 0; i < n; ++i) {
        float* p = dst.pixel(i);
        const float* s = src.pixel(i);
        if (!(std::isfinite(s[0]) && std::isfinite(s[1]) && std::isfinite(s[2])))
            continue;
        // Within [min(input, 0), FLT_MAX]: the bloom is a weighted mean of values in [0, FLT_MAX],
        // so out >= (1 - mix) input >= 0 for input >= 0; the clamp removes rounding beyond that
        for (int ch = 0; ch < 3; ++ch) {
            const double v = double(s[ch]) + o.mix * (spread[ch][i] - bright[ch][i]);
            p[ch] = float(std::clamp(v, std::min(0.0, double(s[ch])), double(std::numeric_limits<float>::max())));
        }
    }
    rep.reason = std::string("bloom ") + bloom_method_name(o.method)
                 + (o.method == BloomMethod::Direct
                        ? std::string()
                        : std::string(o.method == BloomMethod::FFT ? " (pocketfft, double)" : " (pocketfft, float)"))
                 + " r = " + fmt_num(o.radius) + " px, mix "
                 + fmt_num(o.mix) + ", " + std::to_string(rep.bright_pixels) + " pixels"
                 + (o.threshold ? " above " + fmt_num(*o.threshold) + " x display white" : "");
    if (report)
        *report = rep;
    return true;
}

}  // namespace otm
