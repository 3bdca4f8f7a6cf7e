// Drago et al. 2003 adaptive logarithmic mapping (operators/drago/drago.h): eq. 4 by hand, the
// engine on a two-level, a constant and a ramp image, the adaptive Lwmax, the option errors, and
// parity with pfstools' pfstmo_drago03 (a peer: Drago's code as pfstools 2.x ships it).
#include "engine/temporal.h"
#include "engine/tonemap.h"
#include "helpers.h"
#include "operators/drago/drago.h"
#include "operators/registry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace otm;
using namespace otm::test;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
// Parity with pfstmo_drago03 (display-linear, absolute): pfsoutexr writes half floats (relative
// rounding 4.9e-4 of values up to 1) and pfstools converts through XYZ in float.
constexpr double kPeerTol = 5e-3;

}  // namespace

TEST(Drago, Eq4ByHand)
{
    // b = 0.85: p = ln 0.85 / ln 0.5 = 0.2344653. L = 1, W = 100: (L/W)^p = 0.01^p = 0.3397,
    // ln(2 + 8 * 0.3397) = ln 4.7176 = 1.55130, ln 2 = 0.693147, log10 101 = 2.004321:
    // Ld = 0.693147 / 1.55130 / 2.004321 = 0.222932
    const double p = drago_bias_exponent(0.85);
    EXPECT_NEAR(p, 0.23446525363702297, 1e-15);
    EXPECT_NEAR(drago_curve(1, 100, p), 0.22293175290199491, 1e-15);
    EXPECT_NEAR(drago_curve(10, 100, p), 0.6308251898133459, 1e-15);
    EXPECT_NEAR(drago_curve(0.01, 100, p), 0.0046282850276052629, 1e-17);
    // b = 0.5: p = 1, L = 3, W = 1000: ln 4 / ln(2 + 0.024) / log10 1001 = 0.655293
    EXPECT_NEAR(drago_curve(3, 1000, drago_bias_exponent(0.5)), 0.65529309011593806, 1e-15);
    // b = 1: p = 0, the base-10 logarithm throughout: log10(6) / log10(101)
    EXPECT_NEAR(drago_curve(5, 100, drago_bias_exponent(1.0)), std::log10(6.0) / std::log10(101.0), 1e-15);
    // At Lwmax both logarithms meet: eq. 4 tends to display white, for every W and b
    for (double W : { 1e-3, 0.5, 1.0, 100.0, 1e6, 1e15 })
        for (double b : { 0.3, 0.7, 0.85, 1.0 })
            EXPECT_NEAR(drago_curve(W * (1 - 1e-12), W, drago_bias_exponent(b)), 1.0, 1e-11) << W << " " << b;
    // The extremes: 0, negative and NaN give black; +Inf white; beyond W white
    EXPECT_EQ(drago_curve(0, 100, p), 0.0);
    EXPECT_EQ(drago_curve(-1, 100, p), 0.0);
    EXPECT_EQ(drago_curve(kNaN, 100, p), 0.0);
    EXPECT_EQ(drago_curve(std::numeric_limits<double>::infinity(), 100, p), 1.0);
    EXPECT_EQ(drago_curve(100.5, 100, p), 1.0);
    EXPECT_EQ(drago_curve(1e12, 100, p), 1.0);
    EXPECT_GT(drago_curve(1e-310, 100, p), 0.0);  // a denormal
}

TEST(Drago, DisplayedCurveIsMonotoneAndInverts)
{
    // min(f, 1) never decreases on a fine log grid up to 1e6 W, for b over (0, 1]; its inverse
    // gives back the display level
    for (double b : { 0.01, 0.1, 0.3, 0.5, 0.7, 0.85, 0.95, 1.0 })
        for (double W : { 1e-6, 1e-2, 1.5, 100.0, 1e4, 1e9, 1e15 }) {
            const double p = drago_bias_exponent(b);
            double prev = 0;
            for (int i = 0; i <= 4000; ++i) {
                const double L = W * std::pow(10.0, -12.0 + 18.0 * i / 4000.0);
                const double f = std::min(drago_curve(L, W, p), 1.0);
                ASSERT_GE(f, prev - 1e-15) << "b " << b << " W " << W << " L " << L;
                prev = f;
            }
            for (double Ld : { 1e-6, 0.01, 0.18, 0.5, 0.9, 1.0 }) {
                const double L = drago_inverse_curve(Ld, W, p);
                ASSERT_TRUE(std::isfinite(L)) << b << " " << W << " " << Ld;
                EXPECT_NEAR(std::min(drago_curve(L, W, p), 1.0), Ld, 1e-9) << b << " " << W << " " << Ld;
            }
            EXPECT_EQ(drago_inverse_curve(0.0, W, p), 0.0);
            EXPECT_TRUE(std::isinf(drago_inverse_curve(1.5, W, p)));
        }
}

TEST(Drago, TwoLevelConstantAndRampImages)
{
    const Params p = make_params("drago");
    EXPECT_EQ(p.delta, kDragoDelta);
    const double bp = drago_bias_exponent(kDragoBias);
    // Two levels 0.01 and 4: Lwa = exp((ln(1e-4 + 0.01) + ln(1e-4 + 4)) / 2), W = 4 / Lwa
    {
        const Image img = grey_row({ 0.01f, 4.0f, 0.01f, 4.0f });
        const ToneResult r = tonemap_image(img, p, Display::Linear, Calibration{});
        const double lwa = std::exp((std::log(1e-4 + double(0.01f)) + std::log(1e-4 + 4.0)) / 2);
        // The statistics weigh luminance in float: relative 6e-8
        EXPECT_NEAR(r.setup.scale, 1 / lwa, 1e-7 / lwa);
        EXPECT_NEAR(r.setup.white, 4 / lwa, 1e-7 * 4 / lwa);
        const double lo = drago_curve(double(0.01f) / lwa, 4 / lwa, bp);
        for (int i : { 0, 2 })
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(r.image.pixel(size_t(i))[c], lo, 2e-6) << i;
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(r.image.pixel(1)[c], 1.0, 2e-6);  // the maximum is Lwmax: white
    }
    // A constant image: L = W, every pixel display white
    {
        const ToneResult r = tonemap_image(grey_row(std::vector<float>(16, 0.3f)), p, Display::Linear, Calibration{});
        for (size_t i = 0; i < 16; ++i)
            EXPECT_NEAR(r.image.pixel(i)[1], 1.0, 2e-6);
    }
    // A ramp over 8 decades: increasing, inside [0, 1], white at its top
    {
        std::vector<float> Y;
        for (int i = 0; i <= 64; ++i)
            Y.push_back(float(std::pow(10.0, -4 + 8.0 * i / 64)));
        const ToneResult r = tonemap_image(grey_row(Y), p, Display::Linear, Calibration{});
        for (size_t i = 1; i < Y.size(); ++i) {
            EXPECT_GT(r.image.pixel(i)[1], r.image.pixel(i - 1)[1]) << i;
            EXPECT_LE(r.image.pixel(i)[1], 1.0f);
        }
        EXPECT_NEAR(r.image.pixel(Y.size() - 1)[1], 1.0, 2e-6);
    }
}

TEST(Drago, LwmaxIsAnAdaptiveValue)
{
    // --lwmax max: "lwmax_stops" = log2 W; temporal adaptation sets it back
    Params p = make_params("drago");
    ImageStats s = reference_stats();
    s.log_average = 0.25, s.max = 64;  // s = 4, W = 256 = 2^8
    ToneSetup t = resolve_setup(p, s, reference_calibration());
    const temporal::Target g = temporal::target_of(t);
    EXPECT_NEAR(g.exposure, 2.0, 1e-12);
    EXPECT_NEAR(g.values.scalar("lwmax_stops"), 8.0, 1e-12);
    temporal::Target v = g;
    v.values.set("lwmax_stops", 6.0);
    temporal::apply_target(t, v);
    EXPECT_NEAR(t.white, 64.0, 1e-12);
    EXPECT_NEAR(t.curve(64.0), 1.0, 1e-14);
    // A given Lwmax is not adaptive
    p = make_params("drago", OptionMap({ { "--lwmax", "500" } }));
    const ToneSetup u = resolve_setup(p, s, reference_calibration());
    EXPECT_EQ(u.white, 500.0);
    EXPECT_TRUE(std::isnan(temporal::target_of(u).values.scalar("lwmax_stops")));
}

TEST(Drago, OptionErrorsNameTheRange)
{
    auto error = [](std::initializer_list<std::pair<const std::string, std::string>> v) {
        try {
            make_params("drago", OptionMap(v));
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(error({ { "--bias", "0" } }), "--bias: 0 is out of range; expected 0 < bias <= 1");
    EXPECT_EQ(error({ { "--bias", "1.5" } }), "--bias: 1.5 is out of range; expected 0 < bias <= 1");
    EXPECT_EQ(error({ { "--bias", "nan" } }), "--bias: nan is out of range; expected 0 < bias <= 1");
    EXPECT_EQ(error({ { "--lwmax", "0" } }), "--lwmax: 0 is out of range; expected 0 < lwmax <= 1e30, or max");
    EXPECT_EQ(error({ { "--lwmax", "inf" } }), "--lwmax: inf is out of range; expected 0 < lwmax <= 1e30, or max");
    EXPECT_EQ(error({ { "--lwmax", "x" } }), "--lwmax: 'x' is not a number");
    EXPECT_EQ(error({ { "--bias", "1" }, { "--lwmax", "max" } }), "no error");
}

TEST(Peer, DragoMatchesPfstmoDrago03)
{
    OTM_REQUIRE_SHARED_HDR();
    if (run("command -v pfstmo_drago03 >/dev/null && command -v pfsinexr >/dev/null").code != 0)
        GTEST_SKIP() << "pfstools is not installed (apt-get install pfstools pfstmo)";
    const std::string dir = temp_dir("peer_drago");
    int compared = 0;
    for (const std::string& rel : pfs_clean_images()) {
        const std::string in = shared_hdr() + "/" + rel;
        for (const char* bias : { "0.85", "0.7" }) {
            const std::string pfs = dir + "/pfs.exr", ours = dir + "/ours.exr";
            ASSERT_EQ(run("pfsinexr " + quote(in) + " | pfstmo_drago03 --bias " + bias + " | pfsoutexr " + quote(pfs)).code, 0);
            const RunResult r = run(quote(cli()) + " apply " + quote(in) + " -o " + quote(ours)
                                    + " --operator drago --bias " + bias + " --display linear --gamut none --depth float");
            ASSERT_EQ(r.code, 0) << r.output;
            const Image a = read_image(pfs), b = read_image(ours);
            ASSERT_EQ(a.pixel_count(), b.pixel_count());
            double worst = 0;
            for (size_t i = 0; i < a.pixel_count(); ++i)
                for (int c = 0; c < 3; ++c) {
                    // Display-linear, as a display shows it: clipped to [0, 1]
                    const double x = std::clamp(double(a.pixel(i)[c]), 0.0, 1.0);
                    const double y = std::clamp(double(b.pixel(i)[c]), 0.0, 1.0);
                    worst = std::max(worst, std::fabs(x - y));
                    ASSERT_LE(std::fabs(x - y), kPeerTol)
                        << rel << " bias " << bias << " pixel " << i << " channel " << c << ": pfstmo " << x << " ours " << y;
                }
            std::printf("[ pfstmo ] %s bias %s: worst display-linear difference %.2e\n", rel.c_str(), bias, worst);
            ++compared;
        }
    }
    EXPECT_GE(compared, 4) << "too few clean real images to compare";
}
