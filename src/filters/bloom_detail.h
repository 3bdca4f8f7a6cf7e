// Internal to the bloom: the kernel's row spans, progress reporting, the border weights, and
// the fft and fast methods' convolution by pocketfft (bloom_pocketfft.cpp).
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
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

// The transforms' precision: Double for the fft method, Single for the fast one
enum class FftPrecision { Double, Single };

// The normalised bloom by FFT (pocketfft) in the given precision: bloom_planes(...,
// BloomMethod::FFT or Fast)
void fft_bloom(FftPrecision prec, std::vector<Plane>& planes, int w, int h, double r, int nthreads = 0,
               const std::function<void(double)>& progress = {});
namespace pocket {
// Transform lengths: the smallest >= n that pocketfft runs fast (its good_size_real and
// good_size_cmplx: products of 2, 3, 5 for the real row transforms, and also 7, 11 for the
// complex column transforms)
int fft_size_real(int n);
int fft_size_complex(int n);
// For every plane p (w x h), p := (p convolved with the kernel k) * inv_wsum, by 2D FFT
void convolve(FftPrecision prec, std::vector<Plane>& planes, int w, int h, const KernelRows& k,
              const FrameWeights& inv_wsum, int nthreads, Progress& prog);
// The same for a stream of planes: next(p) fills p (w x h) and returns true, or returns false at
// the end; each is convolved and handed to done(p). One kernel spectrum for the stream.
void convolve_stream(FftPrecision prec, int w, int h, const KernelRows& k, const FrameWeights& inv_wsum, int nthreads,
                     Progress& prog, const std::function<bool(Plane&)>& next, const std::function<void(Plane&)>& done);
int64_t progress_units(FftPrecision prec, const KernelRows& k, int w, int h, int nplanes);
}  // namespace pocket

}  // namespace otm::detail
