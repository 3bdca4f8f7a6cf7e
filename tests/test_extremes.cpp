// Numerical stability at the extremes, through every operator and every path: the exact
// engine (every look's parameters and every operator), OCIO CPU through the plugin, and bloom.
// Required everywhere: finite output inside the display range, monotone in input luminance,
// finite statistics and adaptive values, and black for an all-black frame.
#include "operators/registry.h"
#include "config_builder.h"
#include "naming.h"
#include "engine/tonemap.h"
#include "helpers.h"
#include "filters/bloom.h"
#include "engine/local.h"
#include "engine/pipeline.h"
#include "plugin.h"
#include "operators/gamma/gamma.h"
#include "operators/reinhard/reinhard.h"
#include "operators/ward94/ward94.h"

#include <Imath/half.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

using namespace otm;
using namespace otm::test;

namespace {
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInfF = std::numeric_limits<float>::infinity();
using json = nlohmann::json;

// Tolerance of a display value computed by the engine against the paper's formula evaluated by
// hand (mpmath, 40 digits): the float statistics path (log-average within kStatsFloatRel =
// 1e-6 relative, which moves Ld = L/(1+L) by at most 0.85e-6 relative), the engine's sRGB /
// gamma table (<= 4.7e-7 relative, engine/tonemap.cpp) and float output rounding (6e-8).
constexpr double kEngineTol = 2e-6;

// Expects every pixel of `img` to be RGB (r, g, b) exactly, alpha `a`.
void expect_every_pixel(const Image& img, float r, float g, float b, float a, const std::string& what)
{
    for (size_t i = 0; i < img.pixel_count(); ++i) {
        const float* q = img.pixel(i);
        ASSERT_EQ(q[0], r) << what << " pixel " << i;
        ASSERT_EQ(q[1], g) << what << " pixel " << i;
        ASSERT_EQ(q[2], b) << what << " pixel " << i;
        ASSERT_EQ(q[3], a) << what << " pixel " << i;
    }
}

// The analyze --json output as JSON (the whole output must parse)
json analyze_json(const std::string& file)
{
    const RunResult a = run(quote(cli()) + " analyze --json " + quote(file));
    EXPECT_EQ(a.code, 0) << a.output;
    try {
        return json::parse(a.output);
    } catch (const json::exception& e) {
        ADD_FAILURE() << "analyze --json is not JSON: " << e.what() << "\n" << a.output;
        return json();
    }
}

// A count in the analyze --json output: an unsigned integer
uint64_t json_count(const json& j, const char* key)
{
    if (!j.is_object() || !j.contains(key) || !j[key].is_number_unsigned()) {
        ADD_FAILURE() << key << " is not an unsigned integer in\n" << j.dump(2);
        return ~uint64_t(0);
    }
    return j[key].get<uint64_t>();
}

// Every extreme value of the issue
std::vector<float> extreme_values()
{
    std::vector<float> v = { 0.0f, -0.0f, std::numeric_limits<float>::denorm_min(), 1e-40f,
                             float(half(std::numeric_limits<half>::denorm_min())), 6.0e-5f /* half normal min ~6.1e-5 */,
                             65504.0f, 65519.0f, 65520.0f /* rounds to half +Inf */, 70000.0f, kInfF, -kInfF, kNaN,
                             -1.0f, -1e30f, std::numeric_limits<float>::max() };
    for (int e = -30; e <= 30; ++e)
        v.push_back(float(std::pow(10.0, e)));
    return v;
}

// One pixel per (value, pattern): the value in R only (G, B = 0.18), in all channels, and
// saturated primaries at that value
Image extreme_grid()
{
    const std::vector<float> v = extreme_values();
    Image img = Image::make(int(v.size()), 5);
    for (size_t i = 0; i < v.size(); ++i) {
        float* one = img.pixel(i);
        one[0] = v[i], one[1] = 0.18f, one[2] = 0.18f;
        float* all = img.pixel(v.size() + i);
        all[0] = all[1] = all[2] = v[i];
        for (int p = 0; p < 3; ++p) {
            float* prim = img.pixel((2 + p) * v.size() + i);
            prim[0] = prim[1] = prim[2] = 0.0f;
            prim[p] = v[i];
        }
    }
    return img;
}

std::vector<Image> extreme_images()
{
    std::vector<Image> imgs;
    imgs.push_back(extreme_grid());
    imgs.push_back(Image::make(7, 5));  // all black
    Image c = Image::make(9, 4);
    for (size_t i = 0; i < c.pixel_count(); ++i)
        c.pixel(i)[0] = c.pixel(i)[1] = c.pixel(i)[2] = 3.0f;
    imgs.push_back(c);                   // constant
    Image one = Image::make(1, 1);
    one.pixel(0)[0] = 1e10f;
    imgs.push_back(one);                 // 1x1
    Image row = Image::make(1, 33), col = Image::make(33, 1);
    for (int i = 0; i < 33; ++i) {
        row.pixel(i)[1] = float(std::pow(2.0, i - 16));
        col.pixel(i)[2] = float(std::pow(2.0, i - 16));
    }
    imgs.push_back(row);                 // 1xN
    imgs.push_back(col);                 // Nx1
    Image wide = Image::make(100000, 2);  // very wide
    for (size_t i = 0; i < wide.pixel_count(); ++i)
        wide.pixel(i)[0] = wide.pixel(i)[1] = wide.pixel(i)[2] = float(std::pow(10.0, double(i % 61) - 30));
    imgs.push_back(wide);
    Image nan_all = Image::make(3, 3);
    for (size_t i = 0; i < 9; ++i)
        nan_all.pixel(i)[0] = nan_all.pixel(i)[1] = nan_all.pixel(i)[2] = kNaN;
    imgs.push_back(nan_all);             // all NaN
    return imgs;
}

void expect_display_range(const Image& out, const std::string& what)
{
    for (size_t i = 0; i < out.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c) {
            const float v = out.pixel(i)[c];
            ASSERT_TRUE(std::isfinite(v)) << what << " pixel " << i << " channel " << c;
            ASSERT_GE(v, 0.0f) << what << " pixel " << i;
            ASSERT_LE(v, 1.0f) << what << " pixel " << i;
        }
}

// A grey ramp 1e-30 .. 1e30 (with 0 first): output luminance must not decrease
Image grey_ramp()
{
    Image img = Image::make(62, 1);
    for (int i = 1; i < 62; ++i)
        img.pixel(i)[0] = img.pixel(i)[1] = img.pixel(i)[2] = float(std::pow(10.0, i - 31));
    return img;
}

void expect_monotone(const Image& out, const std::string& what)
{
    const Vec3 w = luminance_weights(rec709_chromaticities());
    double prev = -1;
    for (size_t i = 0; i < out.pixel_count(); ++i) {
        const float* p = out.pixel(i);
        const double y = w[0] * p[0] + w[1] * p[1] + w[2] * p[2];
        // Float output: the engine's float path and its double path for huge values (above 1e18)
        // differ by float rounding, 1e-7 in luminance; 1e-6 is 1/4000 of an 8-bit code
        ASSERT_GE(y, prev - 1e-6) << what << " at ramp step " << i;
        prev = y;
    }
}
}  // namespace

TEST(Extremes, StatisticsAndAdaptiveValuesStayFinite)
{
    for (const Image& img : extreme_images()) {
        const ImageStats s = compute_stats(img, luminance_weights(img.chromaticities));
        EXPECT_TRUE(std::isfinite(s.log_average) && s.log_average > 0) << img.width << "x" << img.height;
        EXPECT_TRUE(std::isfinite(s.max) && std::isfinite(s.min) && std::isfinite(s.p999));
        for (const LookDef& l : all_looks()) {
            const ToneSetup t = resolve_setup(l.params, s, reference_calibration());
            EXPECT_TRUE(std::isfinite(t.scale) && t.scale > 0) << l.name;
            EXPECT_TRUE(std::isfinite(exposure_for_scale(t.scale))) << l.name;
        }
    }
    // NaN and Inf are counted, never summed
    const ImageStats g = compute_stats(extreme_grid(), luminance_weights(rec709_chromaticities()));
    EXPECT_EQ(g.nan_count, 5u);      // the NaN column, 5 patterns
    EXPECT_EQ(g.inf_count, 10u);     // +Inf and -Inf columns, 5 patterns each (65520 is finite in float)
}

TEST(Extremes, ExactEngineEveryOperatorAndLook)
{
    std::vector<Params> all;
    for (const LookDef& l : all_looks())
        all.push_back(l.params);
    for (const auto& op : operators()) {
        Params p;
        p.op = op->name();
        all.push_back(p);
    }
    Params burn;
    burn.own<ReinhardOptions>().white_mode = WhiteMode::Max;
    all.push_back(burn);
    Params autok;
    autok.own<ReinhardOptions>().key_auto = true;
    autok.own<ReinhardOptions>().white_mode = WhiteMode::Auto;
    all.push_back(autok);
    for (GamutPolicy g : { GamutPolicy::Scale, GamutPolicy::Desaturate }) {
        Params p;
        p.gamut = g;
        all.push_back(p);
    }
    for (const Params& p : all) {
        const std::string name = operator_info(p.op).name();
        for (const Image& img : extreme_images()) {
            for (Display d : { Display::SRGB, Display::Gamma, Display::Linear }) {
                ToneResult r = tonemap_image(img, p, d, reference_calibration());
                expect_display_range(r.image, name);
            }
        }
        expect_monotone(tonemap_image(grey_ramp(), p, Display::Linear, reference_calibration()).image, name);
        for (Display d : { Display::SRGB, Display::Gamma, Display::Linear }) {
            const std::string what = name + " display " + std::to_string(int(d));
            // All black gives black: Y = 0, so L = 0 and Ld = 0 (eq. 2-4; every operator maps 0
            // to 0), encoded 0 by sRGB and gamma; alpha (1 from Image::make) passes through
            const Image black = Image::make(5, 5);
            expect_every_pixel(tonemap_image(black, p, d, reference_calibration()).image, 0.0f, 0.0f, 0.0f, 1.0f,
                               what + " black frame");
            // Input policy (engine/tonemap.h), one pixel per rule:
            //   +Inf in one channel: display white (1, 1, 1);  NaN in every channel: 0;
            //   negatives and -Inf: 0 (so the pixel has Y = 0 and is black)
            Image pol = Image::make(3, 1);
            pol.pixel(0)[1] = kInfF;
            pol.pixel(1)[0] = pol.pixel(1)[1] = pol.pixel(1)[2] = kNaN;
            pol.pixel(2)[0] = -1.0f, pol.pixel(2)[1] = -kInfF, pol.pixel(2)[2] = -1e30f;
            const ToneResult ri = tonemap_image(pol, p, d, reference_calibration());
            for (int c = 0; c < 3; ++c) {
                EXPECT_EQ(ri.image.pixel(0)[c], 1.0f) << what << " +Inf pixel, channel " << c;
                EXPECT_EQ(ri.image.pixel(1)[c], 0.0f) << what << " NaN pixel, channel " << c;
                EXPECT_EQ(ri.image.pixel(2)[c], 0.0f) << what << " negative pixel, channel " << c;
            }
            for (size_t i = 0; i < 3; ++i)
                EXPECT_EQ(ri.image.pixel(i)[3], 1.0f) << what << " alpha of pixel " << i;
        }
    }
}

TEST(Extremes, ExactEngineDefaultReinhardOnExtremeFramesByHand)
{
    // Params{}: Reinhard 2002 eq. 1-3, key a = 0.18, delta = 1e-5, no white, clip. Values by
    // hand (mpmath) from the RP 177 weights 0.21263900587151036, 0.71516867876775593,
    // 0.072192315360733715 (sum 1):
    //   constant 3.0 frame: Lw = 3, L~w = 3 + 1e-5 (eq. 1), L = 0.18 * 3 / 3.00001 = 0.17999940
    //     (eq. 2), Ld = L / (1 + L) = 0.15254194197191533 (eq. 3), grey;
    //     sRGB: 1.055 Ld^(1/2.4) - 0.055 = 0.42694556620252671; gamma 2.2: Ld^(1/2.2) = 0.42541549571910349
    //   1x1 frame (1e10, 0, 0): Lw = 0.212639 * 1e10, L = 0.18 Lw / (Lw + 1e-5), Ld = 0.18/1.18
    //     (to 1e-16), R = 1e10 / Lw * Ld = 0.7173771917158551, G = B = 0;
    //     sRGB 0.86364407482492107, gamma 2.2: 0.85986587002444327
    const Params p;
    ASSERT_EQ(p.op, "reinhard");
    ASSERT_EQ(p.own<ReinhardOptions>().key, 0.18);
    Image c = Image::make(9, 4);
    for (size_t i = 0; i < c.pixel_count(); ++i)
        c.pixel(i)[0] = c.pixel(i)[1] = c.pixel(i)[2] = 3.0f;
    Image one = Image::make(1, 1);
    one.pixel(0)[0] = 1e10f;  // exact in float
    struct Expect {
        Display d;
        double grey, red;
    };
    for (const Expect& e : { Expect{ Display::Linear, 0.15254194197191533, 0.7173771917158551 },
                             Expect{ Display::SRGB, 0.42694556620252671, 0.86364407482492107 },
                             Expect{ Display::Gamma, 0.42541549571910349, 0.85986587002444327 } }) {
        const ToneResult rc = tonemap_image(c, p, e.d, reference_calibration());
        for (size_t i = 0; i < rc.image.pixel_count(); ++i)
            for (int ch = 0; ch < 3; ++ch)
                ASSERT_NEAR(rc.image.pixel(i)[ch], e.grey, kEngineTol) << "display " << int(e.d) << " pixel " << i;
        const ToneResult r1 = tonemap_image(one, p, e.d, reference_calibration());
        EXPECT_NEAR(r1.image.pixel(0)[0], e.red, kEngineTol) << "display " << int(e.d);
        EXPECT_EQ(r1.image.pixel(0)[1], 0.0f) << "display " << int(e.d);
        EXPECT_EQ(r1.image.pixel(0)[2], 0.0f) << "display " << int(e.d);
    }
}

TEST(Extremes, OcioCpuThroughThePluginEveryLook)
{
    auto cfg = OCIO::Config::CreateFromFile(config_path().c_str());
    for (const LookDef& l : all_looks()) {
        for (const Image& img : extreme_images()) {
            plugin::LookProcessor lp(cfg, l.name, names::kSceneLinear, names::kSRGBDisplay);
            lp.adapt(img);
            EXPECT_TRUE(std::isfinite(lp.exposure()));
            Image out = img;
            lp.apply(out);
            // What a display shows: the encoded value clamped to the code range. Values must
            // already be finite and non-negative; the clamp is only at the top.
            for (size_t i = 0; i < out.pixel_count(); ++i)
                for (int c = 0; c < 3; ++c) {
                    float& v = out.pixel(i)[c];
                    ASSERT_TRUE(std::isfinite(v)) << l.name << " pixel " << i << " of " << img.width << "x" << img.height;
                    ASSERT_GE(v, 0.0f) << l.name << " pixel " << i;
                    v = std::min(std::max(v, 0.0f), 1.0f);
                }
            // +Inf pixels reach display white (the night look's white is its blue-shifted grey)
            for (size_t i = 0; i < img.pixel_count(); ++i) {
                if (img.pixel(i)[0] == kInfF || img.pixel(i)[1] == kInfF || img.pixel(i)[2] == kInfF) {
                    const float* q = out.pixel(i);
                    ASSERT_NEAR(std::max({ q[0], q[1], q[2] }), 1.0f, 1e-4) << l.name;
                }
            }
        }
        plugin::LookProcessor lp(cfg, l.name, names::kSceneLinear, names::kDisplayLinear);
        Image ramp = grey_ramp();
        lp.adapt(ramp);
        lp.apply(ramp);
        for (float& v : ramp.rgba)
            v = std::min(v, 1.0f);
        expect_monotone(ramp, l.name);
        Image black = Image::make(4, 4);
        lp.adapt(black);
        lp.apply(black);
        // Display-linear black for every look (exposure and curve map 0 to 0), alpha kept
        expect_every_pixel(black, 0.0f, 0.0f, 0.0f, 1.0f, l.name + " black frame");
    }
}

TEST(Extremes, BloomEveryMethod)
{
    for (BloomMethod m : { BloomMethod::Direct, BloomMethod::FFT, BloomMethod::Fast })
        for (const Image& img : extreme_images()) {
            if (img.width > 1000 && m == BloomMethod::Direct)
                continue;  // the very wide frame: fft and fast only (direct is the same code)
            BloomOptions o;
            o.radius = 8;
            o.method = m;
            Image out;
            bloom(out, img, o);
            for (size_t i = 0; i < out.pixel_count(); ++i) {
                const float* s = img.pixel(i);
                if (!(std::isfinite(s[0]) && std::isfinite(s[1]) && std::isfinite(s[2])))
                    continue;  // passes through for the tone mapper
                for (int c = 0; c < 3; ++c)
                    ASSERT_TRUE(std::isfinite(out.pixel(i)[c])) << bloom_method_name(m) << " pixel " << i;
            }
            // Then tone mapping gives the display range
            ToneResult r = tonemap_image(out, Params{}, Display::SRGB, reference_calibration());
            expect_display_range(r.image, bloom_method_name(m));
        }
}

// Local adaptation (Reinhard dodging-and-burning, Ward with a local Lwa) on every extreme frame:
// display values finite in [0, 1], through sRGB and display-linear
TEST(Extremes, LocalAdaptation)
{
    for (const std::string op : { "reinhard", "ward94" })
        for (Display d : { Display::SRGB, Display::Linear })
            for (const Image& img : extreme_images()) {
                Pipeline pl;
                pl.tone = operator_info(op).defaults();
                pl.tone.local = true;
                if (op == "ward94")
                    parse_adapt_radius("3px", pl.tone.own<Ward94Options>());  // the frames are small

                pl.display = d;
                const PipelineResult r = run_pipeline(pl, Image(img));
                expect_display_range(r.tone.image, operator_info(op).name() + " --local, " + std::to_string(img.width)
                                                       + "x" + std::to_string(img.height));
            }
}

TEST(Extremes, ThroughTheFilePathHalfAndFloat)
{
    const std::string dir = temp_dir("extremes_files");
    const Image grid = extreme_grid();
    for (PixelDepth d : { PixelDepth::Half, PixelDepth::Float }) {
        const std::string in = dir + (d == PixelDepth::Half ? "/grid_half.exr" : "/grid_float.exr");
        write_exr(in, grid, d);
        for (const auto& op : operators())
            for (const char* engine : { "exact", "ocio" }) {
                const std::string out = dir + "/out.exr";
                std::string cmd = quote(cli()) + " apply " + quote(in) + " -o " + quote(out) + " --display linear";
                if (std::string(engine) == "ocio") {
                    std::string look;
                    for (const LookDef& l : all_looks())
                        if (l.params.op == op->name() && look.empty())
                            look = l.name;
                    if (look.empty())
                        continue;  // an operator without an OCIO look (ward97: its curve is per image)
                    cmd += " --engine ocio --config " + quote(config_path()) + " --look " + quote(look);
                } else {
                    cmd += " --operator " + op->name();
                }
                const RunResult r = run(cmd);
                ASSERT_EQ(r.code, 0) << cmd << "\n" << r.output;
                expect_display_range(read_image(out), op->name() + " " + engine);
            }
    }
    // analyze reports the NaN and Inf counts, as integers, at the top level and in the
    // recommendation's statistics, and finite statistics as numbers
    const json a = analyze_json(dir + "/grid_float.exr");
    const ImageStats g = compute_stats(grid, luminance_weights(rec709_chromaticities()));
    ASSERT_EQ(g.nan_count, 5u);
    ASSERT_EQ(g.inf_count, 10u);
    EXPECT_EQ(json_count(a, "nan_count"), 5u) << a.dump(2);   // the NaN column, 5 patterns
    EXPECT_EQ(json_count(a, "inf_count"), 10u) << a.dump(2);  // the +Inf and -Inf columns
    EXPECT_EQ(json_count(a, "pixel_count"), grid.pixel_count());
    EXPECT_EQ(json_count(a, "nonpositive_count"), g.nonpositive_count);
    EXPECT_EQ(json_count(a, "negative_channel_count"), g.negative_channel_count);
    ASSERT_TRUE(a.contains("recommendation") && a["recommendation"].contains("statistics")) << a.dump(2);
    EXPECT_EQ(json_count(a["recommendation"]["statistics"], "nan_count"), 5u);
    EXPECT_EQ(json_count(a["recommendation"]["statistics"], "inf_count"), 10u);
    for (const char* k : { "log_average", "min", "max", "mean", "p1", "p50", "p99", "p99_9", "auto_key" }) {
        ASSERT_TRUE(a.contains(k)) << k;
        ASSERT_TRUE(a[k].is_number()) << k << " is " << a[k].dump() << ": the statistics must stay finite";
    }
    EXPECT_EQ(a["log_average"].get<double>(), g.log_average);
    EXPECT_EQ(a["max"].get<double>(), g.max);
}

TEST(Extremes, RealTestImages)
{
    OTM_REQUIRE_SHARED_HDR();
    const std::string dir = temp_dir("extremes_real");
    for (const char* f : { "TestImages/AllHalfValues.exr", "TestImages/BrightRingsNanInf.exr", "TestImages/WideFloatRange.exr" })
        for (const auto& op : operators()) {
            const std::string out = dir + "/out.exr";
            const RunResult r = run(quote(cli()) + " apply " + quote(shared_hdr() + "/" + f) + " -o " + quote(out)
                                    + " --display linear --operator " + op->name());
            ASSERT_EQ(r.code, 0) << f << " " << op->name() << "\n" << r.output;
            expect_display_range(read_image(out), std::string(f) + " " + op->name());
        }
    // BrightRingsNanInf has NaN and Inf pixels: the counts are those of the file, as integers
    const std::string rings = shared_hdr() + "/TestImages/BrightRingsNanInf.exr";
    const Image ri = read_image(rings);
    const ImageStats rs = compute_stats(ri, luminance_weights(ri.chromaticities));
    ASSERT_GT(rs.nan_count, 0u) << "BrightRingsNanInf has NaN pixels";
    ASSERT_GT(rs.inf_count, 0u) << "BrightRingsNanInf has Inf pixels";
    const json a = analyze_json(rings);
    EXPECT_EQ(json_count(a, "nan_count"), rs.nan_count) << a.dump(2);
    EXPECT_EQ(json_count(a, "inf_count"), rs.inf_count) << a.dump(2);
    EXPECT_EQ(json_count(a, "pixel_count"), ri.pixel_count());
}
