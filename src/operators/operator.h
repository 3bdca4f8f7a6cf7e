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
// look as a list of generic steps (operators/package.h). The engine, the config builder, the
// plugin, the auto policy, the bench and the CLI loop over the registry (operators/registry.h)
// and never switch on a particular operator.
#pragma once

#include "core/stats.h"
#include "operators/adaptive.h"
#include "operators/package.h"
#include "util/names.h"

#include <nlohmann/json_fwd.hpp>

#include <algorithm>
#include <any>
#include <array>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <typeinfo>
#include <vector>

namespace otm {

class Operator;

// What happens to a display-linear channel above 1 (or below 0) after the colour step.
//   clip:        clamp each channel to [0, 1] (what every OCIO display does; the default)
//   scale:       divide RGB by its largest channel when above 1 (keeps hue and RGB ratios, dims)
//   desaturate:  blend toward the grey Ld until the largest channel is 1 (keeps luminance)
//   none:        leave display-linear values above 1 as they are (for --display linear EXRs
//                that another tool will grade; what pfstools writes)
enum class GamutPolicy { Clip, Scale, Desaturate, None };
const Names<GamutPolicy>& gamut_names();  // clip, scale, desaturate, none (--gamut)

constexpr double kInf = std::numeric_limits<double>::infinity();

// The options an operator owns are its own type, defined in its folder beside its maths (e.g.
// ReinhardOptions in operators/reinhard/reinhard.h). Params holds the operator's id, the options
// every operator and the pipeline's steps share, and one value of the operator's own type.
// Hosts and the CLI set options by flag (set_options, operators/registry.h) or by the look
// tags' JSON (Operator::params_from_json); code that knows the operator uses own<T>().
struct Params {
    // The operator, by its registry name (Operator::name(); operators/registry.cpp lists them)
    std::string op = "reinhard";
    // Shared by every operator and by the pipeline's steps
    double gamma = 2.2;                   // the `--display gamma` exponent, and the gamma operator's g, [1, 3]
    double delta = kDefaultDelta;         // log-average delta in (0, 1] (every log-average statistic)
    std::optional<double> nits_per_unit;  // cd/m^2 per scene unit, (0, 1e9]; overrides the file
    double fov_degrees = 60.0;            // horizontal field of view, (0, 180) degrees: the viewing geometry
                                          // of night's acuity blur and of angular radii (ward94 --local)
    bool local = false;                   // the local-adaptation step (engine/local.h), where
                                          // the operator has one (Operator::has_local)
    GamutPolicy gamut = GamutPolicy::Clip;

    // The operator's own options: those held, else (first use) its type's defaults. Throws
    // otm::Error when another operator's type is held (a Params whose `op` was changed by hand
    // after its options were set).
    template <class T>
    T& own();
    template <class T>
    const T& own() const;
    // Replaces the options held by `v` (an operator composing another's, e.g. night's curve)
    template <class T>
    void set_own(T v)
    {
        own_ = std::move(v);
    }

private:
    std::any own_;
    [[noreturn]] static void wrong_own(const char* held, const char* wanted);
};

template <class T>
T& Params::own()
{
    if (!own_.has_value())
        own_.emplace<T>();
    if (T* t = std::any_cast<T>(&own_))
        return *t;
    wrong_own(own_.type().name(), typeid(T).name());
}

template <class T>
const T& Params::own() const
{
    static const T defaults{};
    if (!own_.has_value())
        return defaults;
    if (const T* t = std::any_cast<T>(&own_))
        return *t;
    wrong_own(own_.type().name(), typeid(T).name());
}

// What a command line (or a host) gives for options: the value of a flag, where given. Numbers
// must parse completely; errors name the flag ("--key: 'x' is not a number"). Each read marks
// the flag as used, so that a caller can refuse options that no one read (read()).
class OptionValues {
public:
    virtual ~OptionValues() = default;
    // The text of a valued option, where given
    virtual std::optional<std::string> text(const std::string& flag) const = 0;
    // Whether a flag without a value is given
    virtual bool given(const std::string& flag) const = 0;
    std::optional<std::string> str(const std::string& flag) const;
    bool flag(const std::string& flag) const;
    std::optional<double> num(const std::string& flag) const;
    std::optional<int> integer(const std::string& flag) const;
    // Sets `field` to the option's value where given (an int field takes an integer)
    void set(const std::string& flag, double& field) const;
    void set(const std::string& flag, std::optional<double>& field) const;
    void set(const std::string& flag, int& field) const;
    // The flags read so far, through any of the above
    const std::vector<std::string>& read() const { return read_; }

private:
    void mark(const std::string& flag) const;
    mutable std::vector<std::string> read_;
};

// Options as text by flag, as on the command line: {{"--key", "0.5"}, {"--white", "max"}} and
// flags without a value {"--per-channel"} (hosts, tests, the bench; registry.h make_params).
class OptionMap final : public OptionValues {
public:
    explicit OptionMap(std::initializer_list<std::pair<const std::string, std::string>> values = {},
                       std::initializer_list<std::string> flags = {})
        : values_(values), flags_(flags)
    {
    }
    OptionMap(std::map<std::string, std::string> values, std::vector<std::string> flags)
        : values_(std::move(values)), flags_(std::move(flags))
    {
    }
    std::optional<std::string> text(const std::string& flag) const override
    {
        const auto it = values_.find(flag);
        return it == values_.end() ? std::nullopt : std::optional<std::string>(it->second);
    }
    bool given(const std::string& flag) const override
    {
        return std::find(flags_.begin(), flags_.end(), flag) != flags_.end();
    }
    // Adds (or replaces) a valued option, and a flag without a value
    void put(const std::string& flag, const std::string& text) { values_[flag] = text; }
    void put_flag(const std::string& flag)
    {
        if (!given(flag))
            flags_.push_back(flag);
    }
    const std::map<std::string, std::string>& values() const { return values_; }
    const std::vector<std::string>& flags() const { return flags_; }

private:
    std::map<std::string, std::string> values_;
    std::vector<std::string> flags_;
};

// The state of the viewer's eye that an operator resolved (CIE 191:2010 photopic, mesopic and
// scotopic vision; core/vision.h)
struct ViewerAdaptation {
    bool modelled = false;          // the operator models it (its premap blends rod and cone vision)
    double la_nits = 0.0;           // the adaptation luminance La, cd/m^2
    double photopic_weight = 1.0;   // w of the mesopic blend: 1 photopic (the identity), 0 scotopic
    bool weight_from_frame = false;  // w from La (temporal adaptation smooths it), not given by the user
};

// The operator resolved against one image's statistics: everything the per-pixel map needs.
struct ToneSetup {
    const Operator* op = nullptr;  // who resolved it: its curve, pre-map and kernel (nullptr: identity)
    double scale = 1.0;    // s, multiplies relative scene-linear values
    double white = kInf;   // L_white in scaled units (kInf: none); used by the operator's curve
    bool per_channel = false;
    double saturation = 1.0;
    GamutPolicy gamut = GamutPolicy::Clip;
    // Whether the frame's statistics gave the white (e.g. Reinhard's `max` and `auto` modes), not
    // the user: temporal adaptation smooths it across a shot (engine/temporal.h)
    bool white_from_frame = false;
    // The viewer's adaptation, for an operator that models it (night): the pipeline's acuity
    // step reads it, temporal adaptation smooths it, the operator's premap() uses it.
    ViewerAdaptation viewer;
    // Constants of the operator's curve that do not adapt and that only its curve and kernel read
    // (Drago's bias exponent), by index as the operator defines them
    std::array<double, 4> shape{};
    // A per-image curve's nodes, as the operator that resolved it defines them (histogram
    // adjustment's range and cumulative distribution); temporal adaptation smooths them through
    // the operator's adaptive values
    std::vector<double> nodes;
    Mat3 to_xyz = identity3(), from_xyz = identity3();  // working space <-> XYZ for premap(), set by the engine
    std::string explain;   // one line: how s and white were derived, with the numbers

    // The curve f (display-linear) and its inverse, as the resolving operator defines them.
    double curve(double L) const;
    double inverse_curve(double Ld) const;
};

// Calibration of relative scene values to cd/m^2 (engine/calibration.h).
struct Calibration {
    double nits_per_unit = 100.0;
    std::string source;
    bool assumed = false;  // the default: nothing (option, file) gave the image's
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

// One of an operator's options, as the usage text, `list` and the refusal of another operator's
// options read it (the CLI's option tables take flag and metavar as they are).
struct OptionDoc {
    std::string flag;     // "--key"; for a note row, the options it documents: "--key, --delta, --white"
    std::string metavar;  // "A|auto"; empty for a flag without a value (and for a note)
    std::string default_value, range, help;
    bool note = false;    // a row about other operators' options (night's "as reinhard"), which no one gives
    // "--key A|auto"
    std::string usage() const { return metavar.empty() ? flag : flag + " " + metavar; }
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
    virtual std::string name() const = 0;     // registry key, CLI name and the config's look-tag operator
    virtual std::string summary() const = 0;  // one line, with its citation
    virtual std::vector<OptionDoc> options() const = 0;
    // The parameters `--operator NAME` starts from (its own defaults, then the options given).
    virtual Params defaults() const
    {
        Params p;
        p.op = name();
        return p;
    }
    // True for an operator that is itself a display encoding (gamma correction): `apply` then
    // defaults to `--display gamma`, and its looks sit under the Raw display.
    virtual bool is_display_encoding() const { return false; }
    // The inverse of set_options: into `out`, the options that set p's own fields to their values
    // (numbers exactly, fmt_full). registry.h options_of adds the shared ones; make_params(name(),
    // options_of(p)) gives p back (tests run each look's parameters through the CLI this way).
    virtual void own_options(const Params& /*p*/, OptionMap& /*out*/) const {}
    // Reads its own options (those of options()) from `v` into p.own<its type>(); the shared
    // ones (Params' fields) are read by set_options (registry.h). Throws otm::Error naming the
    // option for a value that does not parse.
    virtual void set_options(const OptionValues& /*v*/, Params& /*p*/) const {}
    // Throws otm::Error naming the first of this operator's parameters out of range, e.g.
    //   "--key: 0 is out of range; expected 0 < key <= 1, or auto"
    virtual void validate(const Params&) const {}
    // The statistics it needs: percentiles (p1, p99, robust max) cost a partial sort of every
    // pixel, so they are off unless asked for; and the robust maximum's percentile.
    virtual void request_statistics(const Params&, StatsOptions&) const {}
    // Whether its result depends on absolute luminance (cd/m^2: Calibration), not only on
    // relative values: a host must then say what scene value 1.0 is, or the default is assumed
    virtual bool uses_absolute_luminance() const { return false; }
    // Whether its curve is drawn from the whole image (a histogram), not from a few statistics:
    // `analyze` then resolves it at its defaults and prints the curve
    virtual bool per_image_curve() const { return false; }
    // Where a per-image curve may bend, for a LUT whose nodes fall on those points (package.h
    // curve_table): [lo, hi] in ln L split into `intervals` equal ones, the curve smooth inside
    // each, linear in L below lo (f(L) = f(e^lo) L / e^lo) and constant above hi; none for a
    // curve drawn from a few statistics
    struct CurveGrid {
        double lo = 0, hi = 0;  // ln L
        int intervals = 1;
    };
    virtual std::optional<CurveGrid> curve_grid(const ToneSetup&) const { return std::nullopt; }
    // Whether it has a local-adaptation variant (Params::local; engine/local.h)
    virtual bool has_local() const { return false; }
    // Whether the operator is a spatial step by default (defaults().local: gradient-domain
    // compression); its global form is then `--global`, and it has no separate local candidate.
    bool spatial_by_default() const { return has_local() && defaults().local; }
    // The widest neighbourhood its local variant adapts over, in pixels of a frame `width` wide:
    // regions wider than this keep the global curve's tone inside them (0: no local variant;
    // +Inf: every scale of the frame, as a gradient-domain pyramid). The auto policy compares
    // it with the scene's wide regions (engine/local.h, advise_local).
    virtual double local_reach_px(const Params&, int /*width*/) const { return 0.0; }
    // A Gaussian neighbourhood's width for local_reach_px: +-2 sigma, 95.4 % of its weight.
    static constexpr double kGaussianReachSigmas = 4.0;
    // The local variant, for local_adapt (engine/local.h). Its input is the frame's
    // luminance times local_luminance_scale(t) (w x h, row-major, finite, >= 0): Reinhard's
    // dodging-and-burning works on the scaled L of eq. 2, Ward's on relative Y (scale 1). It
    // writes the display luminance Ld per pixel, and scale_map (when given and the variant has
    // one: Reinhard's s_m index per pixel), and returns one line saying what ran, with numbers.
    virtual double local_luminance_scale(const ToneSetup&) const { return 1.0; }
    virtual std::string local_luminance(const Params&, const ToneSetup&, const ImageStats&, const Calibration&,
                                        const std::vector<double>& Y, int w, int h, std::vector<double>& Ld,
                                        std::vector<uint8_t>* scale_map, int nthreads) const;
    // Its own spatial step on the scene-linear image, after the statistics and before bloom
    // (night: the acuity blur and the noise, operators/night/acuity.h), for the setup it
    // resolved; returns one line for the log, or nothing when it has no step or it did not run.
    virtual std::optional<std::string> spatial_step(const Params&, const ToneSetup&, Image& /*img*/,
                                                    int /*nthreads*/) const
    {
        return std::nullopt;
    }
    // Resolves s and f for these statistics (pure). Sets setup.op.
    virtual ToneSetup resolve(const Params&, const ImageStats&, const Calibration&) const = 0;
    // Resolves for the image itself, given its statistics: operators whose statistic is of a
    // mapped image (night) override; the default is resolve(p, stats, cal).
    virtual ToneSetup resolve_image(const Params& p, const Image& img, const ImageStats& stats,
                                    const Calibration& cal, int nthreads) const;
    // Whether resolve_image is resolve (the statistics of the scene as given suffice), so that a
    // frame can be measured and tone-mapped in bands without ever being whole in memory.
    virtual bool resolves_from_statistics() const { return true; }

    // Its image-adaptive values beyond the scale (operators/adaptive.h), as this setup resolved
    // them: each of its keys always, NaN where the user fixed the value rather than the frame.
    // Temporal adaptation smooths them across a shot; the frame-stats files and the plan carry them.
    virtual AdaptiveValues adaptive_values(const ToneSetup&) const { return {}; }
    // Sets the setup's fields from `v` (planned values); an absent or non-finite value leaves its
    // field. Returns what it set for the log ("Lwhite 32"), or "" when nothing.
    virtual std::string set_adaptive_values(ToneSetup&, const AdaptiveValues& /*v*/) const { return {}; }

    // The curve f in double precision (the reference) and its inverse: the scaled L with
    // f(L) = Ld, or +Inf when f never reaches Ld. An operator whose map is its scale alone
    // derives from ScaleOnlyOperator (below), which gives the identity.
    virtual double curve(const ToneSetup&, double L) const = 0;
    virtual double inverse_curve(const ToneSetup&, double Ld) const = 0;
    // Per-pixel map before the curve, on finite non-negative working-space RGB (night).
    virtual void premap(const ToneSetup&, double /*rgb*/[3]) const {}

    // The fast path: whether `fast_block` serves this setup. None unless the operator gives a
    // kernel: the default is false, so the engine runs the reference for an operator that has
    // no fast_block of its own. An operator with a kernel usually returns
    // luminance_ratio_setup(t) (luminance-ratio colour, no pre-map).
    virtual bool has_fast_path(const ToneSetup&) const { return false; }
    // Luminance-ratio tone mapping of n RGBA pixels `in` to `out` (no overlap) in float:
    // C_d = C k(L), k = f(L)/Y. big[i] := 1 where the float path cannot hold the pixel (s Y at
    // or above kFloatLimit: +Inf, overflow, a huge scale); the engine redoes those in double.
    // Returns whether any pixel is flagged. Called only where has_fast_path(t); the default
    // throws (an operator that claims a fast path gives its kernel).
    virtual bool fast_block(const ToneSetup& t, const KernelArgs& a, const float* in, float* out, int n,
                            uint32_t* big) const;
    // Whether a setup is one the luminance-ratio kernels serve: one luminance ratio for the
    // three channels (not per channel) and no saturation exponent.
    static bool luminance_ratio_setup(const ToneSetup& t);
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
    // The options the user gave that the auto policy keeps when it picks this operator (those
    // it does not choose itself, e.g. night's noise and seed): from `given` into `picked`.
    virtual void keep_under_auto(const Params& /*given*/, Params& /*picked*/) const {}
};

// An operator whose map is its image-adaptive scale alone (Ld = s Y: normalisation, Ward
// 1994, gamma's linear part): the identity curve, its inverse, and the float kernel k = s.
class ScaleOnlyOperator : public Operator {
public:
    double curve(const ToneSetup&, double L) const override;
    double inverse_curve(const ToneSetup&, double Ld) const override;
    bool has_fast_path(const ToneSetup& t) const override { return luminance_ratio_setup(t); }
    bool fast_block(const ToneSetup& t, const KernelArgs& a, const float* in, float* out, int n,
                    uint32_t* big) const override;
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
