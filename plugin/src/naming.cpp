#include "naming.h"

#include <cmath>

#ifndef OTM_PROJECT_VERSION
#error "OTM_PROJECT_VERSION must come from CMake"
#endif
#ifndef OTM_OCIO_PROFILE
#error "OTM_OCIO_PROFILE must come from CMake"
#endif

namespace otm {

std::string project_version() { return OTM_PROJECT_VERSION; }
std::string ocio_profile_version() { return OTM_OCIO_PROFILE; }
std::string config_name() { return "ocio-tonemap-config-v" + project_version() + "_ocio-v" + ocio_profile_version(); }
std::string blender_config_file() { return "config_blender.ocio"; }
std::string blender_config_name() { return config_name() + "_blender"; }
const std::vector<std::pair<std::string, std::string>>& blender_names()
{
    static const std::vector<std::pair<std::string, std::string>> v = {
        { names::kSceneLinear, "Linear" }, { names::kACEScg, "Linear ACEScg" }, { names::kACES2065, "Linear ACES" },
        { names::kXYZ, "XYZ" },            { names::kSRGBDisplay, "sRGB" },
    };
    return v;
}
std::string look_scale_file(const std::string& id) { return id + "_grade.clf"; }
std::string look_dynamic_file(const std::string& id) { return id + "_dynamic.ctf"; }
std::string curve_file(const std::string& id) { return "curve_" + id + ".ctf"; }
std::string merged_name(const std::string& ours) { return "ocio-tonemap " + ours; }
std::string merged_family() { return "ocio-tonemap"; }
std::string merged_folder() { return "ocio-tonemap"; }
std::string merged_config_name(const std::string& base) { return base + "_ocio-tonemap-v" + project_version(); }
std::string transform_id(const std::string& what) { return "urn:ocio-tonemap:v" + project_version() + ":" + what; }

namespace names {
const char* const kSceneLinear = "Linear Rec.709";
const char* const kACEScg = "ACEScg";
const char* const kACES2065 = "ACES2065-1";
const char* const kXYZ = "CIE XYZ D65";
const char* const kLog = "Log2 Rec.709";
const char* const kRaw = "Raw";
const char* const kDisplayLinear = "Display Linear";
const char* const kSRGBDisplay = "sRGB Display";
const char* const kGamma22Display = "Gamma 2.2 Display";
const char* const kGamma18Display = "Gamma 1.8 Display";
const char* const kUntonemappedView = "Un-tone-mapped";
const char* const kLandingView = "Photographic key 0.18";

std::string display_space(Display d, double gamma)
{
    if (d == Display::Linear)
        return kDisplayLinear;
    if (d == Display::SRGB)
        return kSRGBDisplay;
    if (std::fabs(gamma - 2.2) < 1e-9)
        return kGamma22Display;
    if (std::fabs(gamma - 1.8) < 1e-9)
        return kGamma18Display;
    return "";
}

}  // namespace names

}  // namespace otm
