// Temporal adaptation of a shot's adaptive values: pure functions, no I/O.
//
// An adaptive look measured per frame flickers: the log-average moves with every spark and
// every noisy frame. This adapter smooths every adaptive value of a frame's setup:
//   exposure      log2 of the adaptive scale s (ToneSetup::scale), every operator's
//   values        the operator's own, by name (operators/adaptive.h, Operator::adaptive_values):
//                 scalars and curves, each node in the domain its operator chose (stops for a
//                 scale or a luminance: Reinhard's white_stops, night's la_stops; as it is for a
//                 weight: night_weight); a curve node by node
// by asymmetric exponential smoothing in real time, the model of pfstmo_pattanaik00
// (Pattanaik et al. 2000, "Time-dependent visual adaptation for fast realistic image display":
//     A += (G - A) (1 - exp(-dt / t0)))
// with one time constant when the exposure rises (the scene got darker: dark adaptation, slow)
// and another when it falls (the scene got brighter: light adaptation, fast), as game engines
// meter in stops (Unity HDRP's automatic exposure: "Speed Dark To Light" 3 /s, "Speed Light To
// Dark" 1 /s, i.e. time constants 1/3 s and 1 s). dt = 1 / fps, so the same shot at 24 and 48
// fps adapts in the same seconds. The direction of a step is the exposure's; every value of the
// frame uses that step's time constant (one eye adapts).
//
// Modes: none (per frame), causal (a forward pass: previews, live hosts), centered (zero-phase:
// the forward pass, then a backward pass over its output, as filtfilt; a change of light starts
// to adapt before it arrives as much as after; the backward pass uses the time constant of the
// forward-time direction, so the response is symmetric in time). Centered starts each segment's
// forward pass from a backward pre-pass over its targets (filtfilt's initial-condition problem:
// started at the first frame's own target, the forward pass would carry that frame's noise).
//
// Cuts: a frame whose exposure target jumps by more than cut_threshold stops from the previous
// frame's target, or a frame in an explicit cut list, restarts adaptation at its own target:
// no fade across a cut (each side is smoothed alone, in both passes: nothing before a cut
// reaches a frame after it). Causal: the cut frame takes its own target. Centered: the backward
// pass runs over the new segment too, so the cut frame takes the zero-phase value of its own
// segment (its target smoothed with the frames after it, never with those before).
//
// Non-finite targets (NaN, +-Inf: no measurement, or a value that is not adaptive) carry no
// information: the adapted value holds through them; before the first finite target of a
// segment the frame keeps its own (non-finite) value, which means "use the frame's own setup"
// (apply_target leaves that field alone). A non-finite exposure target never makes a cut.
#pragma once

#include "operators/operator.h"
#include "util/names.h"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace otm::temporal {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

enum class Mode { None, Causal, Centered };

// Unity HDRP automatic exposure defaults (Exposure override, "Adaptation Mode: Progressive"):
// Speed Dark To Light 3, Speed Light To Dark 1 (per second; HDRP's step is 1 - exp(-dt speed)).
// A scene that gets darker raises the exposure: light-to-dark, 1 s; brighter lowers it: 1/3 s.
constexpr double kDefaultAdaptUp = 1.0;          // s, exposure rising (scene darker)
constexpr double kDefaultAdaptDown = 1.0 / 3.0;  // s, exposure falling (scene brighter)
// Default cut threshold, stops of the exposure target between two frames: on the shot of
// scripts/temporal_bench.sh (docs/shots.md) the largest jump without a cut was 0.32 stops (a
// blinking light) and the cut 4.55 stops; 1.5 is over four times the first, a third of the second.
constexpr double kDefaultCutThreshold = 1.5;
constexpr double kDefaultFps = 24.0;             // film; when the file has no framesPerSecond
constexpr double kMaxTimeConstant = 3600.0;      // s: ranges below
constexpr double kMaxFps = 1000.0;

struct Options {
    Mode mode = Mode::Centered;
    double adapt_up = kDefaultAdaptUp;      // s, [0, 3600]; 0: instant
    double adapt_down = kDefaultAdaptDown;  // s, [0, 3600]; 0: instant
    double cut_threshold = kDefaultCutThreshold;  // stops, > 0 (+Inf: cuts only from the list)
    double fps = kDefaultFps;               // (0, 1000]
};

// Throws otm::Error naming the option (--adapt-up, --adapt-down, --cut-threshold, --fps), the
// value and the range.
void validate(const Options& o);
// "none", "causal", "centered"; parse returns false for anything else.
const Names<Mode>& mode_names();
std::string mode_name(Mode m);
bool parse_mode(const std::string& s, Mode& m);

// One frame's adaptive values (see the top of this file); NaN: not adaptive / no value.
struct Target {
    double exposure = kNaN;  // stops: log2(s), kScaleStopsKey in files
    AdaptiveValues values;   // the operator's own, by name
};
// The key of log2(s), every operator's first adaptive value, in every file and dict: "scale_stops".
// Not the viewer exposure: that is scale_stops minus the stops of the grade in effect (the
// `viewer_exposure_stops` of analyze and Python's measure()).
constexpr const char* kScaleStopsKey = "scale_stops";

// One smoothing step of one value: state + (target - state)(1 - exp(-dt / tau)), tau >= 0
// (tau 0: the target). A non-finite target returns the state; a non-finite state the target.
double smooth(double state, double target, double dt, double tau);
// The same for every value of a target, matched by key: node by node where the state has the
// value with as many nodes; the target's value where the state lacks it or its node count
// differs (a curve that changed shape restarts); the state's where the target lacks it.
Target smooth(const Target& state, const Target& target, double dt, double tau);

// The time constant of a step from `state` to `target` exposure: adapt_up when it rises,
// adapt_down otherwise.
double time_constant(double state, double target, const Options& o);

// The streaming, causal adapter for hosts that play a shot live: update() gives the values to
// set on this frame (e.g. exposure: the stops of the look's dynamic exposure, before the grade).
class Adapter {
public:
    explicit Adapter(const Options& o = {});
    // One frame: its targets, the time since the previous frame (s, >= 0; non-finite or negative
    // as 0) and whether it starts a new shot. The first frame, an explicit cut, or an exposure
    // jump above cut_threshold restart at the frame's targets.
    Target update(const Target& target, double dt, bool cut = false);
    // update(target, 1 / fps, cut)
    Target update(const Target& target, bool cut = false);
    bool last_was_cut() const { return last_cut_; }
    void reset();  // the next update starts afresh
    const Options& options() const { return o_; }

private:
    Options o_;
    Target state_, last_target_;
    bool started_ = false, last_cut_ = false;
};

// A whole shot's plan: each frame's adapted values and whether it is a cut.
struct Planned {
    Target value;
    bool cut = false;
};
// `cuts`: indices into targets of frames that start a shot (any order; out-of-range ignored).
// `frames`: the frame numbers (a frame list with gaps, 1001-1100x2 or missing frames skipped,
// adapts over the real time between them: (frame[i] - frame[i-1]) / fps); empty: consecutive.
// Throws otm::Error for invalid options (validate) or frames that do not increase.
std::vector<Planned> plan(const std::vector<Target>& targets, const Options& o,
                          const std::vector<size_t>& cuts = {}, const std::vector<int>& frames = {});

// Indices of the frames the threshold (and the first frame) mark as cuts, plus `cuts`, sorted.
std::vector<size_t> find_cuts(const std::vector<Target>& targets, double cut_threshold,
                              const std::vector<size_t>& cuts = {});

// The targets of a resolved setup: exposure always (log2 scale), then its operator's adaptive
// values (Operator::adaptive_values).
Target target_of(const ToneSetup& t);
// The same for a frame measured with statistics `s`: NaN throughout (no measurement, which the
// model holds through and which never makes a cut) when no pixel of the frame is finite (all NaN
// or Inf), whose setup is only the operator's fallback for an empty measurement.
Target target_of(const ToneSetup& t, const ImageStats& s);
// Sets the setup's values from planned ones; a non-finite value leaves its field. The scale
// here, the rest by the operator (Operator::set_adaptive_values), whose curve and kernel read
// only those fields: the result is the operator's own map at the planned values (no second copy
// of the operator's logic). Appends to t.explain.
void apply_target(ToneSetup& t, const Target& v);

}  // namespace otm::temporal
