// The common shape of a global tone-mapping operator, and the interface each one implements.
//
// Every operator in this project is, for one image, the map
//     L  = s * Y                          (s: the image-adaptive scale)
//     Ld = f(L)                           (f: the operator's tone curve, display-linear [0, 1])
//     C_d = (C_w / Y)^sat * Ld            (luminance-ratio colour, Reinhard 2002 sec. 3 / Schlick 1994)
//  or C_d = f(s * C_w)                    (per-channel variant)
// where Y is the luminance of the working-space RGB C_w.
//
// One operator lives in one folder, operators/<name>/, behind the `Operator` interface below:
// its options (docs and validation), the statistics it needs, how it resolves s and f against
// an image's statistics, f itself in double precision (the reference), its float block kernel
// (the fast path, tested against the reference), its looks, and the OCIO packaging of each
// look as a list of generic steps (ocio_tonemap/package.h). The engine, the config builder, the
// plugin, the auto policy, the bench and the CLI loop over the registry (ocio_tonemap/registry.h)
// and never switch on a particular operator.
#pragma once

#include "ocio_tonemap/stats.h"
#include "ocio_tonemap/package.h"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace otm {

class Operator;

// The registry's keys (operators/registry.cpp lists one entry per operator).
enum class OperatorId { Gamma, Normalize, Ward94, Reinhard, Night };
enum class WhiteMode { None, Value, Max, Auto };  // Reinhard 2002 eq. 4 L_white
// What happens to a display-linear channel above 1 (or below 0) after the colour step.
//   clip:        clamp each channel to [0, 1] (what every OCIO display does; the default)
//   scale:       divide RGB by its largest channel when above 1 (keeps hue and RGB ratios, dims)
//   desaturate:  blend toward the grey Ld until the largest channel is 1 (keeps luminance)
//   none:        leave display-linear values above 1 as they are (for --display linear EXRs
//                that another tool will grade; what pfstools writes)
enum class GamutPolicy { Clip, Scale, Desaturate, None };

constexpr double kInf = std::numeric_limits<double>::infinity();

// The options of every operator, with their defaults. Each operator documents and validates
// its own (Operator::options, Operator::validate); the CLI fills this from the command line.
struct Params {
    OperatorId op = OperatorId::Reinhard;
    double gamma = 2.2;                 // gamma: g in [1, 3]; also the `--display gamma` exponent
    double max_percentile = 99.9;       // normalize: Lmax percentile in (0, 100]; 100 = true maximum
    double ld_max = 100.0;              // ward94: display maximum luminance, cd/m^2, (0, 1e4]
    std::optional<double> nits_per_unit;  // ward94, night: cd/m^2 per scene unit, overrides the file
    double key = 0.18;                  // reinhard: key a in (0, 1]
    bool key_auto = false;              // reinhard: Reinhard 2002 JGT automatic key
    double delta = kDefaultDelta;       // log-average delta in (0, 1] (every log-average statistic)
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
    bool night_acuity = true;            // the acuity blur (spatial)
    // reinhard, ward94: local adaptation, a spatial step of the pipeline (ocio_tonemap/local.h)
    bool local = false;                  // --local
    int local_scales = 8;                // reinhard --scales, [1, 16] (Reinhard 2002 sec. 3.2)
    double local_phi = 8.0;              // reinhard --phi, [0, 64] (Reinhard 2002 sec. 3.2)
    double local_epsilon = 0.05;         // reinhard --epsilon, (0, 1] (Reinhard 2002 sec. 3.2)
    double adapt_radius = 0.5;           // ward94 --adapt-radius, Gaussian sigma (local.h)
    bool adapt_radius_degrees = true;    // adapt_radius in degrees of the --fov field, else pixels
};

// The operator resolved against one image's statistics: everything the per-pixel map needs.
struct ToneSetup {
    const Operator* op = nullptr;  // who resolved it: its curve, pre-map and kernel (nullptr: identity)
    double scale = 1.0;    // s, multiplies relative scene-linear values
    double white = kInf;   // L_white in scaled units (kInf: none); used by the operator's curve
    bool per_channel = false;
    double saturation = 1.0;
    GamutPolicy gamut = GamutPolicy::Clip;
    // Night map before the curve (operators/night/night.h); data for op->premap()
    bool night = false;
    double night_weight = 1.0;      // w of the mesopic blend
    double adaptation_nits = 0.0;   // La, cd/m^2
    Mat3 to_xyz = identity3(), from_xyz = identity3();  // working space <-> XYZ, set by the engine
    std::string explain;   // one line: how s and white were derived, with the numbers

    // The curve f (display-linear) and its inverse, as the resolving operator defines them.
    double curve(double L) const;
    double inverse_curve(double Ld) const;
};

// Calibration of relative scene values to cd/m^2 (ocio_tonemap/calibration.h).
struct Calibration {
    double nits_per_unit = 100.0;
    std::string source;
};

struct LookDef {
    std::string name;         // display name, no ',' or ':' (OCIO look-list separators)
    std::string id;           // file-name-safe id
    std::string description;  // names the paper and equation, and the default assumption
    Params params;
    // True for looks that encode for the display themselves (gamma correction): they sit under
    // the Raw display's Display Linear, not under an encoded display.
    bool display_encoded = false;
    // The operator that owns the look (registry); its package() gives the OCIO steps.
    const Operator& op() const;
    LookPackage package() const;
    bool adaptive() const;    // whether the package has a dynamic scale for the plugin to set
};

struct OptionDoc {
    std::string flag, default_value, range, help;
};

// One decision of the auto policy: what was chosen and why, with the numbers.
struct Decision {
    std::string name;    // "tone_curve", "burn_out", "night", "bloom", "key"
    std::string value;   // "normalize", "yes", "no", "0.146"...
    std::string reason;  // measured numbers against the threshold
};

// A named figure of a scene that an operator's policy computes (analyze prints each, and its
// --json has it under `key`), e.g. Reinhard's automatic key.
struct Figure {
    std::string key;    // JSON key, e.g. "auto_key"
    double value;
    std::string label;  // e.g. "auto key (Reinhard 2002 JGT)"
};

// What the auto policy knows of a scene before it picks an operator.
struct SceneFacts {
    const ImageStats& stats;
    const Calibration& calibration;
    double la_nits;     // adaptation luminance: log-average in cd/m^2
    double delta;       // the log-average's delta
};

// Float block kernel arguments: luminance weights, the clamp ceiling of the gamut policy.
struct KernelArgs {
    float wr, wg, wb;  // luminance weights
    float top;         // 1 (clip) or +Inf (none)
};

class Operator {
public:
    virtual ~Operator() = default;
    virtual OperatorId id() const = 0;
    virtual std::string name() const = 0;     // CLI name and the config's look-tag operator
    virtual std::string summary() const = 0;  // one line, with its citation
    virtual std::vector<OptionDoc> options() const = 0;
    // The parameters `--operator NAME` starts from (its own defaults, then the options given).
    virtual Params defaults() const
    {
        Params p;
        p.op = id();
        return p;
    }
    // True for an operator that is itself a display encoding (gamma correction): `apply` then
    // defaults to `--display gamma`, and its looks sit under the Raw display.
    virtual bool is_display_encoding() const { return false; }
    // Throws otm::Error naming the first of this operator's parameters out of range, e.g.
    //   "--key: 0 is out of range; expected 0 < key <= 1, or auto"
    virtual void validate(const Params&) const {}
    // Whether it needs the percentiles (p1, p99, robust max) or only the log-average, minimum
    // and maximum: percentiles cost a partial sort of every pixel.
    virtual bool needs_percentiles(const Params&) const { return false; }
    // Resolves s and f for these statistics (pure). Sets setup.op.
    virtual ToneSetup resolve(const Params&, const ImageStats&, const Calibration&) const = 0;
    // Resolves for the image itself, given its statistics: operators whose statistic is of a
    // mapped image (night) override; the default is resolve(p, stats, cal).
    virtual ToneSetup resolve_image(const Params& p, const Image& img, const ImageStats& stats,
                                    const Calibration& cal, int nthreads) const;
    // Whether resolve_image is resolve (the statistics of the scene as given suffice), so that a
    // frame can be measured and tone-mapped in bands without ever being whole in memory.
    virtual bool resolves_from_statistics() const { return true; }

    // The curve f in double precision (the reference) and its inverse: the scaled L with
    // f(L) = Ld, or +Inf when f never reaches Ld. Default: the identity (values above 1 clip).
    virtual double curve(const ToneSetup&, double L) const;
    virtual double inverse_curve(const ToneSetup&, double Ld) const;
    // Per-pixel map before the curve, on finite non-negative working-space RGB (night).
    virtual void premap(const ToneSetup&, double /*rgb*/[3]) const {}

    // The fast path: whether `fast_block` serves this setup (luminance-ratio colour, no pre-map).
    virtual bool has_fast_path(const ToneSetup& t) const;
    // Luminance-ratio tone mapping of n RGBA pixels `in` to `out` (no overlap) in float:
    // C_d = C k(L), k = f(L)/Y. big[i] := 1 where the float path cannot hold the pixel (s Y at
    // or above kFloatLimit: +Inf, overflow, a huge scale); the engine redoes those in double.
    // Returns whether any pixel is flagged. Default: the identity curve, k = s.
    virtual bool fast_block(const ToneSetup& t, const KernelArgs& a, const float* in, float* out, int n,
                            uint32_t* big) const;
    static constexpr float kFloatLimit = 1e18f;

    virtual std::vector<LookDef> looks() const = 0;
    // The look as OCIO steps (the config builder turns them into transforms and files).
    virtual LookPackage package(const LookDef&) const = 0;
    // This operator's fields of Params as JSON (the config's look tags) and back.
    virtual void params_to_json(const Params&, nlohmann::json&) const {}
    virtual void params_from_json(const nlohmann::json&, Params&) const {}

    // The auto policy: operators with a rank >= 0 are offered the scene in rank order; the
    // first that returns params is chosen. `log` receives the operator's decisions either way.
    virtual int auto_rank() const { return -1; }
    virtual std::optional<Params> auto_pick(const SceneFacts&, std::vector<Decision>& /*log*/) const
    {
        return std::nullopt;
    }
    // Figures of the scene this operator's policy reports whatever is chosen.
    virtual void scene_figures(const SceneFacts&, std::vector<Figure>& /*out*/) const {}
};

// The scene a look assumes when no plugin measured the image: log-average 0.18, maximum and
// robust maximum 1.0, calibrated at the default nits_per_unit. Looks' dynamic defaults come
// from resolve(params, reference_stats(), reference_calibration()).
ImageStats reference_stats();
Calibration reference_calibration();

// Throws otm::Error "FLAG: V is out of range; expected RANGE" unless `ok` (operators' validate()).
void check_range(bool ok, const std::string& flag, double v, const std::string& range);

// The GradingPrimary exposure (stops) that realises scale s: log2(s), finite for any s.
double exposure_for_scale(double s);

}  // namespace otm
