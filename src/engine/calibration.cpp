#include "engine/calibration.h"

#include "core/units.h"

#include <cmath>
#include "util/format.h"

namespace otm {

Calibration resolve_calibration(const Image& img, std::optional<double> flag)
{
    if (flag)
        return { *flag, "--nits-per-unit " + fmt_num(*flag) };
    if (img.white_luminance && *img.white_luminance > 0 && std::isfinite(*img.white_luminance))
        return { *img.white_luminance, "whiteLuminance " + fmt_num(*img.white_luminance) + " cd/m^2" };
    if (img.source_format == "hdr")
        return { kRadianceEfficacy, "Radiance 179 lm/W" };
    return { kDefaultNitsPerUnit, "default " + fmt_num(kDefaultNitsPerUnit) + " cd/m^2 per unit", true };
}

}  // namespace otm
