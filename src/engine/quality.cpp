// Each operator's TMQI and time (engine/quality.h).
#include "engine/quality.h"

#include "engine/auto.h"
#include "operators/registry.h"

#include "util/format.h"

#include <algorithm>
#include <chrono>

namespace otm {

Display default_display(const Params& p)
{
    return operator_info(p.op).is_display_encoding() ? Display::Gamma : Display::SRGB;
}

OperatorScore score_pipeline(const Pipeline& pl, const Image& img, const std::string& label)
{
    OperatorScore s;
    s.label = label;
    s.pipeline = pl;
    Image copy = img;
    const auto t0 = std::chrono::steady_clock::now();
    const PipelineResult r = run_pipeline(pl, std::move(copy));
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    s.tmqi = tmqi(img, r.tone.image, 255, pl.nthreads);
    return s;
}

std::vector<OperatorScore> score_operators(const Image& img, const Params& shared, int nthreads,
                                           const std::vector<Params>& given, const std::optional<BloomOptions>& bloom)
{
    std::vector<OperatorScore> out;
    for (bool local : { false, true })
        for (const Operator* op : operators()) {
            // An operator whose defaults are spatial (fattal) runs once, as itself
            const bool spatial = op->spatial_by_default();
            if ((local && !op->has_local()) || (!local && spatial))
                continue;
            Pipeline pl;
            pl.tone = op->defaults();
            pl.tone.delta = shared.delta;
            keep_user_options(pl.tone, shared, given);
            pl.tone.local = local;
            pl.bloom = bloom;
            pl.display = default_display(pl.tone);
            pl.nthreads = nthreads;
            out.push_back(score_pipeline(pl, img, op->name() + (local && !spatial ? " --local" : "") + (bloom ? " + bloom" : "")));
        }
    return out;
}

namespace {

OperatorScore score_recommendation(const Recommendation& rec, const Image& img, const Params& shared,
                                   const std::vector<Params>& given, int nthreads)
{
    Pipeline pl;
    pl.tone = auto_params(rec, shared, given);
    if (rec.bloom)
        pl.bloom = rec.bloom_options;
    pl.display = default_display(pl.tone);
    pl.nthreads = nthreads;
    return score_pipeline(pl, img,
                          "auto (" + operator_info(pl.tone.op).name()
                              + (pl.tone.local && !operator_info(pl.tone.op).spatial_by_default() ? " --local" : "")
                              + (pl.bloom ? " + bloom" : "") + ")");
}

std::string q_text(double q) { return fmt_fixed(q, 4); }

}  // namespace

OperatorScore score_auto(const Image& img, const Params& shared, int nthreads)
{
    return score_recommendation(recommend(img, shared.nits_per_unit, shared.delta, nthreads), img, shared, {},
                                nthreads);
}

ScoredAuto scored_auto(const Image& img, const Params& user, const std::vector<Params>& given, int nthreads)
{
    ScoredAuto r;
    // Step 1: the statistics' policy, and its pick scored
    r.rec = recommend(img, user.nits_per_unit, user.delta, nthreads);
    r.candidates.push_back(score_recommendation(r.rec, img, user, given, nthreads));
    // Step 2: every operator, global then local, with the scene's bloom
    for (OperatorScore& s : score_operators(img, user, nthreads, given,
                                            r.rec.bloom ? std::optional<BloomOptions>(r.rec.bloom_options) : std::nullopt))
        r.candidates.push_back(std::move(s));
    size_t best = 0;
    for (size_t i = 1; i < r.candidates.size(); ++i)
        if (r.candidates[i].tmqi.q > r.candidates[best].tmqi.q)
            best = i;
    const OperatorScore& b = r.candidates[best];
    const OperatorScore& pick = r.candidates[0];
    const std::string best_text = "the best of " + std::to_string(r.candidates.size()) + " candidates is " + b.label
                                  + " at " + q_text(b.tmqi.q);
    // Step 3: the rule (quality.h)
    if (r.rec.night) {
        r.chosen = 0;
        r.decision = { "quality", pick.label,
                       "TMQI " + q_text(pick.tmqi.q) + "; the night model is kept for a "
                           + vision_class_name(r.rec.vision) + " scene (La " + fmt_num(r.rec.la_nits)
                           + " cd/m^2): TMQI does not score night vision; " + best_text };
        return r;
    }
    // In order of cost: global before local, the statistics' pick first in its group
    std::vector<size_t> order(r.candidates.size());
    for (size_t i = 0; i < order.size(); ++i)
        order[i] = i;
    auto is_local = [&](size_t i) { return r.candidates[i].pipeline.tone.local; };
    std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return !is_local(x) && is_local(y); });
    for (size_t i : order)
        if (r.candidates[i].tmqi.q >= b.tmqi.q - kAutoScoreMargin) {
            r.chosen = i;
            break;
        }
    const OperatorScore& c = r.candidates[r.chosen];
    std::string why;
    if (r.chosen == best)
        why = "the best of " + std::to_string(r.candidates.size()) + " candidates";
    else
        why = "within " + fmt_num(kAutoScoreMargin) + " of the best, " + b.label + " at " + q_text(b.tmqi.q) + ", and "
              + (is_local(best) && !is_local(r.chosen) ? "global (local adaptation costs more)"
                 : r.chosen == 0                        ? "the statistics' pick"
                                                        : "before it in the order of cost");
    if (r.chosen != 0)
        why += "; the statistics' pick, " + pick.label + ", scores " + q_text(pick.tmqi.q);
    r.decision = { "quality", c.label, "TMQI " + q_text(c.tmqi.q) + ", " + why };
    return r;
}

}  // namespace otm
