// The float block kernel of the luminance-ratio operators (the fast path; the reference is
// each operator's curve() in double). One template, instantiated by each operator with its own
// ratio k(L) = f(L) / L * s, so the loop stays branch-free and vectorises:
//   L = s (w . max(C, 0)),  C_d = max(C, 0) k(L),  clamped at `top` (1 for clip, +Inf for none).
// Y = 0 gives C = 0 whatever k is. big[i] := 1 where L >= Operator::kFloatLimit (+Inf,
// overflow, a huge scale): the engine redoes those pixels in double.
#pragma once

#include "operators/operator.h"

#include <cstdint>

namespace otm {

template <class K>
inline bool ratio_block(const float* __restrict in, float* __restrict out, int n, const KernelArgs& a,
                        uint32_t* __restrict big, K k, float s)
{
    const float wr = a.wr, wg = a.wg, wb = a.wb, top = a.top;
    for (int i = 0; i < n; ++i) {
        const float* p = in + 4 * i;
        float* o = out + 4 * i;
        const float r = p[0] > 0.0f ? p[0] : 0.0f, g = p[1] > 0.0f ? p[1] : 0.0f, b = p[2] > 0.0f ? p[2] : 0.0f;
        const float L = s * (wr * r + wg * g + wb * b);
        const float kk = k(L);
        const float cr = r * kk, cg = g * kk, cb = b * kk;
        o[0] = cr < top ? cr : top;
        o[1] = cg < top ? cg : top;
        o[2] = cb < top ? cb : top;
        o[3] = p[3];
        big[i] = !(L < Operator::kFloatLimit);
    }
    uint32_t any = 0;
    for (int i = 0; i < n; ++i)
        any |= big[i];
    return any != 0;
}

}  // namespace otm
