#include "engine/auto.h"

#include "engine/calibration.h"
#include "engine/local.h"
#include "engine/stats_json.h"
#include "util/format.h"

#include <algorithm>
#include <cmath>

namespace otm {

Recommendation recommend(const Image& img, std::optional<double> nits, double delta, int nthreads)
{
    Recommendation r;
    const Vec3 w = luminance_weights(img.chromaticities);
    StatsOptions so;
    so.delta = delta;
    so.nthreads = nthreads;
    r.stats = compute_stats(img, w, so);
    r.calibration = resolve_calibration(img, nits);
    r.la_nits = r.stats.log_average * r.calibration.nits_per_unit;
    r.vision = vision_class(r.la_nits);
    const ImageStats& s = r.stats;
    const SceneFacts facts{ s, r.calibration, r.la_nits, delta };

    // Offer the scene to the operators in rank order; the first that takes it is chosen
    std::vector<const Operator*> ranked;
    for (const Operator* op : operators()) {
        if (op->auto_rank() >= 0)
            ranked.push_back(op);
        op->scene_figures(facts, r.figures);
    }
    std::stable_sort(ranked.begin(), ranked.end(),
                     [](const Operator* a, const Operator* b) { return a->auto_rank() < b->auto_rank(); });
    bool chosen = false;
    for (const Operator* op : ranked)
        if (auto p = op->auto_pick(facts, r.decisions)) {
            r.params = *p;
            r.params.delta = delta;
            chosen = true;
            break;
        }
    if (!chosen)
        throw Error("internal: no operator took the scene in the auto policy");
    // Local adaptation: where the global curve crushes much of a wide-range frame
    r.setup = resolve_setup(r.params, img, s, r.calibration, nthreads);
    const LocalAdvice la = advise_local(img, r.setup, s, nthreads);
    r.figures.push_back({ "local_range_stops", la.range_stops, "p1..p99 range, stops (local adaptation)" });
    r.figures.push_back({ "local_crushed_fraction", la.crushed, "frame in the outer 5 % of codes, global curve" });
    const Operator& picked = operator_info(r.params.op);
    r.local = la.recommended && picked.has_local() && !r.setup.per_channel;
    r.params.local = r.local;
    r.decisions.push_back({ "local", r.local ? "yes" : "no",
                            picked.has_local() ? la.reason : picked.name() + " has no local variant" });
    // Gradient compression: where the crushed regions are wider than the local variant reaches
    if (picked.has_local() && !r.setup.per_channel) {
        const double reach = picked.local_reach_px(r.params, img.width);
        const GradientAdvice ga = advise_gradient(img, r.setup, reach, nthreads);
        r.figures.push_back({ "gradient_wide_crushed_fraction", ga.wide_crushed,
                              "frame in cells of the local variant's reach that the global curve crushes" });
        const Operator* grad = nullptr;
        for (const Operator* op : operators())
            if (op->spatial_by_default() && std::isinf(op->local_reach_px(op->defaults(), img.width)))
                grad = op;
        const bool use = r.local && ga.recommended && grad != nullptr && grad != &picked;
        std::string why = ga.reason;
        if (!r.local)
            why = "local adaptation is not called for; " + why;
        else if (use)
            why += ": regions wider than " + picked.name() + "'s widest neighbourhood keep its global tone; gradient-domain "
                   "compression (" + grad->name() + ", at its defaults) attenuates the large gradients between them at every scale";
        else if (!ga.recommended)
            why += ": " + picked.name() + "'s local variant reaches the crushed regions";
        else
            why += ", but no operator compresses gradients at every scale: " + picked.name() + "'s local variant is kept";
        r.decisions.push_back({ "gradient", use ? "yes" : "no", why });
        if (use) {
            r.params = grad->defaults();
            r.params.delta = delta;
            r.setup = resolve_setup(r.params, img, s, r.calibration, nthreads);
        }
    }
    // Bloom: what does the chosen curve map to display white?
    const ToneSetup& t = r.setup;
    r.night = t.viewer.modelled;
    const double white_scene = t.inverse_curve(1.0) / t.scale;
    r.bloom = std::isfinite(white_scene) && s.max > kBloomOverWhite * white_scene;
    const double diag = std::hypot(double(img.width), double(img.height));
    r.bloom_options.radius = std::max(2.0, std::round(kBloomRadiusFraction * diag));
    r.bloom_options.threshold = 1.0;
    r.bloom_options.mix = 1.0;
    r.decisions.push_back({ "bloom", r.bloom ? "yes" : "no",
                            std::isfinite(white_scene)
                                ? "Lmax " + fmt_num(s.max) + (r.bloom ? " > " : " <= ") + fmt_num(kBloomOverWhite)
                                      + " x display white " + fmt_num(white_scene)
                                      + (r.bloom ? "; radius " + fmt_num(r.bloom_options.radius) + " px (1 % of the diagonal)" : "")
                                : std::string("the curve never reaches display white: nothing to bloom") });
    return r;
}

nlohmann::ordered_json Recommendation::to_json() const
{
    nlohmann::ordered_json j;
    j["statistics"] = { { "width", stats.width },
                        { "height", stats.height },
                        { "log_average", json_number(stats.log_average) },
                        { "min", json_number(stats.min) },
                        { "max", json_number(stats.max) },
                        { "p1", json_number(stats.p1) },
                        { "p50", json_number(stats.p50) },
                        { "p99", json_number(stats.p99) },
                        { "p99_9", json_number(stats.p999) },
                        { "dynamic_range_stops", json_number(stats.dynamic_range_stops()) },
                        { "nan_count", stats.nan_count },
                        { "inf_count", stats.inf_count },
                        { "nonpositive_count", stats.nonpositive_count } };
    j["calibration"] = { { "nits_per_unit", json_number(calibration.nits_per_unit) }, { "source", calibration.source } };
    j["adaptation_nits"] = json_number(la_nits);
    j["vision"] = vision_class_name(vision);
    for (const Figure& f : figures)
        j[f.key] = json_number(f.value);
    j["decisions"] = nlohmann::ordered_json::array();
    for (const Decision& d : decisions)
        j["decisions"].push_back({ { "name", d.name }, { "value", d.value }, { "reason", d.reason } });
    j["operator"] = operator_info(params.op).name();
    j["bloom"] = bloom;
    j["night"] = night;
    j["local"] = local;
    return j;
}

std::string Recommendation::json() const { return to_json().dump(2) + "\n"; }

std::vector<Params> auto_given_params(const OptionValues& v)
{
    std::vector<Params> given;
    for (const Operator* op : operators()) {
        Params q = op->defaults();
        op->set_options(v, q);
        op->validate(q);
        given.push_back(std::move(q));
    }
    return given;
}

Params auto_params(const Recommendation& rec, const Params& user, const std::vector<Params>& given)
{
    // The policy picks the operator and its parameters; the user's other options stay
    Params t = rec.params;
    keep_user_options(t, user, given);
    return t;
}

void keep_user_options(Params& t, const Params& user, const std::vector<Params>& given)
{
    t.gamma = user.gamma;
    t.gamut = user.gamut;
    t.nits_per_unit = user.nits_per_unit;
    t.fov_degrees = user.fov_degrees;
    for (const Params& g : given)
        if (g.op == t.op)
            operator_info(t.op).keep_under_auto(g, t);
}

}  // namespace otm
