// Photopic, mesopic and scotopic vision by adaptation luminance (CIE 191:2010): the night
// operator's blend and the auto policy's night decision use these limits.
#pragma once

#include <cmath>

namespace otm {

constexpr double kMesopicLow = 0.005;  // cd/m^2, CIE 191:2010 lower mesopic limit
constexpr double kMesopicHigh = 5.0;   // cd/m^2, CIE 191:2010 upper mesopic limit

enum class VisionClass { Photopic, Mesopic, Scotopic };
inline VisionClass vision_class(double la_nits)
{
    return la_nits >= kMesopicHigh ? VisionClass::Photopic
                                   : (la_nits <= kMesopicLow ? VisionClass::Scotopic : VisionClass::Mesopic);
}
inline const char* vision_class_name(VisionClass v)
{
    return v == VisionClass::Photopic ? "photopic" : v == VisionClass::Mesopic ? "mesopic" : "scotopic";
}

// The threshold of visible luminance difference dLt (cd/m^2) at adaptation luminance La (cd/m^2):
// Ferwerda, Pattanaik, Shirley and Greenberg 1996 (SIGGRAPH, "A model of visual adaptation for
// realistic image synthesis"), its rod curve below log10 La = -0.0184 (where the rod and cone
// curves cross) and its cone curve above, as Ward Larson, Rushmeier and Piatko 1997 join them for
// their human-contrast-sensitivity ceiling (the authors' code: Radiance src/px/pcond3.c htcontrs):
//   log10 dLt = -2.86                              log10 La < -3.94
//             = (0.405 log10 La + 1.6)^2.18 - 2.86  -3.94 <= log10 La < -1.44
//             = log10 La - 0.395                   -1.44 <= log10 La < -0.0184
//             = (0.249 log10 La + 0.65)^2.7 - 0.72  -0.0184 <= log10 La < 1.9
//             = log10 La - 1.255                   1.9 <= log10 La
// La <= 0 and NaN take the lowest branch (the absolute threshold); +Inf gives +Inf.
inline double ferwerda_threshold_nits(double la_nits)
{
    if (!(la_nits >= 1.148e-4))  // 10^-3.94
        return std::pow(10.0, -2.86);
    const double l = std::log10(la_nits);
    double t;
    if (l < -1.44)
        t = std::pow(0.405 * l + 1.6, 2.18) - 2.86;
    else if (l < -0.0184)
        t = l - 0.395;
    else if (l < 1.9)
        t = std::pow(0.249 * l + 0.65, 2.7) - 0.72;
    else
        t = l - 1.255;
    return std::pow(10.0, t);
}

}  // namespace otm
