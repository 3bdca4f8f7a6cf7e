// "Model only what the scene requires": measured statistics decide which operator, whether
// burn-out, bloom and the night model are needed, and why. The operators decide for themselves
// (Operator::auto_pick, offered the scene in auto_rank order: night, then normalize, then the
// photographic operator, each with its threshold documented in its folder); this file adds the
// one decision that is not an operator's:
//   bloom        when some pixel exceeds display white (what the chosen curve maps to 1) by
//                kBloomOverWhite (2 stops: a light source, not a clipped highlight); radius 1 %
//                of the frame diagonal (the lecture's 8 px on an 800 px frame), bright pass at
//                display white, mix 1 (energy above white is spread, energy is conserved).
//   local        local adaptation (engine/local.h, advise_local) for an operator that has
//                one, when the p1..p99 range and the part of the frame that the global curve
//                crushes into the outer display codes both pass their thresholds.
// The result is a pipeline (engine/pipeline.h): auto chooses, it never runs a step itself.
#pragma once

#include "core/image.h"
#include "engine/tonemap.h"
#include "filters/bloom.h"
#include "core/vision.h"
#include "operators/registry.h"
#include "operators/operator.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace otm {

constexpr double kBloomOverWhite = 4.0;
constexpr double kBloomRadiusFraction = 0.01;

struct Recommendation {
    ImageStats stats;
    Calibration calibration;
    double la_nits = 0;
    VisionClass vision = VisionClass::Photopic;
    std::vector<Figure> figures;  // the operators' scene figures (e.g. auto_key), whatever is chosen
    Params params;  // what --operator auto runs
    ToneSetup setup;  // params resolved for this image (night map included): what apply runs
    bool bloom = false;
    BloomOptions bloom_options;
    bool night = false;
    bool local = false;  // local adaptation (engine/local.h: advise_local), in params.local too
    std::vector<Decision> decisions;

    std::string json() const;  // one JSON object: statistics, decisions with reasons, parameters
    nlohmann::ordered_json to_json() const;
};

// Measures `img` once (log-average with `delta`) and decides; every figure the decisions use is kept.
Recommendation recommend(const Image& img, std::optional<double> nits_per_unit = std::nullopt,
                         double delta = kDefaultDelta, int nthreads = 0);

// Each operator's defaults with the options `v` gives, read by that operator and validated:
// what keep_under_auto takes the user's own options from. Throws otm::Error naming an option
// out of range for any operator.
std::vector<Params> auto_given_params(const OptionValues& v);

// What `--operator auto` runs: the policy's operator and parameters (rec.params), with the
// user's shared options of `user` (display gamma, gamut policy, calibration, field of view) and,
// for the operator picked, the options it keeps from the user's (Operator::keep_under_auto, e.g.
// night's noise, seed and acuity; `given`: auto_given_params).
Params auto_params(const Recommendation& rec, const Params& user, const std::vector<Params>& given = {});
// The part of auto_params that any chosen parameters take: into `picked`, the options every
// operator shares from `user` (gamma, gamut, nits_per_unit, fov) and those of its own operator
// that it keeps under auto, from `given` (the scored candidates of engine/quality.h take it too)
void keep_user_options(Params& picked, const Params& user, const std::vector<Params>& given);

}  // namespace otm
