// The common shape of a global tone-mapping operator.
//
// Every operator in this project is, for one image, the map
//     L  = s * Y                          (s: the image-adaptive scale)
//     Ld = f(L)                           (f: the operator's tone curve, display-linear [0, 1])
//     C_d = (C_w / Y)^sat * Ld            (luminance-ratio colour, Reinhard 2002 sec. 3 / Schlick 1994)
//  or C_d = f(s * C_w)                    (per-channel variant)
// where Y is the luminance of the working-space RGB C_w. The exact engine (engine/tonemap.h)
// evaluates this in double precision per pixel; the OCIO config (ocio/config_builder.h)
// packages the very same s and f as a dynamic GradingPrimary exposure = log2(s) followed by a
// LUT of f, so both come from one definition per operator: operators/<name>/<name>.{h,cpp}.
#pragma once

#include "core/stats.h"

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace otm {

enum class OperatorId { Gamma, Normalize, Ward94, Reinhard, Night };
enum class WhiteMode { None, Value, Max, Auto };  // Reinhard 2002 eq. 4 L_white
enum class Curve { Identity, Reinhard };
// What happens to a display-linear channel above 1 (or below 0) after the colour step.
//   clip:        clamp each channel to [0, 1] (what every OCIO display does; the default)
//   scale:       divide RGB by its largest channel when above 1 (keeps hue and RGB ratios, dims)
//   desaturate:  blend toward the grey Ld until the largest channel is 1 (keeps luminance)
//   none:        leave display-linear values above 1 as they are (for --display linear EXRs
//                that another tool will grade; what pfstools writes)
enum class GamutPolicy { Clip, Scale, Desaturate, None };

constexpr double kInf = std::numeric_limits<double>::infinity();

// Every option of every operator, with its default. Ranges are checked by validate().
struct Params {
    OperatorId op = OperatorId::Reinhard;
    double gamma = 2.2;                 // gamma: g in [1, 3]; also the `--display gamma` exponent
    double max_percentile = 99.9;       // normalize: Lmax percentile in (0, 100]; 100 = true maximum
    double ld_max = 100.0;              // ward94: display maximum luminance, cd/m^2, (0, 1e4]
    std::optional<double> nits_per_unit;  // ward94: cd/m^2 per scene unit, overrides the file
    double key = 0.18;                  // reinhard: key a in (0, 1]
    bool key_auto = false;              // reinhard: Reinhard 2002 JGT automatic key
    double delta = kDefaultDelta;       // reinhard: log-average delta in (0, 1]
    WhiteMode white_mode = WhiteMode::None;
    double white = kInf;                // reinhard: L_white for WhiteMode::Value, > 0
    bool per_channel = false;           // reinhard: curve per RGB channel instead of luminance
    double saturation = 1.0;            // reinhard: colour exponent s in [0, 2]
    GamutPolicy gamut = GamutPolicy::Clip;
    // night: photographic curve (key, delta, white above) after the night map
    std::optional<double> night_weight;  // photopic weight w in [0, 1]; default from La (night.h)
    double night_noise = 0.0;            // std. dev. of seeded luminance noise, [0, 1]; 0 = off
    unsigned night_seed = 1;
    double fov_degrees = 60.0;           // horizontal field of view for the acuity blur, (0, 180)
    bool night_acuity = true;            // the plugin's acuity blur (spatial)
};

// The operator resolved against one image's statistics.
struct ToneSetup {
    double scale = 1.0;    // s, multiplies relative scene-linear values
    double white = kInf;   // L_white in scaled units (kInf: none)
    Curve curve = Curve::Identity;
    bool per_channel = false;
    double saturation = 1.0;
    GamutPolicy gamut = GamutPolicy::Clip;
    // Night map before the curve (operators/night/night.h)
    bool night = false;
    double night_weight = 1.0;      // w of the mesopic blend
    double adaptation_nits = 0.0;   // La, cd/m^2
    Mat3 to_xyz = identity3(), from_xyz = identity3();  // working space <-> XYZ, set by the engine
    std::string explain;   // one line: how s and white were derived, with the numbers
};

// Calibration of relative scene values to cd/m^2 (engine/calibration.h).
struct Calibration {
    double nits_per_unit = 100.0;
    std::string source;
};

// How a look is packaged as OCIO transforms (ocio/config_builder.cpp maps each to ops).
enum class LookShape {
    Exponent,             // per-channel L^(1/g): gamma correction
    Scale,                // dynamic exposure only (normalize, ward94)
    ScaleLuminanceCurve,  // dynamic exposure, then f on Y in xyY (chromaticity kept)
    ScaleRgbCurve,        // dynamic exposure, then f on each channel
    NightScotopicCurve,   // dynamic exposure, scotopic V in xyY, blue shift, f on V
};

struct LookDef {
    std::string name;         // display name, no ',' or ':' (OCIO look-list separators)
    std::string id;           // file-name-safe id
    std::string description;  // names the paper and equation, and the default assumption
    Params params;
    LookShape shape;
};

struct OptionDoc {
    std::string flag, default_value, range, help;
};

struct OperatorInfo {
    OperatorId id;
    std::string name;     // CLI name
    std::string summary;  // one line, with its citation
    std::vector<OptionDoc> options;
    std::function<ToneSetup(const Params&, const ImageStats&, const Calibration&)> setup;
    std::function<std::vector<LookDef>()> looks;
};

// The registry: every operator, in a fixed order (operators/registry.cpp).
const std::vector<OperatorInfo>& operators();
const OperatorInfo& operator_info(OperatorId id);
const OperatorInfo* find_operator(const std::string& name);
// Every look of every operator, in registry order.
std::vector<LookDef> all_looks();

// The scene a look assumes when no plugin measured the image: log-average 0.18, maximum and
// robust maximum 1.0, calibrated at the default nits_per_unit. Looks' dynamic defaults come
// from setup(params, reference_stats(), reference_calibration()).
ImageStats reference_stats();
Calibration reference_calibration();

// Whether the operator needs the percentiles (p1, p99, robust max) or only the log-average,
// minimum and maximum: percentiles cost a partial sort of every pixel.
bool needs_percentiles(const Params& p);

// Throws otm::Error naming the first parameter out of range, e.g.
//   "--key: 0 is out of range; expected 0 < key <= 1"
void validate(const Params& p);

// The operator's tone curve f (display-linear). `white` is used by Curve::Reinhard only.
double tone_curve(Curve c, double L, double white);
// Its inverse: the scaled L with f(L) = Ld, or +Inf when the curve never reaches Ld
// (Reinhard eq. 3 for Ld >= 1). Reinhard eq. 4 inverted: L^2/W^2 + (1 - Ld) L - Ld = 0.
double inverse_tone_curve(Curve c, double Ld, double white);

}  // namespace otm
