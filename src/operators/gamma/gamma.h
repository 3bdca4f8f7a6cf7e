// Gamma correction (the lecture, "Gamma Correction"):
//     Ld = L^(1/g),   g in [1.0, 3.0], default 2.2.
// Not tone mapping: it compensates for the display's power-law response (CRT gamma ~2.2;
// the lecture gives g = 1.7 to 2.2). As an operator it leaves the scene values unscaled
// (s = 1, f = identity, so values above 1 clip) and encodes with g. It is also the
// `--display gamma` encoding applied after any other operator (core/encoding.h).
//   Input: display-linear L, any float; negative and NaN map to 0, +Inf to 1.
//   Output: encoded value in [0, 1] for L in [0, 1]; L > 1 gives > 1 (clipped by the writer).
#pragma once

#include "core/encoding.h"

#include <cmath>

namespace otm {

// g, its default and range: the display exponent, shared with `--display gamma`
// (Params::gamma; kDefaultGamma, kMinGamma, kMaxGamma in core/encoding.h)

}  // namespace otm
