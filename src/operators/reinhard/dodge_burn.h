// Reinhard 2002's local variant, dodging-and-burning: its maths, on a luminance plane (the
// operator's local_luminance, reinhard.cpp, calls it; engine/local.h hands the result back to
// the global curve).
//
// Reinhard, Stark, Shirley, Ferwerda 2002, sec. 3.2, "dodging-and-burning" (eq. 5-9):
//   R_i(x, y, s) = 1/(pi (alpha_i s)^2) exp(-(x^2 + y^2)/(alpha_i s)^2)                   (eq. 5)
//   alpha_1 = 1/(2 sqrt 2), alpha_2 = 1.6 alpha_1                                     (sec. 3.2)
//   V_i(x, y, s) = L conv R_i                                                            (eq. 6)
//   V(x, y, s) = (V_1 - V_2) / (2^phi a / s^2 + V_1)                                     (eq. 7)
//   scales s_i = 1.6^i, i = 0 .. n - 1 (n = --scales, 8); phi = 8, epsilon = 0.05     (sec. 3.2)
//   s_m: scanning i from the smallest scale, the last scale before the first with |V| >= eps
//        (the smallest if even that one fails; the largest if none fails)                (eq. 8)
//   L_d(x, y) = L(x, y) / (1 + V_1(x, y, s_m))                                           (eq. 9)
// L is the scaled luminance of eq. 2 (a / L~w Lw, the key and log-average of the global
// operator). Eq. 9 has no white point: Lwhite (eq. 4) is not used, as in Reinhard's own code.
// Because alpha_2 s_i = alpha_1 s_{i+1}, V_2 at scale i is V_1 at scale i + 1: n scales need
// n + 1 Gaussians.
//
#pragma once

#include <cstdint>
#include <vector>

namespace otm {

constexpr double kLocalAlpha1 = 0.35355339059327373;  // 1/(2 sqrt 2), Reinhard 2002 sec. 3.2
constexpr double kLocalAlpha2 = 1.6 * kLocalAlpha1;   // Reinhard 2002 sec. 3.2
constexpr double kLocalScaleRatio = 1.6;              // s_i = 1.6^i, Reinhard 2002 sec. 3.2
constexpr int kLocalScales = 8;                       // Reinhard 2002 sec. 3.2 (pfstools: 8)
constexpr double kLocalPhi = 8.0;                     // Reinhard 2002 sec. 3.2 (pfstools: 1)
constexpr double kLocalEpsilon = 0.05;                // Reinhard 2002 sec. 3.2

// Reinhard 2002 eq. 5-9 on the scaled luminance L (w x h, finite, >= 0) with key a: Ld per
// pixel; scale_map (if given) receives the index m of s_m per pixel.
struct DodgeBurnOptions {
    double key = 0.18;
    int scales = kLocalScales;
    double phi = kLocalPhi;
    double epsilon = kLocalEpsilon;
    int nthreads = 0;
};
void dodge_and_burn(const std::vector<double>& L, int w, int h, const DodgeBurnOptions& o, std::vector<double>& Ld,
                    std::vector<uint8_t>* scale_map = nullptr);

}  // namespace otm
