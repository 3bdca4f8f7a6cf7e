// Local adaptation (engine/local.h; filters/gaussian.h, operators/reinhard/dodge_burn.h,
// operators/ward94/ward94.h): the exact Gaussians against a direct double-precision
// convolution, Reinhard 2002 dodging-and-burning and Ward 1994 with a local adaptation
// luminance against the paper's formulas by hand, the halo bound, the pipeline and the CLI.
#include "engine/local.h"
#include "engine/pipeline.h"
#include "engine/auto.h"
#include "naming.h"
#include "plugin.h"
#include "operators/reinhard/reinhard.h"
#include "operators/ward94/ward94.h"
#include "filters/gaussian_reference.h"
#include "scenes/scenes.h"
#include "helpers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <random>

using namespace otm;
using namespace otm::test;

namespace {

using reference::reflect;

// Direct convolution in double at every pixel (filters/gaussian_reference.h; local_kernel_1d is
// checked against erf by hand below)
std::vector<double> direct_2d(const std::vector<double>& p, int w, int h, double sigma_p, int radius)
{
    const std::vector<double> k = local_kernel_1d(sigma_p, radius);
    std::vector<double> out(p.size(), 0.0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            out[size_t(y) * w + x] = reference::direct_2d_at(p, w, h, k, radius, x, y);
    return out;
}

// The same sum done separably (rows, then columns): equal in exact arithmetic, for the wide kernels
std::vector<double> direct_separable(const std::vector<double>& p, int w, int h, double sigma_p, int radius)
{
    const std::vector<double> k = local_kernel_1d(sigma_p, radius);
    std::vector<double> t(p.size(), 0.0), out(p.size(), 0.0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double acc = 0;
            for (int d = -radius; d <= radius; ++d)
                acc += k[size_t(d + radius)] * p[size_t(y) * w + size_t(reflect(x + d, w))];
            t[size_t(y) * w + x] = acc;
        }
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double acc = 0;
            for (int d = -radius; d <= radius; ++d)
                acc += k[size_t(d + radius)] * t[size_t(reflect(y + d, h)) * w + x];
            out[size_t(y) * w + x] = acc;
        }
    return out;
}

// Log-uniform HDR values over 7 orders of magnitude
std::vector<double> hdr_plane(int w, int h, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-3.0, 4.0);
    std::vector<double> p(size_t(w) * h);
    for (double& v : p)
        v = std::pow(10.0, u(rng));
    return p;
}

double max_rel(const std::vector<double>& a, const std::vector<double>& b)
{
    double m = 0;
    for (size_t i = 0; i < a.size(); ++i)
        m = std::max(m, std::fabs(a[i] - b[i]) / std::fabs(b[i]));
    return m;
}

Image grey_image(int w, int h, const std::function<double(int, int)>& f)
{
    Image img = Image::make(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float* p = img.pixel(size_t(y) * w + x);
            p[0] = p[1] = p[2] = float(f(x, y));
        }
    return img;
}

PipelineResult run_local(const Image& img, const std::string& op, bool local, Display d = Display::Linear)
{
    Pipeline pl;
    pl.tone = operator_info(op).defaults();
    pl.tone.local = local;
    pl.display = d;
    return run_pipeline(pl, Image(img));
}

}  // namespace

// erf(sqrt 2) = 0.95449973610364158 (Abramowitz and Stegun 7.1.26 tables; mpmath): the centre
// weight of the s = 1 profile (sigma_p = 1/(2 sqrt 2), so (1/2)/sigma_p = sqrt 2)
TEST(Local, KernelWeightsAreErfIntegralsAndSumToOne)
{
    const std::vector<double> k = local_kernel_1d(kLocalAlpha1, 40);
    EXPECT_NEAR(k[40], 0.95449973610364158, 1e-15);
    // erf(3 sqrt 2) = 0.99999999802682471 (mpmath): w(1) = (erf(3 sqrt 2) - erf(sqrt 2)) / 2
    EXPECT_NEAR(k[41], (0.99999999802682471 - 0.95449973610364158) / 2, 1e-15);
    EXPECT_NEAR(k[39], k[41], 1e-17);
    double sum = 0;
    for (double v : k)
        sum += v;
    EXPECT_NEAR(sum, 1.0, 1e-15);
    // The transfer function at frequency 0 is the kernel's sum, for every scale
    for (int i = 0; i <= 12; ++i)
        EXPECT_NEAR(local_transfer(kLocalAlpha1 * std::pow(1.6, i), 37)[0], 1.0, 1e-14) << "scale " << i;
}

TEST(Local, GaussiansMatchDirectDoubleConvolution)
{
    const int w = 37, h = 23;  // odd sizes; the widest kernel is wider than the frame
    const std::vector<double> p = hdr_plane(w, h, 7);
    const GaussianBank bank(p, w, h, 2);
    double worst = 0;
    for (int i = 0; i <= 12; ++i) {
        const double sp = kLocalAlpha1 * std::pow(1.6, i);
        const int radius = int(std::ceil(8.0 * sp)) + 2;  // erfc(8) ~ 1e-29: the rest of the tail
        std::vector<double> fast;
        bank.convolve(sp, fast);
        const std::vector<double> ref = i <= 5 ? direct_2d(p, w, h, sp, radius) : direct_separable(p, w, h, sp, radius);
        const double e = max_rel(fast, ref);
        worst = std::max(worst, e);
        EXPECT_LT(e, 1e-4) << "scale 1.6^" << i << " (sigma_p " << sp << " px)";
    }
    // Double rounding, for the record (1e-4 is the bar)
    EXPECT_LT(worst, 1e-9);
    RecordProperty("max_relative_error", std::to_string(worst));
}

TEST(Local, ConstantImageGivesTheGlobalResult)
{
    const Image img = grey_image(40, 30, [](int, int) { return 2.5; });
    for (const std::string op : { "reinhard", "ward94" }) {
        const PipelineResult g = run_local(img, op, false), l = run_local(img, op, true);
        ASSERT_EQ(l.log.size(), 1u);
        for (size_t i = 0; i < img.pixel_count(); ++i)
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(l.tone.image.pixel(i)[c], g.tone.image.pixel(i)[c], 1e-6) << operator_info(op).name();
    }
    // And the global result is eq. 3 at the key: L = 0.18 (constant frame), Ld = 0.18 / 1.18
    const PipelineResult l = run_local(img, "reinhard", true);
    EXPECT_NEAR(l.tone.image.pixel(0)[1], 0.18 / 1.18, 2e-6);
}

// A bright disc on a dark ground: far from the edge every Gaussian sees one level, V_1 = L, and
// eq. 9 is eq. 3 with the frame's scale a / L~w (L~w by hand from the two levels' pixel counts)
TEST(Local, DiscFarFromTheEdgeMatchesTheGlobalCurve)
{
    const int n = 320;
    const double r = 100, bright = 100.0, dark = 0.01, delta = kDefaultDelta;
    auto inside = [&](int x, int y) { return std::hypot(x - 159.5, y - 159.5) < r; };
    std::vector<double> Y(size_t(n) * n);
    double logsum = 0;
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            Y[size_t(y) * n + x] = inside(x, y) ? bright : dark;
            logsum += std::log(delta + Y[size_t(y) * n + x]);
        }
    const double lw = std::exp(logsum / (double(n) * n)), key = 0.18, s = key / lw;
    std::vector<double> L(Y.size()), Ld;
    for (size_t i = 0; i < Y.size(); ++i)
        L[i] = s * Y[i];
    DodgeBurnOptions o;
    o.key = key;
    dodge_and_burn(L, n, n, o, Ld);
    int checked = 0;
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            // 80 px from the edge: the widest Gaussian (sigma_p = 15.2 px) weighs the other side
            // by exp(-(80/15.2)^2) = 1e-12 of it
            const double d = std::fabs(std::hypot(x - 159.5, y - 159.5) - r);
            if (d < 80)
                continue;
            const double l = L[size_t(y) * n + x];
            ASSERT_NEAR(Ld[size_t(y) * n + x], l / (1 + l), 1e-9 * l / (1 + l)) << x << ", " << y;
            ++checked;
        }
    EXPECT_GT(checked, 2000);

    // Ward 1994 with the local adaptation luminance: in the disc Lwa is the disc's own delta + Y
    Image img = grey_image(n, n, [&](int x, int y) { return inside(x, y) ? bright : dark; });
    Pipeline pl;
    pl.tone = operator_info("ward94").defaults();
    pl.tone.local = true;
    pl.tone.own<Ward94Options>().adapt_radius = 4;  // px
    pl.tone.own<Ward94Options>().adapt_radius_degrees = false;
    pl.display = Display::Linear;
    pl.tone.gamut = GamutPolicy::None;
    const PipelineResult res = run_pipeline(pl, std::move(img));
    const double nits = kDefaultNitsPerUnit;
    const double m_disc = (1.0 / 100.0) * std::pow((1.219 + std::pow(50.0, 0.4)) / (1.219 + std::pow((delta + bright) * nits, 0.4)), 2.5);
    const double m_dark = (1.0 / 100.0) * std::pow((1.219 + std::pow(50.0, 0.4)) / (1.219 + std::pow((delta + dark) * nits, 0.4)), 2.5);
    // Ward 1994 eq. 6 by hand; the disc maps above display white and clips, the ground does not
    EXPECT_NEAR(res.tone.image.pixel(size_t(160) * n + 160)[1], std::min(1.0, m_disc * nits * bright), 1e-6);
    EXPECT_NEAR(res.tone.image.pixel(0)[1], m_dark * nits * dark, 1e-6 * m_dark * nits * dark);
    EXPECT_LT(m_dark * nits * dark, 1.0);
}

// A high-contrast step: the pixels on both sides of the edge choose the smallest scale, and the
// overshoot on the bright side stays within the bound of the smallest kernel
TEST(Local, StepEdgeChoosesTheSmallestScaleWithinTheHaloBound)
{
    const int w = 96, h = 24, edge = 48;
    const double dark = 0.01, bright = 1000.0;
    std::vector<double> L(size_t(w) * h), Ld;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            L[size_t(y) * w + x] = x < edge ? dark : bright;
    DodgeBurnOptions o;
    std::vector<uint8_t> map;
    dodge_and_burn(L, w, h, o, Ld, &map);
    for (int y = 0; y < h; ++y) {
        EXPECT_EQ(map[size_t(y) * w + edge - 1], 0) << "dark side, row " << y;
        EXPECT_EQ(map[size_t(y) * w + edge], 0) << "bright side, row " << y;
    }
    // Halo bound. At the edge s_m = 1, so V_1 >= w0^2 L with w0 = erf(sqrt 2) the centre weight:
    // Ld <= L / (1 + w0^2 L), at most 1/w0^2 = 1.098 of eq. 3's plateau. We hold the whole
    // bright side to 5 % above its plateau (a scale chosen too large would give ~2x), and the
    // dark side never above its plateau (burning darkens, it does not brighten)
    const double w0 = 0.95449973610364158;
    const double plateau_b = bright / (1 + bright), plateau_d = dark / (1 + dark);
    double over = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double v = Ld[size_t(y) * w + x];
            if (x >= edge) {
                over = std::max(over, v / plateau_b - 1);
                EXPECT_LE(v, bright / (1 + w0 * w0 * bright) * (1 + 1e-12));
            } else {
                EXPECT_LE(v, plateau_d * (1 + 1e-9)) << x;
            }
        }
    EXPECT_LT(over, 0.05);
    RecordProperty("bright_side_overshoot", std::to_string(over));
    // Far from the edge on both sides the plateaus hold (eq. 3)
    EXPECT_NEAR(Ld[size_t(12) * w + 0], plateau_d, 1e-3 * plateau_d);
    EXPECT_NEAR(Ld[size_t(12) * w + w - 1], plateau_b, 1e-3 * plateau_b);
}

TEST(Local, ColorKeepsChromaticity)
{
    // A red-ish patch in a grey frame: local and global outputs have the same RGB ratios
    Image img = grey_image(48, 32, [](int x, int) { return x < 24 ? 0.05 : 20.0; });
    for (size_t i = 0; i < img.pixel_count(); ++i)
        img.pixel(i)[0] *= 1.5f, img.pixel(i)[2] *= 0.5f;
    const PipelineResult l = run_local(img, "reinhard", true);
    for (size_t i = 0; i < img.pixel_count(); ++i) {
        const float* in = img.pixel(i);
        const float* out = l.tone.image.pixel(i);
        if (out[0] >= 1.0f)
            continue;  // clipped
        EXPECT_NEAR(out[0] / out[1], in[0] / in[1], 1e-5);
        EXPECT_NEAR(out[2] / out[1], in[2] / in[1], 1e-5);
    }
}

TEST(Local, OptionsAndErrors)
{
    Params p = operator_info("ward94").defaults();
    Ward94Options& w = p.own<Ward94Options>();
    parse_adapt_radius("0.5deg", w);
    EXPECT_TRUE(w.adapt_radius_degrees);
    EXPECT_DOUBLE_EQ(adapt_radius_px(p, 3840), 0.5 * 3840 / 60.0);  // --fov 60
    parse_adapt_radius("16px", w);
    EXPECT_FALSE(w.adapt_radius_degrees);
    EXPECT_DOUBLE_EQ(w.adapt_radius, 16);
    EXPECT_THROW(parse_adapt_radius("0", w), Error);
    EXPECT_THROW(parse_adapt_radius("2degs", w), Error);
    p = operator_info("gamma").defaults();
    p.local = true;
    EXPECT_THROW(validate(p), Error);
    p = operator_info("reinhard").defaults();
    p.local = true;
    p.own<ReinhardOptions>().per_channel = true;  // eq. 9 maps luminance
    EXPECT_THROW(validate(p), Error);
    p.own<ReinhardOptions>().per_channel = false;
    p.own<ReinhardOptions>().local_epsilon = 0;
    EXPECT_THROW(validate(p), Error);
    p.own<ReinhardOptions>().local_epsilon = 0.05;
    EXPECT_NO_THROW(validate(p));

    const std::string dir = temp_dir("local_cli");
    const std::string in = dir + "/interior.exr";
    write_exr(in, make_scene("sunlit_interior", 96, 64), PixelDepth::Float);
    RunResult r = run(quote(cli()) + " apply " + quote(in) + " -o " + quote(dir + "/g.png") + " --operator gamma --local");
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.output.find("--local: operator 'gamma' has no local variant"), std::string::npos) << r.output;
    r = run(quote(cli()) + " apply " + quote(in) + " -o " + quote(dir + "/r.png") + " --operator reinhard --local --scales 0");
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.output.find("--scales: 0 is out of range"), std::string::npos) << r.output;
    r = run(quote(cli()) + " apply " + quote(in) + " -o " + quote(dir + "/w.png") + " --operator ward94 --local --adapt-radius -3");
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.output.find("--adapt-radius: '-3' is out of range"), std::string::npos) << r.output;
    r = run(quote(cli()) + " apply " + quote(in) + " -o " + quote(dir + "/r.png") + " --operator reinhard --local");
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("local: Reinhard 2002 dodging-and-burning"), std::string::npos) << r.output;
    r = run(quote(cli()) + " apply " + quote(in) + " -o " + quote(dir + "/w.png") + " --operator ward94 --local --adapt-radius 4px");
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("local: Ward 1994"), std::string::npos) << r.output;
}

// The advice by hand. Half the frame at Y = 1e-4, half at 1e3: p1 = 1e-4, p99 = 1e3, so the
// range is log2(1e7) = 23.25 stops; L~w = sqrt((1e-4 + 1e-5)(1e3 + 1e-5)) = 0.3317, s = 0.5427,
// eq. 3 maps the dark half to 5.4e-5 (sRGB code 7e-4 < 0.05) and the bright half to 0.998 (code
// 0.999 > 0.95): all of the frame is crushed. At 0.1 and 0.4 (2 stops) none is.
TEST(Local, AdviceByHand)
{
    for (const bool wide : { true, false }) {
        const double lo = wide ? 1e-4 : 0.1, hi = wide ? 1e3 : 0.4;
        const Image img = grey_image(40, 20, [&](int x, int) { return x < 20 ? lo : hi; });
        const ImageStats st = compute_stats(img, luminance_weights(img.chromaticities));  // with percentiles
        const ToneSetup t = operator_info("reinhard").resolve(operator_info("reinhard").defaults(), st,
                                                                        reference_calibration());
        const LocalAdvice a = advise_local(img, t, st);
        EXPECT_NEAR(a.range_stops, std::log2(hi / lo), 1e-5);
        EXPECT_NEAR(a.crushed_low, wide ? 0.5 : 0.0, 1e-12);
        EXPECT_NEAR(a.crushed_high, wide ? 0.5 : 0.0, 1e-12);
        EXPECT_EQ(a.recommended, wide);
        EXPECT_NE(a.reason.find("stops"), std::string::npos);
    }
}

// The auto policy: the sunlit interior (> 7 orders, window and room) calls for local adaptation;
// the overcast scene goes to an operator without a local variant; the decision is in the report
TEST(Local, AutoRecommendsLocalOnlyWhereTheSceneNeedsIt)
{
    const Recommendation hi = recommend(make_scene("sunlit_interior", 320, 240));
    EXPECT_TRUE(hi.params.local);
    const nlohmann::ordered_json j = hi.to_json();
    EXPECT_TRUE(j["local"].get<bool>());
    EXPECT_GE(j["local_range_stops"].get<double>(), kLocalRangeStops);
    EXPECT_GE(j["local_crushed_fraction"].get<double>(), kLocalCrushed);
    const Recommendation r = recommend(make_scene("overcast", 160, 120));
    EXPECT_FALSE(r.params.local);
    bool found = false;
    for (const Decision& d : r.decisions)
        if (d.name == "local") {
            found = true;
            EXPECT_EQ(d.value, "no");
            EXPECT_NE(d.reason.find("no local variant"), std::string::npos) << d.reason;
        }
    EXPECT_TRUE(found);
}

// Gradient compression or dodging-and-burning, by hand. Reinhard's widest neighbourhood is
// 4 sigma of the last surround (sec. 3.2): eq. 5's exp(-r^2/(alpha s)^2) has sigma = alpha s /
// sqrt 2, so 4 alpha_2 1.6^7 / sqrt 2 = 4 (1.6 / (2 sqrt 2)) 1.6^7 / sqrt 2 = 1.6^8 = 42.95 px:
// cells of 43 px. Two frames with the same luminance histogram, half at Y = a, half at 4900 a
// (12.26 stops), a = 1: L~w = 70 (delta 1e-5 moves it by 5e-6 relative), s = 0.18 / 70, so
// eq. 2 gives L = 12.6 and 0.00257, and eq. 3 maps them to 0.9265 (code 0.967 > 0.95) and
// 0.00257 (code 0.033 < 0.05): every pixel is crushed, so local adaptation is called for in both.
//   - halves, each 86 px wide: every 43-px cell is one of the two values, all crushed (1.0);
//   - 1-px stripes: each cell's mean is about 12.6 x 21/43 or 22/43 = 6.15..6.45, which eq. 3
//     maps to 0.860..0.866 (code 0.936..0.939): no cell is crushed (0.0); the neighbourhoods of
//     dodging-and-burning see that mean too.
TEST(Local, GradientAdviceByHand)
{
    const double a = 1.0, b = 4900 * a;
    const double reach = std::pow(1.6, 8);
    EXPECT_NEAR(operator_info("reinhard").local_reach_px(operator_info("reinhard").defaults(), 172), reach, 1e-9);
    EXPECT_NEAR(reach, 42.95, 0.005);
    EXPECT_TRUE(std::isinf(operator_info("fattal").local_reach_px(operator_info("fattal").defaults(), 172)));
    EXPECT_TRUE(operator_info("fattal").spatial_by_default());
    EXPECT_FALSE(operator_info("reinhard").spatial_by_default());
    // Ward 1994 local: 4 sigma, sigma = --adapt-radius (0.5 deg of a 60 deg field = width / 120 px)
    EXPECT_NEAR(operator_info("ward94").local_reach_px(operator_info("ward94").defaults(), 1200), 4 * 1200 / 120.0, 1e-9);
    ToneSetup halves_setup;
    for (const bool halves : { true, false }) {
        const Image img = grey_image(172, 43, [&](int x, int) { return (halves ? x < 86 : x % 2 == 0) ? a : b; });
        const ImageStats st = compute_stats(img, luminance_weights(img.chromaticities));
        const ToneSetup t = operator_info("reinhard").resolve(operator_info("reinhard").defaults(), st,
                                                              reference_calibration());
        EXPECT_NEAR(t.scale * b, 12.6, 1e-4);
        if (halves)
            halves_setup = t;
        const LocalAdvice la = advise_local(img, t, st);
        EXPECT_NEAR(la.crushed, 1.0, 1e-12);
        const GradientAdvice ga = advise_gradient(img, t, reach);
        EXPECT_EQ(ga.cells_x, 4);
        EXPECT_EQ(ga.cells_y, 1);
        EXPECT_NEAR(ga.wide_crushed, halves ? 1.0 : 0.0, 1e-12);
        EXPECT_NEAR(ga.wide_crushed_low, halves ? 0.5 : 0.0, 1e-12);
        EXPECT_EQ(ga.recommended, halves);
        // The policy: fattal for the halves, Reinhard's dodging-and-burning for the stripes
        const Recommendation r = recommend(img);
        EXPECT_TRUE(r.params.local);
        EXPECT_EQ(r.params.op, halves ? "fattal" : "reinhard");
        const nlohmann::ordered_json j = r.to_json();
        EXPECT_NEAR(j["gradient_wide_crushed_fraction"].get<double>(), halves ? 1.0 : 0.0, 1e-12);
        bool found = false;
        for (const Decision& d : r.decisions)
            if (d.name == "gradient") {
                found = true;
                EXPECT_EQ(d.value, halves ? "yes" : "no");
                EXPECT_NE(d.reason.find(halves ? "4 x 1 cells of 43 px" : "local variant reaches the crushed regions"),
                          std::string::npos)
                    << d.reason;
            }
        EXPECT_TRUE(found);
    }
    // NaN and Inf are counted out, never summed, with the halves' setup (a -> L = 0.00257,
    // crushed low; b -> 12.6, crushed high). The 8 x 8 frame is one cell; its left half is +Inf
    // or NaN, its right half a or b: the cell's mean is a or b. Summing +Inf would crush the
    // dark cell high; summing NaN would crush nothing.
    const float inf = std::numeric_limits<float>::infinity();
    const Image with_inf = grey_image(8, 8, [&](int x, int) { return x < 4 ? double(inf) : a; });
    const GradientAdvice gi = advise_gradient(with_inf, halves_setup, reach);
    EXPECT_EQ(gi.cells_x, 1);
    EXPECT_EQ(gi.wide_crushed_low, 1.0);
    EXPECT_EQ(gi.wide_crushed_high, 0.0);
    const Image with_nan = grey_image(8, 8, [&](int x, int) { return x < 4 ? std::nan("") : b; });
    const GradientAdvice gn = advise_gradient(with_nan, halves_setup, reach);
    EXPECT_EQ(gn.wide_crushed_high, 1.0);
    EXPECT_TRUE(gn.recommended);
}

// On the real images where local adaptation is called for (docs/local.md): the wide-range test
// chart goes to gradient compression, Desk and Tree keep dodging-and-burning; TMQI agrees on each
// (docs/local.md's table, from scripts/local_rule.sh)
TEST(Local, GradientRuleOnRealImages)
{
    OTM_REQUIRE_SHARED_HDR();
    const struct {
        const char* file;
        const char* op;
    } cases[] = { { "TestImages/WideFloatRange.exr", "fattal" }, { "ScanLines/Desk.exr", "reinhard" },
                  { "ScanLines/Tree.exr", "reinhard" } };
    for (const auto& c : cases) {
        const Recommendation r = recommend(read_image(shared_hdr() + "/" + c.file));
        EXPECT_TRUE(r.params.local) << c.file;
        EXPECT_EQ(r.params.op, c.op) << c.file;
    }
    const Recommendation hi = recommend(make_scene("sunlit_interior", 320, 240));
    EXPECT_EQ(hi.params.op, "reinhard");
}

// A host with the config: measure the look, the local step with that setup, then the look on the
// CPU. Equal to the exact engine's local pipeline within the config's accuracy (README: 2.4e-5
// display-linear, held to 3e-5 there)
TEST(Local, PluginHostBeforeTheLookMatchesTheEngine)
{
    const auto config = OCIO_NAMESPACE::Config::CreateFromFile(config_path().c_str());
    const Image scene = make_scene("sunlit_interior", 160, 120);
    for (const char* look : { "Photographic key 0.18", "Ward 1994" }) {
        plugin::LookProcessor lp(config, look, names::kSceneLinear, names::kDisplayLinear);
        Image img = scene;
        const plugin::Adaptation ad = lp.adapt(img);
        Params p = lp.look().params;
        p.local = true;
        const LocalReport rep = local_adapt(img, ad.setup, p, ad.stats, ad.calibration);
        EXPECT_TRUE(rep.applied);
        lp.apply(img);
        Pipeline pl;
        pl.tone = p;
        pl.display = Display::Linear;
        const PipelineResult ref = run_pipeline(pl, Image(scene));
        double worst = 0;
        for (size_t i = 0; i < img.pixel_count(); ++i)
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::fabs(std::clamp(double(img.pixel(i)[c]), 0.0, 1.0)
                                                  - double(ref.tone.image.pixel(i)[c])));
        EXPECT_LT(worst, 3e-5) << look;
    }
}
