// Quality beside speed: each operator's result on an image scored by TMQI (metrics/tmqi.h), with
// the time it took, so a user (and the auto policy's tests) can see what each costs and gives.
// Every operator of the registry runs at its defaults through run_pipeline (engine/pipeline.h)
// to an 8-bit sRGB image (the gamma operator to its own gamma display, as the CLI does), and
// again with local adaptation where it has one; the scores are of the 8-bit codes, as the file
// would hold them.
#pragma once

#include "engine/auto.h"
#include "engine/pipeline.h"
#include "metrics/tmqi.h"

#include <string>
#include <vector>

namespace otm {

struct OperatorScore {
    std::string label;  // "reinhard", "reinhard --local", "auto (reinhard --local)"
    Pipeline pipeline;  // what ran
    TmqiResult tmqi;
    double seconds = 0;  // run_pipeline's wall time (statistics, spatial steps, tone map, encode)
};

// The display a pipeline of `p` writes by default: the operator's own encoding (gamma) where it
// is one, else sRGB
Display default_display(const Params& p);

// Runs `pl` on a copy of `img` and scores its result, rounded to 8 bits, against `img`
OperatorScore score_pipeline(const Pipeline& pl, const Image& img, const std::string& label);

// Every operator at its defaults with the shared options of `shared` (calibration, delta, field
// of view, gamma, gamut) and, where `given` (auto_given_params) has it, the options the auto
// policy keeps (Operator::keep_under_auto), global and local, in registry order; `bloom` on each
std::vector<OperatorScore> score_operators(const Image& img, const Params& shared, int nthreads = 0,
                                           const std::vector<Params>& given = {},
                                           const std::optional<BloomOptions>& bloom = std::nullopt);

// What `--operator auto` runs on `img` (engine/auto.h: the policy's operator, local step and
// bloom), scored the same way; labelled "auto (OPERATOR[ --local][ + bloom])"
OperatorScore score_auto(const Image& img, const Params& shared, int nthreads = 0);

// `--operator auto --auto-score`: the statistics' policy (recommend) checked against every
// operator's result on this image, scored by TMQI. Candidates: the statistics' pick, then
// every operator global and local (score_operators), each with the policy's bloom where the
// scene has a light source above white (bloom models the scene, not the display). The rule:
//   - where the policy chose the night model (a mesopic or scotopic scene), it is kept: TMQI
//     scores daylight fidelity and naturalness, not the loss of colour and acuity at night;
//   - else the first candidate within kAutoScoreMargin of the best Q, in order of cost: the
//     global candidates, then the local ones (local adaptation costs 5-30x a global curve,
//     docs/local-bench.md), the statistics' pick first in its group, then registry order. The
//     order is fixed, not timed, so that a run gives the same choice every time.
// Alpha is ignored, as the authors' code does: the colour is scored as the engine computes it.
// The decision ("quality") says which was chosen, its Q, the best's, and why.
constexpr double kAutoScoreMargin = 0.01;  // of Q: below the spread of subjective scores TMQI was fitted to

struct ScoredAuto {
    Recommendation rec;                     // the statistics' policy
    std::vector<OperatorScore> candidates;  // [0]: the statistics' pick
    size_t chosen = 0;
    Decision decision;
    const Pipeline& pipeline() const { return candidates[chosen].pipeline; }
};

ScoredAuto scored_auto(const Image& img, const Params& user, const std::vector<Params>& given = {}, int nthreads = 0);

}  // namespace otm
