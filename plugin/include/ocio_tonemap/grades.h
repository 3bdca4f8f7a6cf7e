// Grade files: the adaptive part of a look for hosts without the plugin.
//
// Every adaptive look in the generated config reads its scale from one file,
//     FileTransform {src: $OTM_GRADES/<look id>_scale.ctf}
// a CTF v2 GradingPrimary (style linear) whose Exposure master is log2(scale) and which is the
// look's dynamic property (DynamicParameter PRIMARY). The config's `environment:` declares
// OTM_GRADES with the default `grades`, the shipped neutral grades beside config.ocio (each look's
// scale for reference_stats(): the behaviour of a look nobody measured). `analyze --write-grades
// DIR` writes the same files for one image; OTM_GRADES=DIR (environment or an OCIO context
// key/value) then gives oiiotool, Blender, Nuke, RV or ociodisplay that image's adaptive look.
//
// The plugin and a grade never both apply, because they are the same operator: the file's
// exposure is only the dynamic property's starting value. LookProcessor::adapt() replaces it
// with the plugin's measurement; LookProcessor::grade_exposure() says what the file held.
#pragma once

#include "ocio_tonemap/image.h"
#include "ocio_tonemap/operator.h"
#include "ocio_tonemap/plugin.h"

#include <OpenColorIO/OpenColorIO.h>

#include <optional>
#include <string>
#include <vector>

namespace otm {

namespace OCIO = OCIO_NAMESPACE;

constexpr const char* kGradesVar = "OTM_GRADES";        // the context variable (a folder)
constexpr const char* kNeutralGradesDir = "grades";     // its default, relative to the config

// The grade file name of a look: "<id>_scale.ctf"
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

// Measures `img` (any primaries; converted to the config's Linear Rec.709 first, as
// `apply --engine ocio` does) for every adaptive ocio-tonemap look of `config`, in config order.
std::vector<LookGrade> measure_grades(const OCIO::ConstConfigRcPtr& config, const Image& img,
                                      std::optional<double> nits_per_unit = std::nullopt, int nthreads = 0);

// The grade as a CTF ProcessList: a dynamic GradingPrimary (linear) of `exposure` stops, with
// `description` and, when `stats` is given, the measured statistics in an <Info> element.
OCIO::GroupTransformRcPtr grade_transform(const LookDef& look, double exposure, const std::string& description,
                                          const LookGrade* measured = nullptr, const std::string& source = "");
std::string grade_ctf_text(const OCIO::GroupTransformRcPtr& g);

// Writes DIR/<id>_scale.ctf for each grade (DIR is created if absent; each file is written to a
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

// Loads an OCIO config, throwing otm::Error "--config: PATH: ..." in one line on failure.
OCIO::ConstConfigRcPtr load_config_file(const std::string& path);

}  // namespace otm
