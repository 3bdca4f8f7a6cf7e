// Numerical stability at the extremes, through every operator and every path: the exact
// engine (every look's parameters and every operator), OCIO CPU through the plugin, and bloom.
// Required everywhere: finite output inside the display range, monotone in input luminance,
// finite statistics and adaptive values, and black for an all-black frame.
#include "config/config_builder.h"
#include "config/naming.h"
#include "engine/tonemap.h"
#include "helpers.h"
#include "ocio_tonemap/bloom.h"
#include "ocio_tonemap/plugin.h"
#include "operators/gamma/gamma.h"

#include <Imath/half.h>

#include <algorithm>
#include <cmath>
#include <limits>

using namespace otm;
using namespace otm::test;

namespace {
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInfF = std::numeric_limits<float>::infinity();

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
    EXPECT_GE(g.inf_count, 10u);     // +Inf and -Inf columns
}

TEST(Extremes, ExactEngineEveryOperatorAndLook)
{
    std::vector<Params> all;
    for (const LookDef& l : all_looks())
        all.push_back(l.params);
    for (const auto& op : operators()) {
        Params p;
        p.op = op.id;
        all.push_back(p);
    }
    Params burn;
    burn.white_mode = WhiteMode::Max;
    all.push_back(burn);
    Params autok;
    autok.key_auto = true;
    autok.white_mode = WhiteMode::Auto;
    all.push_back(autok);
    for (GamutPolicy g : { GamutPolicy::Scale, GamutPolicy::Desaturate }) {
        Params p;
        p.gamut = g;
        all.push_back(p);
    }
    for (const Params& p : all) {
        const std::string name = operator_info(p.op).name;
        for (const Image& img : extreme_images()) {
            for (Display d : { Display::SRGB, Display::Gamma, Display::Linear }) {
                ToneResult r = tonemap_image(img, p, d, reference_calibration());
                expect_display_range(r.image, name);
            }
        }
        expect_monotone(tonemap_image(grey_ramp(), p, Display::Linear, reference_calibration()).image, name);
        // All black gives black
        const Image black = Image::make(5, 5);
        const ToneResult rb = tonemap_image(black, p, Display::SRGB, reference_calibration());
        for (float v : rb.image.rgba)
            ASSERT_TRUE(v == 0.0f || v == 1.0f);  // RGB 0, alpha 1
        // +Inf is white, NaN is black
        Image inf = Image::make(2, 1);
        inf.pixel(0)[1] = kInfF;
        inf.pixel(1)[0] = inf.pixel(1)[1] = inf.pixel(1)[2] = kNaN;
        const ToneResult ri = tonemap_image(inf, p, Display::Linear, reference_calibration());
        EXPECT_EQ(ri.image.pixel(0)[0], 1.0f) << name;
        EXPECT_EQ(ri.image.pixel(1)[0], 0.0f) << name;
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
        for (size_t i = 0; i < black.pixel_count(); ++i)
            EXPECT_EQ(black.pixel(i)[1], 0.0f) << l.name;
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
                        if (l.params.op == op.id && look.empty())
                            look = l.name;
                    cmd += " --engine ocio --config " + quote(config_path()) + " --look " + quote(look);
                } else {
                    cmd += " --operator " + op.name;
                }
                const RunResult r = run(cmd);
                ASSERT_EQ(r.code, 0) << cmd << "\n" << r.output;
                expect_display_range(read_image(out), op.name + " " + engine);
            }
    }
    // analyze reports the NaN and Inf counts
    const RunResult a = run(quote(cli()) + " analyze --json " + quote(dir + "/grid_float.exr"));
    ASSERT_EQ(a.code, 0);
    EXPECT_NE(a.output.find("\"nan_count\": 5,"), std::string::npos) << a.output;
}

TEST(Extremes, RealTestImages)
{
    OTM_REQUIRE_SHARED_HDR();
    const std::string dir = temp_dir("extremes_real");
    for (const char* f : { "TestImages/AllHalfValues.exr", "TestImages/BrightRingsNanInf.exr", "TestImages/WideFloatRange.exr" })
        for (const auto& op : operators()) {
            const std::string out = dir + "/out.exr";
            const RunResult r = run(quote(cli()) + " apply " + quote(shared_hdr() + "/" + f) + " -o " + quote(out)
                                    + " --display linear --operator " + op.name);
            ASSERT_EQ(r.code, 0) << f << " " << op.name << "\n" << r.output;
            expect_display_range(read_image(out), std::string(f) + " " + op.name);
        }
    const RunResult a = run(quote(cli()) + " analyze --json " + quote(shared_hdr() + "/TestImages/BrightRingsNanInf.exr"));
    ASSERT_EQ(a.code, 0);
    EXPECT_EQ(a.output.find("\"nan_count\": 0,"), std::string::npos) << "BrightRingsNanInf has NaN pixels\n" << a.output;
    EXPECT_EQ(a.output.find("\"inf_count\": 0,"), std::string::npos) << a.output;
}
