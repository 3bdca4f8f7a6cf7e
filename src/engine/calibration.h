// Absolute calibration: cd/m^2 per relative scene unit (see operators/ward94/ward94.h for the
// reasons). Order: explicit --nits-per-unit; the EXR whiteLuminance attribute; 179 lm/W for
// Radiance files; the default 100 cd/m^2.
#pragma once

#include "core/image.h"
#include "operators/operator.h"

#include <optional>

namespace otm {

Calibration resolve_calibration(const Image& img, std::optional<double> nits_per_unit_flag);

}  // namespace otm
