// Image statistics as JSON: the "stats" of `ocio-tonemap analyze --json` and of the Python
// module's measure(), key for key, in one place.
#pragma once

#include "operators/operator.h"
#include "core/stats.h"
#include "metrics/tmqi.h"

#include <nlohmann/json.hpp>

#include <vector>

namespace otm {

// A finite number, else null (JSON has no NaN or infinity)
nlohmann::ordered_json json_number(double v);

// width, height, pixel_count, log_average, delta, min, max, mean, p1, p50, p99, p99_9,
// dynamic_range_stops, dynamic_range_orders, robust_range_stops, nan_count, inf_count,
// nonpositive_count, negative_channel_count (non-finite numbers as null); then each of
// `figures` under its key (e.g. auto_key)
nlohmann::ordered_json stats_json(const ImageStats& s, const std::vector<Figure>& figures = {});

// A TMQI result as JSON: the keys of `ocio-tonemap score --json`, of analyze --score's entries and
// of the Python module's tmqi(), in one place: tmqi, structural_fidelity, naturalness,
// structural_fidelity_per_scale, brightness, contrast; with `counts`, nan_count and inf_count
nlohmann::ordered_json tmqi_json(const TmqiResult& r, bool counts = false);

// Every key of `from` into `into`, in order (replacing keys `into` has)
void merge_json(nlohmann::ordered_json& into, const nlohmann::ordered_json& from);

}  // namespace otm
