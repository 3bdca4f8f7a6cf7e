#include "engine/stats_json.h"

#include <cmath>

namespace otm {

nlohmann::ordered_json json_number(double v)
{
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
}

nlohmann::ordered_json stats_json(const ImageStats& s, const std::vector<Figure>& figures)
{
    nlohmann::ordered_json j;
    j["width"] = s.width;
    j["height"] = s.height;
    j["pixel_count"] = s.pixel_count;
    j["log_average"] = json_number(s.log_average);
    j["delta"] = json_number(s.delta);
    j["min"] = json_number(s.min);
    j["max"] = json_number(s.max);
    j["mean"] = json_number(s.mean);
    // Percentiles the measurement did not compute (an operator that needs none) are null, not 0
    const auto pct = [&](double v) { return s.has_percentiles ? json_number(v) : nlohmann::ordered_json(); };
    j["p1"] = pct(s.p1);
    j["p50"] = pct(s.p50);
    j["p99"] = pct(s.p99);
    j["p99_9"] = pct(s.p999);
    j["dynamic_range_stops"] = json_number(s.dynamic_range_stops());
    j["dynamic_range_orders"] = json_number(s.dynamic_range_orders());
    j["robust_range_stops"] = pct(s.robust_range_stops());
    j["nan_count"] = s.nan_count;
    j["inf_count"] = s.inf_count;
    j["nonpositive_count"] = s.nonpositive_count;
    j["negative_channel_count"] = s.negative_channel_count;
    for (const Figure& f : figures)
        j[f.key] = json_number(f.value);
    return j;
}

nlohmann::ordered_json tmqi_json(const TmqiResult& r, bool counts)
{
    nlohmann::ordered_json j;
    j["tmqi"] = json_number(r.q);
    j["structural_fidelity"] = json_number(r.s);
    j["naturalness"] = json_number(r.n);
    nlohmann::ordered_json scales = nlohmann::ordered_json::array();
    for (double s : r.s_local)
        scales.push_back(json_number(s));
    j["structural_fidelity_per_scale"] = scales;
    j["brightness"] = json_number(r.brightness);
    j["contrast"] = json_number(r.contrast);
    if (counts) {
        j["nan_count"] = r.nan_count;
        j["inf_count"] = r.inf_count;
    }
    return j;
}

void merge_json(nlohmann::ordered_json& into, const nlohmann::ordered_json& from)
{
    for (auto it = from.begin(); it != from.end(); ++it)
        into[it.key()] = it.value();
}

}  // namespace otm
