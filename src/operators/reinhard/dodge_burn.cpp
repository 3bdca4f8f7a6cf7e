// Reinhard 2002 dodging-and-burning (operators/reinhard/dodge_burn.h)
#include "operators/reinhard/dodge_burn.h"

#include "core/image.h"
#include "filters/gaussian.h"
#include "util/parallel.h"

#include <OpenImageIO/parallel.h>

#include <algorithm>
#include <atomic>
#include <cmath>

namespace otm {

using Plane = std::vector<double, DefaultInitAllocator<double>>;  // huge pages from 4 MiB

void dodge_and_burn(const std::vector<double>& L, int w, int h, const DodgeBurnOptions& o, std::vector<double>& Ld,
                    std::vector<uint8_t>* scale_map)
{
    const size_t n = size_t(w) * size_t(h);
    Ld.resize(n);
    if (scale_map)
        scale_map->resize(n);
    if (n == 0)
        return;
    const GaussianBank bank(L, w, h, o.nthreads);
    // prev: V_1 at s_i; cur: V_1 at s_{i+1}; result: V_1 at the last scale that passed; state:
    // that scale's index, +128 once the pixel has stopped
    Plane prev(n), cur(n), result(n);
    std::vector<uint8_t, DefaultInitAllocator<uint8_t>> state(n);
    bank.convolve_rows(kLocalAlpha1, prev.data(), [&](int y0, int y1) {  // V_1 at s_0 = 1
        const size_t j0 = size_t(y0) * w, j1 = size_t(y1) * w;
        std::copy(prev.begin() + j0, prev.begin() + j1, result.begin() + j0);
        std::fill(state.begin() + j0, state.begin() + j1, uint8_t(0));
    });
    const double two_phi_a = std::pow(2.0, o.phi) * o.key;
    for (int i = 0; i < o.scales; ++i) {
        const double s = std::pow(kLocalScaleRatio, i);
        const double c = two_phi_a / (s * s);
        const bool last = i + 1 == o.scales;
        std::atomic<bool> scanning{ false };
        // V_2(s_i) = V_1(s_{i+1}): alpha_2 s_i = alpha_1 s_{i+1}
        bank.convolve_rows(kLocalAlpha1 * std::pow(kLocalScaleRatio, i + 1), cur.data(), [&](int y0, int y1) {
            bool any = false;
            for (size_t j = size_t(y0) * w; j < size_t(y1) * w; ++j) {
                if (state[j] & 128)
                    continue;
                const double v1 = prev[j], v = (v1 - cur[j]) / (c + v1);  // eq. 7
                if (std::fabs(v) >= o.epsilon) {
                    state[j] |= 128;  // s_m stays the scale before (eq. 8)
                } else {
                    result[j] = v1;
                    state[j] = uint8_t(i);
                    any = true;
                }
            }
            if (last)  // eq. 9; V_1 is an average of L >= 0, so >= 0 but for the transforms'
                       // rounding (relative to the frame's peak) far below the peak
                for (size_t j = size_t(y0) * w; j < size_t(y1) * w; ++j) {
                    Ld[j] = L[j] / (1.0 + std::max(result[j], 0.0));
                    if (scale_map)
                        (*scale_map)[j] = uint8_t(state[j] & 127);
                }
            if (any)
                scanning = true;
        });
        prev.swap(cur);
        if (!scanning && !last) {  // every pixel has stopped: the larger scales cannot change s_m
            OIIO::parallel_for_range(int64_t(0), int64_t(n), [&](int64_t j0, int64_t j1) {
                for (int64_t j = j0; j < j1; ++j) {
                    Ld[size_t(j)] = L[size_t(j)] / (1.0 + std::max(result[size_t(j)], 0.0));
                    if (scale_map)
                        (*scale_map)[size_t(j)] = uint8_t(state[size_t(j)] & 127);
                }
            }, par(o.nthreads));
            break;
        }
    }
}

}  // namespace otm
