// One place for every name, id and version in the generated OCIO config
// (after OpenColorIO-Config-ACES' naming functions).
#pragma once

#include "engine/tonemap.h"

#include <string>
#include <utility>
#include <vector>

namespace otm {

std::string project_version();          // "0.2.0" (CMake project version)
std::string ocio_profile_version();     // "2.1"
// "ocio-tonemap-config-v0.2.0_ocio-v2.1"
std::string config_name();
// The same config with Blender's colour-space names, beside it: "config_blender.ocio",
// named "ocio-tonemap-config-v0.2.0_ocio-v2.1_blender"
std::string blender_config_file();
std::string blender_config_name();
// Blender 3.4's name (its bundled config) for each of our colour spaces it has, in config order:
// Linear Rec.709 "Linear", ACEScg "Linear ACEScg", ACES2065-1 "Linear ACES", CIE XYZ D65 "XYZ",
// sRGB Display "sRGB"; and its data space "Non-Color" beside our Raw (Blender has both)
const std::vector<std::pair<std::string, std::string>>& blender_names();
constexpr const char* kBlenderData = "Non-Color";
// File names inside the config folder: grades in $OTM_GRADES (default grades/), curves in luts/.
std::string look_scale_file(const std::string& look_id);   // "<id>_grade.clf" (grades)
std::string look_dynamic_file(const std::string& look_id); // "<id>_dynamic.ctf" (luts)
std::string curve_file(const std::string& curve_id);       // "curve_<id>.ctf"
// Our additions to a studio's config (`make-config DIR --base CONFIG`): looks, views and colour
// spaces "ocio-tonemap <name>" (no " - ": Blender would list "A - B" looks only under a view A),
// colour-space family "ocio-tonemap", files in DIR/ocio-tonemap/, and the merged config's name
// "<base name>_ocio-tonemap-v0.2.0".
std::string merged_name(const std::string& ours);
std::string merged_family();
std::string merged_folder();
std::string merged_config_name(const std::string& base_name);
// Stable CTF ProcessList ids: "urn:ocio-tonemap:v0.2.0:<what>"
std::string transform_id(const std::string& what);

// Colour-space, display and role names used by the config, the plugin and the tests.
namespace names {
extern const char* const kSceneLinear;     // "Linear Rec.709"
extern const char* const kACEScg;          // "ACEScg"
extern const char* const kACES2065;        // "ACES2065-1"
extern const char* const kXYZ;             // "CIE XYZ D65"
extern const char* const kLog;             // "Log2 Rec.709"
extern const char* const kRaw;             // "Raw"
extern const char* const kDisplayLinear;   // "Display Linear"
extern const char* const kSRGBDisplay;     // "sRGB Display"
extern const char* const kGamma22Display;  // "Gamma 2.2 Display"
extern const char* const kGamma18Display;  // "Gamma 1.8 Display"
// The config's display colour space for a display encoding (gamma: 2.2 or 1.8, the displays
// it has); "" for a gamma it has no display for.
std::string display_space(Display d, double gamma);
extern const char* const kUntonemappedView;  // "Un-tone-mapped"
// The first view of every encoded display, where hosts land: "Photographic key 0.18"
extern const char* const kLandingView;
}  // namespace names

}  // namespace otm
