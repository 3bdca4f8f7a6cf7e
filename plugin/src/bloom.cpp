#include "ocio_tonemap/bloom.h"

#include "util/format.h"

#include "util/parallel.h"

#include <OpenImageIO/parallel.h>
#include <kissfft/kissfft.hh>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <complex>
#include <mutex>

namespace otm {

std::optional<BloomMethod> parse_bloom_method(const std::string& n)
{
    if (n == "direct")
        return BloomMethod::Direct;
    if (n == "fft")
        return BloomMethod::FFT;
    if (n == "fast")
        return BloomMethod::Fast;
    return std::nullopt;
}

const char* bloom_method_name(BloomMethod m)
{
    return m == BloomMethod::Direct ? "direct" : m == BloomMethod::FFT ? "fft" : "fast";
}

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

namespace {

using Plane = std::vector<double>;
using cpx = std::complex<double>;

// Calls `progress` with monotone fractions, at most every 1 %
class Progress {
public:
    Progress(std::function<void(double)> f, int64_t total) : f_(std::move(f)), total_(std::max<int64_t>(total, 1)) {}
    void add(int64_t n)
    {
        if (!f_)
            return;
        const int64_t done = done_ += n;
        const int pct = int(100 * done / total_);
        std::lock_guard<std::mutex> lock(m_);
        if (pct > last_) {
            last_ = pct;
            f_(double(done) / double(total_));
        }
    }

private:
    std::function<void(double)> f_;
    int64_t total_;
    std::atomic<int64_t> done_{ 0 };
    std::mutex m_;
    int last_ = -1;
};

// Kernel rows: for |dy| < r, the half-width s(dy) and weights f(sqrt(dx^2 + dy^2)) for dx in [-s, s]
struct KernelRows {
    int K = 0;  // max |dx| = max |dy|
    std::vector<int> span;              // per dy + K
    std::vector<std::vector<double>> w;  // per dy + K, index dx + span
    std::vector<std::vector<double>> prefix;  // prefix sums of w
};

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

// The FFT length >= n that kissfft runs fastest: a 2^a 3^b 5^c (its fast radices) in
// [n, 2n] minimising m * (sum of its prime factors), the butterfly work per element
int smooth_size(int n)
{
    n = std::max(n, 1);
    int best = 0;
    double best_cost = 0;
    for (int m = n; m <= 2 * n; ++m) {
        int v = m, sum = 0;
        for (int p : { 2, 3, 5 })
            while (v % p == 0) {
                v /= p;
                sum += p;
            }
        if (v != 1)
            continue;
        const double cost = double(m) * std::max(sum, 1);
        if (best == 0 || cost < best_cost) {
            best = m;
            best_cost = cost;
        }
    }
    return best;
}

// 1D FFTs of the rows y with rows[y] set, in place, multi-threaded
void fft_rows(std::vector<cpx>& a, int pw, int ph, bool inverse, const std::vector<char>& rows, int nthreads,
              Progress& prog)
{
    OIIO::parallel_for_range(int64_t(0), int64_t(ph), [&](int64_t y0, int64_t y1) {
        kissfft<double> f(size_t(pw), inverse);  // one plan per task: no shared scratch
        std::vector<cpx> tmp(static_cast<size_t>(pw));
        for (int64_t y = y0; y < y1; ++y) {
            if (!rows[size_t(y)])
                continue;
            cpx* row = a.data() + size_t(y) * pw;
            f.transform(row, tmp.data());
            std::copy(tmp.begin(), tmp.end(), row);
        }
        prog.add(y1 - y0);
    }, par(nthreads));
}

// 1D FFTs of every column, in blocks of kB columns gathered row by row (contiguous reads)
void fft_cols(std::vector<cpx>& a, int pw, int ph, bool inverse, int nthreads, Progress& prog)
{
    constexpr int64_t kB = 16;
    const int64_t blocks = (pw + kB - 1) / kB;
    OIIO::parallel_for_range(int64_t(0), blocks, [&](int64_t b0, int64_t b1) {
        kissfft<double> f(size_t(ph), inverse);
        std::vector<cpx> cols(static_cast<size_t>(ph * kB)), tmp(static_cast<size_t>(ph));
        for (int64_t b = b0; b < b1; ++b) {
            const int64_t x0 = b * kB, nb = std::min<int64_t>(kB, pw - x0);
            for (int y = 0; y < ph; ++y)
                for (int64_t j = 0; j < nb; ++j)
                    cols[size_t(j) * ph + y] = a[size_t(y) * pw + size_t(x0 + j)];
            for (int64_t j = 0; j < nb; ++j) {
                f.transform(&cols[size_t(j) * ph], tmp.data());
                std::copy(tmp.begin(), tmp.end(), cols.begin() + j * ph);
            }
            for (int y = 0; y < ph; ++y)
                for (int64_t j = 0; j < nb; ++j)
                    a[size_t(y) * pw + size_t(x0 + j)] = cols[size_t(j) * ph + y];
        }
        prog.add((b1 - b0) * kB * ph / std::max(pw, 1));
    }, par(nthreads));
}

void fft_bloom(std::vector<Plane>& planes, int w, int h, double r, int nthreads, Progress& prog)
{
    const KernelRows k = kernel_rows(r);
    // Pad so circular convolution equals linear convolution on [0,w) x [0,h)
    const int pw = smooth_size(w + k.K), ph = smooth_size(h + k.K);
    const size_t n = size_t(pw) * ph;
    const OIIO::paropt popt = par(nthreads);
    // Kernel, centred at the origin with wrap-around; its spectrum is real (f is even).
    // Forward transforms skip the rows that are all zero.
    std::vector<cpx> kern(n, 0.0);
    std::vector<char> krows(size_t(ph), 0), rows(size_t(ph), 0), all_rows(size_t(ph), 1);
    for (int dy = -k.K; dy <= k.K; ++dy) {
        const int s = k.span[dy + k.K];
        const size_t y = size_t((dy + ph) % ph);
        krows[y] = 1;
        for (int dx = -s; dx <= s; ++dx)
            kern[y * pw + size_t((dx + pw) % pw)] = k.w[dy + k.K][dx + s];
    }
    for (int y = 0; y < h; ++y)
        rows[size_t(y)] = 1;
    fft_rows(kern, pw, ph, false, krows, nthreads, prog);
    fft_cols(kern, pw, ph, false, nthreads, prog);
    std::vector<double> kspec(n);
    OIIO::parallel_for(int64_t(0), int64_t(ph), [&](int64_t y) {
        for (int x = 0; x < pw; ++x)
            kspec[size_t(y) * pw + x] = kern[size_t(y) * pw + x].real();
    }, popt);
    std::vector<cpx>().swap(kern);

    // Two real planes per complex FFT: (p0 + i p1), (p2 + i frame indicator), ...
    const size_t nplanes = planes.size() + 1;  // + the indicator, for the weights
    auto plane = [&](size_t c, size_t i) { return c < planes.size() ? planes[c][i] : (c == planes.size() ? 1.0 : 0.0); };
    std::vector<Plane> conv(nplanes + (nplanes % 2), Plane(size_t(w) * h));
    std::vector<cpx> a(n);
    for (size_t pair = 0; pair < nplanes; pair += 2) {
        // Pack, transform, multiply by the kernel spectrum, transform back, unpack
        OIIO::parallel_for(int64_t(0), int64_t(ph), [&](int64_t y) {
            cpx* row = a.data() + size_t(y) * pw;
            if (y >= h) {
                std::fill(row, row + pw, cpx());
                return;
            }
            for (int x = 0; x < w; ++x) {
                const size_t i = size_t(y) * w + x;
                row[x] = cpx(plane(pair, i), plane(pair + 1, i));
            }
            std::fill(row + w, row + pw, cpx());
        }, popt);
        fft_rows(a, pw, ph, false, rows, nthreads, prog);
        fft_cols(a, pw, ph, false, nthreads, prog);
        OIIO::parallel_for(int64_t(0), int64_t(ph), [&](int64_t y) {
            for (int x = 0; x < pw; ++x)
                a[size_t(y) * pw + x] *= kspec[size_t(y) * pw + x];
        }, popt);
        fft_cols(a, pw, ph, true, nthreads, prog);
        fft_rows(a, pw, ph, true, rows, nthreads, prog);  // only the rows inside the frame are needed
        const double norm = 1.0 / double(n);
        OIIO::parallel_for(int64_t(0), int64_t(h), [&](int64_t y) {
            for (int x = 0; x < w; ++x) {
                const cpx v = a[size_t(y) * pw + x] * norm;
                conv[pair][size_t(y) * w + x] = v.real();
                conv[pair + 1][size_t(y) * w + x] = v.imag();
            }
        }, popt);
    }
    // Normalise by the weights
    const Plane& wsum = conv[planes.size()];
    OIIO::parallel_for(int64_t(0), int64_t(h), [&](int64_t y) {
        for (size_t c = 0; c < planes.size(); ++c)
            for (int x = 0; x < w; ++x) {
                const size_t i = size_t(y) * w + x;
                planes[c][i] = conv[c][i] / wsum[i];
            }
    }, popt);
}

// Fitted to f over the disc, least squares with area weight (see bloom.h)

// One pass of a box filter of odd width bw along a line, zero outside
void box_line(const double* in, double* out, int n, int stride, int bw)
{
    const int hr = bw / 2;
    double s = 0;
    for (int i = 0; i <= std::min(hr, n - 1); ++i)
        s += in[size_t(i) * stride];
    for (int i = 0; i < n; ++i) {
        out[size_t(i) * stride] = s / bw;
        const int add = i + hr + 1, rem = i - hr;
        if (add < n)
            s += in[size_t(add) * stride];
        if (rem >= 0)
            s -= in[size_t(rem) * stride];
    }
}

void gauss_line(const double* in, double* out, int n, int stride, const std::vector<double>& g)
{
    const int R = int(g.size()) / 2;
    for (int i = 0; i < n; ++i) {
        double s = 0;
        for (int j = std::max(-R, -i); j <= std::min(R, n - 1 - i); ++j)
            s += g[j + R] * in[size_t(i + j) * stride];
        out[size_t(i) * stride] = s;
    }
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

// Separable convolution with plan.kernel1d along x and y, zero padding.
void gaussian_blur(Plane& p, int w, int h, const BlurPlan& plan, int nthreads)
{
    const std::vector<double>& g = plan.g;
    const std::vector<int>& boxes = plan.boxes;
    // Box passes run over a line padded with zeros by the cascade's half-width: a later pass
    // must see what an earlier one spread beyond the frame, or borders lose energy
    int pad = 0;
    for (int bw : boxes)
        pad += bw / 2;
    auto pass = [&](int lines, int len, int line_step, int stride) {
        OIIO::parallel_for(int64_t(0), int64_t(lines), [&](int64_t l) {
            const int n = len + 2 * pad;
            std::vector<double> a(static_cast<size_t>(n), 0.0), b(static_cast<size_t>(n), 0.0);
            for (int i = 0; i < len; ++i)
                a[size_t(i + pad)] = p[size_t(l) * line_step + size_t(i) * stride];
            if (g.empty()) {
                for (int bw : boxes) {
                    box_line(a.data(), b.data(), n, 1, bw);
                    a.swap(b);
                }
            } else {
                gauss_line(a.data(), b.data(), n, 1, g);
                a.swap(b);
            }
            for (int i = 0; i < len; ++i)
                p[size_t(l) * line_step + size_t(i) * stride] = a[size_t(i + pad)];
        }, par(nthreads));
    };
    pass(h, w, w, 1);  // rows
    pass(w, h, 1, w);  // columns
}

constexpr int kFastTerms = 4;
constexpr double kFastSigma[kFastTerms] = { 0.02, 0.06, 0.13, 0.25 };

// Weights of the four blurs for radius r: least squares against f on the pixel grid, with
// each blur's actual 2D kernel (kernel1d x kernel1d: the sampled Gaussian, or the box
// cascade), over offsets up to 1.6 r so that the tails beyond r are penalised too.
std::array<double, kFastTerms> fast_weights(double r, const std::array<BlurPlan, kFastTerms>& plans)
{
    double A[kFastTerms][kFastTerms] = {}, b[kFastTerms] = {};
    int R = int(std::ceil(1.6 * r));
    for (const BlurPlan& p : plans)
        R = std::max(R, int(p.kernel1d.size() / 2));
    auto tap = [](const BlurPlan& p, int d) {
        const int c = int(p.kernel1d.size() / 2);
        return (d + c >= 0 && d + c < int(p.kernel1d.size())) ? p.kernel1d[size_t(d + c)] : 0.0;
    };
    for (int dy = -R; dy <= R; ++dy)
        for (int dx = -R; dx <= R; ++dx) {
            const double d2 = double(dx * dx + dy * dy);
            double g[kFastTerms];
            for (int i = 0; i < kFastTerms; ++i)
                g[i] = tap(plans[i], dx) * tap(plans[i], dy);
            const double f = bloom_kernel(std::sqrt(d2), r);
            for (int i = 0; i < kFastTerms; ++i) {
                b[i] += g[i] * f;
                for (int j = 0; j < kFastTerms; ++j)
                    A[i][j] += g[i] * g[j];
            }
        }
    // Solve the normal equations (Gaussian elimination with partial pivoting)
    for (int c = 0; c < kFastTerms; ++c) {
        int piv = c;
        for (int r2 = c + 1; r2 < kFastTerms; ++r2)
            if (std::fabs(A[r2][c]) > std::fabs(A[piv][c]))
                piv = r2;
        std::swap(A[c], A[piv]);
        std::swap(b[c], b[piv]);
        for (int r2 = c + 1; r2 < kFastTerms; ++r2) {
            const double k = A[r2][c] / A[c][c];
            for (int j = c; j < kFastTerms; ++j)
                A[r2][j] -= k * A[c][j];
            b[r2] -= k * b[c];
        }
    }
    std::array<double, kFastTerms> a{};
    for (int c = kFastTerms - 1; c >= 0; --c) {
        double v = b[c];
        for (int j = c + 1; j < kFastTerms; ++j)
            v -= A[c][j] * a[j];
        a[c] = v / A[c][c];
    }
    return a;
}

void fast_bloom(std::vector<Plane>& planes, int w, int h, double r, int nthreads, Progress& prog)
{
    std::vector<Plane> all = planes;
    all.emplace_back(size_t(w) * h, 1.0);
    std::vector<Plane> sum(all.size(), Plane(size_t(w) * h, 0.0));
    std::array<BlurPlan, kFastTerms> plans;
    for (int g = 0; g < kFastTerms; ++g)
        plans[g] = blur_plan(kFastSigma[g] * r);
    const std::array<double, kFastTerms> weight = fast_weights(r, plans);
    for (int g = 0; g < kFastTerms; ++g) {
        for (size_t c = 0; c < all.size(); ++c) {
            Plane p = all[c];
            gaussian_blur(p, w, h, plans[g], nthreads);
            for (size_t i = 0; i < p.size(); ++i)
                sum[c][i] += weight[g] * p[i];
        }
        prog.add(1);
    }
    const Plane& wsum = sum.back();
    for (size_t c = 0; c < planes.size(); ++c)
        for (size_t i = 0; i < planes[c].size(); ++i)
            planes[c][i] = wsum[i] > 0 ? sum[c][i] / wsum[i] : planes[c][i];
}

}  // namespace

void blur_planes_gaussian(std::vector<Plane>& planes, int w, int h, double sigma, int nthreads)
{
    if (!(sigma > 0) || w <= 0 || h <= 0)
        return;
    const BlurPlan plan = blur_plan(sigma);
    Plane ones(size_t(w) * h, 1.0);
    gaussian_blur(ones, w, h, plan, nthreads);
    for (Plane& p : planes) {
        gaussian_blur(p, w, h, plan, nthreads);
        for (size_t i = 0; i < p.size(); ++i)
            p[i] /= ones[i];
    }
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
    } else if (m == BloomMethod::FFT) {
        const int K = kernel_rows(r).K;
        const int ph = smooth_size(h + K);
        Progress p(progress, int64_t(ph) * 2 * (1 + 2 * int64_t((planes.size() + 2) / 2)));  // row + column passes
        fft_bloom(planes, w, h, r, nthreads, p);
    } else {
        Progress p(progress, kFastTerms);
        fast_bloom(planes, w, h, r, nthreads, p);
    }
    if (progress)
        progress(1.0);
}

bool bloom(Image& dst, const Image& src, const BloomOptions& o, const ToneSetup* tone, BloomReport* report)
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
        if (!tone)
            throw Error("--threshold: needs a tone-mapping operator to define display white");
        yt = inverse_tone_curve(tone->curve, *o.threshold, tone->white) / tone->scale;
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
        for (int ch = 0; ch < 3; ++ch)
            p[ch] = float(double(s[ch]) + o.mix * (spread[ch][i] - bright[ch][i]));
    }
    rep.reason = std::string("bloom ") + bloom_method_name(o.method) + " r = " + fmt_num(o.radius) + " px, mix "
                 + fmt_num(o.mix) + ", " + std::to_string(rep.bright_pixels) + " pixels"
                 + (o.threshold ? " above " + fmt_num(*o.threshold) + " x display white" : "");
    if (report)
        *report = rep;
    return true;
}

}  // namespace otm
