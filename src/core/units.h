// Photometric constants for absolute luminance (see operators/ward94/ward94.h for the reasons).
#pragma once

namespace otm {

constexpr double kRadianceEfficacy = 179.0;      // lm/W, Radiance WHTEFFICACY (Ward 1994, RADIANCE)
constexpr double kDefaultNitsPerUnit = 100.0;    // cd/m^2 for relative scene value 1.0 (SDR reference white)
constexpr double kPeakLuminousEfficacy = 683.0;  // lm/W at 555 nm (CIE; the lecture's constant)

}  // namespace otm
