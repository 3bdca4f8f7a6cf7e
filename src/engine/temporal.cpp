#include "engine/temporal.h"

#include "util/format.h"

#include <algorithm>
#include <cmath>

namespace otm::temporal {


void validate(const Options& o)
{
    check_range(o.adapt_up >= 0 && o.adapt_up <= kMaxTimeConstant, "--adapt-up", o.adapt_up,
                "0 <= seconds <= 3600");
    check_range(o.adapt_down >= 0 && o.adapt_down <= kMaxTimeConstant, "--adapt-down", o.adapt_down,
                "0 <= seconds <= 3600");
    check_range(o.cut_threshold > 0, "--cut-threshold", o.cut_threshold, "stops > 0 (inf: only --cuts)");
    check_range(o.fps > 0 && o.fps <= kMaxFps, "--fps", o.fps, "0 < fps <= 1000");
}

const Names<Mode>& mode_names()
{
    static const Names<Mode> names{ { Mode::None, "none" }, { Mode::Causal, "causal" }, { Mode::Centered, "centered" } };
    return names;
}

std::string mode_name(Mode m) { return mode_names().name(m); }

bool parse_mode(const std::string& s, Mode& m)
{
    const std::optional<Mode> p = mode_names().parse(s);
    if (p)
        m = *p;
    return bool(p);
}

double smooth(double state, double target, double dt, double tau)
{
    if (!std::isfinite(target))
        return std::isfinite(state) ? state : target;
    if (!std::isfinite(state))
        return target;
    if (!(tau > 0))
        return target;
    const double k = -std::expm1(-dt / tau);  // 1 - exp(-dt / tau), exact for small dt / tau
    return state + (target - state) * k;
}

Target smooth(const Target& state, const Target& target, double dt, double tau)
{
    Target r;
    r.exposure = smooth(state.exposure, target.exposure, dt, tau);
    for (const AdaptiveValue& t : target.values.values()) {
        const AdaptiveValue* s = state.values.find(t.key);
        if (!s || s->nodes.size() != t.nodes.size() || s->curve != t.curve) {
            r.values.put(t);
            continue;
        }
        AdaptiveValue v = t;
        for (size_t i = 0; i < v.nodes.size(); ++i)
            v.nodes[i] = smooth(s->nodes[i], t.nodes[i], dt, tau);
        r.values.put(std::move(v));
    }
    for (const AdaptiveValue& s : state.values.values())
        if (!target.values.find(s.key))
            r.values.put(s);
    return r;
}

double time_constant(double state, double target, const Options& o)
{
    return target > state ? o.adapt_up : o.adapt_down;
}

Adapter::Adapter(const Options& o) : o_(o) {}

void Adapter::reset()
{
    started_ = false;
    last_cut_ = false;
    state_ = last_target_ = Target{};
}

Target Adapter::update(const Target& target, bool cut) { return update(target, 1.0 / o_.fps, cut); }

Target Adapter::update(const Target& target, double dt, bool cut)
{
    if (!(dt >= 0) || !std::isfinite(dt))
        dt = 0;
    const double prev = last_target_.exposure;
    const bool jump = std::isfinite(prev) && std::isfinite(target.exposure)
                      && std::fabs(target.exposure - prev) > o_.cut_threshold;
    last_cut_ = !started_ || cut || jump;
    if (std::isfinite(target.exposure))
        last_target_.exposure = target.exposure;
    if (last_cut_) {
        started_ = true;
        state_ = target;
        return state_;
    }
    state_ = smooth(state_, target, dt, time_constant(state_.exposure, target.exposure, o_));
    return state_;
}

std::vector<size_t> find_cuts(const std::vector<Target>& targets, double cut_threshold, const std::vector<size_t>& cuts)
{
    Options o;
    o.cut_threshold = cut_threshold;
    Adapter a(o);
    std::vector<bool> listed(targets.size(), false);
    for (size_t c : cuts)
        if (c < targets.size())
            listed[c] = true;
    std::vector<size_t> out;
    for (size_t i = 0; i < targets.size(); ++i) {
        a.update(targets[i], 0.0, listed[i]);
        if (a.last_was_cut())
            out.push_back(i);
    }
    return out;
}

std::vector<Planned> plan(const std::vector<Target>& targets, const Options& o, const std::vector<size_t>& cuts,
                          const std::vector<int>& frames)
{
    validate(o);
    const size_t n = targets.size();
    if (!frames.empty() && frames.size() != n)
        throw Error("temporal plan: " + std::to_string(frames.size()) + " frame numbers for " + std::to_string(n)
                    + " targets");
    for (size_t i = 1; i < frames.size(); ++i)
        if (frames[i] <= frames[i - 1])
            throw Error("temporal plan: frame " + std::to_string(frames[i]) + " follows frame "
                        + std::to_string(frames[i - 1]) + "; expected increasing frame numbers");
    // Seconds from frame i - 1 to frame i
    auto dt = [&](size_t i) { return (frames.empty() ? 1.0 : double(frames[i]) - double(frames[i - 1])) / o.fps; };
    std::vector<Planned> out(n);
    std::vector<bool> listed(n, false);
    for (size_t c : cuts)
        if (c < n)
            listed[c] = true;
    // Forward pass (causal), which also finds the cuts
    Adapter a(o);
    for (size_t i = 0; i < n; ++i) {
        out[i].value = a.update(targets[i], i ? dt(i) : 0.0, listed[i]);
        out[i].cut = a.last_was_cut();
    }
    if (o.mode == Mode::None)
        for (size_t i = 0; i < n; ++i)
            out[i].value = targets[i];
    if (o.mode != Mode::Centered)
        return out;
    // Segment by segment (a segment ends before a cut): a backward pre-pass over the targets
    // gives the forward pass its start (so the first frame's own noise does not linger), the
    // forward pass runs from there, and the backward pass over the forward output makes it
    // zero-phase. Each pass uses the time constant of the forward-time direction of its step.
    auto backward = [&](size_t begin, size_t end, const std::vector<Target>& in, std::vector<Target>& res) {
        Target b = in[end - 1];
        for (size_t i = end; i-- > begin;) {
            const Target& f = in[i];
            b = smooth(b, f, i + 1 < end ? dt(i + 1) : 0.0, time_constant(f.exposure, b.exposure, o));
            res[i] = b;
        }
    };
    std::vector<Target> pre(n), fwd(n), res(n);
    for (size_t end = n; end > 0;) {
        size_t begin = end - 1;
        while (!out[begin].cut)
            --begin;  // frame 0 is always a cut
        backward(begin, end, targets, pre);
        fwd[begin] = pre[begin];
        for (size_t i = begin + 1; i < end; ++i)
            fwd[i] = smooth(fwd[i - 1], targets[i], dt(i), time_constant(fwd[i - 1].exposure, targets[i].exposure, o));
        backward(begin, end, fwd, res);
        for (size_t i = begin; i < end; ++i)
            out[i].value = res[i];
        end = begin;
    }
    return out;
}

Target target_of(const ToneSetup& t)
{
    Target r;
    r.exposure = std::log2(t.scale);
    if (t.op)
        r.values = t.op->adaptive_values(t);
    return r;
}

Target target_of(const ToneSetup& t, const ImageStats& s)
{
    Target r = target_of(t);
    if (s.finite_count > 0)
        return r;
    r.exposure = kNaN;
    AdaptiveValues none;
    for (const AdaptiveValue& v : r.values.values()) {
        AdaptiveValue n = v;
        std::fill(n.nodes.begin(), n.nodes.end(), kNaN);
        none.put(std::move(n));
    }
    r.values = none;
    return r;
}

void apply_target(ToneSetup& t, const Target& v)
{
    std::string what;
    if (std::isfinite(v.exposure)) {
        t.scale = std::exp2(v.exposure);
        what += "scale " + fmt_num(t.scale) + " (" + fmt_num(v.exposure) + " stops)";
    }
    if (t.op)
        if (const std::string own = t.op->set_adaptive_values(t, v.values); !own.empty())
            what += (what.empty() ? "" : ", ") + own;
    if (!what.empty())
        t.explain += "; temporal: " + what;
}

}  // namespace otm::temporal
