// The fft and fast methods' convolution by pocketfft (third_party/pocketfft, BSD-3; the FFT of
// numpy and SciPy), in double (fft) or float (fast).
//
// Linear convolution of real planes with the kernel by 2D FFT, padded to pw x ph >= (w + K) x
// (h + K) so that the circular convolution equals the linear one on the frame:
//   1. rows: real-to-complex transforms of the h frame rows (zero-padded to pw) into the half
//      spectrum S, ph x (pw/2 + 1) complex; rows h .. ph - 1 of S are zero;
//   2. columns: for each column u of S, forward transform, times the kernel's spectrum,
//      inverse transform, a few columns at a time so that they stay in cache;
//   3. rows: complex-to-real inverse transforms of rows 0 .. h - 1 only, times 1 / W.
// The kernel is even in x and y, so its spectrum is real and even in v: (ph/2 + 1) x (pw/2 + 1)
// real values, with the inverse transforms' 1 / (pw ph) folded in.
// pocketfft transforms several rows or columns at once in its own SIMD lanes (GCC vector
// extensions where the compiler has them, plain code elsewhere); the calls here are its public
// r2c / c2c / c2r API with nthreads = 1, parallelised over bands of rows or columns with
// OIIO::parallel_for like the rest of the bloom.
#include "filters/bloom_detail.h"
#include "core/image.h"
#include "util/bits.h"
#include "util/parallel.h"

#include <OpenImageIO/parallel.h>

#define POCKETFFT_CACHE_SIZE 16       // plans by length, shared by the threads (pocketfft locks the cache)
#define POCKETFFT_NO_MULTITHREADING  // no thread pool of its own: the calls below parallelise with OIIO
#include <pocketfft_hdronly.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace otm::detail {
namespace pocket {
namespace {

using pocketfft::shape_t;
using pocketfft::stride_t;

constexpr int kRowBand = 16;  // rows per transform call (pocketfft runs them in its lanes)
constexpr int kColBand = 16;  // columns per forward-multiply-inverse step (~16 x ph complex: in L2)

struct Layout {
    int pw, ph, hw, kh;
    Layout(const KernelRows& k, int w, int h)
        : pw(fft_size_real(w + k.K)), ph(fft_size_complex(h + k.K)), hw(pw / 2 + 1), kh(ph / 2 + 1)
    {
    }
};

int64_t bands(int n, int band) { return (int64_t(n) + band - 1) / band; }

template <class T>
class Convolver {
public:
    using C = std::complex<T>;

    Convolver(const KernelRows& k, int w, int h, int nthreads, Progress& prog)
        : w_(w), h_(h), L_(k, w, h), nthreads_(nthreads), prog_(prog),
          ss_(L_.hw + ((size_t(L_.hw) * sizeof(C)) % 4096 == 0 ? 4 : 0)),
          spec_(size_t(L_.ph) * ss_), kspec_(size_t(L_.kh) * L_.hw)
    {
        const int K = k.K, pw = L_.pw, ph = L_.ph, hw = L_.hw;
        // The kernel centred at the origin with wrap-around, at offsets |dx| <= pw/2 and
        // |dy| <= ph/2 only: then it is even on the torus too (index pw - i holds dx = -i),
        // which the real spectrum relies on. The offsets left out (only when pw or ph < 2K + 1,
        // i.e. a frame narrower than K) exceed any offset between two pixels of the frame.
        std::vector<int> dys;
        for (int dy = -K; dy <= K; ++dy)
            if (2 * std::abs(dy) <= ph)
                dys.push_back(dy);
        const int nk = int(dys.size());
        std::vector<T> krows(size_t(nk) * pw, T(0));
        for (int i = 0; i < nk; ++i) {
            const int dy = dys[size_t(i)], s = k.span[dy + K];
            for (int dx = -s; dx <= s; ++dx)
                if (2 * std::abs(dx) <= pw)
                    krows[size_t(i) * pw + size_t((dx + pw) % pw)] = T(k.w[dy + K][dx + s]);
        }
        // Row spectra: real (the rows are even; the imaginary parts are rounding, dropped)
        std::vector<C> kspec_rows(size_t(nk) * hw);
        pocketfft::r2c<T>({ size_t(nk), size_t(pw) }, { ptrdiff_t(pw * sizeof(T)), ptrdiff_t(sizeof(T)) },
                          { ptrdiff_t(hw * sizeof(C)), ptrdiff_t(sizeof(C)) }, 1, true, krows.data(), kspec_rows.data(),
                          T(1), 1);
        // Columns: real and even in v too, so columns u and u + 1 go through one complex
        // transform as its real and imaginary parts and come out as the real and imaginary parts
        const T norm = T(1.0 / (double(pw) * double(ph)));
        const int pairs = (hw + 1) / 2;
        OIIO::parallel_for_range(int64_t(0), bands(pairs, kColBand), [&](int64_t b0, int64_t b1) {
            std::vector<C> col(size_t(ph) * kColBand);
            for (int64_t b = b0; b < b1; ++b) {
                const int p0 = int(b) * kColBand, np = std::min(kColBand, pairs - p0);
                std::fill(col.begin(), col.end(), C());
                for (int i = 0; i < nk; ++i) {
                    const int v = (dys[size_t(i)] + ph) % ph;
                    for (int j = 0; j < np; ++j) {
                        const int u = 2 * (p0 + j);
                        const T re = kspec_rows[size_t(i) * hw + u].real();
                        const T im = u + 1 < hw ? kspec_rows[size_t(i) * hw + u + 1].real() : T(0);
                        col[size_t(v) * np + j] = C(re, im);
                    }
                }
                pocketfft::c2c<T>({ size_t(ph), size_t(np) }, { ptrdiff_t(np * sizeof(C)), ptrdiff_t(sizeof(C)) },
                                  { ptrdiff_t(np * sizeof(C)), ptrdiff_t(sizeof(C)) }, { 0 }, true, col.data(), col.data(),
                                  T(1), 1);
                for (int v = 0; v < L_.kh; ++v)
                    for (int j = 0; j < np; ++j) {
                        const int u = 2 * (p0 + j);
                        const C z = col[size_t(v) * np + j];
                        kspec_[size_t(v) * hw + u] = z.real() * norm;
                        if (u + 1 < hw)
                            kspec_[size_t(v) * hw + u + 1] = z.imag() * norm;
                    }
            }
            prog_.add(b1 - b0);
        }, par(nthreads_));
    }

    // p (w x h) := (p convolved with the kernel) * inv_wsum
    void convolve(Plane& p, const FrameWeights& inv_wsum)
    {
        const int pw = L_.pw, ph = L_.ph, hw = L_.hw;
        // In float, the plane is divided by its largest magnitude first (a power of two, so
        // exactly), so that no sum in the transforms overflows (an HDR frame may hold values up
        // to the float maximum); in double the scale is 1 and nothing changes
        double scale = 1.0, unscale = 1.0;
        if (sizeof(T) < sizeof(double)) {
            // The largest |value| as the largest bit pattern without the sign (same order for
            // non-negative doubles; an integer max that vectorises), per band, merged in order
            const int64_t nb = std::min<int64_t>(h_, 64);
            std::vector<uint64_t> band_max(static_cast<size_t>(nb), 0);
            OIIO::parallel_for(int64_t(0), nb, [&](int64_t b) {
                const size_t i0 = p.size() * size_t(b) / size_t(nb), i1 = p.size() * size_t(b + 1) / size_t(nb);
                uint64_t m = 0;
                for (size_t i = i0; i < i1; ++i)
                    m = std::max<uint64_t>(m, double_bits(p[i]) & 0x7fffffffffffffffull);
                band_max[size_t(b)] = m;
            }, par(nthreads_));
            const double peak = double_from_bits(*std::max_element(band_max.begin(), band_max.end()));
            if (peak > 0 && std::isfinite(peak)) {
                int e;
                std::frexp(peak, &e);  // peak < 2^e
                scale = std::ldexp(1.0, -e);
                unscale = std::ldexp(1.0, e);
            }
        }
        const stride_t real_stride{ ptrdiff_t(pw * sizeof(T)), ptrdiff_t(sizeof(T)) };
        const stride_t spec_stride{ ptrdiff_t(ss_ * sizeof(C)), ptrdiff_t(sizeof(C)) };
        // 1. Rows 0 .. h - 1 forward; the padding rows of the spectrum are zero
        OIIO::parallel_for_range(int64_t(0), bands(h_, kRowBand), [&](int64_t b0, int64_t b1) {
            std::vector<T> buf(size_t(kRowBand) * pw, T(0));  // the padding columns stay zero
            for (int64_t b = b0; b < b1; ++b) {
                const int y0 = int(b) * kRowBand, n = std::min(kRowBand, h_ - y0);
                for (int j = 0; j < n; ++j) {
                    const double* src = p.data() + size_t(y0 + j) * w_;
                    T* dst = buf.data() + size_t(j) * pw;
                    for (int x = 0; x < w_; ++x)
                        dst[x] = T(src[x] * scale);
                }
                pocketfft::r2c<T>({ size_t(n), size_t(pw) }, real_stride, spec_stride, 1, true, buf.data(),
                                  row(y0), T(1), 1);
            }
            prog_.add(b1 - b0);
        }, par(nthreads_));
        OIIO::parallel_for(int64_t(h_), int64_t(ph), [&](int64_t y) {
            std::fill(row(int(y)), row(int(y)) + hw, C());
        }, par(nthreads_));
        // 2. Columns: forward, times the kernel's spectrum (even in v), inverse
        OIIO::parallel_for_range(int64_t(0), bands(hw, kColBand), [&](int64_t b0, int64_t b1) {
            for (int64_t b = b0; b < b1; ++b) {
                const int u0 = int(b) * kColBand, n = std::min(kColBand, hw - u0);
                C* s = row(0) + u0;
                pocketfft::c2c<T>({ size_t(ph), size_t(n) }, spec_stride, spec_stride, { 0 }, true, s, s, T(1), 1);
                for (int v = 0; v < ph; ++v) {
                    const T* ks = &kspec_[size_t(2 * v <= ph ? v : ph - v) * hw + u0];
                    C* z = row(v) + u0;
                    for (int j = 0; j < n; ++j)
                        z[j] *= ks[j];
                }
                pocketfft::c2c<T>({ size_t(ph), size_t(n) }, spec_stride, spec_stride, { 0 }, false, s, s, T(1), 1);
            }
            prog_.add(b1 - b0);
        }, par(nthreads_));
        // 3. Rows 0 .. h - 1 back, normalised
        OIIO::parallel_for_range(int64_t(0), bands(h_, kRowBand), [&](int64_t b0, int64_t b1) {
            std::vector<T> buf(size_t(kRowBand) * pw);
            for (int64_t b = b0; b < b1; ++b) {
                const int y0 = int(b) * kRowBand, n = std::min(kRowBand, h_ - y0);
                pocketfft::c2r<T>({ size_t(n), size_t(pw) }, spec_stride, real_stride, 1, false, row(y0), buf.data(),
                                  T(1), 1);
                for (int j = 0; j < n; ++j) {
                    double* dst = p.data() + size_t(y0 + j) * w_;
                    const double* iw = inv_wsum.row(y0 + j);
                    const T* src = buf.data() + size_t(j) * pw;
                    for (int x = 0; x < w_; ++x)
                        dst[x] = double(src[x]) * iw[x] * unscale;
                }
            }
            prog_.add(b1 - b0);
        }, par(nthreads_));
    }

    static int64_t progress_units(const KernelRows& k, int w, int h, int nplanes)
    {
        const Layout s(k, w, h);
        return bands((s.hw + 1) / 2, kColBand) + nplanes * (2 * bands(h, kRowBand) + bands(s.hw, kColBand));
    }

private:
    C* row(int v) { return spec_.data() + size_t(v) * ss_; }

    int w_, h_;
    Layout L_;
    int nthreads_;
    Progress& prog_;
    size_t ss_;  // row stride of the spectrum: hw, or a little more where hw values would be a multiple of 4 KiB
    std::vector<C, DefaultInitAllocator<C>> spec_;  // ph rows of the half spectrum
    std::vector<T> kspec_;                          // kh x hw: the kernel's real spectrum times 1 / (pw ph)
};

}  // namespace

int fft_size_real(int n) { return int(pocketfft::detail::util::good_size_real(size_t(std::max(n, 1)))); }
int fft_size_complex(int n) { return int(pocketfft::detail::util::good_size_cmplx(size_t(std::max(n, 1)))); }

void convolve(FftPrecision prec, std::vector<Plane>& planes, int w, int h, const KernelRows& k,
              const FrameWeights& inv_wsum, int nthreads, Progress& prog)
{
    if (prec == FftPrecision::Double) {
        Convolver<double> conv(k, w, h, nthreads, prog);
        for (Plane& p : planes)
            conv.convolve(p, inv_wsum);
    } else {
        Convolver<float> conv(k, w, h, nthreads, prog);
        for (Plane& p : planes)
            conv.convolve(p, inv_wsum);
    }
}

void convolve_stream(FftPrecision prec, int w, int h, const KernelRows& k, const FrameWeights& inv_wsum, int nthreads,
                     Progress& prog, const std::function<bool(Plane&)>& next, const std::function<void(Plane&)>& done)
{
    Plane p;
    auto run = [&](auto& conv) {
        while (next(p)) {
            conv.convolve(p, inv_wsum);
            done(p);
        }
    };
    if (prec == FftPrecision::Double) {
        Convolver<double> conv(k, w, h, nthreads, prog);
        run(conv);
    } else {
        Convolver<float> conv(k, w, h, nthreads, prog);
        run(conv);
    }
}

int64_t progress_units(FftPrecision prec, const KernelRows& k, int w, int h, int nplanes)
{
    return prec == FftPrecision::Double ? Convolver<double>::progress_units(k, w, h, nplanes)
                                        : Convolver<float>::progress_units(k, w, h, nplanes);
}

}  // namespace pocket
}  // namespace otm::detail
