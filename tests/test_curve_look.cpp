// A look whose curve is per image (histogram adjustment): the curve table by hand, its grade
// file (CLF) against the exact engine through stock oiiotool, the plugin's in-memory curve, and
// the curve on a shot (plan --write-grades, apply --plan, flicker).
#include "config_builder.h"
#include "grades.h"
#include "helpers.h"
#include "naming.h"
#include "operators/registry.h"
#include "operators/ward97/ward97.h"
#include "plugin.h"
#include "scenes/scenes.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace otm;
using namespace otm::test;
namespace fs = std::filesystem;

namespace {

const char* kLook = "Histogram adjustment";

const LookDef& curve_look()
{
    for (const LookDef& l : all_looks())
        if (l.name == kLook)
            return l;
    throw Error("no look " + std::string(kLook));
}

bool have(const std::string& tool) { return run("command -v " + tool + " >/dev/null").code == 0; }

// Largest difference of two 16-bit PNGs' RGB, in 10-bit codes
double worst_code10(const std::string& a, const std::string& b)
{
    const Image x = read_image(a), y = read_image(b);
    EXPECT_EQ(x.pixel_count(), y.pixel_count());
    if (x.pixel_count() != y.pixel_count())
        return 1e9;
    double worst = 0;
    for (size_t i = 0; i < x.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::fabs(double(x.pixel(i)[c]) - double(y.pixel(i)[c])) * 1023.0);
    return worst;
}

// A histogram-adjustment setup of a built-in scene, resolved from its pixels
ToneSetup scene_setup(const std::string& scene)
{
    const Image img = make_scene(scene, 192, 128);
    const Params p = curve_look().params;
    return measure(img, p, reference_calibration(), 0).setup;
}

}  // namespace

// The table by hand: one linear interval below lo where f is linear in L, then each of the 100
// bins split alike, every node f at its L
TEST(CurveLook, TableNodesFallOnTheBinsAndTheLinearSegment)
{
    const ToneSetup t = scene_setup("sunlit_interior");
    ASSERT_FALSE(t.nodes.empty());
    const auto grid = t.op->curve_grid(t);
    ASSERT_TRUE(grid);
    EXPECT_EQ(grid->intervals, kWard97Bins);
    for (int max_nodes : { 102, 500, kCurveGradeNodes, kPluginCurveNodes }) {
        const CurveTable c = curve_table(t, max_nodes);
        const int m = (max_nodes - 1) / (kWard97Bins + 1);
        EXPECT_EQ(c.per_interval, m) << max_nodes;
        ASSERT_EQ(c.values.size(), size_t((kWard97Bins + 1) * m + 1)) << max_nodes;
        EXPECT_LE(c.values.size(), size_t(max_nodes));
        EXPECT_DOUBLE_EQ(c.lo_stops, grid->lo / std::log(2.0));
        EXPECT_DOUBLE_EQ(c.hi_stops, grid->hi / std::log(2.0));
        // The linear segment: L = 2^lo k / m
        for (int k = 0; k <= m; ++k)
            EXPECT_DOUBLE_EQ(c.values[size_t(k)], t.curve(std::exp2(c.lo_stops) * k / m)) << k;
        // Every m-th node above it is a bin edge: b_lo + i (b_hi - b_lo) / 100
        for (int i = 0; i <= kWard97Bins; ++i) {
            const double b = grid->lo + i * (grid->hi - grid->lo) / kWard97Bins;
            EXPECT_NEAR(c.values[size_t(m + i * m)], t.curve(std::exp(b)), 1e-12) << i;
        }
        EXPECT_EQ(c.values.front(), 0.0);             // f(0) = 0
        EXPECT_NEAR(c.values.back(), 1.0, 1e-12);     // P = 1 at b_hi: display white
        for (size_t k = 1; k < c.values.size(); ++k)  // monotone (to rounding)
            EXPECT_GE(c.values[k], c.values[k - 1] - 1e-12) << k;
    }
    // A setup without a grid (Reinhard's) has no table
    const ToneSetup r = find_operator("reinhard")->resolve(find_operator("reinhard")->defaults(), reference_stats(),
                                                           reference_calibration());
    EXPECT_THROW(curve_table(r, 100), Error);
}

// The grade file through OCIO equals the exact curve: CPU, on a dense ramp over the curve's whole
// range and beyond (0, below lo, above hi, Inf), with x and y passed exactly; under 64 KB
TEST(CurveLook, GradeFileThroughOcioIsTheExactCurve)
{
    const LookDef& l = curve_look();
    for (const char* scene : { "sunlit_interior", "night_street", "overcast" }) {
        const ToneSetup t = scene_setup(scene);
        const auto g = curve_grade_transform(l, t, kCurveGradeNodes, "test");
        const std::string text = grade_clf_text(g);
        EXPECT_LT(text.size(), 64u * 1024u) << scene;
        // A file per scene: OCIO caches a file's transform by its path
        const std::string path = temp_dir(std::string("curve_look_file_") + scene) + "/c.clf";
        std::ofstream(path) << text;
        auto ft = OCIO::FileTransform::Create();
        ft->setSrc(path.c_str());
        ft->setInterpolation(OCIO::INTERP_LINEAR);
        const auto cpu = OCIO::Config::CreateRaw()->getProcessor(ft)->getDefaultCPUProcessor();
        const CurveTable c = curve_table(t, kCurveGradeNodes);
        double worst = 0, worst_xy = 0;
        for (double stops = c.lo_stops - 30; stops <= c.hi_stops + 8; stops += 0.0137) {
            const double L = std::exp2(stops);
            float p[3] = { 0.3127f, 0.329f, float(L) };
            cpu->applyRGB(p);
            const double e = std::fabs(double(p[2]) - t.curve(double(float(L))));
            worst = std::max(worst, e);
            worst_xy = std::max({ worst_xy, double(std::fabs(p[0] - 0.3127f)), double(std::fabs(p[1] - 0.329f)) });
        }
        for (float L : { 0.0f, std::numeric_limits<float>::infinity(), 3e38f }) {
            float p[3] = { 0.64f, 0.33f, L };
            cpu->applyRGB(p);
            EXPECT_NEAR(p[2], t.curve(double(L)), 1e-6) << scene << " L " << L;
            EXPECT_FLOAT_EQ(p[0], 0.64f);
        }
        std::printf("[ curve ] %-16s %zu bytes, %zu nodes: max |OCIO - exact| %.2e, x/y %.1e\n", scene, text.size(),
                    c.values.size(), worst, worst_xy);
        // Measured: 2.2e-6 (overcast) to 3.8e-5 (sunlit_interior, whose bins are 0.23 stops wide
        // and steep): linear interpolation of exp(P ln R) over a twelfth of a bin, (c h)^2 / 8
        EXPECT_LE(worst, 5e-5) << scene;
        EXPECT_LE(worst_xy, 1e-6) << scene;
    }
}

// Stock oiiotool with analyze's grades (scale and curve) matches the exact engine within half a
// 10-bit code on the real photographs in Rec.709, colour included (16-bit PNGs through sRGB)
TEST(CurveLook, OiiotoolWithGradesMatchesTheExactEngineOnRealImages)
{
    OTM_REQUIRE_SHARED_HDR();
    if (!have("oiiotool"))
        GTEST_SKIP() << "oiiotool (openimageio-tools) is not installed";
    const std::string d = temp_dir("curve_look_real");
    int compared = 0;
    for (const std::string& rel : real_images()) {
        const std::string in = shared_hdr() + "/" + rel;
        const Image img = read_image(in);
        if (img.chromaticities_from_file && !img.chromaticities.approx_equal(rec709_chromaticities(), 1e-3))
            continue;  // a host is told other primaries through a colour space (test_hosts.cpp)
        const std::string n = std::to_string(compared++), g = d + "/g" + n;
        RunResult r = run("env -u OTM_GRADES -u OCIO " + quote(cli()) + " analyze " + quote(in) + " --write-grades "
                          + quote(g) + " --config " + quote(config_path()));
        ASSERT_EQ(r.code, 0) << r.output;
        EXPECT_LT(fs::file_size(g + "/" + curve_grade_file(curve_look())), 64u * 1024u);
        r = run("env -u OCIO OTM_GRADES=" + quote(g) + " oiiotool --colorconfig " + quote(config_path()) + " "
                + quote(in) + " --ociodisplay sRGB " + quote(kLook) + " -d uint16 -o " + quote(d + "/" + n + "_oiio.png"));
        ASSERT_EQ(r.code, 0) << r.output;
        r = run(quote(cli()) + " apply " + quote(in) + " --operator ward97 --depth 16 -o " + quote(d + "/" + n + "_exact.png"));
        ASSERT_EQ(r.code, 0) << r.output;
        const double e = worst_code10(d + "/" + n + "_oiio.png", d + "/" + n + "_exact.png");
        std::printf("[ oiiotool ] %-32s %.3f 10-bit codes\n", rel.c_str(), e);
        EXPECT_LE(e, 0.5) << rel;
    }
    EXPECT_GE(compared, 5);
}

// The plugin sets each image's curve in memory: a second image's curve replaces the first's, the
// result equals a fresh processor's, and a look without a curve refuses it
TEST(CurveLook, PluginSetsEachImagesCurve)
{
    auto cfg = OCIO::Config::CreateFromFile(config_path().c_str());
    const Image a = make_scene("sunlit_interior", 96, 64), b = make_scene("night_street", 96, 64);
    plugin::LookProcessor reused(cfg, kLook, names::kSceneLinear, names::kDisplayLinear);
    ASSERT_TRUE(reused.has_curve());
    Image neutral = b;
    reused.apply(neutral);
    reused.adapt(a);
    const plugin::Adaptation ad = reused.adapt(b);
    Image once = b, fresh = b;
    reused.apply(once);
    plugin::LookProcessor p2(cfg, kLook, names::kSceneLinear, names::kDisplayLinear);
    p2.adapt(b);
    p2.apply(fresh);
    EXPECT_EQ(once.rgba, fresh.rgba);
    EXPECT_NE(once.rgba, neutral.rgba);  // the neutral curve is the linear scale
    // Against the exact curve of the same setup (3e-5 display-linear: the config's tolerance)
    double worst = 0;
    for (size_t i = 0; i < b.pixel_count(); ++i) {
        const float* p = b.pixel(i);
        const double Y = 0.2126390059 * p[0] + 0.7151686788 * p[1] + 0.0721923154 * p[2];
        const double Yd = 0.2126390059 * once.pixel(i)[0] + 0.7151686788 * once.pixel(i)[1]
                          + 0.0721923154 * once.pixel(i)[2];
        if (once.pixel(i)[0] <= 1 && once.pixel(i)[1] <= 1 && once.pixel(i)[2] <= 1)
            worst = std::max(worst, std::fabs(Yd - ad.setup.curve(ad.setup.scale * Y)));
    }
    EXPECT_LE(worst, 3e-5);
    plugin::LookProcessor photographic(cfg, "Photographic key 0.18", names::kSceneLinear, names::kDisplayLinear);
    EXPECT_FALSE(photographic.has_curve());
    try {
        photographic.set_curve(ad.setup);
        ADD_FAILURE() << "no throw";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "--look 'Photographic key 0.18': the look has no per-image curve");
    }
}

// On a shot: 12 frames whose right half flickers (x4 on odd frames). The centered curve through the
// look equals the chunked plan run bit for bit, the plan's per-frame grades through oiiotool equal
// it within half a 10-bit code, and on the static left half the picture flickers at most a tenth
// as much as with per-frame adaptation
TEST(CurveLook, OnAShotTheCurveAdaptsAndStaysSteady)
{
    const std::string d = temp_dir("curve_look_shot");
    constexpr int kFrames = 12;
    for (int f = 1; f <= kFrames; ++f) {
        Image img = make_scene("sunlit_interior", 96, 72);
        if (f % 2)
            for (int y = 0; y < img.height; ++y)
                for (int x = img.width / 2; x < img.width; ++x)
                    for (int c = 0; c < 3; ++c)
                        img.pixel(size_t(y) * img.width + x)[c] *= 4.0f;
        write_exr(d + "/s." + std::to_string(f) + ".exr", img, PixelDepth::Float);
    }
    const std::string seq = quote(d + "/s.%d.exr"), env = "env -u OTM_GRADES -u OCIO ";
    const std::string look = " --engine ocio --look " + quote(kLook) + " --config " + quote(config_path());
    const std::string frames = " --frames 1-" + std::to_string(kFrames) + " --fps 24";
    RunResult r = run(env + quote(cli()) + " apply " + seq + frames + " --temporal centered" + look + " --depth 16 -o "
                      + quote(d + "/one.%d.png"));
    ASSERT_EQ(r.code, 0) << r.output;
    r = run(env + quote(cli()) + " apply " + seq + frames + " --temporal none" + look + " --depth 16 -o "
            + quote(d + "/per.%d.png"));
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* chunk : { "7-12", "1-6" }) {
        r = run(env + quote(cli()) + " analyze " + seq + " --frames " + chunk + " --fps 24 --stats-dir "
                + quote(d + "/stats") + " --config " + quote(config_path()));
        ASSERT_EQ(r.code, 0) << r.output;
    }
    r = run(env + quote(cli()) + " plan " + quote(d + "/stats") + " -o " + quote(d + "/plan.json")
            + " --temporal centered --fps 24 --write-grades " + quote(d + "/grades") + " --config " + quote(config_path()));
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* chunk : { "1-5", "6-12" }) {
        r = run(env + quote(cli()) + " apply " + seq + " --frames " + chunk + " --plan " + quote(d + "/plan.json") + look
                + " --depth 16 -o " + quote(d + "/farm.%d.png"));
        ASSERT_EQ(r.code, 0) << r.output;
    }
    const bool oiio = have("oiiotool");
    if (!oiio)
        std::printf("[ skipped ] oiiotool (openimageio-tools) is not installed: the per-frame grades are not rendered\n");
    double flicker_per = 0, flicker_one = 0;
    Image prev_per, prev_one;
    for (int f = 1; f <= kFrames; ++f) {
        const std::string n = std::to_string(f);
        const Image one = read_image(d + "/one." + n + ".png"), per = read_image(d + "/per." + n + ".png");
        EXPECT_EQ(read_image(d + "/farm." + n + ".png").rgba, one.rgba) << f;
        ASSERT_TRUE(fs::exists(d + "/grades/" + n + "/" + curve_grade_file(curve_look()))) << f;
        if (oiio) {
            r = run("env -u OCIO OTM_GRADES=" + quote(d + "/grades/" + n) + " oiiotool --colorconfig "
                    + quote(config_path()) + " " + quote(d + "/s." + n + ".exr") + " --ociodisplay sRGB " + quote(kLook)
                    + " -d uint16 -o " + quote(d + "/oiio." + n + ".png"));
            ASSERT_EQ(r.code, 0) << r.output;
            EXPECT_LE(worst_code10(d + "/oiio." + n + ".png", d + "/one." + n + ".png"), 0.5) << f;
        }
        if (f > 1)
            for (int y = 0; y < one.height; ++y)
                for (int x = 0; x < one.width / 2; ++x)
                    for (int c = 0; c < 3; ++c) {
                        const size_t i = size_t(y) * one.width + x;
                        flicker_per += std::fabs(per.pixel(i)[c] - prev_per.pixel(i)[c]);
                        flicker_one += std::fabs(one.pixel(i)[c] - prev_one.pixel(i)[c]);
                    }
        prev_per = per;
        prev_one = one;
    }
    std::printf("[ shot ] static half's frame-to-frame change: per frame %.4g, centered %.4g (ratio %.3f)\n",
                flicker_per, flicker_one, flicker_one / flicker_per);
    EXPECT_GT(flicker_per, 0.0);
    EXPECT_LE(flicker_one, 0.1 * flicker_per);
    // The plan's look entries carry the curve: 101 nodes of P per frame
    std::ifstream pf(d + "/plan.json");
    const nlohmann::json plan = nlohmann::json::parse(pf);
    EXPECT_EQ(plan["frames"][0]["looks"][kLook]["brightness"].size(), size_t(kWard97Bins + 1));
}
