// Grade files: the adaptive part of a look for hosts without the plugin.
//
// Every adaptive look in the generated config reads its scale from one file,
//     FileTransform {src: $OTM_GRADES/<look id>_grade.clf}
// a CLF (Academy/ASC Common LUT Format v3) ProcessList with one diagonal <Matrix> holding the
// scale s, and the measured statistics in its <Info> metadata; just before it comes the look's
// dynamic property, a GradingPrimary (linear) exposure at 0. The config's `environment:` declares
// OTM_GRADES with the default `grades`, the shipped neutral grades beside config.ocio (each look's
// scale for reference_stats(): the behaviour of a look nobody measured). `analyze --write-grades
// DIR` writes the same files for one image; OTM_GRADES=DIR (environment or an OCIO context
// key/value) then gives oiiotool, Blender, Nuke, RV or ociodisplay that image's adaptive look.
//
// Why the grade is static and the dynamic property separate: OCIO 2.1 shares one processor
// between looks whose ops differ only in a dynamic value (its processor-cache fallback compares
// ops without their dynamic values), so in one host session "Photographic key 0.5" would take
// the value of "Photographic key 0.18". Static grades make each look's ops distinct.
//
// The plugin and a grade never both apply: LookProcessor reads the grade in effect (the file the
// config's current context resolves, OTM_GRADES included) and sets the dynamic exposure to
// measured - grade, so the result is the plugin's measurement whatever the grade.
#pragma once

#include "core/image.h"
#include "engine/temporal.h"
#include "operators/operator.h"
#include "plugin.h"

#include <OpenColorIO/OpenColorIO.h>

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace otm {

namespace OCIO = OCIO_NAMESPACE;

constexpr const char* kGradesVar = "OTM_GRADES";        // the context variable (a folder)
constexpr const char* kNeutralGradesDir = "grades";     // its default, relative to the config
constexpr const char* kShotVar = "SHOT";                // declared too, for OTM_GRADES=.../${SHOT}

// The grade file name of a look: "<id>_grade.clf" (look_scale_file writes its content)
std::string grade_file(const LookDef& look);

// One look's grade for one image.
struct LookGrade {
    LookDef look;
    plugin::Adaptation adaptation;  // what the plugin measures: exposure = log2(scale)
    double default_exposure = 0;    // the neutral grade's exposure (reference_stats())
    // The value to type into a host's scene-linear exposure control (ociodisplay, Blender's
    // view exposure, Nuke's viewer gain as 2^stops) with the neutral grades in effect.
    double viewer_exposure() const { return adaptation.exposure - default_exposure; }
};

// A look with a per-image curve (Operator::per_image_curve; package.h DynamicCurve) reads a second
// file beside its grade, FileTransform {src: $OTM_GRADES/<look id>_curve.clf}, on (x, y, L) in
// xyY: a camera log (CLF cameraLinToLog) whose linear segment passes x and y unchanged (slope 1
// below 2, offset 0) and whose log side takes log2 L from [lo, hi] stops into [0, 1], computed,
// not tabulated (a half-domain LUT would hold L at 65504, 16 stops above Lwa); then a 3-channel
// LUT1D, x and y the identity, L's channel the curve (package.h curve_table); the measured
// statistics in its <Info>. A file holds at most kCurveGradeNodes entries (under 64 KB as CLF text); the plugin
// puts its own LUT of kPluginCurveNodes in its place, in memory (LookProcessor::set_curve).
std::string curve_grade_file(const LookDef& look);  // "<id>_curve.clf"
// The CTF/CLF id of a grade file: transform_id of its name without the extension
std::string grade_transform_id(const std::string& file);
bool ends_with(const std::string& s, const std::string& tail);
bool has_curve_grade(const LookDef& look);
constexpr int kCurveGradeNodes = 1201;
constexpr int kPluginCurveNodes = 4097;
// The curve of setup `t` (resolved by the look's operator) as that file's transform
OCIO::GroupTransformRcPtr curve_grade_transform(const LookDef& look, const ToneSetup& t, int max_nodes,
                                                const std::string& description, const LookGrade* measured = nullptr,
                                                const std::string& source = "");

// A look's measurement as the temporal model smooths it across a shot (the frame-stats files'
// and the plan's `looks`): scale_stops (NaN where nothing was measured) and, for a look with a
// curve, its operator's adaptive values (the curve's nodes)
temporal::Target look_target(const LookDef& look, const plugin::Adaptation& a);
// The look's setup at planned values: the neutral setup (reference_stats()) with the target's
// adaptive values and scale set (temporal::apply_target's counterpart for a look), for the curve
// grade a plan writes per frame
ToneSetup look_setup(const LookDef& look, const temporal::Target& planned);

// Measures `img` (any primaries; converted to the config's Linear Rec.709 first, as
// `apply --engine ocio` does) for every adaptive ocio-tonemap look of `config`, in config order.
std::vector<LookGrade> measure_grades(const OCIO::ConstConfigRcPtr& config, const Image& img,
                                      std::optional<double> nits_per_unit = std::nullopt, int nthreads = 0);

// The grade as a CLF ProcessList: a Matrix of scale 2^exposure, with `description` and, when
// `measured` is given, the measured statistics in an <Info> element.
OCIO::GroupTransformRcPtr grade_transform(const LookDef& look, double exposure, const std::string& description,
                                          const LookGrade* measured = nullptr, const std::string& source = "");
std::string grade_clf_text(const OCIO::GroupTransformRcPtr& g);
// The exposure (log2 of the scale) of a grade file. Throws otm::Error naming the file if OCIO
// cannot read it or it is not a uniform scale.
double read_grade_exposure(const std::string& path);

// Writes DIR/<id>_grade.clf for each grade (DIR is created if absent; each file is written to a
// temporary name and renamed, so no partial file is left). Throws otm::Error naming the path.
// Returns the paths written.
std::vector<std::string> write_grades(const std::string& dir, const std::vector<LookGrade>& grades,
                                      const std::string& source);

// A warning for an image whose primaries an OCIO host will misread: OpenImageIO tags every EXR
// "Linear" (our alias of Linear Rec.709), so a file whose chromaticities attribute says ACES AP1
// or AP0 is taken as Rec.709 unless the host is told its colour space. Also warns when the
// declared `--working-space` contradicts the attribute. `hosts`: include the first (what an OCIO
// host will do). Lines end in '\n'; empty when there is nothing to say.
std::string primaries_warning(const std::string& path, const Image& img, std::optional<WorkingSpace> declared,
                              bool hosts = true);

// The grade file a look of `config` reads in the config's current context ($OTM_GRADES resolved,
// the environment or a host's context key included), and its exposure; path "" and exposure 0
// for a look without one. The dynamic property adds to it: the value to set is measured - exposure.
struct GradeInEffect {
    std::string path;
    double exposure = 0.0;
};
GradeInEffect grade_in_effect(const OCIO::ConstConfigRcPtr& config, const std::string& look);

// A look's measurement, as `analyze --json --look` prints it and Python's measure() returns it:
// name, operator, adaptive and viewer_exposure_stops (the value to set on the look's dynamic
// property: scale_stops minus grade_scale_stops, the grade in effect's); for an adaptive look also
// scale_stops (log2 of the look's scale), grade_scale_stops, scale, uses_absolute_luminance,
// nits_per_unit, calibration (plugin::calibration_line), robust_max and
// stats (engine/stats_json.h). `ad` is not read for a look that is not adaptive.
nlohmann::ordered_json look_measurement_json(const LookDef& look, const plugin::Adaptation& ad, double grade_exposure);

// Loads the OCIO config at `path`, throwing a one-line otm::Error "SOURCE: PATH: ..." that names
// where the path came from (`source`: "--config", "$OCIO", "bundled config"...): "is a directory;
// expected a config file (e.g. DIR/config.ocio)", "no such config file", "is not a regular file;
// expected a config file", or "cannot load (OCIO's message, its newlines as spaces)".
OCIO::ConstConfigRcPtr load_config_file(const std::string& path, const std::string& source);
// The same with source "--config", and "no such config file" for anything not a regular file.
OCIO::ConstConfigRcPtr load_config_file(const std::string& path);

}  // namespace otm
