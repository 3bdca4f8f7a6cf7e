// The Poisson equation with the Neumann boundary, solved exactly by the DCT: the solve of
// Fattal, Lischinski and Werman 2002 (sec. 5, "div G = laplacian I"), for any operator that
// integrates a gradient field.
//
// The discrete problem, on a w x h grid:
//   lap U(x, y) = U(x-1, y) + U(x+1, y) + U(x, y-1) + U(x, y+1) - 4 U(x, y) = F(x, y)
// with the ghost values of the symmetric reflection, the edge repeated: U(-1, y) = U(0, y),
// U(w, y) = U(w-1, y), and likewise in y. This is the zero-flux (Neumann) boundary of a field
// G given on forward differences, G = 0 across the border, and F = div G by backward
// differences. The cosines cos(pi k (x + 1/2) / w), the DCT-II basis (filters/dct.h), are its
// eigenvectors, with eigenvalues
//   lambda(kx, ky) = 2 cos(pi kx / w) + 2 cos(pi ky / h) - 4,
// so one forward transform, a division and one inverse solve it exactly, up to rounding (tests:
// a known U recovered within 1e-8 at 1920 x 1080). lambda(0, 0) = 0: U is defined up to a
// constant, and F must sum to zero (a divergence does); its mean, were it not zero, is dropped.
// The U returned has zero mean.
#pragma once

#include <vector>

namespace otm {

// The 5-point Neumann Laplacian above of the w x h plane u, into f (resized)
void neumann_laplacian(const std::vector<double>& u, int w, int h, std::vector<double>& f);

// Solves lap U = F in place: f (w x h, row-major, finite) becomes U, of zero mean
void solve_poisson_neumann(std::vector<double>& f, int w, int h, int nthreads = 0);

}  // namespace otm
