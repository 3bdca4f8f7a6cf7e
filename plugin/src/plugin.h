// ocio-tonemap plugin: the image-adaptive half of our OCIO looks.
//
// OCIO processes one pixel at a time and cannot measure an image. Every adaptive look in
// ocio/config.ocio has a grade file (a static scale, $OTM_GRADES, grades.h) and
// then a GradingPrimary dynamic property (DYNAMIC_PROPERTY_GRADING_PRIMARY,
// style linear) whose exposure multiplies by 2^exposure. This library measures the statistic
// the look's operator needs (the operator registry says which: log-average for photographic,
// log-average in cd/m^2 for Ward 1994, robust maximum for normalisation), turns it into the
// exposure log2(s), and sets it on a CPU processor, without rebuilding the processor.
// Looks are recognised from the config itself: each of ours ends its description with a tag
// line naming its operator and parameters (config_builder.h), so a regenerated, renamed
// or merged config works without a rebuild of the host.
//
// Host use, in a few lines:
//     auto config = OCIO::Config::CreateFromFile("ocio/config.ocio");
//     otm::plugin::LookProcessor lp(config, "Photographic key 0.18", "Linear Rec.709", "sRGB Display");
//     lp.adapt(image);      // measure and set the dynamic exposure
//     lp.apply(image);      // multi-threaded over scanlines
//
// Thread and image safety: each LookProcessor owns its processor, built with the config's
// processor cache off, so two images (or two threads with two LookProcessors) never share a
// dynamic value (OCIO 2.1's processor cache hands equal processors one shared dynamic property).
// adapt(), set_exposure() and set_curve() must not overlap apply() on the same LookProcessor. A
// look with a per-image curve gets a new processor at each adapt() / set_curve(): processor()
// and cpu() handles taken before (a host's GPU shader) show the previous curve.
#pragma once

#include "core/image.h"
#include "engine/calibration.h"
#include "operators/operator.h"

#include <OpenColorIO/OpenColorIO.h>

#include <string>

namespace otm::plugin {

namespace OCIO = OCIO_NAMESPACE;

// The largest dynamic exposure, in stops, either way: OCIO multiplies float pixels by 2^stops,
// and 2^126 is the largest power of two whose reciprocal is a normal float (the engine's scales
// are clamped there too, exposure_for_scale). An image that needs more than +126 (its luminance
// all below about 1e-38, e.g. 1e-40 through Normalize) cannot go through a float OCIO chain:
// the plugin refuses it instead of a darkened picture (the exact engine maps it in double).
// Below -126 the exposure is clamped: only values beyond 2^126 times the look's white clip.
constexpr double kMaxDynamicStops = 126.0;
// Throws otm::Error "WHAT: STOPS is out of range; expected -126 <= stops <= 126 ..." otherwise
void check_dynamic_stops(double stops, const std::string& what);
// Sets the master exposure (stops) of a look's dynamic GradingPrimary property (linear style):
// the one place that writes it, for the plugin, the host API, the benchmarks and the tests' CPU
// and GPU harnesses. Throws otm::Error for a property of another type or stops beyond
// kMaxDynamicStops.
void set_dynamic_exposure(OCIO::DynamicPropertyRcPtr dp, double stops);
// What the look's dynamic exposure is set to so that it and the look's grade (applied after it,
// `grade_stops`) together make the measured exposure: the measurement replaces the grade, the
// two never compound.
inline double dynamic_value_for(double measured_stops, double grade_stops) { return measured_stops - grade_stops; }

struct Adaptation {
    // Some finite pixel with Y > 0 was measured. A frame without one (all NaN, all Inf, all 0)
    // carries no measurement: the look keeps its grade (a dynamic value of 0)
    bool measured = true;
    double exposure = 0.0;  // stops: the dynamic value, log2(scale), within kMaxDynamicStops
    double needed = 0.0;    // log2(scale) unclamped: beyond kMaxDynamicStops the look cannot show the image
    ToneSetup setup;        // scale and white, as the exact engine resolves them
    ImageStats stats;
    Calibration calibration;
};

// Measures `img` for `look` (delta, percentile and calibration as the look's params say).
// check_applicable(a, look) throws where a look cannot apply the measured exposure (`needed`
// beyond kMaxDynamicStops), naming the look and the stops.
Adaptation measure(const Image& img, const LookDef& look, std::optional<double> nits_per_unit = std::nullopt,
                   int nthreads = 0);
void check_applicable(const Adaptation& a, const std::string& look);

// A message of the shared code as the C++ API and Python give it: without the CLI's flag name
// ("--look: unknown look 'X'" -> "look: unknown look 'X'", "--look 'X': ..." -> "look 'X': ...",
// "--adapt-down: ..." -> "adapt_down: ...", the setting's name in the API, also where the rest of
// the message names it between spaces)
std::string api_message(const std::string& message);
// measure() for a host (the C++ API, Python): `img` in the config's colour space `source`
// converted to the look's process space first ("" or the process space itself: as is), and the
// calibration described without command-line names ("nits_per_unit 250 cd/m^2 (given)").
// Throws otm::Error "source_colorspace: ..." for a colour space the config lacks.
Adaptation measure_for_host(const OCIO::ConstConfigRcPtr& config, Image img, const LookDef& look,
                            const std::string& source, std::optional<double> nits_per_unit, int nthreads = 0);
// The calibration a measurement used, in one line: its source, and for a look whose operator
// works in absolute luminance (Operator::uses_absolute_luminance) on the assumed default, that it
// was assumed. The same words from every caller (CLI, C++, Python).
std::string calibration_line(const LookDef& look, const Calibration& c);

// Replaces, in `cfg`, the curve file of a look with a per-image curve (grades.h
// curve_grade_file) with the curve of `t` as an in-memory LUT of `nodes` entries (or replaces the
// curve an earlier call put there). Returns the scaled L the curve maps to display white (at least
// 65504). Throws otm::Error when the look reads no curve file.
double replace_curve(const OCIO::ConfigRcPtr& cfg, const LookDef& look, const ToneSetup& t, int nodes);
// A copy of `config` for one processor: processor cache off (dynamic values are never shared),
// the default view transform kept (OCIO 2.1.2's copy drops it)
OCIO::ConfigRcPtr own_config(const OCIO::ConstConfigRcPtr& config);

class LookProcessor {
public:
    // Builds src -> (look) -> dst. Throws otm::Error if the config lacks the look or spaces, or
    // the look is not an ocio-tonemap look.
    LookProcessor(OCIO::ConstConfigRcPtr config, const std::string& look, const std::string& src,
                  const std::string& dst, OCIO::OptimizationFlags flags = OCIO::OPTIMIZATION_DEFAULT);

    const LookDef& look() const { return look_; }
    // True when the processor kept the look's dynamic property (false for gamma looks, or
    // when optimisation flags such as OPTIMIZATION_DRAFT stripped it).
    bool is_adaptive() const { return bool(dynamic_); }
    // Sets the look's exposure, log2 of its scale, to `stops` in all: the dynamic property
    // becomes stops - grade_exposure(), so the grade in effect never adds to it. Throws
    // otm::Error if the processor has no dynamic property.
    void set_exposure(double stops);
    // The look's exposure in all: grade_exposure() + dynamic_value().
    double exposure() const;
    // The exposure of the look's grade file (grades.h) in effect when the processor
    // was built: the neutral grade's (the look's default) or, with OTM_GRADES set in the
    // environment or the config's context, the grade `analyze --write-grades` measured. 0 for a
    // look without a grade file (inline packaging). adapt() replaces it, it never multiplies.
    double grade_exposure() const { return grade_exposure_; }
    // The raw value of the dynamic property (stops, with the grade: exposure() in all).
    double dynamic_value() const;
    // The file the look's grade was read from ("" for a look without one).
    const std::string& grade_path() const { return grade_path_; }
    // True for a look with a per-image curve (histogram adjustment): besides the exposure, the
    // curve of its grade file $OTM_GRADES/<id>_curve.clf (grades.h), which adapt() replaces.
    bool has_curve() const { return curve_; }
    // Replaces the look's curve file with the curve of `t` (a setup its operator resolved, e.g.
    // adapt()'s) as an in-memory LUT of kPluginCurveNodes, and rebuilds the processor: OCIO has no
    // dynamic LUT, so a host takes processor() again (on the GPU, a new LUT texture; the shader
    // text is the same). The dynamic exposure is kept. Throws otm::Error for a look without a curve.
    void set_curve(const ToneSetup& t);
    // Back to the curve file of the grade in effect (what adapt() does for an image with nothing
    // to measure); a no-op for a look without a curve.
    void reset_curve();
    // measure() + set_exposure() (+ set_curve() for a look with a curve); a no-op returning the
    // default for non-adaptive looks.
    Adaptation adapt(const Image& img, std::optional<double> nits_per_unit = std::nullopt, int nthreads = 0);
    // Applies the processor to RGBA float pixels in place, in bands of scanlines. With
    // `sanitize` (the default) the project's input policy comes first, because OCIO's ops
    // propagate NaN and turn +Inf into NaN in the xyY step: NaN, -Inf and negative channels
    // become 0, and a pixel with +Inf becomes grey 65504 / scale (a curve look: the top of its
    // curve, when above), which every look maps to display white. After OCIO it clamps at 0 the -1e-7 that the float xyY round trip leaves
    // on saturated primaries. Without the plugin, hosts get OCIO's own NaN/Inf behaviour.
    void apply(Image& img, int nthreads = 0, bool sanitize = true) const;
    // What an OCIO display does after the look: each channel clamped to [0, 1], NaN as 0 (the
    // gamut policies clip and none of the exact engine; none leaves the values as they are)
    static void clip_to_display(Image& img, GamutPolicy gamut);

    OCIO::ConstProcessorRcPtr processor() const { return processor_; }
    OCIO::ConstCPUProcessorRcPtr cpu() const { return cpu_; }

private:
    void build(OCIO::OptimizationFlags flags);
    void rebuild();  // build() keeping the dynamic value
    OCIO::LookRcPtr file_look_;  // a curve look as the config has it (its curve file)
    OCIO::ConfigRcPtr cfg_;  // the processor's own copy (a curve look's curve is edited into it)
    std::string src_, dst_;
    OCIO::OptimizationFlags flags_;
    bool curve_ = false;
    double white_L_ = 65504.0;  // the scaled L that the look maps to display white (apply's +Inf)
    LookDef look_;
    bool look_adaptive_;  // look_.adaptive(): its package has a dynamic scale
    OCIO::ConstProcessorRcPtr processor_;
    OCIO::ConstCPUProcessorRcPtr cpu_;
    OCIO::DynamicPropertyGradingPrimaryRcPtr dynamic_;
    double grade_exposure_ = 0.0;
    std::string grade_path_;
};

}  // namespace otm::plugin
