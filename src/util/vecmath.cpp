// Compiled with -ffast-math -fopenmp-simd (src/CMakeLists.txt) so that <cmath>'s declarations
// of the libmvec entry points apply and the loop below calls _ZGVbN4v_logf (4 lanes). Nothing
// else lives in this file: fast-math is safe here only because the inputs are restricted to
// normal positive floats (see vecmath.h). Other compilers fall back to the scalar logf.
#include "util/vecmath.h"

#include <cmath>

namespace otm {

void log_batch(const float* __restrict in, float* __restrict out, int n)
{
#pragma omp simd
    for (int i = 0; i < n; ++i)
        out[i] = std::log(in[i]);
}

}  // namespace otm
