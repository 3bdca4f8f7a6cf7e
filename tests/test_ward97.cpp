// Ward Larson, Rushmeier & Piatko 1997 histogram adjustment (operators/ward97/ward97.h): Ferwerda's
// threshold, the histogram, the ceilings and the trim loop by hand, the linear fallback, the engine
// on a frame whose pixels are its foveal boxes, NaN and Inf counted out, the adaptive curve through
// temporal adaptation, and the option errors.
#include "core/vision.h"
#include "engine/pipeline.h"
#include "engine/temporal.h"
#include "engine/tonemap.h"
#include "helpers.h"
#include "operators/night/acuity.h"
#include "operators/night/night.h"
#include "operators/registry.h"
#include "operators/ward97/ward97.h"
#include "scenes/scenes.h"
#include "util/format.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <limits>

using namespace otm;
using namespace otm::test;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kLn100 = std::log(100.0);

// The first line of a command's output
std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

// A histogram of `counts` over [b_min, b_max] (ln cd/m^2), as ward97_histogram gives one
Ward97Histogram histogram(std::vector<double> counts, double b_min, double b_max, double b_mean)
{
    Ward97Histogram h;
    for (size_t i = 0; i < counts.size(); ++i)
        h.counts[i] = counts[i];
    for (double c : counts)
        h.total += c;
    h.b_min = b_min, h.b_max = b_max, h.b_mean = b_mean;
    return h;
}

}  // namespace

TEST(Ward97, FerwerdaThresholdByHand)
{
    // Each branch of Ferwerda 1996 (core/vision.h), log10 dLt from log10 La by hand:
    //   La = 100:   2 - 1.255 = 0.745
    //   La = 10:    (0.249 + 0.65)^2.7 - 0.72 = 0.899^2.7 - 0.72 = 0.750155 - 0.72 = 0.030155
    //   La = 0.1:   -1 - 0.395 = -1.395
    //   La = 0.01:  (0.405 (-2) + 1.6)^2.18 - 2.86 = 0.79^2.18 - 2.86 = 0.598173 - 2.86 = -2.261827
    //   La = 1e-5:  -2.86 (the absolute threshold)
    EXPECT_NEAR(std::log10(ferwerda_threshold_nits(100.0)), 0.745, 1e-12);
    EXPECT_NEAR(std::log10(ferwerda_threshold_nits(10.0)), 0.030155, 1e-6);
    EXPECT_NEAR(std::log10(ferwerda_threshold_nits(0.1)), -1.395, 1e-12);
    EXPECT_NEAR(std::log10(ferwerda_threshold_nits(0.01)), -2.261827, 1e-6);
    EXPECT_NEAR(std::log10(ferwerda_threshold_nits(1e-5)), -2.86, 1e-12);
    // The rod and cone curves meet at log10 La = -0.0184 (within 1e-4 in log10 dLt)
    const double below = std::log10(ferwerda_threshold_nits(std::pow(10.0, -0.0184 - 1e-12)));
    const double above = std::log10(ferwerda_threshold_nits(std::pow(10.0, -0.0184 + 1e-12)));
    EXPECT_NEAR(below, above, 1e-4);
    // Monotone over 1e-8 .. 1e8 cd/m^2 (the Weber branches and the joins)
    double prev = 0;
    for (int i = -80; i <= 80; ++i) {
        const double t = ferwerda_threshold_nits(std::pow(10.0, i / 10.0));
        EXPECT_GE(t, prev) << i;
        prev = t;
    }
    // The extremes: 0, negative and NaN the absolute threshold; +Inf +Inf
    EXPECT_EQ(ferwerda_threshold_nits(0.0), std::pow(10.0, -2.86));
    EXPECT_EQ(ferwerda_threshold_nits(-1.0), std::pow(10.0, -2.86));
    EXPECT_EQ(ferwerda_threshold_nits(kNaN), std::pow(10.0, -2.86));
    EXPECT_EQ(ferwerda_threshold_nits(kInf), kInf);
}

TEST(Ward97, HistogramByHand)
{
    // Boxes at 1, 10, 100, 1000 cd/m^2, no points. lw_max = 1.01 * 1000, b_max = ln 1010 = 6.917706;
    // the minimum 1 is above 1e-7, so one bin is added below it:
    //   b_min = b_max - (b_max - ln 1) 100/99 = 6.917706 - 6.987582 = -0.069876
    // Bin of b: int(100 (b - b_min) / 6.987582): ln 1 -> 1 (the bottom edge of bin 1),
    // ln 10 = 2.302585 -> 33.95 -> 33, ln 100 = 4.605170 -> 66.90 -> 66, ln 1000 = 6.907755 -> 99.86 -> 99.
    // Then half of bin 1 moves into bin 0.
    const Ward97Histogram h = ward97_histogram({ 1, 10, 100, 1000 }, {});
    EXPECT_TRUE(h.bottom_duplicated);
    EXPECT_NEAR(h.b_max, std::log(1010.0), 1e-12);
    EXPECT_NEAR(h.b_min, std::log(1010.0) * (1 - 100.0 / 99.0), 1e-12);
    EXPECT_NEAR(h.b_min, -0.069876, 1e-6);
    EXPECT_EQ(h.total, 4.0);
    EXPECT_EQ(h.samples, 4);
    EXPECT_NEAR(h.b_mean, 1.5 * std::log(10.0), 1e-12);  // (0 + 1 + 2 + 3) ln 10 / 4
    for (int i = 0; i < kWard97Bins; ++i) {
        const double want = i == 0 || i == 1 ? 0.5 : (i == 33 || i == 66 || i == 99) ? 1.0 : 0.0;
        EXPECT_EQ(h.counts[size_t(i)], want) << "bin " << i;
    }
    // Points weigh as much as the boxes together: boxes {1, 10}, four points at 100 -> 2/4 each;
    // a zero sample puts the bottom at 1e-7 cd/m^2, with no bin added; NaN and Inf count nowhere
    const Ward97Histogram p = ward97_histogram({ 0, 10, kNaN, kInf }, { 100, 100, 100, 100 });
    EXPECT_FALSE(p.bottom_duplicated);
    EXPECT_NEAR(p.b_min, std::log(1e-7), 1e-12);
    EXPECT_NEAR(p.b_max, std::log(101.0), 1e-12);
    EXPECT_EQ(p.samples, 5);  // 10 and the four points (0 is below the bins, NaN and Inf nowhere)
    EXPECT_DOUBLE_EQ(p.total, 1.0 + 4 * 0.25);  // the boxes' count in range (1) over the 4 points
    // Nothing visible: no bins, total 0, and the curve is the linear scale
    const Ward97Histogram e = ward97_histogram({ 0, 1e-9, kNaN }, {});
    EXPECT_EQ(e.total, 0.0);
    const Ward97Curve c = ward97_adjust(e, {}, Ward97Ceiling::Linear);
    EXPECT_TRUE(c.linear) << c.why;
}

TEST(Ward97, UniformHistogramIsItsOwnCumulative)
{
    // 100 equal bins over 10 ln units (4.34 decades > the display's 2): the linear ceiling is
    // T db / ln 100 = 100 * 0.1 / 4.60517 = 2.17 per bin, above each bin's 1: nothing is cut, one
    // pass, P = i / 100 at the edges. At b = 5 (the middle) P = 1/2: Bd = ln 1 + ln 100 / 2,
    // Ld = 10 cd/m^2, shown as (10 - 1) / (100 - 1) = 0.090909
    const Ward97Histogram h = histogram(std::vector<double>(100, 1.0), 0.0, 10.0, 5.0);
    const Ward97Display d;
    const Ward97Curve c = ward97_adjust(h, d, Ward97Ceiling::Linear);
    EXPECT_FALSE(c.linear) << c.why;
    EXPECT_EQ(c.iterations, 1);
    EXPECT_NEAR(ward97_ceiling(c, d, Ward97Ceiling::Linear, 0, 100.0), 100 * 0.1 / kLn100, 1e-12);
    for (int i = 0; i <= kWard97Bins; ++i)
        EXPECT_NEAR(c.P[size_t(i)], i / 100.0, 1e-15) << i;
    EXPECT_NEAR(ward97_display_value(c, d, 5.0), 9.0 / 99.0, 1e-12);
    // Between edges P is linear in b: at b = 2.55, P = 0.255, Ld = 100^0.255 cd/m^2
    EXPECT_NEAR(ward97_display_value(c, d, 2.55), (std::pow(100.0, 0.255) - 1) / 99, 1e-12);
    // The ends: black at and below b_min, white at and above b_max; NaN black
    EXPECT_EQ(ward97_display_value(c, d, -3.0), 0.0);
    EXPECT_EQ(ward97_display_value(c, d, 0.0), 0.0);
    EXPECT_EQ(ward97_display_value(c, d, 10.0), 1.0);
    EXPECT_EQ(ward97_display_value(c, d, 40.0), 1.0);
    EXPECT_EQ(ward97_display_value(c, d, kNaN), 0.0);
    EXPECT_EQ(c.why, "histogram of " + std::string("4.34294") + " decades onto the display's 2, linear ceiling: 1 pass, "
                                                                "100 % of the samples kept");
}

TEST(Ward97, ThePeakIsCutUntilTheTrimIsUnderTolerance)
{
    // Bin 50 holds 100 samples, the 99 others 1 each: T = 199, db = 0.1, display ln 100.
    //   pass 1: ceiling c1 = 199 * 0.1 / ln 100 = 4.3212: bin 50 cut by 95.68 > 2.5 % of 199
    //   pass 2: T2 = 99 + c1 = 103.32, c2 = T2 * 0.1 / ln 100 = 2.2436: cut by c1 - c2 = 2.08,
    //           under 2.5 % of T2 = 2.58: done, bin 50 = c2
    const Ward97Histogram h = [] {
        std::vector<double> v(100, 1.0);
        v[50] = 100;
        return histogram(v, 0.0, 10.0, 5.0);
    }();
    const Ward97Display d;
    const Ward97Curve c = ward97_adjust(h, d, Ward97Ceiling::Linear);
    const double c1 = 199 * 0.1 / kLn100, T2 = 99 + c1, c2 = T2 * 0.1 / kLn100;
    EXPECT_NEAR(c1, 4.3212, 1e-4);
    EXPECT_NEAR(c2, 2.2436, 1e-4);
    EXPECT_LT(c1 - c2, 0.025 * T2);
    EXPECT_FALSE(c.linear) << c.why;
    EXPECT_EQ(c.iterations, 2);
    EXPECT_NEAR(c.counts[50], c2, 1e-12);
    for (int i = 0; i < 100; ++i)
        if (i != 50)
            EXPECT_EQ(c.counts[size_t(i)], 1.0) << i;
    // P is the distribution the last pass cut against, before its own cut (pcond3.c mkbrmap
    // leaves the loop without mkcumf): bin 50 at c1, T = 99 + c1
    EXPECT_NEAR(c.P[50], 50 / (99 + c1), 1e-12);
    EXPECT_NEAR(c.P[51], (50 + c1) / (99 + c1), 1e-12);
    // The ceiling holds within the tolerance: what the curve's histogram (its P steps times its T)
    // has above its ceiling T db / ln 100, summed, is under 2.5 % of T
    const double T = 99 + c1;
    double over = 0;
    for (int i = 0; i < 100; ++i)
        over += std::max(0.0, (c.P[size_t(i) + 1] - c.P[size_t(i)]) * T - T * 0.1 / kLn100);
    EXPECT_NEAR(over, c1 - c2, 1e-9);  // bin 50 alone
    EXPECT_LE(over, 0.025 * T);
}

TEST(Ward97, HumanCeilingByHand)
{
    // The human ceiling of bin i under the current curve: T db / ln 100 * (dLt(Ld)/dLt(Lw)) (Lw/Ld)
    // at the bin's centre. Uniform histogram over ln Lw in [0, 10]: bin 0's centre b = 0.05,
    // P = 0.5 / 100 there, Ld = 100^0.005 = 1.023293 cd/m^2, Lw = e^0.05 = 1.051271 cd/m^2.
    const Ward97Histogram h = histogram(std::vector<double>(100, 1.0), 0.0, 10.0, 5.0);
    const Ward97Display d;
    const Ward97Curve c = ward97_adjust(h, d, Ward97Ceiling::Linear);
    const double Lw = std::exp(0.05), Ld = std::pow(100.0, 0.005);
    const double want = 100 * 0.1 / kLn100 * ferwerda_threshold_nits(Ld) / ferwerda_threshold_nits(Lw) * Lw / Ld;
    EXPECT_NEAR(ward97_ceiling(c, d, Ward97Ceiling::Human, 0, 100.0), want, 1e-12);
    // Above 10^1.9 cd/m^2 on both sides dLt is Weber (dLt = La 10^-1.255): the human ceiling is
    // the linear one. Display 1e3 .. 1e5 cd/m^2 (ldmax 1e5), scene e^7 .. e^17 cd/m^2.
    const Ward97Display bright{ 1e5, 100 };
    const Ward97Histogram hb = histogram(std::vector<double>(100, 1.0), 7.0, 17.0, 12.0);
    const Ward97Curve cb = ward97_adjust(hb, bright, Ward97Ceiling::Human);
    for (int i = 0; i < 100; i += 9)
        EXPECT_NEAR(ward97_ceiling(cb, bright, Ward97Ceiling::Human, i, 100.0),
                    ward97_ceiling(cb, bright, Ward97Ceiling::Linear, i, 100.0), 1e-9)
            << i;
}

TEST(Ward97, LinearScaleWhereTheSceneFitsOrTheCeilingEmptiesTheHistogram)
{
    const Ward97Display d;
    // A range of 1.5 decades fits the display's 2: Ld = k Lw with k = Ld_mid / Lwa (linear) or
    // dLt(Ld_mid) / dLt(Lwa) (human), Ld_mid = sqrt(1 * 100) = 10 cd/m^2, Lwa = e^3 cd/m^2
    const Ward97Histogram fits = histogram(std::vector<double>(100, 1.0), 2.0, 2.0 + 1.5 * std::log(10.0), 3.0);
    const Ward97Curve lin = ward97_adjust(fits, d, Ward97Ceiling::Linear);
    ASSERT_TRUE(lin.linear);
    EXPECT_NEAR(lin.k, 10.0 / std::exp(3.0), 1e-12);
    EXPECT_EQ(lin.black, 0.0);
    const Ward97Curve hum = ward97_adjust(fits, d, Ward97Ceiling::Human);
    EXPECT_NEAR(hum.k, ferwerda_threshold_nits(10.0) / ferwerda_threshold_nits(std::exp(3.0)), 1e-12);
    // Shown as Ld / Ldmax (pcond's linear output): Lw = 2 cd/m^2 -> k 2 / 100, also below the
    // curve's range (k Lw continues down to black); white from k Lw = 100 on
    for (double Lw : { 2.0, 1e-3, 1e-12, 50.0 })
        EXPECT_NEAR(ward97_display_value(lin, d, std::log(Lw)), std::min(lin.k * Lw / 100, 1.0), 1e-12) << Lw;
    EXPECT_EQ(ward97_display_value(lin, d, std::log(100.0 / lin.k) + 1e-9), 1.0);
    // The operator's inverse: exact on the line, also below the curve's range
    ToneSetup ts = operator_info("ward97").resolve(operator_info("ward97").defaults(), reference_stats(),
                                                   reference_calibration());
    ASSERT_EQ(ts.nodes.size(), size_t(3 + kWard97Bins + 1));
    for (double v : { 1e-9, 1e-4, 0.005, 0.3, 0.99 }) {
        const double L = ts.inverse_curve(v);
        EXPECT_NEAR(ts.curve(L), v, 1e-9 * v + 1e-15) << v;
    }
    EXPECT_EQ(lin.why, "the scene's 1.5 decades fit the display's 2: linear, Ld = " + fmt_num(lin.k) + " Lw");
    // Two spikes 16 decades apart: every pass cuts both to T db / ln 100 with db = 0.37, T falls
    // by 0.16 each pass, and after a few passes under 2.5 % of the start: the linear scale
    std::vector<double> two(100, 0.0);
    two[1] = two[99] = 50;
    const Ward97Histogram spikes = histogram(two, 0.0, 16 * std::log(10.0), 8 * std::log(10.0));
    const Ward97Curve s = ward97_adjust(spikes, d, Ward97Ceiling::Linear);
    EXPECT_TRUE(s.linear);
    EXPECT_NE(s.why.find("under 2.5 %"), std::string::npos) << s.why;
    // Each pass keeps 2 * (T db / ln 100) of T: the fraction 2 * 0.368414 / 4.605170 = 0.16 per pass;
    // 0.16^2 = 0.0256 is still above 2.5 %, 0.16^3 under it: three cutting passes
    const double keep = 2 * (16 * std::log(10.0) / 100) / kLn100;
    EXPECT_NEAR(keep, 0.16, 1e-3);
    EXPECT_EQ(s.iterations, 3);
}

TEST(Ward97, TheEngineMapsEachPixelOnItsOwnHistogram)
{
    // 66 pixels across at --fov 60 (2 tan 30 deg / (pi/180) = 66.2 boxes): each pixel is its own box
    // and its own point sample (16 * 66 > 66), so the histogram is the pixels' twice over.
    // Luminances 1e-2 .. 1e4 cd/m^2 at 100 cd/m^2 per unit: 6 decades onto the display's 2.
    std::vector<float> Y;
    for (int i = 0; i < 66; ++i)
        Y.push_back(float(std::pow(10.0, -4 + 6.0 * i / 65)));
    const Image img = grey_row(Y);
    const Vec3 w = luminance_weights(img.chromaticities);
    const Ward97Samples s = ward97_samples(img, w, 100.0, 60.0);
    EXPECT_EQ(s.boxes_x, 66);
    EXPECT_EQ(s.boxes_y, 1);
    EXPECT_EQ(s.point_stride, 1);
    ASSERT_EQ(s.boxes.size(), 66u);
    for (size_t i = 0; i < 66; ++i) {
        EXPECT_NEAR(s.boxes[i], 100.0 * (w[0] + w[1] + w[2]) * Y[i], 1e-9 * s.boxes[i]);
        EXPECT_EQ(s.points[i], s.boxes[i]);
    }
    for (Ward97Ceiling ceiling : { Ward97Ceiling::Linear, Ward97Ceiling::Human }) {
        Params p = operator_info("ward97").defaults();
        p.own<Ward97Options>().ceiling = ceiling;
        Calibration cal;
        cal.nits_per_unit = 100;
        const ToneResult r = tonemap_image(img, p, Display::Linear, cal, 1);
        const Ward97Curve c = ward97_adjust(ward97_histogram(s.boxes, s.points), {}, ceiling);
        EXPECT_FALSE(c.linear) << c.why;
        EXPECT_NE(r.setup.explain.find(c.why), std::string::npos) << r.setup.explain;
        for (size_t i = 0; i < 66; ++i) {
            const double want = ward97_display_value(c, {}, std::log(s.boxes[i]));
            EXPECT_NEAR(r.image.pixel(i)[1], want, 2e-6 + 1e-5 * want) << i << " " << r.setup.explain;
        }
        // The curve as the operator holds it (relative to Lwa) inverts to the pixels' own L
        for (size_t i = 10; i < 66; i += 11) {
            const double L = r.setup.scale * Y[i];
            const double f = r.setup.curve(L);
            if (f > 0 && f < 1)
                EXPECT_NEAR(r.setup.inverse_curve(f), L, 1e-6 * L) << i;
        }
    }
}

TEST(Ward97, NanAndInfAreCountedOutNeverSummed)
{
    // A frame and the same frame with NaN and Inf pixels in place of some of its values give the
    // same histogram as the frame without those pixels (a summed NaN would empty every box)
    std::vector<float> Y;
    for (int i = 0; i < 132; ++i)
        Y.push_back(float(std::pow(10.0, -3 + 5.0 * (i % 66) / 65)));
    Image a = grey_row(Y), b = grey_row(Y);
    b.pixel(7)[0] = NAN;
    b.pixel(70)[1] = INFINITY;
    const Vec3 w = luminance_weights(a.chromaticities);
    // 132 x 1 at --fov 60: 66 boxes of 2 pixels; the special pixels' boxes keep their other pixel
    const Ward97Samples sa = ward97_samples(a, w, 100.0, 60.0), sb = ward97_samples(b, w, 100.0, 60.0);
    ASSERT_EQ(sb.boxes.size(), sa.boxes.size());
    EXPECT_NEAR(sb.boxes[3], 100.0 * (w[0] + w[1] + w[2]) * Y[6], 1e-9 * sb.boxes[3]);  // pixel 6 alone
    EXPECT_NEAR(sb.boxes[35], 100.0 * (w[0] + w[1] + w[2]) * Y[71], 1e-9 * sb.boxes[35]);
    for (double v : sb.boxes)
        EXPECT_TRUE(std::isfinite(v));
    const Ward97Histogram h = ward97_histogram(sb.boxes, sb.points);
    EXPECT_TRUE(std::isfinite(h.total) && h.total > 0);
    EXPECT_TRUE(std::isfinite(h.b_mean));
    // The special pixels map as the engine's policy says: NaN black, +Inf white
    const ToneResult r = tonemap_image(b, operator_info("ward97").defaults(), Display::Linear, reference_calibration(), 1);
    EXPECT_EQ(r.image.pixel(7)[0], 0.0f);
    EXPECT_EQ(r.image.pixel(70)[1], 1.0f);
}

TEST(Ward97, AdaptiveCurveRoundTripsAndSmoothsMonotone)
{
    const Image img = make_scene("sunlit_interior", 160, 120);
    const Params p = operator_info("ward97").defaults();
    const ToneResult r = tonemap_image(img, p, Display::Linear, reference_calibration(), 1);
    const Operator& op = operator_info("ward97");
    const AdaptiveValues v = op.adaptive_values(r.setup);
    ASSERT_NE(v.find("brightness"), nullptr);
    EXPECT_TRUE(v.find("brightness")->curve);
    EXPECT_EQ(v.find("brightness")->nodes.size(), size_t(kWard97Bins + 1));
    // Set back onto a setup of another frame, the values give this frame's curve
    const ToneResult other = tonemap_image(make_scene("overcast", 160, 120), p, Display::Linear, reference_calibration(), 1);
    ToneSetup t = other.setup;
    EXPECT_NE(op.set_adaptive_values(t, v), "");
    t.scale = r.setup.scale;
    ASSERT_EQ(t.nodes.size(), r.setup.nodes.size());
    for (size_t i = 0; i < t.nodes.size(); ++i)  // through stops and back: within a few ulps
        EXPECT_NEAR(t.nodes[i], r.setup.nodes[i], 1e-14 * (1 + std::fabs(r.setup.nodes[i]))) << i;
    for (double L : { 1e-3, 0.1, 1.0, 3.0, 50.0 })
        EXPECT_NEAR(t.curve(L), r.setup.curve(L), 1e-12) << L;
    // A mean of two curves' values (what temporal smoothing forms) is a monotone curve in [0, 1]
    const AdaptiveValues u = op.adaptive_values(other.setup);
    AdaptiveValues mid;
    for (const AdaptiveValue& a : v.values()) {
        AdaptiveValue m = a;
        const AdaptiveValue* b = u.find(a.key);
        ASSERT_NE(b, nullptr);
        for (size_t i = 0; i < m.nodes.size(); ++i)
            m.nodes[i] = 0.5 * (a.nodes[i] + b->nodes[i]);
        mid.put(m);
    }
    ToneSetup tm = other.setup;
    op.set_adaptive_values(tm, mid);
    double prev = 0;
    for (int i = -200; i <= 200; ++i) {
        const double f = tm.curve(std::exp(i / 20.0));
        EXPECT_GE(f, prev) << i;
        EXPECT_LE(f, 1.0);
        prev = f;
    }
}

TEST(Ward97, OptionErrorsNameTheOptionAndItsRange)
{
    const std::string in = temp_dir("ward97_opts") + "/in.exr";
    write_exr(in, make_scene("overcast", 32, 24), PixelDepth::Float);
    const std::string base = quote(cli()) + " apply " + quote(in) + " -o " + quote(in + ".png") + " --operator ward97 ";
    const std::vector<std::pair<std::string, std::string>> cases = {
        { "--ldmax 0", "ocio-tonemap: --ldmax: 0 is out of range; expected 1e-6 <= ldmax <= 1e6 cd/m^2" },
        { "--ldmax 1e-300", "ocio-tonemap: --ldmax: 1e-300 is out of range; expected 1e-6 <= ldmax <= 1e6 cd/m^2" },
        { "--ldmax 2e6", "ocio-tonemap: --ldmax: 2e+06 is out of range; expected 1e-6 <= ldmax <= 1e6 cd/m^2" },
        { "--ldrange 1.5", "ocio-tonemap: --ldrange: 1.5 is out of range; expected 2 <= ldrange <= 1e6" },
        { "--ldrange nan", "ocio-tonemap: --ldrange: nan is out of range; expected 2 <= ldrange <= 1e6" },
        { "--ceiling visual", "ocio-tonemap: --ceiling: unknown ceiling 'visual'; expected human or linear" },
    };
    for (const auto& [opt, text] : cases) {
        const RunResult r = run(base + opt);
        EXPECT_NE(r.code, 0) << opt;
        EXPECT_EQ(first_line(r.output), text) << opt;
        EXPECT_FALSE(std::filesystem::exists(in + ".png")) << opt;
    }
}

TEST(Ward97, ShotChunkedEqualsTheSingleRunAndTheCurveFollowsTheFrames)
{
    // 8 frames: the sunlit interior brightening by a quarter stop a frame, then a cut to the overcast
    // scene (frames 7-8)
    const std::string d = temp_dir("ward97_shot");
    for (int f = 1; f <= 8; ++f) {
        Image img = make_scene(f <= 6 ? "sunlit_interior" : "overcast", 96, 72);
        const float k = float(std::exp2((f - 3) / 4.0));
        for (size_t i = 0; i < img.pixel_count(); ++i)
            for (int c = 0; c < 3; ++c)
                img.pixel(i)[c] *= k;
        write_exr(d + "/s." + std::to_string(f) + ".exr", img, PixelDepth::Float);
    }
    const std::string seq = quote(d + "/s.%d.exr");
    RunResult r = run(cli() + " apply " + seq + " --frames 1-8 --operator ward97 --temporal centered --display linear -o "
                      + quote(d + "/one.%d.exr"));
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* chunk : { "5-8", "1-4" }) {
        r = run(cli() + " analyze " + seq + " --frames " + chunk + " --operator ward97 --stats-dir " + quote(d + "/stats"));
        ASSERT_EQ(r.code, 0) << r.output;
    }
    r = run(cli() + " plan " + quote(d + "/stats") + " -o " + quote(d + "/plan.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* chunk : { "1-3", "4-8" }) {
        r = run(cli() + " apply " + seq + " --frames " + chunk + " --operator ward97 --plan " + quote(d + "/plan.json")
                + " --display linear -o " + quote(d + "/farm.%d.exr"));
        ASSERT_EQ(r.code, 0) << r.output;
    }
    for (int f = 1; f <= 8; ++f) {
        const Image a = read_image(d + "/farm." + std::to_string(f) + ".exr");
        const Image b = read_image(d + "/one." + std::to_string(f) + ".exr");
        EXPECT_EQ(a.rgba, b.rgba) << f;
    }
    // The plan: a cut at the scene change; within the first shot the planned curve is a smoothed
    // curve (monotone nodes in [0, 1]) between the frames' own
    std::ifstream pf(d + "/plan.json");
    const nlohmann::json plan = nlohmann::json::parse(pf);
    ASSERT_EQ(plan["frames"].size(), 8u);
    for (int i = 0; i < 8; ++i) {
        const auto& e = plan["frames"][size_t(i)];
        EXPECT_EQ(e["cut"].get<bool>(), i == 0 || i == 6) << i;
        const auto& nodes = e["planned"]["brightness"];
        ASSERT_EQ(nodes.size(), size_t(kWard97Bins + 1));
        double prev = 0;
        for (const auto& n : nodes) {
            EXPECT_GE(n.get<double>(), prev);
            EXPECT_LE(n.get<double>(), 1.0);
            prev = n.get<double>();
        }
    }
    // Centered smoothing is a weighted mean of the first shot's frames: each planned node of frame 3
    // lies between the frames' own values of that node (frames 1-6), and differs from frame 3's own
    std::vector<nlohmann::json> own;
    for (int f = 1; f <= 6; ++f) {
        std::ifstream sf(d + "/stats/frame_" + std::to_string(f) + ".json");
        own.push_back(nlohmann::json::parse(sf)["target"]["brightness"]);
    }
    const auto& planned = plan["frames"][2]["planned"]["brightness"];
    double moved = 0;
    for (size_t k = 0; k < planned.size(); ++k) {
        double lo = 1, hi = 0;
        for (const auto& o : own)
            lo = std::min(lo, o[k].get<double>()), hi = std::max(hi, o[k].get<double>());
        EXPECT_GE(planned[k].get<double>(), lo - 1e-12) << k;
        EXPECT_LE(planned[k].get<double>(), hi + 1e-12) << k;
        moved = std::max(moved, std::fabs(own[2][k].get<double>() - planned[k].get<double>()));
    }
    EXPECT_GT(moved, 0.0);  // smoothed, not the frame's own
}

TEST(Ward97, SamplesAreTheSameForAnyThreadCountAndCoverEveryPixel)
{
    // 301 x 157 at --fov 60: 66 x 35 boxes of uneven sizes; every pixel in exactly one box
    Image img = make_scene("sunlit_interior", 301, 157);
    const Vec3 w = luminance_weights(img.chromaticities);
    const Ward97Samples one = ward97_samples(img, w, 100.0, 60.0, 1), all = ward97_samples(img, w, 100.0, 60.0, 0);
    EXPECT_EQ(one.boxes, all.boxes);
    EXPECT_EQ(one.points, all.points);
    EXPECT_EQ(one.boxes_x, 66);
    EXPECT_EQ(one.boxes_y, 35);  // 2 tan 30 deg / (pi/180) * 157 / 301 = 66.158 * 0.52159 = 34.51 -> 35
    // A constant frame: every box's mean is the constant (no pixel lost or counted twice)
    for (size_t i = 0; i < img.pixel_count(); ++i)
        img.pixel(i)[0] = img.pixel(i)[1] = img.pixel(i)[2] = 0.25f;
    const Ward97Samples c = ward97_samples(img, w, 100.0, 60.0, 0);
    ASSERT_EQ(c.boxes.size(), size_t(66 * 35));
    for (double v : c.boxes)
        EXPECT_NEAR(v, 25.0 * (w[0] + w[1] + w[2]), 1e-12);
}

TEST(Ward97, MesopicAndAcuityAreTheNightModelsAtTheHistogramsAdaptation)
{
    // A dim scene (night street at 10 cd/m^2 per unit: La in the mesopic range)
    const Image img = make_scene("night_street", 160, 120);
    Calibration cal;
    cal.nits_per_unit = 10.0;
    Params plain = operator_info("ward97").defaults();
    Params dim = plain;
    dim.own<Ward97Options>().mesopic = true;
    const ToneResult a = tonemap_image(img, plain, Display::Linear, cal, 1);
    const ToneResult b = tonemap_image(img, dim, Display::Linear, cal, 1);
    // La is the histogram's Lwa, w is night's mesopic weight at La
    const double la = b.setup.viewer.la_nits;
    EXPECT_NEAR(la, cal.nits_per_unit / b.setup.scale, 1e-12 * la);
    EXPECT_GT(la, kMesopicLow);
    EXPECT_LT(la, kMesopicHigh);
    EXPECT_DOUBLE_EQ(b.setup.viewer.photopic_weight, mesopic_weight(la));
    EXPECT_FALSE(a.setup.viewer.modelled);
    // Each pixel: night's map at w, then the same curve on the mapped luminance
    const Vec3 w = luminance_weights(img.chromaticities);
    for (size_t i = 0; i < img.pixel_count(); i += 997) {
        double rgb[3] = { std::max(0.0f, img.pixel(i)[0]), std::max(0.0f, img.pixel(i)[1]), std::max(0.0f, img.pixel(i)[2]) };
        const Mat3 m = rgb_to_xyz(img.chromaticities);
        night_pixel(m, invert(m), b.setup.viewer.photopic_weight, rgb);
        const double Y = w[0] * rgb[0] + w[1] * rgb[1] + w[2] * rgb[2];
        const double Ld = b.setup.curve(b.setup.scale * Y);
        for (int c = 0; c < 3; ++c) {
            const double want = Y > 0 ? std::min(rgb[c] * Ld / Y, 1.0) : 0.0;
            EXPECT_NEAR(b.image.pixel(i)[c], want, 1e-5 + 1e-5 * want) << i << " " << c;
        }
    }
    // --acuity: the frame blurred with night's sigma at La before the curve (1200 px across 60
    // degrees: 20 px per degree, sigma 0.5 px at this La)
    const Image wide = make_scene("night_street", 1200, 300);
    Params blur = plain;
    blur.own<Ward97Options>().acuity = true;
    Pipeline pl;
    pl.tone = blur;
    pl.display = Display::Linear;
    pl.tone.nits_per_unit = 10.0;
    const PipelineResult r = run_pipeline(pl, Image(wide));
    ASSERT_FALSE(r.log.empty());
    EXPECT_NE(r.log[0].find("ward97 --acuity"), std::string::npos) << r.log[0];
    Image blurred = wide;
    NightSpatialOptions no;
    no.la_nits = r.tone.setup.viewer.la_nits;
    no.fov_degrees = blur.fov_degrees;
    night_spatial(blurred, no);
    EXPECT_GT(acuity_sigma_px(no.la_nits, wide.width, no.fov_degrees), 0.3);  // it blurs at this La
    Image want;
    apply_setup(want, blurred, r.tone.setup, luminance_weights(wide.chromaticities), Display::Linear, blur.gamma);
    float worst = 0;
    for (size_t i = 0; i < want.rgba.size(); ++i)
        worst = std::max(worst, std::fabs(want.rgba[i] - r.tone.image.rgba[i]));
    EXPECT_LE(worst, 1e-6f);
    // The options through the command line and the look tags' JSON
    const Params q = make_params("ward97", OptionMap({}, { "--mesopic", "--acuity" }));
    EXPECT_TRUE(q.own<Ward97Options>().mesopic);
    EXPECT_TRUE(q.own<Ward97Options>().acuity);
}

TEST(Ward97, FastPathMatchesTheReferenceOverWideRangesAndDisplays)
{
    // 14 decades of grey and colour (1e-7 .. 1e7 relative), with NaN, Inf and negatives, for the
    // default display, a 1e6 : 1 display of 1e6 cd/m^2 and the narrowest range, both ceilings
    Image img = Image::make(241, 3);
    for (int i = 0; i < 241; ++i) {
        const float y = float(std::pow(10.0, -7 + 14.0 * i / 240));
        const float row[3][3] = { { y, y, y }, { y, 0.3f * y, 0.05f * y }, { 0.1f * y, 0.6f * y, 1.4f * y } };
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                img.pixel(size_t(r) * 241 + size_t(i))[c] = row[r][c];
    }
    img.pixel(5)[0] = NAN;
    img.pixel(6)[1] = INFINITY;
    img.pixel(7)[2] = -3.0f;
    for (const auto& [ldmax, range] :
         std::vector<std::pair<double, double>>{ { 100, 100 }, { 1e6, 1000 }, { 1e6, 1e6 }, { 100, 2 } })
        for (Ward97Ceiling ceiling : { Ward97Ceiling::Human, Ward97Ceiling::Linear }) {
            Params p = operator_info("ward97").defaults();
            Ward97Options& o = p.own<Ward97Options>();
            o.ld_max = ldmax, o.ld_range = range, o.ceiling = ceiling;
            const ToneResult r = measure(img, p);
            // The float kernel serves displays up to 1000 : 1; wider ones run in double
            ASSERT_EQ(r.setup.op->has_fast_path(r.setup), range <= 1000) << range;
            for (Display d : { Display::SRGB, Display::Linear }) {
                Image a, b;
                apply_setup(a, img, r.setup, r.weights, d, p.gamma, 0, EnginePath::Fast);
                apply_setup(b, img, r.setup, r.weights, d, p.gamma, 0, EnginePath::Reference);
                float worst = 0;
                size_t at = 0;
                for (size_t i = 0; i < a.rgba.size(); ++i)
                    if (!(std::isnan(a.rgba[i]) && std::isnan(b.rgba[i])) && std::fabs(a.rgba[i] - b.rgba[i]) > worst)
                        worst = std::fabs(a.rgba[i] - b.rgba[i]), at = i;
                if (worst > 2e-6f)
                    std::printf("worst at pixel %zu channel %zu: %.9g vs %.9g, in %g %g %g\n", at / 4, at % 4, a.rgba[at], b.rgba[at],
                                img.rgba[at / 4 * 4], img.rgba[at / 4 * 4 + 1], img.rgba[at / 4 * 4 + 2]);
                EXPECT_LE(worst, 2e-6f) << ldmax << " " << range << " " << int(ceiling) << " display " << int(d) << ": "
                                        << r.setup.explain;
            }
        }
}
