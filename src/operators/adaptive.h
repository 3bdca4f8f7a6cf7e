// An operator's image-adaptive state beyond its scale: named values that follow the frame.
//
// Every operator adapts its scale s to the image (ToneSetup::scale, the looks' dynamic exposure;
// temporal adaptation smooths it as `exposure`, in stops, and decides cuts on it). Some adapt
// more: a white that follows the frame's maximum (Reinhard's --white max|auto, Drago's Lwmax),
// the viewer's adaptation (night's La and mesopic weight), or a whole per-image tone curve (its
// nodes). The operator names these values (Operator::adaptive_values) and sets them back
// (Operator::set_adaptive_values); the frame-stats files, the plan, temporal adaptation and
// `apply SEQ` carry them by name and never know what they are.
//
// A value is a scalar or a curve (its nodes), always in the domain temporal adaptation smooths it
// in, which its key names: "_stops" for log2 of a positive scale or luminance, none for a
// dimensionless weight; a curve's nodes each in the domain the operator chose (e.g. per-node log
// values). NaN means "no value this frame" (not adaptive, or not measured): temporal adaptation
// holds the previous value through it and set_adaptive_values leaves the field alone.
#pragma once

#include <string>
#include <vector>

namespace otm {

struct AdaptiveValue {
    std::string key;            // JSON key, [a-z0-9_], unique within the set: "white_stops", "la_stops"
    std::vector<double> nodes;  // a scalar: one node; a curve: its nodes, in order
    bool curve = false;         // a curve (a JSON array, even with one node)
};

class AdaptiveValues {
public:
    // Sets scalar `key` (added in call order when new)
    void set(const std::string& key, double v);
    // Sets curve `key` to `nodes`
    void set_curve(const std::string& key, std::vector<double> nodes);
    // Adds or replaces a value as it is
    void put(AdaptiveValue v);
    // The value `key`, or nullptr
    const AdaptiveValue* find(const std::string& key) const;
    // Scalar `key`: its node; NaN where absent or a curve
    double scalar(const std::string& key) const;
    const std::vector<AdaptiveValue>& values() const { return values_; }
    bool empty() const { return values_.empty(); }
    bool operator==(const AdaptiveValues& o) const;

private:
    std::vector<AdaptiveValue> values_;
};

}  // namespace otm
