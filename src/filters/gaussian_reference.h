// The direct (brute-force) reference of local adaptation's Gaussians (filters/gaussian.h): the
// 2D sum in double over every offset, edges reflected, that tests/test_local.cpp and
// ocio-tonemap-bench local check GaussianBank against. Internal, header-only (namespace
// otm::reference).
#pragma once

#include "filters/gaussian.h"

#include <cstddef>
#include <vector>

namespace otm::reference {

using otm::reflect;  // filters/gaussian.h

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
