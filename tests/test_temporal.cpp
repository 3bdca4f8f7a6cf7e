// The temporal adapter (engine/temporal.h): values computed by hand from its formulas.
#include "engine/temporal.h"
#include "io/sequence.h"
#include "operators/registry.h"
#include "operators/reinhard/reinhard.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace otm;
using namespace otm::temporal;

namespace {

constexpr double kTol = 1e-12;  // double rounding of a few steps of the formulas
const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInfinity = std::numeric_limits<double>::infinity();

Target exposure(double e)
{
    Target t;
    t.exposure = e;
    return t;
}

std::vector<Target> exposures(std::initializer_list<double> v)
{
    std::vector<Target> out;
    for (double e : v)
        out.push_back(exposure(e));
    return out;
}

Options opts(Mode m, double up, double down, double fps = 24, double thr = 1.5)
{
    Options o;
    o.mode = m;
    o.adapt_up = up;
    o.adapt_down = down;
    o.fps = fps;
    o.cut_threshold = thr;
    return o;
}

}  // namespace

TEST(Temporal, SmoothIsPattanaikStep)
{
    // A += (G - A)(1 - exp(-dt / t0))
    EXPECT_NEAR(smooth(0, 1, 1.0 / 24, 1.0), 1 - std::exp(-1.0 / 24), kTol);
    EXPECT_NEAR(smooth(2, -1, 0.1, 0.08), 2 - 3 * (1 - std::exp(-0.1 / 0.08)), kTol);
    EXPECT_EQ(smooth(0.5, 3, 0.04, 0), 3);          // tau 0: instant
    EXPECT_EQ(smooth(0.5, kNan, 0.04, 1), 0.5);     // no measurement: hold
    EXPECT_EQ(smooth(0.5, kInfinity, 0.04, 1), 0.5);
    EXPECT_EQ(smooth(kNan, 0.25, 0.04, 1), 0.25);   // no state: the target
    EXPECT_TRUE(std::isnan(smooth(kNan, kNan, 0.04, 1)));
}

TEST(Temporal, AsymmetricTimeConstants)
{
    // Up 1 s, down 1/3 s at 24 fps: a rise takes exp(-1/24) per frame, a fall exp(-1/8)
    Adapter a(opts(Mode::Causal, 1.0, 1.0 / 3.0));
    EXPECT_EQ(a.update(exposure(0)).exposure, 0);
    EXPECT_TRUE(a.last_was_cut());
    EXPECT_NEAR(a.update(exposure(1)).exposure, 1 - std::exp(-1.0 / 24), kTol);
    EXPECT_FALSE(a.last_was_cut());
    EXPECT_NEAR(a.update(exposure(1)).exposure, 1 - std::exp(-2.0 / 24), kTol);
    const double s = 1 - std::exp(-2.0 / 24);
    EXPECT_NEAR(a.update(exposure(0)).exposure, s * std::exp(-1.0 / 8), kTol);
}

TEST(Temporal, SameSecondsAtAnyFrameRate)
{
    // One second of a one-stop step: 1 - exp(-1) at 24 and at 48 fps
    for (double fps : { 24.0, 48.0, 23.976 }) {
        Adapter a(opts(Mode::Causal, 1.0, 1.0, fps));
        a.update(exposure(0));
        double v = 0;
        const int n = int(std::lround(fps));
        for (int i = 0; i < n; ++i)
            v = a.update(exposure(1)).exposure;
        EXPECT_NEAR(v, 1 - std::exp(-n / fps), kTol) << fps;
    }
}

TEST(Temporal, CutRestartsAtTheTarget)
{
    Adapter a(opts(Mode::Causal, 1.0, 1.0, 24, 1.5));
    a.update(exposure(0));
    a.update(exposure(1.4));  // below the threshold: adapts
    EXPECT_FALSE(a.last_was_cut());
    EXPECT_EQ(a.update(exposure(-2.5)).exposure, -2.5);  // 3.9 stops from 1.4: a cut
    EXPECT_TRUE(a.last_was_cut());
    EXPECT_EQ(a.update(exposure(-2.4), 1.0 / 24, true).exposure, -2.4);  // explicit cut
    // The threshold compares targets, not the adapted state
    const auto c = find_cuts(exposures({ 0, 1, 2, 3, 4, 4 }), 1.5);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_EQ(c[0], 0u);
    const auto c2 = find_cuts(exposures({ 0, 0, 4, 4 }), 1.5, { 1 });
    EXPECT_EQ(c2, (std::vector<size_t>{ 0, 1, 2 }));
}

TEST(Temporal, CausalPlanIsTheAdapter)
{
    const auto t = exposures({ 0, 1, 1, 0.5, 4.5, 4.4 });
    const auto p = plan(t, opts(Mode::Causal, 1.0, 0.5));
    Adapter a(opts(Mode::Causal, 1.0, 0.5));
    for (size_t i = 0; i < t.size(); ++i) {
        EXPECT_EQ(p[i].value.exposure, a.update(t[i]).exposure) << i;
        EXPECT_EQ(p[i].cut, a.last_was_cut()) << i;
    }
    EXPECT_TRUE(p[4].cut);
    EXPECT_EQ(p[4].value.exposure, 4.5);
}

TEST(Temporal, NoneIsPerFrame)
{
    const auto t = exposures({ 0, 0.3, -0.2 });
    const auto p = plan(t, opts(Mode::None, 1.0, 1.0));
    for (size_t i = 0; i < t.size(); ++i)
        EXPECT_EQ(p[i].value.exposure, t[i].exposure);
}

TEST(Temporal, CenteredIsForwardThenBackward)
{
    // Equal constants, k = 1 - exp(-dt/tau), targets 0, 1, 0. Pre-pass (backward over the
    // targets): p2 = 0, p1 = k, p0 = k(1 - k). Forward from p0: f0 = p0, f1 = f0 + (1 - f0) k,
    // f2 = f1 (1 - k). Backward: b2 = f2, b1 = b2 + (f1 - b2) k, b0 = b1 + (f0 - b1) k
    const double k = 1 - std::exp(-1.0 / 24 / 0.5);
    const double f0 = k * (1 - k), f1 = f0 + (1 - f0) * k, f2 = f1 * (1 - k);
    const double b2 = f2, b1 = b2 + (f1 - b2) * k, b0 = b1 + (f0 - b1) * k;
    const auto p = plan(exposures({ 0, 1, 0 }), opts(Mode::Centered, 0.5, 0.5));
    EXPECT_NEAR(p[0].value.exposure, b0, kTol);
    EXPECT_NEAR(p[1].value.exposure, b1, kTol);
    EXPECT_NEAR(p[2].value.exposure, b2, kTol);
}

TEST(Temporal, CenteredStartsBeforeAStepAsMuchAsAfter)
{
    // A long shot with a one-stop step at frame 100 and the same constant both ways: the
    // adapted exposure is half-way at the step and antisymmetric about it (zero phase)
    std::vector<Target> t;
    for (int i = 0; i < 200; ++i)
        t.push_back(exposure(i < 100 ? 0.0 : 1.0));
    const auto p = plan(t, opts(Mode::Centered, 0.5, 0.5));
    constexpr double kEdgeTol = 5e-4;  // the segment's ends, 100 frames from the step: (1 - k)^100 = 2.4e-4
    for (int d = 1; d < 40; ++d)
        EXPECT_NEAR(p[100 - d].value.exposure + p[99 + d].value.exposure, 1.0, kEdgeTol * 10) << d;
    EXPECT_NEAR(p[0].value.exposure, 0.0, kEdgeTol);
    EXPECT_NEAR(p[199].value.exposure, 1.0, kEdgeTol);
    EXPECT_GT(p[99].value.exposure, 0.3);  // it moved before the step arrived
    EXPECT_LT(p[100].value.exposure, 0.7);
}

TEST(Temporal, NoFadeAcrossACut)
{
    const auto p = plan(exposures({ 0, 0, 0, 4, 4, 4 }), opts(Mode::Centered, 1.0, 1.0, 24, 1.5));
    for (int i = 0; i < 6; ++i)
        EXPECT_EQ(p[i].value.exposure, i < 3 ? 0.0 : 4.0) << i;
    EXPECT_TRUE(p[3].cut);
}

TEST(Temporal, NonFiniteTargetsHold)
{
    // NaN and Inf carry no measurement: the adapted value holds; before any finite value a frame
    // keeps its own; a non-finite value never makes a cut
    const double k = 1 - std::exp(-1.0 / 24);
    auto t = exposures({ kNan, 0, kNan, kInfinity, 1 });
    const auto p = plan(t, opts(Mode::Causal, 1.0, 1.0));
    EXPECT_TRUE(std::isnan(p[0].value.exposure));
    EXPECT_EQ(p[1].value.exposure, 0);
    EXPECT_EQ(p[2].value.exposure, 0);
    EXPECT_EQ(p[3].value.exposure, 0);
    EXPECT_NEAR(p[4].value.exposure, k, kTol);
    for (int i = 1; i < 5; ++i)
        EXPECT_FALSE(p[i].cut) << i;
    // A field that is never adaptive stays NaN (apply_target leaves the setup's own)
    for (const Planned& f : p)
        EXPECT_TRUE(std::isnan(f.value.values.scalar("white_stops")));
}

TEST(Temporal, EveryFieldUsesTheExposuresDirection)
{
    // The exposure rises (up: 1 s); the white and night weight fall, with the same constant
    Target a, b;
    a.exposure = 0, b.exposure = 1;
    a.values.set("white_stops", 3), a.values.set("la_stops", 1), a.values.set("night_weight", 0.8);
    b.values.set("white_stops", 2), b.values.set("la_stops", 0), b.values.set("night_weight", 0.4);
    Adapter ad(opts(Mode::Causal, 1.0, 0.1));
    ad.update(a);
    const Target r = ad.update(b);
    const double k = 1 - std::exp(-1.0 / 24);
    EXPECT_NEAR(r.exposure, k, kTol);
    EXPECT_NEAR(r.values.scalar("white_stops"), 3 - k, kTol);
    EXPECT_NEAR(r.values.scalar("la_stops"), 1 - k, kTol);
    EXPECT_NEAR(r.values.scalar("night_weight"), 0.8 - 0.4 * k, kTol);
}

TEST(Temporal, CurvesSmoothNodeByNode)
{
    // A curve's nodes each take the step k = 1 - exp(-dt / tau) of the exposure's direction (up:
    // 1 s); a NaN node holds; a value the target lacks holds; a curve of another size restarts.
    Target a, b;
    a.exposure = 0, b.exposure = 1;
    a.values.set_curve("nodes", { 0, 1, 2 });
    a.values.set("held", 7);
    b.values.set_curve("nodes", { 1, 1, kNan });
    Adapter ad(opts(Mode::Causal, 1.0, 0.1));
    ad.update(a);
    const Target r = ad.update(b);
    const double k = 1 - std::exp(-1.0 / 24);
    const AdaptiveValue* n = r.values.find("nodes");
    ASSERT_TRUE(n);
    ASSERT_EQ(n->nodes.size(), 3u);
    EXPECT_TRUE(n->curve);
    EXPECT_NEAR(n->nodes[0], k, kTol);
    EXPECT_EQ(n->nodes[1], 1.0);
    EXPECT_EQ(n->nodes[2], 2.0);
    EXPECT_EQ(r.values.scalar("held"), 7.0);
    Target c = b;
    c.values.set_curve("nodes", { 5, 6, 7, 8 });
    const Target rc = ad.update(c);
    const AdaptiveValue* m = rc.values.find("nodes");
    ASSERT_TRUE(m);
    EXPECT_EQ(m->nodes, (std::vector<double>{ 5, 6, 7, 8 }));
    // Centered planning smooths each node as it smooths the exposure (a ramp of both)
    std::vector<Target> ramp(6);
    for (int i = 0; i < 6; ++i) {
        ramp[i].exposure = 0.1 * i;
        ramp[i].values.set_curve("nodes", { 0.1 * i, -0.1 * i });
    }
    const std::vector<Planned> p = plan(ramp, opts(Mode::Centered, 1.0, 1.0));
    for (const Planned& f : p) {
        const AdaptiveValue* v = f.value.values.find("nodes");
        ASSERT_TRUE(v);
        EXPECT_NEAR(v->nodes[0], f.value.exposure, kTol);
        EXPECT_NEAR(v->nodes[1], -f.value.exposure, kTol);
    }
}

TEST(Temporal, TargetJsonCarriesAnyValue)
{
    // The frame-stats files' target: scale_stops, then each value by its key, NaN as null
    Target t;
    t.exposure = 1.5;
    t.values.set("white_stops", kNan);
    t.values.set("la_stops", -3.25);
    t.values.set_curve("nodes", { 0.25, kNan, 3 });
    const nlohmann::ordered_json j = target_json(t);
    EXPECT_EQ(j.dump(), R"({"scale_stops":1.5,"white_stops":null,"la_stops":-3.25,"nodes":[0.25,null,3.0]})");
    const Target r = target_from_json(nlohmann::json::parse(j.dump()), "f.json");
    EXPECT_EQ(r.exposure, 1.5);
    EXPECT_TRUE(std::isnan(r.values.scalar("white_stops")));
    EXPECT_EQ(r.values.scalar("la_stops"), -3.25);
    const AdaptiveValue* n = r.values.find("nodes");
    ASSERT_TRUE(n);
    EXPECT_TRUE(n->curve);
    ASSERT_EQ(n->nodes.size(), 3u);
    EXPECT_EQ(n->nodes[0], 0.25);
    EXPECT_TRUE(std::isnan(n->nodes[1]));
    EXPECT_EQ(n->nodes[2], 3.0);
    try {
        target_from_json(nlohmann::json::parse(R"({"scale_stops":0,"lwmax_stops":"x"})"), "f.json");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "f.json: lwmax_stops is not a number, null or an array of them");
    }
    // 0.2's name for scale_stops, in a version-2 target: refused, not taken as an operator's value
    try {
        target_from_json(nlohmann::json::parse(R"({"exposure_stops":1.5})"), "f.json");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "f.json: exposure_stops: renamed scale_stops in version 2 of the shot files; expected "
                               "scale_stops");
    }
}

TEST(Temporal, TargetsOfASetupAndBack)
{
    Params p = operator_info("reinhard").defaults();
    p.own<ReinhardOptions>().white_mode = WhiteMode::Max;
    ImageStats s = reference_stats();
    s.log_average = 0.045;  // key 0.18: s = 4, log2 = 2
    s.max = 8;
    ToneSetup t = operator_info("reinhard").resolve(p, s, reference_calibration());
    const Target g = target_of(t);
    EXPECT_NEAR(g.exposure, 2.0, kTol);
    EXPECT_NEAR(g.values.scalar("white_stops"), 5.0, kTol);  // white = s max = 32
    EXPECT_TRUE(std::isnan(g.values.scalar("la_stops")));
    Target v = g;
    v.exposure = 1.5;
    apply_target(t, v);
    EXPECT_NEAR(t.scale, std::exp2(1.5), kTol);
    EXPECT_NEAR(t.white, 32.0, 1e-12 * 32);
    // Without --white max the white is not adaptive
    p.own<ReinhardOptions>().white_mode = WhiteMode::None;
    EXPECT_TRUE(std::isnan(target_of(operator_info("reinhard").resolve(p, s, reference_calibration())).values.scalar("white_stops")));
}

TEST(Temporal, OptionRanges)
{
    auto message = [](Options o) {
        try {
            validate(o);
        } catch (const std::exception& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    Options o;
    EXPECT_EQ(message(o), "");
    o.adapt_up = -1;
    EXPECT_EQ(message(o), "--adapt-up: -1 is out of range; expected 0 <= seconds <= 3600");
    o = Options{};
    o.fps = 0;
    EXPECT_EQ(message(o), "--fps: 0 is out of range; expected 0 < fps <= 1000");
    o = Options{};
    o.cut_threshold = 0;
    EXPECT_NE(message(o).find("--cut-threshold: 0 is out of range"), std::string::npos);
    Mode m;
    EXPECT_TRUE(parse_mode("centered", m));
    EXPECT_EQ(m, Mode::Centered);
    EXPECT_FALSE(parse_mode("forward", m));
}

TEST(Temporal, GapsAdaptOverRealTime)
{
    // Frames 1, 3 (1-3x2) at 24 fps: 2/24 s between them
    const auto p = plan(exposures({ 0, 1 }), opts(Mode::Causal, 1.0, 1.0), {}, { 1, 3 });
    EXPECT_NEAR(p[1].value.exposure, 1 - std::exp(-2.0 / 24), kTol);
    EXPECT_THROW(plan(exposures({ 0, 1 }), opts(Mode::Causal, 1.0, 1.0), {}, { 3, 1 }), std::exception);
}
