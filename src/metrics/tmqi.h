// The tone-mapped image quality index (TMQI): Yeganeh & Wang 2013, "Objective quality
// assessment of tone-mapped images", IEEE Transactions on Image Processing 22(2), 657-667.
// It scores a display-encoded (LDR) image against the HDR scene it was tone-mapped from.
//
//   Q = a S^alpha + (1 - a) N^beta,   a = 0.8012, alpha = 0.3046, beta = 0.7088     (sec. II.C)
//
// Structural fidelity S (sec. II.A), an SSIM-like comparison of the two luminance planes,
// without SSIM's luminance term: at each scale l = 1..5,
//   s(x, y) = (2 sh' sl' + C1) / (sh'^2 + sl'^2 + C1) * (shl + C2) / (sh sl + C2),
//   C1 = 0.01, C2 = 10,
// where sh, sl, shl are the local standard deviations and covariance of the HDR and LDR planes in
// an 11 x 11 Gaussian window of sigma 1.5 (weights summing to 1, zero outside the image), and
// s' = Phi((s - u) / (u / 3)) maps a standard deviation through the normal CDF centred on the
// visibility threshold u = 128 / (1.4 CSF(f)) of the spatial frequency f = 16, 8, 4, 2, 1
// cycles/degree at the 5 scales; CSF is Mannos & Sakrison's (1974), scaled as the authors do:
//   CSF(f) = 100 * 2.6 (0.0192 + 0.114 f) exp(-(0.114 f)^1.1).
// S_l is the mean of s over the plane; S = prod S_l^w_l, w = (0.0448, 0.2856, 0.3001, 0.2363,
// 0.1333) (the MS-SSIM weights of Wang, Simoncelli & Bovik 2003). Between scales each plane is
// the mean of 2 x 2 blocks (the last row and column repeated where the size is odd).
// The HDR plane is the scene's luminance mapped linearly onto [0, 2^32 - 1] (its minimum to 0);
// the LDR plane is the luminance of the 8-bit code values, in [0, 255].
//
// Statistical naturalness N (sec. II.B), of the LDR plane alone:
//   N = P_m(m) P_d(d) / K, m the plane's mean, d the mean of the standard deviations of its
//   11 x 11 blocks; P_m Gaussian (mean 115.94, sd 27.99), P_d the Beta(4.4, 10.1) density of
//   d / 64.29, and K normalises each by its value at its mode, so N is in [0, 1].
//
// What the paper leaves to its code, and where we follow the authors' code (TMQI.m and its
// helpers, as HDR Toolbox distributes them, run under Octave by tests/test_tmqi.cpp) or differ:
//   - the window's weights and the zero outside the image: as the code (MATLAB filter2 'same');
//   - blocks at the right and bottom edges of the naturalness are padded with zeros to 11 x 11,
//     as the code's blockproc does, and every block counts once;
//   - standard deviations are the unbiased ones (n - 1) of the code's std();
//   - luminance weights: the HDR's from its primaries (core/color.h), the LDR's those of the
//     sRGB display (Rec.709 primaries: 0.2126, 0.7152, 0.0722, as the code's lum()) on its codes;
//   - we differ: the HDR's scale to [0, 2^32 - 1] is not rounded to an integer (the code rounds
//     (2^32 - 1) / (max - min), which is 0 for a range over 2^33 and turns such a scene black);
//     a constant HDR plane maps to 0; a scale whose structure is anti-correlated (S_l < 0, where
//     the code returns a complex number) counts as 0;
//   - non-finite and negative input follow the engine's input policy (engine/pipeline.h): a
//     NaN pixel counts as 0, +Inf as the largest finite luminance, a negative channel as 0; the
//     result counts them.
// Sums are per row in double and merged in row order: the same result for any thread count.
#pragma once

#include "core/color.h"
#include "core/image.h"

#include <array>
#include <cstdint>
#include <vector>

namespace otm {

// Yeganeh & Wang 2013, sec. II.C (fitted on their subjective data)
constexpr double kTmqiA = 0.8012, kTmqiAlpha = 0.3046, kTmqiBeta = 0.7088;
constexpr int kTmqiScales = 5;
// The MS-SSIM weights (Wang, Simoncelli & Bovik 2003), sec. II.A
constexpr std::array<double, kTmqiScales> kTmqiScaleWeights = { 0.0448, 0.2856, 0.3001, 0.2363, 0.1333 };
// Sec. II.A: the stabilising constants of the local structural fidelity
constexpr double kTmqiC1 = 0.01, kTmqiC2 = 10;
// Sec. II.A: the window (11 x 11 Gaussian, sigma 1.5 pixels), also the naturalness' block size
constexpr int kTmqiWindow = 11;
constexpr double kTmqiWindowSigma = 1.5;
// Sec. II.B: the naturalness model's fits over 3000 natural 8-bit images
constexpr double kTmqiBrightnessMean = 115.94, kTmqiBrightnessSd = 27.99;
constexpr double kTmqiContrastA = 4.4, kTmqiContrastB = 10.1, kTmqiContrastScale = 64.29;
// The HDR plane's range (the authors' code)
constexpr double kTmqiHdrRange = 4294967295.0;  // 2^32 - 1

struct TmqiResult {
    double q = 0;  // the index, in [0, 1]
    double s = 0;  // structural fidelity, in [0, 1]
    double n = 0;  // statistical naturalness, in [0, 1]
    std::array<double, kTmqiScales> s_local{};  // S_l at each scale, finest first
    double brightness = 0;  // m: the LDR plane's mean, 0..255
    double contrast = 0;    // d: the mean standard deviation of its 11 x 11 blocks
    int width = 0, height = 0;
    uint64_t nan_count = 0, inf_count = 0;  // of either image's pixels (input policy above)
};

// Mannos & Sakrison's CSF as the authors scale it (see above), f in cycles/degree
double tmqi_csf(double f);
// The mapped standard deviation s' of one scale: Phi((sigma - u) / (u / 3)), u = 128 / (1.4 CSF(f))
double tmqi_sigma_map(double sigma, double f);
// The naturalness N of an LDR luminance plane (w x h, values 0..255); m and d into *brightness
// and *contrast where given
double tmqi_naturalness(const std::vector<double>& ldr, int w, int h, double* brightness = nullptr,
                        double* contrast = nullptr);
// S_l of one scale: the mean of s(x, y) over the planes (w x h each), at frequency f
double tmqi_local_fidelity(const std::vector<double>& hdr, const std::vector<double>& ldr, int w, int h, double f,
                           int nthreads = 0);
// One step down the pyramid: the mean of each 2 x 2 block, into (w + 1) / 2 x (h + 1) / 2
std::vector<double> tmqi_downsample(const std::vector<double>& plane, int w, int h);

// TMQI of the two luminance planes (w x h, finite): `hdr` any scale (it is normalised as above),
// `ldr` 0..255. Throws std::invalid_argument under 11 x 11 pixels.
TmqiResult tmqi_planes(const std::vector<double>& hdr, const std::vector<double>& ldr, int w, int h,
                       int nthreads = 0);

// TMQI of a tone-mapped image against its scene. `hdr`: scene-linear, in its primaries (any
// scale). `ldr`: display-encoded values in [0, 1] (an 8-bit file's codes / 255, or the engine's
// encoded result), on an sRGB (Rec.709-primaries) display; `ldr_levels` > 0 rounds them to that
// many steps first, as writing them to a file of that depth does (255 for 8 bits; 0 keeps them).
// The images must have the same size, at least 11 x 11 (std::invalid_argument otherwise, naming
// both sizes).
TmqiResult tmqi(const Image& hdr, const Image& ldr, int ldr_levels = 0, int nthreads = 0);

}  // namespace otm
