// The fft and fast methods' convolution, for one instruction set and precision. Included only
// by bloom_fft_<isa>_<f64|f32>.cpp, which define
//   OTM_FFT_NS          the namespace (fft_sse2_f64, ..., fft_avx512_f32),
//   OTM_FFT_T           the transforms' scalar: double (the fft method) or float (fast),
//   OTM_FFT_BYTES       bytes per lane vector (16, 32, 64),
//   OTM_FFT_ISA_TARGET  the GCC target string for the code below; none for the SSE2 baseline.
// OTM_FFT_BUILT says whether the code is built for that target (GCC on x86 only).
//
// Linear convolution of real planes with the kernel by 2D FFT (kissfft, in T), padded to
// pw x ph >= (w + K) x (h + K) so that the circular convolution equals the linear one on the
// frame. kissfft's scalar type is a vector V of L values of T, so one call transforms L rows or
// L columns at once, each in its own lane, with kissfft's own butterflies. Real input halves the
// work twice over:
//   - rows: two real rows a, b go through one complex FFT of z = a + i b, and
//     A[u] = (Z[u] + conj Z[-u]) / 2, B[u] = (Z[u] - conj Z[-u]) / 2i;
//   - columns: the row spectra are Hermitian, so only columns u in [0, pw/2] are transformed;
//     the inverse row pass rebuilds u > pw/2 as conj(X[pw - u]) and again pairs two rows.
// The kernel is even in x and y, so its spectrum is real: one real factor per frequency.
//
// Why a target region and not a per-file -mavx512f: only code defined inside the region gets
// the wider instructions. Inline library functions instantiated here for ordinary types
// (std::vector<double>, ...) keep the baseline code they have in every other file, so the
// linker cannot pick an AVX-512 copy of them for the rest of the program. Everything defined
// in the region is internal (an unnamed namespace, or kissfft<V> and std::complex<V> for the
// internal V), and V holds a plain array, so it is passed the same way whatever the target.
// <complex> is first included inside the region, so that std::complex<V>'s operators share
// the target and inline into kissfft's butterflies; these files use no other std::complex.
#include "bloom_detail.h"
#include "core/image.h"
#include "util/bits.h"
#include "util/parallel.h"

#include <OpenImageIO/parallel.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <sstream>  // what <complex> includes, so that only <complex> itself is in the region
#include <type_traits>
#include <utility>
#include <vector>

#if defined(OTM_FFT_ISA_TARGET)
#if defined(__GNUC__) && !defined(__clang__) && (defined(__x86_64__) || defined(__i386__))
#define OTM_FFT_TARGET OTM_FFT_ISA_TARGET
#define OTM_FFT_BUILT true
#else
#define OTM_FFT_BUILT false  // the lanes still work, without the wider instructions
#endif
#else
#define OTM_FFT_BUILT true
#endif

#if defined(OTM_FFT_TARGET)
#if defined(_GLIBCXX_COMPLEX)
#error "<complex> must first be included below, inside the target region"
#endif
#pragma GCC push_options
#define OTM_FFT_PRAGMA(x) _Pragma(#x)
#define OTM_FFT_TARGET_PRAGMA(t) OTM_FFT_PRAGMA(GCC target(t))
OTM_FFT_TARGET_PRAGMA(OTM_FFT_TARGET)
#endif

#include <complex>

namespace otm::detail {
namespace OTM_FFT_NS {
namespace {

using T = OTM_FFT_T;
constexpr int L = OTM_FFT_BYTES / int(sizeof(T));

// L values of T, one transform per lane. kissfft asks of its scalar type: arithmetic,
// construction from a number ((scalar_t)-1, scalar_t(0.5)), std::acos of one (through the
// conversion to T) and exp, cos, sin for the twiddles, which are the same in every lane.
// The values are a plain array, so V is passed and constructed like any struct of numbers,
// also by the library code outside the region (std::vector<std::complex<V>>). A vector
// member instead makes GCC 12 fail there (internal compiler error in convert_move).
struct V {
    typedef T Raw __attribute__((vector_size(OTM_FFT_BYTES), may_alias));
    alignas(OTM_FFT_BYTES) T x[L];

    V() = default;  // trivial: buffers of V stay uninitialised until written
    V(double d)
    {
        for (int l = 0; l < L; ++l)
            x[l] = T(d);
    }
    operator T() const { return x[0]; }  // for kissfft's std::acos((scalar_t)-1) only
    // The lanes as one vector (declared may_alias: it views the array of T)
    Raw& raw() { return *reinterpret_cast<Raw*>(x); }
    const Raw& raw() const { return *reinterpret_cast<const Raw*>(x); }
};

// a op b lane by lane, as one vector operation: a load, the operation and a store, small
// enough that GCC inlines std::complex<V>'s operators into kissfft's butterflies
#define OTM_FFT_LANE_OP(op)                                                      \
    inline V operator op(const V& a, const V& b)                                 \
    {                                                                            \
        V r;                                                                     \
        r.raw() = a.raw() op b.raw();                                            \
        return r;                                                                \
    }                                                                            \
    inline V& operator op##=(V& a, const V& b)                                   \
    {                                                                            \
        a.raw() = a.raw() op b.raw();                                            \
        return a;                                                                \
    }
OTM_FFT_LANE_OP(+)
OTM_FFT_LANE_OP(-)
OTM_FFT_LANE_OP(*)
OTM_FFT_LANE_OP(/)
#undef OTM_FFT_LANE_OP
inline V operator-(const V& a) { return V(0.0) - a; }
// Mixed with a number (kissfft: i * phinc): exact matches, so the conversion to double is never chosen
template <class S, class = std::enable_if_t<std::is_arithmetic_v<S>>>
inline V operator*(S a, const V& b) { return V(double(a)) * b; }
template <class S, class = std::enable_if_t<std::is_arithmetic_v<S>>>
inline V operator*(const V& a, S b) { return a * V(double(b)); }
inline bool operator>=(const V& a, int b) { return a.x[0] >= b; }  // std::polar's assertion
inline V exp(const V& a) { return V(std::exp(a.x[0])); }
inline V cos(const V& a) { return V(std::cos(a.x[0])); }
inline V sin(const V& a) { return V(std::sin(a.x[0])); }

}  // namespace
}  // namespace OTM_FFT_NS
}  // namespace otm::detail

#include <kissfft/kissfft.hh>  // its templates take the region's target too

namespace otm::detail {
namespace OTM_FFT_NS {
namespace {

using C = std::complex<V>;  // lanes: re in values [0, L), im in [L, 2L)
using Fft = kissfft<V>;
static_assert(sizeof(C) == 2 * sizeof(V), "std::complex<V> must be {re, im}");

inline T* lanes(C* z) { return reinterpret_cast<T*>(z); }
inline const T* lanes(const C* z) { return reinterpret_cast<const T*>(z); }

constexpr int kRows = 2 * L;  // rows per row-pass step: L pairs, one per lane

// An L x L block of T in L vectors, for the transposes between rows and lanes
typedef T Raw __attribute__((vector_size(OTM_FFT_BYTES)));
typedef std::conditional_t<sizeof(T) == 8, long long, int> IndexT;
typedef IndexT RawIndex __attribute__((vector_size(OTM_FFT_BYTES)));

inline Raw load(const T* p)
{
    Raw r;
    __builtin_memcpy(&r, p, sizeof r);
    return r;
}
inline void store(T* p, Raw r) { __builtin_memcpy(p, &r, sizeof r); }
// L planar values (double) times s, as T; and back: d := double(m) * iw * s
inline Raw load_scaled(const double* p, double s)
{
    Raw r;
    for (int i = 0; i < L; ++i)
        r[i] = T(p[i] * s);
    return r;
}
inline void store_scaled(double* d, Raw m, const double* iw, double s)
{
    for (int i = 0; i < L; ++i)
        d[i] = double(m[i]) * iw[i] * s;
}

// m := its transpose. At each step H = L/2, ..., 1, rows i and i + H (bit H of i clear) swap
// the H x H blocks off their diagonal: after all steps every element has moved from (i, l)
// to (l, i).
inline void transpose(Raw (&m)[L])
{
    for (int H = L / 2; H >= 1; H /= 2) {
        RawIndex lo, hi;
        for (int l = 0; l < L; ++l) {
            lo[l] = (l & H) ? L + l - H : l;  // row i keeps its lanes without bit H, takes row j's
            hi[l] = (l & H) ? L + l : l + H;  // row j keeps its lanes with bit H, takes row i's
        }
        for (int i = 0; i < L; ++i)
            if (!(i & H)) {
                const Raw a = m[i], b = m[i + H];
#if defined(__clang__)  // no __builtin_shuffle (the clang build: the fuzzer)
                for (int l = 0; l < L; ++l) {
                    m[i][l] = lo[l] < L ? a[lo[l]] : b[lo[l] - L];
                    m[i + H][l] = hi[l] < L ? a[hi[l]] : b[hi[l] - L];
                }
#else
                m[i] = __builtin_shuffle(a, b, lo);
                m[i + H] = __builtin_shuffle(a, b, hi);
#endif
            }
    }
}

// The padded transform sizes, from the kernel and the frame alone
struct Layout {
    int pw, ph;  // transform lengths along x and y
    int hw, nb;  // columns u in [0, pw/2], and blocks of L of them
    Layout(const KernelRows& k, int w, int h)
        : pw(smooth_size(w + k.K, true)), ph(smooth_size(h + k.K)), hw(pw / 2 + 1), nb((hw + L - 1) / L)
    {
    }
};

class Convolver {
public:
    Convolver(const KernelRows& k, int w, int h, int nthreads, Progress& prog)
        : Convolver(k, w, h, Layout(k, w, h), nthreads, prog)
    {
    }

    Convolver(const KernelRows& k, int w, int h, const Layout& s, int nthreads, Progress& prog)
        : w_(w), h_(h), pw_(s.pw), ph_(s.ph), hw_(s.hw), nb_(s.nb), kh_(ph_ / 2 + 1),
          ps_((ph_ + kRows - 1) / kRows * kRows), bs_(2 * ps_ + 2), nthreads_(nthreads), prog_(prog),
          spec_(size_t(nb_) * bs_), kspec_(size_t(nb_) * kh_)
    {
        // The kernel centred at the origin with wrap-around, at offsets |dx| <= pw/2 and
        // |dy| <= ph/2 only: then it is even on the torus too (index pw - i holds dx = -i), which
        // the real spectrum below relies on. The offsets left out (only when pw or ph < 2K + 1,
        // i.e. a frame narrower than K) exceed any offset between two pixels of the frame.
        const int K = k.K;
        std::vector<double> krows(size_t(2 * K + 1) * pw_, 0.0);
        for (int dy = -K; dy <= K; ++dy) {
            double* row = &krows[size_t(dy + K) * pw_];
            const int s = k.span[dy + K];
            for (int dx = -s; dx <= s; ++dx)
                if (2 * std::abs(dx) <= pw_)
                    row[(dx + pw_) % pw_] = k.w[dy + K][dx + s];
        }
        auto kernel_row = [&](int y) -> const double* {
            const int dy = 2 * y <= ph_ ? y : y - ph_;
            return dy < -K || dy > K ? nullptr : &krows[size_t(dy + K) * pw_];
        };
        forward_rows(ph_, pw_, kernel_row, 1.0);
        // Columns. The kernel is even in x, so its row spectra are real (their imaginary parts
        // are rounding, dropped), and even in y, so each column's transform is real too: columns
        // u and u + 1 (u even) go through one complex transform as its real and imaginary parts
        // and come out as the real and imaginary parts. Lane j of the transform for blocks
        // 2c, 2c + 1 holds columns 2Lc + 2j and 2Lc + 2j + 1: every column has the same partner
        // whatever L, so every instruction set still gives the same bits.
        const T norm = T(1.0 / (double(pw_) * double(ph_)));  // the inverse transforms' 1/N
        OIIO::parallel_for_range(int64_t(0), int64_t((nb_ + 1) / 2), [&](int64_t c0, int64_t c1) {
            const Fft fwd_col(size_t(ph_), false);  // one plan per task: no shared scratch
            std::vector<C> in(static_cast<size_t>(ph_)), out(static_cast<size_t>(ph_));
            T* il = lanes(in.data());
            const T* ol = lanes(out.data());
            for (int64_t c = c0; c < c1; ++c) {
                const int nblocks = std::min<int>(2, nb_ - int(2 * c));
                // Column 2Lc + i is lane i % L of block 2c + i / L (zero past the last block)
                auto column = [&](int i, int v) {
                    return i / L < nblocks ? lanes(block(2 * c + i / L) + v)[i % L] : T(0);
                };
                for (int v = 0; v < ph_; ++v)
                    for (int j = 0; j < L; ++j) {
                        il[size_t(v) * 2 * L + j] = column(2 * j, v);
                        il[size_t(v) * 2 * L + L + j] = column(2 * j + 1, v);
                    }
                fwd_col.transform(in.data(), out.data());
                for (int i = 0; i < nblocks * L; ++i) {
                    T* ks = reinterpret_cast<T*>(&kspec_[size_t(2 * c + i / L) * kh_]) + i % L;
                    const int part = (i % 2) * L + i / 2;  // re or im of lane i / 2
                    for (int v = 0; v < kh_; ++v)
                        ks[size_t(v) * L] = ol[size_t(v) * 2 * L + part] * norm;
                }
                prog_.add(nblocks);
            }
        }, par(nthreads_));
    }

    // p (w x h) := (p convolved with the kernel) * inv_wsum
    void convolve(Plane& p, const FrameWeights& inv_wsum)
    {
        // In float, the plane is divided by its largest magnitude first, so that no sum in the
        // transforms overflows (an HDR frame may hold values up to the float maximum); in double
        // the scale is 1 and nothing changes
        double scale = 1.0, unscale = 1.0;
        if (sizeof(T) < sizeof(double)) {
            // The largest |value| as the largest bit pattern without the sign (same order for
            // non-negative doubles; an integer max that vectorises), per band, merged in order
            const int64_t bands = std::min<int64_t>(h_, 64);
            std::vector<uint64_t> band_max(static_cast<size_t>(bands), 0);
            OIIO::parallel_for(int64_t(0), bands, [&](int64_t b) {
                const size_t i0 = p.size() * size_t(b) / size_t(bands), i1 = p.size() * size_t(b + 1) / size_t(bands);
                uint64_t m = 0;
                for (size_t i = i0; i < i1; ++i)
                    m = std::max<uint64_t>(m, double_bits(p[i]) & 0x7fffffffffffffffull);
                band_max[size_t(b)] = m;
            }, par(nthreads_));
            const double peak = double_from_bits(*std::max_element(band_max.begin(), band_max.end()));
            if (peak > 0 && std::isfinite(peak)) {  // a power of two: the scaling itself is exact
                int e;
                std::frexp(peak, &e);  // peak < 2^e
                scale = std::ldexp(1.0, -e);
                unscale = std::ldexp(1.0, e);
            }
        }
        forward_rows(h_, w_, [&](int y) { return p.data() + size_t(y) * w_; }, scale);
        // Columns: transform, multiply by the kernel's spectrum, transform back
        OIIO::parallel_for_range(int64_t(0), int64_t(nb_), [&](int64_t b0, int64_t b1) {
            const Fft fwd_col(size_t(ph_), false), inv_col(size_t(ph_), true);
            std::vector<C> tmp(static_cast<size_t>(ph_));
            for (int64_t b = b0; b < b1; ++b) {
                const V* ks = &kspec_[size_t(b) * kh_];
                fwd_col.transform(block(b), tmp.data());
                for (int v = 0; v < kh_; ++v)
                    tmp[size_t(v)] *= ks[v];
                for (int v = kh_; v < ph_; ++v)  // the spectrum is even in v too
                    tmp[size_t(v)] *= ks[ph_ - v];
                inv_col.transform(tmp.data(), block(b));
            }
            prog_.add(2 * (b1 - b0));
        }, par(nthreads_));
        inverse_rows(p, inv_wsum, unscale);
    }

    // Progress units (one per column block or row step) for the kernel and for each plane
    static int64_t progress_units(const KernelRows& k, int w, int h, int nplanes)
    {
        const Layout s(k, w, h);
        const int64_t kernel = (s.ph + kRows - 1) / kRows + s.nb;
        return kernel + nplanes * (2 * ((h + kRows - 1) / kRows) + 2 * int64_t(s.nb));
    }

private:
    // Spectrum layout: column block b holds columns u = b L + l (lane l) for rows v in [0, ps)
    // Blocks are bs = 2 ps + 2 V apart: one extra complex value, so that the row passes, which
    // touch the same rows of every block in turn, do not find them all at one offset modulo
    // 4 KiB (the same cache sets) when ps is a multiple of 32
    C* block(int64_t b) { return reinterpret_cast<C*>(&spec_[size_t(b) * bs_]); }

    // spectrum rows [0, ph) := the half spectra (u in [0, pw/2]) along x of rows [0, rows) times
    // `scale` (zero beyond); row(y) gives the n <= pw values of row y (zero beyond n), or null
    // for a row of zeros
    template <class RowFn>
    void forward_rows(int rows, int n, RowFn row, double scale)
    {
        const int64_t steps = (int64_t(rows) + kRows - 1) / kRows;
        const int written = int(std::min<int64_t>(steps * kRows, ps_));
        if (written < ps_)
            OIIO::parallel_for(int64_t(0), int64_t(nb_), [&](int64_t b) {
                std::fill(block(b) + written, block(b) + ps_, C());
            }, par(nthreads_));
        OIIO::parallel_for_range(int64_t(0), steps, [&](int64_t s0, int64_t s1) {
            const Fft fwd_row(size_t(pw_), false);
            std::vector<C> z(static_cast<size_t>(pw_)), Z(static_cast<size_t>(pw_));
            T* zl = lanes(z.data());
            const std::vector<double> zeros(static_cast<size_t>(n), 0.0);
            for (int64_t st = s0; st < s1; ++st) {
                const int y0 = int(st) * kRows;
                // Pack row pair q into lane q: re = row y0 + 2q, im = row y0 + 2q + 1
                // (z as values: per x, re of lanes 0..L-1, then im: row y0 + j goes to (j % 2) L + j / 2)
                const double* src[kRows];
                bool any = false;
                for (int j = 0; j < kRows; ++j) {
                    const double* r = y0 + j < rows ? row(y0 + j) : nullptr;
                    any = any || r;
                    src[(j % 2) * L + j / 2] = r ? r : zeros.data();
                }
                if (!any) {
                    for (int b = 0; b < nb_; ++b)
                        std::fill(block(b) + y0, block(b) + y0 + kRows, C());
                    continue;
                }
                int x = 0;
                for (; x + L <= n; x += L)  // L values of each row: two L x L blocks per step
                    for (int half = 0; half < 2; ++half) {
                        Raw m[L];
                        for (int q = 0; q < L; ++q)
                            m[q] = load_scaled(src[half * L + q] + x, scale);
                        transpose(m);
                        for (int i = 0; i < L; ++i)
                            store(zl + size_t(x + i) * kRows + half * L, m[i]);
                    }
                for (; x < n; ++x)
                    for (int j = 0; j < kRows; ++j)
                        zl[size_t(x) * kRows + j] = T(src[j][x] * scale);
                std::fill(zl + size_t(n) * kRows, zl + size_t(pw_) * kRows, T(0));
                fwd_row.transform(z.data(), Z.data());
                // Split into the pair's spectra and transpose lanes (pairs) into blocks (columns)
                for (int b = 0; b < nb_; ++b) {
                    T* out = lanes(block(b) + y0);  // rows y0 .. y0 + 2L - 1 of columns b L ..
                    if (b + 2 < nb_)  // the kRows rows of a block two ahead
                        prefetch_lines<true>(block(b + 2) + y0, size_t(kRows) * sizeof(C));
                    Raw ar[L], ai[L], br[L], bi[L];
                    for (int l = 0; l < L; ++l) {
                        const int u = std::min(b * L + l, hw_ - 1);  // lanes past pw/2: a repeat, unused
                        const T* zu = lanes(&Z[size_t(u)]);
                        const T* zm = lanes(&Z[size_t((pw_ - u) % pw_)]);
                        const Raw zr = load(zu), zi = load(zu + L), mr = load(zm), mi = load(zm + L);
                        // A = (Z[u] + conj Z[-u]) / 2, B = (Z[u] - conj Z[-u]) / 2i
                        ar[l] = T(0.5) * (zr + mr);
                        ai[l] = T(0.5) * (zi - mi);
                        br[l] = T(0.5) * (zi + mi);
                        bi[l] = T(0.5) * (mr - zr);
                    }
                    transpose(ar);
                    transpose(ai);
                    transpose(br);
                    transpose(bi);
                    for (int q = 0; q < L; ++q) {
                        T* ra = out + size_t(2 * q) * 2 * L;  // row y0 + 2q
                        T* rb = ra + 2 * L;                   // row y0 + 2q + 1
                        store(ra, ar[q]);
                        store(ra + L, ai[q]);
                        store(rb, br[q]);
                        store(rb + L, bi[q]);
                    }
                }
            }
            prog_.add(s1 - s0);
        }, par(nthreads_));
    }

    // p := rows [0, h) of the inverse transform along x of the spectrum (two rows per lane),
    // * inv_wsum * unscale
    void inverse_rows(Plane& p, const FrameWeights& inv_wsum, double unscale)
    {
        const int64_t steps = (int64_t(h_) + kRows - 1) / kRows;
        OIIO::parallel_for_range(int64_t(0), steps, [&](int64_t s0, int64_t s1) {
            const Fft inv_row(size_t(pw_), true);
            std::vector<C> Z(static_cast<size_t>(pw_)), z(static_cast<size_t>(pw_));
            T* Zl = lanes(Z.data());
            const T* zl = lanes(z.data());
            for (int64_t st = s0; st < s1; ++st) {
                const int y0 = int(st) * kRows;
                // Z = X + i Y over the full row, X and Y Hermitian; lane q for rows y0 + 2q, y0 + 2q + 1
                for (int b = 0; b < nb_; ++b) {
                    const T* in = lanes(block(b) + y0);
                    if (b + 2 < nb_)  // blocks lie far apart: too many streams for the hardware prefetcher
                        prefetch_lines(block(b + 2) + y0, size_t(kRows) * sizeof(C));
                    Raw xr[L], xi[L], yr[L], yi[L];  // row q: lanes l (columns); transposed: row l, lanes q
                    for (int q = 0; q < L; ++q) {
                        const T* ra = in + size_t(2 * q) * 2 * L;
                        xr[q] = load(ra);
                        xi[q] = load(ra + L);
                        yr[q] = load(ra + 2 * L);
                        yi[q] = load(ra + 3 * L);
                    }
                    transpose(xr);
                    transpose(xi);
                    transpose(yr);
                    transpose(yi);
                    for (int l = 0; l < L && b * L + l < hw_; ++l) {
                        const int u = b * L + l;
                        T* zu = Zl + size_t(u) * 2 * L;
                        store(zu, xr[l] - yi[l]);
                        store(zu + L, xi[l] + yr[l]);
                        if (u > 0 && u < pw_ - u) {  // conj X + i conj Y
                            T* zm = Zl + size_t(pw_ - u) * 2 * L;
                            store(zm, xr[l] + yi[l]);
                            store(zm + L, yr[l] - xi[l]);
                        }
                    }
                }
                inv_row.transform(Z.data(), z.data());
                // Row y0 + j is lane (j % 2) L + j / 2 of z, as packed
                double* dst[kRows];
                const double* iw[kRows];
                const int nrows = std::min(kRows, h_ - y0);
                for (int j = 0; j < nrows; ++j) {
                    dst[(j % 2) * L + j / 2] = p.data() + size_t(y0 + j) * w_;
                    iw[(j % 2) * L + j / 2] = inv_wsum.row(y0 + j);
                }
                // L values of every row at a time while all kRows rows are in the frame, then the
                // rest (the frame's right edge, or its last, partial step) value by value
                int x0 = 0;
                if (nrows == kRows)
                    for (; x0 + L <= w_; x0 += L)
                        for (int half = 0; half < 2; ++half) {
                            Raw m[L];
                            for (int i = 0; i < L; ++i)
                                m[i] = load(zl + size_t(x0 + i) * kRows + half * L);
                            transpose(m);
                            for (int q = 0; q < L; ++q)
                                store_scaled(dst[half * L + q] + x0, m[q], iw[half * L + q] + x0, unscale);
                        }
                for (int j = 0; j < nrows; ++j) {
                    const int o = (j % 2) * L + j / 2;
                    for (int x = x0; x < w_; ++x)
                        dst[o][x] = double(zl[size_t(x) * kRows + o]) * iw[o][x] * unscale;
                }
            }
            prog_.add(s1 - s0);
        }, par(nthreads_));
    }

    int w_, h_, pw_, ph_, hw_, nb_;
    int kh_;  // rows v in [0, ph/2] of the kernel's spectrum, which is even in v
    int ps_, bs_, nthreads_;
    Progress& prog_;
    // On huge pages (DefaultInitAllocator); V is trivial, so nothing is zeroed before use
    std::vector<V, DefaultInitAllocator<V>> spec_;   // nb blocks of ps rows of C (two V each), bs V apart
    std::vector<V, DefaultInitAllocator<V>> kspec_;  // the kernel's real spectrum times 1/N: kh rows a block
};

}  // namespace

void convolve(std::vector<Plane>& planes, int w, int h, const KernelRows& k, const FrameWeights& inv_wsum, int nthreads,
              Progress& prog)
{
    Convolver conv(k, w, h, nthreads, prog);
    for (Plane& p : planes)
        conv.convolve(p, inv_wsum);
}

int64_t progress_units(const KernelRows& k, int w, int h, int nplanes)
{
    return Convolver::progress_units(k, w, h, nplanes);
}

bool built() { return OTM_FFT_BUILT; }

}  // namespace OTM_FFT_NS
}  // namespace otm::detail

#if defined(OTM_FFT_TARGET)
#pragma GCC pop_options
#endif
