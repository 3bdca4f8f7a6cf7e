// The direct (brute-force) reference of local adaptation's Gaussians (ocio_tonemap/local.h): the
// 2D sum in double over every offset, edges reflected, that tests/test_local.cpp and
// ocio-tonemap-bench local check GaussianBank against. Internal, header-only (namespace
// otm::reference).
#pragma once

#include <cstddef>
#include <vector>

namespace otm::reference {

// Symmetric reflection, the edge pixel repeated (... c b a | a b c ...), for any offset
inline int reflect(int i, int n)
{
    const int p = 2 * n;
    i %= p;
    if (i < 0)
        i += p;
    return i < n ? i : p - 1 - i;
}

// The direct convolution at (x, y) of the w x h plane `p`: the 2D sum over every offset within
// `radius`, weights k[dx + radius] * k[dy + radius] of the 1D kernel k (local_kernel_1d(sigma_p,
// radius): products of erf differences)
inline double direct_2d_at(const std::vector<double>& p, int w, int h, const std::vector<double>& k, int radius,
                           int x, int y)
{
    double acc = 0;
    for (int dy = -radius; dy <= radius; ++dy)
        for (int dx = -radius; dx <= radius; ++dx)
            acc += k[size_t(dx + radius)] * k[size_t(dy + radius)]
                   * p[size_t(reflect(y + dy, h)) * w + size_t(reflect(x + dx, w))];
    return acc;
}

}  // namespace otm::reference
