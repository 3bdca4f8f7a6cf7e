// Internal to the bloom: the kernel's row spans, progress reporting, and the fft and fast
// methods' convolution, compiled once per instruction set and precision
// (bloom_fft_<isa>_<f64|f32>.cpp) and picked at run time.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace otm::detail {

using Plane = std::vector<double>;

// Kernel rows: for |dy| <= K, the half-width s(dy) and weights f(sqrt(dx^2 + dy^2)) for dx in [-s, s]
struct KernelRows {
    int K = 0;                                // max |dx| = max |dy|
    std::vector<int> span;                    // per dy + K
    std::vector<std::vector<double>> w;       // per dy + K, index dx + span
    std::vector<std::vector<double>> prefix;  // prefix sums of w
};
KernelRows kernel_rows(double r);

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

// Reciprocal normalisation weights 1 / W(x, y), W = sum of f over the kernel offsets inside the
// frame (bloom.cpp). Rows within K of the top or bottom each have their own; the rows between
// share one, so this holds (2K + 1) x w values, not w x h.
struct FrameWeights {
    int w = 0, top = 0, bottom = 0;  // rows [top, bottom) are interior
    std::vector<double> rows;        // rows 0 .. top - 1, the interior row, rows bottom .. h - 1
    size_t offset(int y) const  // of row y in `rows`
    {
        const int i = y < top ? y : y < bottom ? top : top + 1 + (y - bottom);
        return size_t(i) * size_t(w);
    }
    const double* row(int y) const { return rows.data() + offset(y); }
};
FrameWeights frame_weights(const KernelRows& k, int w, int h, int nthreads);

// The FFT length >= n that kissfft runs fastest (bloom.cpp); `even` for the row length
int smooth_size(int n, bool even = false);

// Instruction sets the fft and fast methods are built for. Each runs kissfft on lanes of
// 16, 32 or 64 bytes (2, 4, 8 doubles; 4, 8, 16 floats): kissfft's scalar type is a lane
// vector, so each call runs that many transforms at once, with the same IEEE operations in the
// same order in every lane, so every set gives bit-identical results.
enum class FftIsa { SSE2, AVX2, AVX512 };
// The transforms' precision: Double for the fft method, Single for the fast one
enum class FftPrecision { Double, Single };
const char* fft_isa_name(FftIsa isa);
int fft_isa_lanes(FftIsa isa, FftPrecision prec = FftPrecision::Double);
bool fft_isa_supported(FftIsa isa);  // this build has it and this CPU and OS run it
std::optional<FftIsa> fft_isa_named(const std::string& name);  // the supported set of that name
// The widest supported set, or the one named by the environment variable OTM_FFT_ISA
// (sse2, avx2, avx512); throws otm::Error if that names a set that does not run here
FftIsa fft_isa_default();

// The normalised bloom by FFT on one instruction set and precision: bloom_planes(...,
// BloomMethod::FFT or Fast) with `isa`
void fft_bloom(FftIsa isa, FftPrecision prec, std::vector<Plane>& planes, int w, int h, double r, int nthreads = 0,
               const std::function<void(double)>& progress = {});

// The same by pocketfft (bloom_pocketfft.cpp), in the given precision
void fft_bloom_pocketfft(FftPrecision prec, std::vector<Plane>& planes, int w, int h, double r, int nthreads = 0,
                         const std::function<void(double)>& progress = {});
namespace pocket {
int fft_size_real(int n);     // the smallest 2^a 3^b 5^c >= n (pocketfft's good_size_real)
int fft_size_complex(int n);  // the smallest 2^a 3^b 5^c 7^d 11^e >= n (good_size_cmplx)
// For every plane p (w x h), p := (p convolved with the kernel k) * inv_wsum, by 2D FFT
void convolve(FftPrecision prec, std::vector<Plane>& planes, int w, int h, const KernelRows& k,
              const FrameWeights& inv_wsum, int nthreads, Progress& prog);
int64_t progress_units(FftPrecision prec, const KernelRows& k, int w, int h, int nplanes);
}  // namespace pocket

// Each set and precision's entry points. convolve: for every plane p (w x h),
// p := (p convolved with the kernel k) * inv_wsum, by 2D FFT.
#define OTM_FFT_DECLARE(ns)                                                                                 \
    namespace ns {                                                                                          \
    void convolve(std::vector<Plane>& planes, int w, int h, const KernelRows& k, const FrameWeights& inv_wsum, \
                  int nthreads, Progress& prog);                                                            \
    int64_t progress_units(const KernelRows& k, int w, int h, int nplanes);                                 \
    bool built(); /* compiled for its instruction set */                                                   \
    }
OTM_FFT_DECLARE(fft_sse2_f64)
OTM_FFT_DECLARE(fft_avx2_f64)
OTM_FFT_DECLARE(fft_avx512_f64)
OTM_FFT_DECLARE(fft_sse2_f32)
OTM_FFT_DECLARE(fft_avx2_f32)
OTM_FFT_DECLARE(fft_avx512_f32)
#undef OTM_FFT_DECLARE

}  // namespace otm::detail
