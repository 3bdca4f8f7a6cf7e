// The OCIO adapter: generates the config from the operator registry (operators/registry.h),
// so the config and the engine share one definition per operator.
//
// Each look is its operator's package(): a list of generic steps (operators/package.h) that
// this file turns into transforms, the same for every operator:
//   ClampNegative  RangeTransform min 0        Exponent  ExponentTransform, negatives clamp
//   DynamicScale   FileTransform <id>_dynamic.ctf, then FileTransform $OTM_GRADES/<id>_grade.clf,
//                  the look's grade (grades.h): a CLF Matrix of the scale s (default
//                  grades/, the neutral grades: s for reference_stats()). The first is a CTF v2 GradingPrimary
//                  (style linear) at exposure 0 with a DynamicParameter PRIMARY, which the plugin
//                  sets to its measurement minus the grade (a GradingPrimary, so a host's own
//                  DYNAMIC_PROPERTY_EXPOSURE does not clash; a CTF, because the config's YAML
//                  cannot hold a dynamic GradingPrimary). Inline (Packaging::files false): the
//                  GradingPrimary alone, at the default or Packaging::exposure
//   Matrix         MatrixTransform             ToxyY / FromxyY  FixedFunction XYZ_TO_xyY
//   HalfLut        FileTransform curve_<id>.ctf: a half-domain LUT1D, one entry per half-float
//                  code: exact at every half value, linear between adjacent codes for float
//                  input, clamped above 65504
// Every look's description ends with a tag line, "ocio-tonemap-look: {JSON}", that names its
// operator and parameters: the plugin recognises looks from the config itself by it.
#pragma once

#include "operators/operator.h"

#include <OpenColorIO/OpenColorIO.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace otm {

namespace OCIO = OCIO_NAMESPACE;

// Default exposure of a look: the stops of its dynamic scale for reference_stats() (0 if none).
double look_default_exposure(const LookDef& look);

// How look_transform() builds a look: with FileTransforms into the config's `luts` folder (the
// config), or inline; with half-domain LUTs, or a log2 shaper + N-entry LUT (the benchmark's
// LUT methods; LUTs on logarithms keep the half domain); with the default exposure or another.
enum class LutMethod { HalfDomain, Shaper };
struct Packaging {
    bool files = true;
    LutMethod lut = LutMethod::HalfDomain;
    int shaper_size = 4096;
    std::optional<double> exposure;  // inline only: the dynamic scale's value, stops
};
OCIO::TransformRcPtr look_transform(const LookDef& look, const Packaging& packaging = {});

// The look's tag line, the last line of its description in the config.
constexpr const char* kLookTagPrefix = "ocio-tonemap-look: ";
std::string look_tag(const LookDef& look);

// Recognises an ocio-tonemap look in any config (ours, or one a studio merged our looks into)
// by its tag line: its operator and parameters. Throws otm::Error "--look: unknown look 'X';
// expected one of 'A', ..." (the config's tagged looks) for a look that is absent or not ours.
LookDef recognise_look(const OCIO::ConstConfigRcPtr& config, const std::string& name);
// The names of the config's ocio-tonemap looks, in config order.
std::vector<std::string> tagged_looks(const OCIO::ConstConfigRcPtr& config);

// The config in memory; its FileTransforms name files in the `luts` search path.
OCIO::ConfigRcPtr make_config();
// The config with Blender's colour-space names (naming.h blender_names: "Linear", "sRGB",
// "Non-Color", ...), our names as their aliases: a Blender script's
// `colorspace_settings.name = 'Non-Color'` needs a colour space of that name, not an alias.
// The same transforms, looks, views and files; written beside the config as config_blender.ocio.
OCIO::ConfigRcPtr blender_named(const OCIO::ConstConfigRcPtr& config);
// The same for any config: each colour space `from` renamed `to` (`from` its alias), Non-Color a
// copy of `data_space` after it, roles, looks' process spaces and views by the new names; `name`
// the config's name
OCIO::ConfigRcPtr blender_named(const OCIO::ConstConfigRcPtr& config,
                                const std::vector<std::pair<std::string, std::string>>& renames,
                                const std::string& data_space, const std::string& name);

// The files the config reads, by path relative to its folder ("luts/curve_reinhard_Y.ctf",
// "grades/normalize_grade.clf") with their content.
std::map<std::string, std::string> config_files();

// Writes DIR/config.ocio, DIR/config_blender.ocio (blender_named), DIR/luts/*.ctf and the
// neutral grades DIR/grades/*.ctf. Throws otm::Error on I/O failure.
void write_config(const std::string& dir);

}  // namespace otm
