// Bloom, the lecture's spatial effect ("Make lights look brighter"), on scene-linear HDR
// before tone mapping.
//
//   f(d) = (1 - d/r)^4 for d = sqrt(x^2 + y^2) < r, else 0                  (lecture "Bloom")
//   bloom(I)(p) = sum_q f(|p - q|) I(q) / sum_q f(|p - q|),  q over the image pixels
// This is the lecture's algorithm ("add f to the output image, update the weight of each
// output pixel, normalise"): a scatter with per-output-pixel weights equals this gather
// because f is symmetric. The weight sum runs over pixels inside the image only, so borders
// are normalised by the part of the kernel that lies in the frame. The centre pixel (d = 0,
// f = 1) is included, as the lecture's f is; pbrt-v2's exrtotiff, which introduced the
// kernel, skipped it. r = 8 and r = 32 are the lecture's examples; r <= 1 is the identity.
//
// Practical form: out = (1 - a) I + a bloom(I), with mix a in [0, 1] (a = 1: the lecture).
// Bright pass (optional): only the part of each pixel above the scene luminance that the
// tone mapping maps to `threshold` x display white blooms:
//   Y_T = f_tone^-1(threshold) / s,   bright = C (Y - Y_T)/Y for Y > Y_T,
//   out = I - a bright + a bloom(bright).
// A frame with no pixel above Y_T skips the work and says so.
// Energy: away from the borders sum(bloom(I)) = sum(I) (the kernel is normalised).
// NaN/Inf policy: non-finite and negative values neither spread nor receive bloom: they are
// 0 in the bloom input, and those pixels pass through unchanged, so the tone mapper applies
// its own policy (NaN as 0, +Inf as white) to them. Alpha is untouched.
//
// Methods (same result up to their error):
//   direct  O(N r^2) reference, double accumulation.
//   fft     exact up to rounding: double-precision FFT (by magnitude bands; a band of few pixels,
//           such as a sun, directly: bloom.cpp) (pocketfft, BSD-3, the FFT of numpy and
//           SciPy; third_party/pocketfft), padded so the circular convolution equals the linear
//           one (borders identical to direct); O(N log N), cost nearly independent of r. Real-
//           to-complex transforms of the rows, complex transforms of the pw/2 + 1 Hermitian
//           columns, complex-to-real transforms back of the frame's rows only; pocketfft runs
//           several rows or columns at once in its own SIMD lanes (those of the build's target:
//           SSE2 on a baseline x86-64 build). The kernel's spectrum is real (f is even), two
//           columns per transform. The border weights sum_q f are exact sums of kernel spans
//           (prefix sums), not a transform.
//   fast    the fft method in single precision (each plane first scaled by a power of two to at
//           most 1, so that no sum overflows float); its time against fft is measured in docs/bloom.md
//           (scripts/bench.sh): 1.3-1.4x slower than fft there. Its error against direct
//           is measured in tests/test_bloom.cpp and docs/bloom.md: ~2e-7 of the frame's peak,
//           ~2e-5 per pixel on average; the largest relative errors (~1e-3) are in pixels far
//           darker than the peak.
#pragma once

#include "core/image.h"
#include "util/names.h"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace otm {

enum class BloomMethod { Direct, FFT, Fast };
const Names<BloomMethod>& bloom_method_names();
std::optional<BloomMethod> parse_bloom_method(const std::string& name);
const char* bloom_method_name(BloomMethod m);

struct BloomOptions {
    double radius = 8.0;                 // r, pixels, in [0, 4096]
    BloomMethod method = BloomMethod::FFT;
    double mix = 1.0;                    // a in [0, 1]
    std::optional<double> threshold;     // in units of display white, > 0; needs a DisplayToScene
    int nthreads = 0;
    std::function<void(double)> progress;  // fraction done in [0, 1], from the calling thread or a worker
};

struct BloomReport {
    bool skipped = false;
    std::string reason;          // one line: what was done or why not
    uint64_t bright_pixels = 0;  // pixels that contributed to the bloom
    double scene_threshold = 0;  // Y_T in relative scene units (0 without a threshold)
};

// The lecture's kernel at distance d for radius r. Pure; d, r >= 0.
double bloom_kernel(double d, double r);

// Throws otm::Error naming the option for values out of range.
void validate(const BloomOptions& o);

// Normalised bloom of planar channels (w x h each, in place), no mix and no bright pass.
void bloom_planes(std::vector<std::vector<double>>& planes, int w, int h, double r, BloomMethod m,
                  int nthreads = 0, const std::function<void(double)>& progress = {});

// The direct method for output rows [y0, y1) only (the rest of `planes` is left as it was);
// benchmarks time it on a band and check the other methods against it.
void bloom_direct_rows(std::vector<std::vector<double>>& planes, int w, int h, double r, int y0, int y1,
                       int nthreads = 0);

// Normalised Gaussian blur of planar channels (zero outside the frame, divided by the blur
// of the frame's indicator, so borders keep their level): exact separable kernel for
// sigma < 3 px, four box passes above (the fast method's machinery). sigma in pixels.
void blur_planes_gaussian(std::vector<std::vector<double>>& planes, int w, int h, double sigma, int nthreads = 0);

// A display level (a fraction of display white) as relative scene luminance: the inverse of
// the tone curve over its scale (engine/tonemap.h display_to_scene(ToneSetup)).
using DisplayToScene = std::function<double(double)>;

// Blooms the RGB of `src` into `dst` (may alias). `to_scene` gives the bright-pass level; it
// may be empty without a threshold. Returns false when skipped (dst = src).
bool bloom(Image& dst, const Image& src, const BloomOptions& o, const DisplayToScene& to_scene = {},
           BloomReport* report = nullptr);

}  // namespace otm
