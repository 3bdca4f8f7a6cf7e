// Batch math that the compiler turns into SIMD calls to glibc's vector math library (libmvec,
// LGPL-2.1 with the C library, linked as part of libm): the per-pixel logarithm of the
// statistics pass is the engine's most expensive step, and a scalar double log costs about
// 4x the whole frame's memory traffic (docs/benchmarks.md).
//
// Accuracy (libmvec's documented bound, glibc manual "Errors in Math Functions"): <= 4 ulp;
// measured on this project's inputs in tests/test_core.cpp (kLogBatchTolerance).
#pragma once

namespace otm {

// out[i] = ln(in[i]) for i in [0, n).
// Input range: finite, normal, positive floats (FLT_MIN <= in[i] <= FLT_MAX); callers route
// anything else (zero, denormals, Inf, NaN) around it. in and out must not overlap.
void log_batch(const float* in, float* out, int n);

}  // namespace otm
