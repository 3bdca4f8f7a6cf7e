// The Neumann Poisson solve by DCT (filters/poisson.h)
#include "filters/poisson.h"

#include "filters/dct.h"
#include "util/error.h"
#include "util/parallel.h"

#include <OpenImageIO/parallel.h>

#include <cmath>
#include <cstdint>
#include <string>

namespace otm {

void neumann_laplacian(const std::vector<double>& u, int w, int h, std::vector<double>& f)
{
    f.resize(size_t(w) * size_t(h));
    for (int y = 0; y < h; ++y) {
        const double* c = u.data() + size_t(y) * w;
        const double* n = u.data() + size_t(y > 0 ? y - 1 : y) * w;
        const double* s = u.data() + size_t(y + 1 < h ? y + 1 : y) * w;
        double* o = f.data() + size_t(y) * w;
        for (int x = 0; x < w; ++x) {
            const double west = c[x > 0 ? x - 1 : x], east = c[x + 1 < w ? x + 1 : x];
            o[x] = west + east + n[x] + s[x] - 4.0 * c[x];
        }
    }
}

void solve_poisson_neumann(std::vector<double>& f, int w, int h, int nthreads)
{
    if (w <= 0 || h <= 0 || f.size() != size_t(w) * size_t(h))
        throw Error("internal: solve_poisson_neumann plane of " + std::to_string(f.size()) + " values for "
                    + std::to_string(w) + " x " + std::to_string(h));
    // Forward: F's coefficients in the eigenbasis
    dct_2d(f.data(), w, h, 2, nthreads);
    // Divide by the eigenvalues (and by the 4 w h of the unnormalised pair); the constant term,
    // whose eigenvalue is 0, is set to 0: U of zero mean
    std::vector<double> cx(static_cast<size_t>(w)), cy(static_cast<size_t>(h));
    for (int k = 0; k < w; ++k)
        cx[size_t(k)] = 2.0 * std::cos(M_PI * k / w) - 2.0;
    for (int k = 0; k < h; ++k)
        cy[size_t(k)] = 2.0 * std::cos(M_PI * k / h) - 2.0;
    const double norm = 1.0 / (4.0 * double(w) * double(h));
    OIIO::parallel_for_range(int64_t(0), int64_t(h), [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y) {
            double* r = f.data() + size_t(y) * w;
            const double ly = cy[size_t(y)];
            for (int x = 0; x < w; ++x) {
                const double l = cx[size_t(x)] + ly;
                r[x] = l != 0.0 ? r[x] * norm / l : 0.0;
            }
        }
    }, par(nthreads));
    // Inverse
    dct_2d(f.data(), w, h, 3, nthreads);
}

}  // namespace otm
