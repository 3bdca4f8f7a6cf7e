#include "operators/adaptive.h"

#include <cmath>
#include <limits>

namespace otm {

void AdaptiveValues::put(AdaptiveValue v)
{
    for (AdaptiveValue& e : values_)
        if (e.key == v.key) {
            e = std::move(v);
            return;
        }
    values_.push_back(std::move(v));
}

void AdaptiveValues::set(const std::string& key, double v) { put({ key, { v }, false }); }

void AdaptiveValues::set_curve(const std::string& key, std::vector<double> nodes)
{
    put({ key, std::move(nodes), true });
}

const AdaptiveValue* AdaptiveValues::find(const std::string& key) const
{
    for (const AdaptiveValue& e : values_)
        if (e.key == key)
            return &e;
    return nullptr;
}

double AdaptiveValues::scalar(const std::string& key) const
{
    const AdaptiveValue* v = find(key);
    return v && !v->curve && v->nodes.size() == 1 ? v->nodes[0] : std::numeric_limits<double>::quiet_NaN();
}

bool AdaptiveValues::operator==(const AdaptiveValues& o) const
{
    if (values_.size() != o.values_.size())
        return false;
    for (size_t i = 0; i < values_.size(); ++i) {
        const AdaptiveValue &a = values_[i], &b = o.values_[i];
        if (a.key != b.key || a.curve != b.curve || a.nodes.size() != b.nodes.size())
            return false;
        for (size_t k = 0; k < a.nodes.size(); ++k)
            if (!(a.nodes[k] == b.nodes[k] || (std::isnan(a.nodes[k]) && std::isnan(b.nodes[k]))))
                return false;
    }
    return true;
}

}  // namespace otm
