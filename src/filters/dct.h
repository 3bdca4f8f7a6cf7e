// The 2D discrete cosine transforms the local operators share (pocketfft, double, unnormalised):
//   DCT-II   X(k) = 2 sum_n x(n) cos(pi k (2n + 1) / (2N))
//   DCT-III  x(n) = X(0) + 2 sum_{k>=1} X(k) cos(pi k (2n + 1) / (2N))
// along each axis, so that DCT-III after DCT-II gives 2N times the input per axis (4 w h in 2D).
// The DCT-II basis is that of the symmetric reflection with the edge pixel repeated
// (... c b a | a b c ...): convolution with an even kernel (filters/gaussian.h) and the
// Neumann Laplacian (filters/poisson.h) are diagonal in it.
#pragma once

#include <cstdint>

namespace otm {

// The banding of the 2D transforms: lines per dct_rows / dct_cols call (pocketfft runs them in
// its SIMD lanes), and the number of bands of n lines
constexpr int kDctRowBand = 16;
constexpr int kDctColBand = 16;
inline int64_t dct_bands(int n, int band) { return (int64_t(n) + band - 1) / band; }

// 1D transforms (type 2 forward, 3 inverse), in place: along the rows [y0, y1) of a w-wide
// plane, and along the columns [x0, x1) of a w x h plane (one call, the lines in SIMD lanes)
void dct_rows(double* p, int w, int y0, int y1, int type);
void dct_cols(double* p, int w, int h, int x0, int x1, int type);

// The 2D transform of type 2 or 3 of a w x h row-major plane, in place, on nthreads
// (rows then columns for type 2, columns then rows for type 3)
void dct_2d(double* p, int w, int h, int type, int nthreads = 0);

}  // namespace otm
