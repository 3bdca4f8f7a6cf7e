// Photopic, mesopic and scotopic vision by adaptation luminance (CIE 191:2010): the night
// operator's blend and the auto policy's night decision use these limits.
#pragma once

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

}  // namespace otm
