// The generated OCIO config: byte-identical regeneration, ociocheck, and OCIO CPU against the
// exact engine for every look, on a dense luminance grid and on the real images.
#include "operators/registry.h"
#include "config_builder.h"
#include "grades.h"
#include "naming.h"
#include "core/stats.h"
#include "engine/tonemap.h"
#include "helpers.h"
#include "plugin.h"
#include "operators/gamma/gamma.h"
#include "scenes/scenes.h"
#include "util/format.h"

#include <cmath>
#include <fstream>
#include <sstream>

using namespace otm;
using namespace otm::test;
namespace fs = std::filesystem;

namespace {

// Measured error of the half-domain LUT method against the double-precision engine (OCIO 2.1
// CPU, float input; `LutErrorIsWithinPublishedTolerance` prints the numbers): at most 2.4e-5
// display-linear, 0.003 8-bit and 0.011 10-bit sRGB code values. The largest error is the
// LUT's clamp at the half maximum: f(65504) = 0.9999847 where the engine gives ~1 (the night
// look also clamps log2 Y at 16). Below it, linear interpolation between half codes
// (relative spacing 2^-10) and the float xyY round trip stay under 3e-6. The tolerances
// below are published in the README.
constexpr double kDisplayLinearTolerance = 3e-5;  // display-linear, absolute, on [0, 1]
constexpr double kCode10Tolerance = 0.015;        // sRGB-encoded 10-bit code values
constexpr double kCode8Tolerance = 0.005;         // sRGB-encoded 8-bit code values
// A view adds the sRGB Display encoding: OCIO's moncurve (gamma 2.4, offset 0.055, break
// derived at 0.0030399) differs from IEC 61966-2-1's piecewise curve (break 0.0031308) by up
// to 9.8e-6 in encoded value, 0.010 10-bit codes; with the LUT's 0.011 codes:
constexpr double kViewCode10Tolerance = 0.025;
const Vec3 kW709 = luminance_weights(rec709_chromaticities());

OCIO::ConstConfigRcPtr load_config() { return OCIO::Config::CreateFromFile(config_path().c_str()); }

// Grid: luminance 1e-6 .. 65504 log-spaced, times grey and five chromaticities (Y kept)
Image dense_grid(int per_decade)
{
    const double colors[6][3] = { { 1, 1, 1 }, { 1, 0.5, 0.25 }, { 0.2, 0.3, 1 }, { 0.1, 1, 0.1 }, { 1, 0.05, 0.05 }, { 0.6, 0.6, 0.2 } };
    const int n = int(std::ceil((std::log10(65504.0) + 6) * per_decade)) + 1;
    Image img = Image::make(n, 6);
    for (int c = 0; c < 6; ++c) {
        const double y = kW709[0] * colors[c][0] + kW709[1] * colors[c][1] + kW709[2] * colors[c][2];
        for (int i = 0; i < n; ++i) {
            const double L = std::min(65504.0, std::pow(10.0, -6.0 + double(i) / per_decade));
            float* p = img.pixel(size_t(c) * n + i);
            for (int k = 0; k < 3; ++k)
                p[k] = float(colors[c][k] / y * L);
        }
    }
    return img;
}

struct Errors {
    double linear = 0, code8 = 0, code10 = 0;
    size_t worst_pixel = 0;
};

// OCIO (display-linear, then clipped as a display would) against the exact engine (clip policy)
Errors compare(const Image& ocio_out, const Image& exact_out)
{
    Errors e;
    for (size_t i = 0; i < ocio_out.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c) {
            double o = ocio_out.pixel(i)[c];
            o = std::isnan(o) ? 0.0 : std::clamp(o, 0.0, 1.0);
            const double x = exact_out.pixel(i)[c];
            const double d = std::fabs(o - x);
            if (d > e.linear) {
                e.linear = d;
                e.worst_pixel = i;
            }
            const double de = std::fabs(srgb_encode(o) - srgb_encode(x));
            e.code8 = std::max(e.code8, de * 255);
            e.code10 = std::max(e.code10, de * 1023);
        }
    return e;
}

// The engine with the scale the plugin measured (or the reference scale when stats is null)
Image exact(const Image& in, const LookDef& look, const ToneSetup& t)
{
    Image out;
    apply_setup(out, in, t, luminance_weights(in.chromaticities), Display::Linear, look.params.gamma, 0);
    if (look.display_encoded)
        for (size_t i = 0; i < out.pixel_count(); ++i)
            for (int c = 0; c < 3; ++c)
                out.pixel(i)[c] = float(gamma_encode(out.pixel(i)[c], look.params.gamma));
    return out;
}

ToneSetup reference_setup(const LookDef& look)
{
    return resolve_setup(look.params, reference_stats(), reference_calibration());
}

}  // namespace

TEST(Config, RegeneratesByteIdentical)
{
    const std::string dir = temp_dir("config_regen");
    write_config(dir);
    const fs::path committed = fs::path(source_dir()) / "ocio";
    size_t files = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        if (!e.is_regular_file())
            continue;
        const fs::path rel = fs::relative(e.path(), dir);
        ASSERT_TRUE(fs::exists(committed / rel)) << rel << " is generated but not committed";
        ASSERT_TRUE(slurp(e.path()) == slurp(committed / rel))
            << rel << " differs from the committed config: run `build/bin/ocio-tonemap make-config ocio`";
        ++files;
    }
    for (const auto& e : fs::recursive_directory_iterator(committed)) {
        if (e.is_regular_file()) {
            EXPECT_TRUE(fs::exists(fs::path(dir) / fs::relative(e.path(), committed)))
                << e.path() << " is committed but no longer generated";
        }
    }
    EXPECT_GE(files, 8u);
}

TEST(Config, NameVersionAndLooksFromOnePlace)
{
    auto cfg = load_config();
    EXPECT_EQ(std::string(cfg->getName()), "ocio-tonemap-config-v" + project_version() + "_ocio-v2.1");
    EXPECT_EQ(cfg->getMajorVersion(), 2u);
    EXPECT_EQ(cfg->getMinorVersion(), 1u);
    const auto looks = all_looks();
    ASSERT_EQ(cfg->getNumLooks(), int(looks.size()));
    for (const LookDef& l : looks) {
        auto look = cfg->getLook(l.name.c_str());
        ASSERT_TRUE(look) << l.name;
        EXPECT_EQ(l.name.find_first_of(",:"), std::string::npos) << l.name;
        EXPECT_NE(std::string(look->getDescription()).find("Jensen CSE168"), std::string::npos) << l.name;
        // Every look is reachable as a view of some display
        bool as_view = false;
        for (int d = 0; d < cfg->getNumDisplays(); ++d)
            for (int v = 0; v < cfg->getNumViews(cfg->getDisplay(d)); ++v)
                as_view |= std::string(cfg->getDisplayViewLooks(cfg->getDisplay(d), cfg->getView(cfg->getDisplay(d), v))) == l.name;
        EXPECT_TRUE(as_view) << l.name;
    }
    for (const char* role : { "scene_linear", "data", "color_picking", "texture_paint", "default_byte",
                              "default_float", "default_sequencer", "compositing_log", "color_timing",
                              "matte_paint", "rendering" })
        EXPECT_TRUE(cfg->hasRole(role)) << role;
    // OIIO tags EXRs "Linear": an alias of the reference
    EXPECT_STREQ(cfg->getColorSpace("Linear")->getName(), names::kSceneLinear);
}

TEST(Config, OciocheckPasses)
{
    const RunResult r = run("ociocheck --iconfig " + quote(config_path()));
    if (r.code == 127 || r.output.find("not found") != std::string::npos)
        GTEST_SKIP() << "ociocheck (opencolorio-tools) is not installed";
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output.find("ERROR"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("WARNING"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("passed"), std::string::npos) << r.output;
}

TEST(Config, GreyThroughKey018WithoutPluginIs018Over118)
{
    auto cfg = load_config();
    plugin::LookProcessor lp(cfg, "Photographic key 0.18", names::kSceneLinear, names::kDisplayLinear);
    float px[4] = { 0.18f, 0.18f, 0.18f, 1.0f };
    lp.cpu()->applyRGBA(px);
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(px[c], 0.18 / 1.18, kDisplayLinearTolerance);
    EXPECT_EQ(px[3], 1.0f);
    EXPECT_NEAR(lp.exposure(), 0.0, 1e-12);  // the default assumes L~w = 0.18: scale 1
}

TEST(Config, EveryAdaptiveLookHasTheDynamicProperty)
{
    auto cfg = load_config();
    for (const LookDef& l : all_looks()) {
        plugin::LookProcessor lp(cfg, l.name, names::kSceneLinear, names::kSRGBDisplay);
        EXPECT_EQ(lp.is_adaptive(), !l.display_encoded) << l.name;
        if (lp.is_adaptive()) {
            EXPECT_NEAR(lp.exposure(), look_default_exposure(l), 1e-6) << l.name;
        }
    }
}

TEST(Config, LutErrorIsWithinPublishedTolerance)
{
    // Dense grid, every look, at the default and at four other dynamic values
    auto cfg = load_config();
    const Image grid = dense_grid(40);
    for (const LookDef& l : all_looks()) {
        plugin::LookProcessor lp(cfg, l.name, names::kSceneLinear, names::kDisplayLinear);
        for (double extra : { 0.0, -6.0, -2.5, 3.0, 9.0 }) {
            if (!lp.is_adaptive() && extra != 0.0)
                continue;
            ToneSetup t = reference_setup(l);
            if (lp.is_adaptive()) {
                lp.set_exposure(look_default_exposure(l) + extra);
                t.scale = std::exp2(look_default_exposure(l) + extra);
            }
            Image o = grid;
            lp.apply(o);
            const Errors e = compare(o, exact(grid, l, t));
            std::printf("[ lut ] %-32s exposure %+5.1f: max display-linear %.2e, 8-bit %.3f, 10-bit %.3f codes\n",
                        l.name.c_str(), extra, e.linear, e.code8, e.code10);
            EXPECT_LE(e.linear, kDisplayLinearTolerance) << l.name << " pixel " << e.worst_pixel;
            EXPECT_LE(e.code8, kCode8Tolerance) << l.name;
            EXPECT_LE(e.code10, kCode10Tolerance) << l.name;
        }
    }
}

TEST(Config, PluginAdaptedLooksMatchTheEngineOnRealImages)
{
    OTM_REQUIRE_SHARED_HDR();
    auto cfg = load_config();
    for (const std::string& rel : real_images()) {
        Image in = read_image(shared_hdr() + "/" + rel);
        // The config's looks work in Rec.709; files in other primaries go through the CLI
        if (in.chromaticities_from_file && !in.chromaticities.approx_equal(rec709_chromaticities()))
            continue;
        for (const LookDef& l : all_looks()) {
            plugin::LookProcessor lp(cfg, l.name, names::kSceneLinear, names::kDisplayLinear);
            const plugin::Adaptation a = lp.adapt(in);
            Image o = in;
            lp.apply(o);
            const ToneSetup t = lp.is_adaptive() ? a.setup : reference_setup(l);
            // NaN/Inf pixels follow the engine's policy only in the engine; compare the finite ones
            Image ref = exact(in, l, t);
            for (size_t i = 0; i < in.pixel_count(); ++i) {
                const float* p = in.pixel(i);
                if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
                    for (int c = 0; c < 3; ++c)
                        o.pixel(i)[c] = ref.pixel(i)[c];
            }
            const Errors e = compare(o, ref);
            EXPECT_LE(e.linear, kDisplayLinearTolerance) << rel << " " << l.name << " pixel " << e.worst_pixel;
            EXPECT_LE(e.code10, kCode10Tolerance) << rel << " " << l.name;
        }
    }
}

// Writes OCIO 2.1's output for every look on the dense grid and a built-in scene, for
// tests/py/ocio26_parity.py to compare with OCIO 2.6 (PyPI). Runs when that script asks.
TEST(Reference, WriteOcio21Outputs)
{
    const char* dir = std::getenv("OTM_OCIO21_REFERENCE_DIR");
    if (!dir)
        GTEST_SKIP() << "run by tests/py/ocio26_parity.py";
    auto cfg = load_config();
    const std::vector<std::pair<std::string, Image>> inputs = { { "grid", dense_grid(20) },
                                                                { "scene", make_scene("sunlit_interior", 48, 32) } };
    std::ofstream meta(std::string(dir) + "/meta.txt");
    for (const auto& [name, img] : inputs) {
        const std::string in_file = std::string(dir) + "/" + name + ".f32";
        std::ofstream(in_file, std::ios::binary)
            .write(reinterpret_cast<const char*>(img.rgba.data()), std::streamsize(img.rgba.size() * sizeof(float)));
        int i = 0;
        for (const LookDef& l : all_looks()) {
            plugin::LookProcessor lp(cfg, l.name, names::kSceneLinear, names::kSRGBDisplay);
            const plugin::Adaptation a = lp.adapt(img);
            Image o = img;
            lp.apply(o);
            const std::string out = name + "_" + std::to_string(i) + ".f32";
            std::ofstream(std::string(dir) + "/" + out, std::ios::binary)
                .write(reinterpret_cast<const char*>(o.rgba.data()), std::streamsize(o.rgba.size() * sizeof(float)));
            // A look with a curve: the curve the plugin set, as a grade folder (with the neutral
            // scale grade, which the dynamic value is relative to) for OTM_GRADES
            std::string grades = "-";
            if (lp.has_curve()) {
                grades = name + "_" + std::to_string(i) + "_grades";
                const fs::path gdir = fs::path(dir) / grades;
                fs::create_directories(gdir);
                fs::copy_file(lp.grade_path(), gdir / grade_file(l), fs::copy_options::overwrite_existing);
                std::ofstream(gdir / curve_grade_file(l))
                    << grade_clf_text(curve_grade_transform(l, a.setup, kPluginCurveNodes, "the plugin's curve"));
            }
            ++i;
            // name.f32 | width | height | look | dynamic value (stops, besides the grade) | output | grades
            meta << name << ".f32\t" << img.width << "\t" << img.height << "\t" << l.name << "\t"
                 << fmt_full(lp.dynamic_value()) << "\t" << out << "\t" << grades << "\n";
        }
    }
    ASSERT_TRUE(meta.good());
}

// Real hosts: oiiotool applies our looks and views from --colorconfig (without the plugin, so
// with each look's default dynamic value)
TEST(Config, OiiotoolOciolookAndOciodisplay)
{
    if (run("command -v oiiotool >/dev/null").code != 0)
        GTEST_SKIP() << "oiiotool (openimageio-tools) is not installed";
    const std::string dir = temp_dir("hosts_oiiotool");
    const Image scene = make_scene("sunlit_interior", 96, 64);
    const std::string in = dir + "/in.exr";
    write_exr(in, scene, PixelDepth::Float);
    for (const LookDef& l : all_looks()) {
        const Image ref = exact(scene, l, reference_setup(l));
        // --ociolook to Display Linear; EXRs are tagged "Linear", an alias of our reference
        const std::string out_lin = dir + "/" + l.id + "_lin.exr";
        RunResult r = run("oiiotool --colorconfig " + quote(config_path()) + " " + quote(in)
                          + " --ociolook:from=\"Linear Rec.709\":to=\"Display Linear\" " + quote(l.name)
                          + " -d float -o " + quote(out_lin));
        ASSERT_EQ(r.code, 0) << r.output;
        const Errors e = compare(read_image(out_lin), ref);
        EXPECT_LE(e.linear, kDisplayLinearTolerance) << l.name;
        if (l.display_encoded)
            continue;
        // --ociodisplay sRGB <view> gives the sRGB encoding of the same values
        const std::string out_srgb = dir + "/" + l.id + "_srgb.exr";
        r = run("oiiotool --colorconfig " + quote(config_path()) + " " + quote(in) + " --ociodisplay sRGB "
                + quote(l.name) + " -d float -o " + quote(out_srgb));
        ASSERT_EQ(r.code, 0) << r.output;
        const Image got = read_image(out_srgb);
        double worst = 0;
        for (size_t i = 0; i < got.pixel_count(); ++i)
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::fabs(std::clamp(double(got.pixel(i)[c]), 0.0, 1.0)
                                                  - srgb_encode(ref.pixel(i)[c])));
        EXPECT_LE(worst * 1023, kViewCode10Tolerance) << l.name << ": " << worst * 1023 << " 10-bit codes";
    }
}

// Blender 3.4 (Debian `blender`, headless) loads the config, lists our views and looks, and
// renders an EXR through one of our views to a PNG that matches the engine.
TEST(Config, BlenderListsAndRendersOurViews)
{
    if (run("command -v blender >/dev/null").code != 0)
        GTEST_SKIP() << "blender is not installed (apt-get install blender)";
    const std::string dir = temp_dir("hosts_blender");
    const Image scene = make_scene("sunlit_interior", 96, 64);
    const std::string in = dir + "/in.exr", out = dir + "/out.png";
    write_exr(in, scene, PixelDepth::Float);
    const LookDef& look = find_look("Photographic key 0.18");
    const RunResult r = run("OCIO=" + quote(config_path()) + " blender -b --factory-startup --python "
                            + quote(source_dir() + "/tests/py/blender_render.py") + " -- " + quote(in) + " "
                            + quote(out) + " " + quote(look.name));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output.find("Error"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("OTM displays: sRGB|Gamma 2.2|Gamma 1.8|Raw"), std::string::npos) << r.output;
    for (const LookDef& l : all_looks()) {
        EXPECT_NE(r.output.find("|" + l.name), std::string::npos) << l.name << " not listed\n" << r.output;
    }
    const Image got = read_image(out);
    const Image ref = exact(scene, look, reference_setup(look));
    ASSERT_EQ(got.pixel_count(), ref.pixel_count());
    double worst = 0;
    for (size_t i = 0; i < got.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::fabs(got.pixel(i)[c] - srgb_encode(ref.pixel(i)[c])) * 255);
    // Blender rounds OCIO's float result to 8 bits (0.5 code); the LUT and sRGB-curve error add
    // 0.005 codes at most (kCode8Tolerance, kViewCode10Tolerance / 4)
    EXPECT_LE(worst, 0.5 + kCode8Tolerance + kViewCode10Tolerance / 4) << "8-bit codes";
    std::printf("[ blender ] worst difference %.3f 8-bit codes\n", worst);
}

// ociodisplay (Debian opencolorio-tools 2.1) under Xvfb opens a real EXR with our config and
// one of our views; its screenshot matches the CPU processor for that view.
TEST(Config, OciodisplayScreenshotMatchesCpu)
{
    const std::string dir = temp_dir("hosts_ociodisplay");
    const Image scene = make_scene("sunlit_interior", 256, 192);
    const std::string in = dir + "/in.exr", shot = dir + "/shot.png";
    write_exr(in, scene, PixelDepth::Half);
    const RunResult r = run("bash " + quote(source_dir() + "/scripts/ociodisplay_shot.sh") + " " + quote(in) + " "
                            + quote(shot) + " 'Photographic key 0.18'");
    if (r.code == 77)
        GTEST_SKIP() << r.output;
    ASSERT_EQ(r.code, 0) << r.output;
    const Image s = read_image(shot);
    // The window: the bounding box of non-black pixels; the image is fitted into it, centred
    int x0 = s.width, y0 = s.height, x1 = -1, y1 = -1;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            const float* p = s.pixel(size_t(y) * s.width + x);
            if (p[0] + p[1] + p[2] > 0) {
                x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
            }
        }
    ASSERT_GT(x1, x0) << "empty screenshot";
    const double ww = x1 - x0 + 1, wh = y1 - y0 + 1;
    const double scale = std::min(ww / scene.width, wh / scene.height);
    const double ox = x0 + (ww - scene.width * scale) / 2, oy = y0 + (wh - scene.height * scale) / 2;
    // CPU reference: the same view with the look's default dynamic value (no plugin in ociodisplay)
    auto cfg = load_config();
    plugin::LookProcessor lp(cfg, "Photographic key 0.18", names::kSceneLinear, names::kSRGBDisplay);
    Image half_in = read_image(in), ref = half_in;
    lp.apply(ref, 0, false);
    std::vector<double> diff;
    for (int y = 1; y + 1 < scene.height; ++y)
        for (int x = 1; x + 1 < scene.width; ++x) {
            const int sx = int(ox + (x + 0.5) * scale), sy = int(oy + (y + 0.5) * scale);
            const float* p = s.pixel(size_t(sy) * s.width + sx);
            const float* q = ref.pixel(size_t(y) * scene.width + x);
            for (int c = 0; c < 3; ++c)
                diff.push_back(std::fabs(p[c] - std::clamp(q[c], 0.0f, 1.0f)) * 255);
        }
    std::sort(diff.begin(), diff.end());
    const double median = diff[diff.size() / 2], p90 = diff[size_t(0.9 * double(diff.size()))];
    std::printf("[ ociodisplay ] window %gx%g, scale %g: median %.2f, p90 %.2f 8-bit codes\n", ww, wh, scale, median, p90);
    // ociodisplay draws the image magnified with bilinear filtering in 8 bits: texel centres fall
    // between screen pixels, so we hold the median and the 90th percentile, not the maximum
    // (measured: 0.25 and 0.55 codes; the un-tone-mapped view differs by tens of codes)
    EXPECT_LE(median, 0.5);
    EXPECT_LE(p90, 1.0);
}

// Hosts open the first view of the first display: a tone-mapped one
TEST(Config, LandingViewIsToneMapped)
{
    auto cfg = OCIO::Config::CreateFromFile(config_path().c_str());
    EXPECT_STREQ(cfg->getDefaultDisplay(), "sRGB");
    for (const char* disp : { "sRGB", "Gamma 2.2", "Gamma 1.8" }) {
        EXPECT_STREQ(cfg->getDefaultView(disp), names::kLandingView) << disp;
        EXPECT_STREQ(cfg->getDisplayViewLooks(disp, names::kLandingView), names::kLandingView) << disp;
        EXPECT_STREQ(cfg->getView(disp, cfg->getNumViews(disp) - 1), names::kUntonemappedView) << disp;
    }
    EXPECT_NE(std::string(cfg->getDescription()).find("first view"), std::string::npos);
}

// config_blender.ocio: Blender's colour-space names, ours as aliases, and otherwise the same
// config: every view of every display and every renamed space gives the same pixels
TEST(Config, BlenderNamedTwinIsTheSameConfigUnderBlendersNames)
{
    auto ours = load_config();
    auto blender = OCIO::Config::CreateFromFile((source_dir() + "/ocio/" + blender_config_file()).c_str());
    EXPECT_EQ(std::string(blender->getName()), config_name() + "_blender");
    for (const auto& [mine, theirs] : blender_names()) {
        ASSERT_TRUE(blender->getColorSpace(theirs.c_str())) << theirs;
        EXPECT_EQ(std::string(blender->getColorSpace(theirs.c_str())->getName()), theirs);
        EXPECT_EQ(std::string(blender->getColorSpace(mine.c_str())->getName()), theirs) << mine << " is an alias";
    }
    ASSERT_TRUE(blender->getColorSpace(kBlenderData));
    EXPECT_TRUE(blender->getColorSpace(kBlenderData)->isData());
    EXPECT_TRUE(blender->getColorSpace(names::kRaw)->isData());
    EXPECT_EQ(std::string(blender->getColorSpace(names::kRaw)->getName()), names::kRaw);  // Blender has Raw too
    EXPECT_EQ(std::string(blender->getColorSpace(OCIO::ROLE_DATA)->getName()), kBlenderData);
    EXPECT_EQ(std::string(blender->getColorSpace(OCIO::ROLE_SCENE_LINEAR)->getName()), "Linear");
    EXPECT_EQ(blender->getNumColorSpaces(), ours->getNumColorSpaces() + 1);
    // Pixels: a ramp of colours over 1e-3 .. 1e3, NaN and Inf, through every view
    std::vector<float> px;
    for (int i = 0; i < 64; ++i) {
        const float y = float(std::pow(10.0, -3 + 6.0 * i / 63));
        px.insert(px.end(), { y, 0.5f * y, 0.2f * y + 0.01f });
    }
    px.insert(px.end(), { NAN, 1.0f, 1.0f, INFINITY, 0.0f, 0.5f, -1.0f, 0.3f, 2.0f });
    auto through = [&](const OCIO::ConstProcessorRcPtr& p) {
        std::vector<float> v = px;
        OCIO::PackedImageDesc d(v.data(), long(v.size() / 3), 1, 3);
        p->getDefaultCPUProcessor()->apply(d);
        return v;
    };
    auto same = [](const std::vector<float>& a, const std::vector<float>& b) {
        if (a.size() != b.size())
            return false;
        for (size_t i = 0; i < a.size(); ++i)
            if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i]))))
                return false;
        return true;
    };
    int views = 0;
    ASSERT_EQ(blender->getNumDisplays(), ours->getNumDisplays());
    for (int d = 0; d < ours->getNumDisplays(); ++d) {
        const char* disp = ours->getDisplay(d);
        ASSERT_EQ(blender->getNumViews(disp), ours->getNumViews(disp)) << disp;
        for (int v = 0; v < ours->getNumViews(disp); ++v) {
            const char* view = ours->getView(disp, v);
            EXPECT_STREQ(blender->getView(disp, v), view);
            const auto a = through(ours->getProcessor(names::kSceneLinear, disp, view, OCIO::TRANSFORM_DIR_FORWARD));
            const auto b = through(blender->getProcessor("Linear", disp, view, OCIO::TRANSFORM_DIR_FORWARD));
            EXPECT_TRUE(same(a, b)) << disp << " / " << view;
            ++views;
        }
    }
    EXPECT_GT(views, 30);
    for (const auto& [mine, theirs] : blender_names()) {
        const auto a = through(ours->getProcessor(names::kSceneLinear, mine.c_str()));
        const auto b = through(blender->getProcessor("Linear", theirs.c_str()));
        EXPECT_TRUE(same(a, b)) << mine << " / " << theirs;
    }
}
