// The adaptive looks in stock OCIO hosts, without the plugin: grade files through the context
// variable OTM_GRADES (oiiotool, Blender), the viewer exposure (Blender, ociodisplay), Blender's
// own names, the landing view, and the warning for ACEScg files that hosts take as Rec.709.
#include "config_builder.h"
#include "grades.h"
#include "naming.h"
#include "plugin.h"
#include "operators/registry.h"
#include "helpers.h"
#include "scenes/scenes.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <map>
#include <fstream>
#include <sstream>

using namespace otm;
using namespace otm::test;
namespace fs = std::filesystem;

namespace {

// Rec.709 luminance weights from its primaries and D65 (SMPTE RP 177, core/color.h)
constexpr double kWr = 0.2126390, kWg = 0.7151687, kWb = 0.0721923;
constexpr double kDelta = 1e-5;  // Reinhard 2002 eq. 1 delta, the project's default
// One 8-bit code value, and the float rounding of reading k/255 back from a PNG
constexpr double kOneCode = 1.0 + 1e-4;

// Reinhard 2002 eq. 1 by hand, in double: exp(mean(log(delta + Y)))
double log_average(const Image& img)
{
    double sum = 0;
    for (size_t i = 0; i < img.pixel_count(); ++i) {
        const float* p = img.pixel(i);
        const double y = kWr * p[0] + kWg * p[1] + kWb * p[2];
        sum += std::log(kDelta + std::max(y, 0.0));
    }
    return std::exp(sum / double(img.pixel_count()));
}

// Every command runs without an OTM_GRADES the user may have set
std::string clean(const std::string& cmd) { return "env -u OTM_GRADES -u OCIO " + cmd; }

std::vector<std::string> adaptive_looks()
{
    std::vector<std::string> v;
    for (const LookDef& l : all_looks())
        if (l.adaptive())
            v.push_back(l.name);
    return v;
}

// Largest difference of the RGB channels, in 8-bit codes, of two 8-bit PNGs of one size
double worst_code_diff(const std::string& a, const std::string& b)
{
    const Image x = read_image(a), y = read_image(b);
    EXPECT_EQ(x.width, y.width);
    EXPECT_EQ(x.height, y.height);
    if (x.pixel_count() != y.pixel_count())
        return 1e9;
    double worst = 0;
    for (size_t i = 0; i < x.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::fabs(double(x.pixel(i)[c]) - double(y.pixel(i)[c])) * 255.0);
    return worst;
}

nlohmann::json analyze_json(const std::string& in, const std::string& extra = "")
{
    const RunResult r = run("{ " + clean(quote(cli()) + " analyze " + quote(in) + " --json " + extra) + " 2>/dev/null; }");
    EXPECT_EQ(r.code, 0) << r.output;
    return nlohmann::json::parse(r.output, nullptr, false);
}

// `apply --engine ocio` (the plugin) to an 8-bit PNG
void cli_apply(const std::string& in, const std::string& look, const std::string& out, const std::string& env = "")
{
    const RunResult r = run(clean(env + " " + quote(cli()) + " apply " + quote(in) + " -o " + quote(out)
                                  + " --engine ocio --config " + quote(config_path()) + " --look " + quote(look)));
    ASSERT_EQ(r.code, 0) << r.output;
}

// oiiotool through display sRGB and each view, one process for all of them
void oiiotool_views(const std::string& in, const std::vector<std::string>& views, const std::vector<std::string>& outs,
                    const std::string& env, const std::string& in_space = "")
{
    std::string cmd = clean(env + " oiiotool --colorconfig " + quote(config_path()) + " " + quote(in));
    if (!in_space.empty())
        cmd += " --iscolorspace " + quote(in_space);
    for (size_t i = 0; i < views.size(); ++i)
        cmd += " --dup --ociodisplay sRGB " + quote(views[i]) + " -d uint8 -o " + quote(outs[i]) + " --pop";
    const RunResult r = run(cmd);
    ASSERT_EQ(r.code, 0) << cmd << "\n" << r.output;
}

bool have(const std::string& tool) { return run("command -v " + tool + " >/dev/null").code == 0; }

}  // namespace

// The shipped neutral grades hold each look's scale for a scene of log-average 0.18 (maximum 1)
TEST(Grades, NeutralGradesHoldEachLooksDefaultScale)
{
    unsetenv(kGradesVar);
    auto cfg = OCIO::Config::CreateFromFile(config_path().c_str());
    EXPECT_STREQ(cfg->getEnvironmentVarDefault(kGradesVar), kNeutralGradesDir);
    // By hand: Reinhard s = a / 0.18; normalisation s = 1 / Lmax = 1; Ward 1994 (Graphics Gems IV
    // eq. 6) s = nits * (1/Ldmax) ((1.219 + (Ldmax/2)^0.4) / (1.219 + Lwa^0.4))^2.5 with Ldmax 100,
    // Lwa = 0.18 * 100 cd/m^2, 100 cd/m^2 per unit
    const double ward = std::pow((1.219 + std::pow(50.0, 0.4)) / (1.219 + std::pow(18.0, 0.4)), 2.5);
    const std::map<std::string, double> expected = {
        { "Photographic key 0.18", 0.0 },
        { "Photographic key 0.5", std::log2(0.5 / 0.18) },
        { "Photographic burn-out white 4", 0.0 },
        { "Photographic per-channel", 0.0 },
        { "Normalize", 0.0 },
        { "Ward 1994", std::log2(ward) },
    };
    size_t checked = 0;
    for (const std::string& name : adaptive_looks()) {
        plugin::LookProcessor lp(cfg, name, names::kSceneLinear, names::kSRGBDisplay);
        const LookDef& l = find_look(name);
        EXPECT_EQ(fs::path(lp.grade_path()).lexically_normal(),
                  (fs::path(source_dir()) / "ocio" / "grades" / grade_file(l)).lexically_normal())
            << name;
        EXPECT_DOUBLE_EQ(lp.exposure(), lp.grade_exposure());
        EXPECT_EQ(lp.dynamic_value(), 0.0) << name;
        if (auto it = expected.find(name); it != expected.end()) {
            EXPECT_NEAR(lp.grade_exposure(), it->second, 1e-12) << name;
            ++checked;
        }
    }
    EXPECT_EQ(checked, expected.size());
}

// analyze --write-grades: one file per adaptive look, holding the measured scale (read back
// through OCIO) and the statistics in its metadata; --json's looks{} give the same numbers
TEST(Grades, WriteGradesHoldTheMeasuredScale)
{
    const std::string dir = temp_dir("grades_write"), in = dir + "/in.exr", grades = dir + "/g";
    const Image scene = make_scene("sunlit_interior", 96, 64);
    write_exr(in, scene, PixelDepth::Float);
    const double lavg = log_average(read_image(in));
    ASSERT_GT(std::fabs(std::log2(0.18 / lavg)), 0.25) << "the scene must not be a 0.18 one";
    const nlohmann::json j = analyze_json(in, "--write-grades " + quote(grades));
    ASSERT_TRUE(j.contains("looks")) << j.dump();
    EXPECT_EQ(j["looks"].size(), adaptive_looks().size());
    for (const std::string& name : adaptive_looks()) {
        const LookDef& l = find_look(name);
        ASSERT_TRUE(j["looks"].contains(name)) << name;
        const nlohmann::json& e = j["looks"][name];
        const double grade = e["scale_stops"].get<double>();
        EXPECT_NEAR(std::exp2(grade), e["scale"].get<double>(), 1e-9 * e["scale"].get<double>());
        // The viewer exposure adds to the neutral grade: the two give the measured scale
        EXPECT_NEAR(e["viewer_exposure_stops"].get<double>() + look_default_exposure(l), grade, 1e-9) << name;
        EXPECT_NEAR(e["neutral_scale_stops"].get<double>(), look_default_exposure(l), 1e-12) << name;
        if (l.params.op == "reinhard") {
            // s = a / L~w (Reinhard 2002 eq. 2), viewer exposure log2(0.18 / L~w) for every key
            nlohmann::json tags;  // the look's own options, as its tag in the config carries them
            l.op().params_to_json(l.params, tags);
            EXPECT_NEAR(grade, std::log2(tags["key"].get<double>() / lavg), 2e-6) << name;
            EXPECT_NEAR(e["viewer_exposure_stops"].get<double>(), std::log2(0.18 / lavg), 2e-6) << name;
        }
        // The file, through OCIO: 1.0 comes out as 2^grade
        const fs::path file = fs::path(grades) / grade_file(l);
        ASSERT_TRUE(fs::exists(file)) << file;
        auto ft = OCIO::FileTransform::Create();
        ft->setSrc(file.c_str());
        auto proc = OCIO::Config::CreateRaw()->getProcessor(ft)->getDefaultCPUProcessor();
        float px[3] = { 1, 1, 1 };
        proc->applyRGB(px);
        EXPECT_NEAR(px[0], std::exp2(grade), 1e-5 * std::exp2(grade)) << name;
        const std::string text = slurp(file);
        EXPECT_NE(text.find("compCLFversion=\"3"), std::string::npos) << text;
        EXPECT_NE(text.find("<Matrix"), std::string::npos) << text;
        EXPECT_NEAR(read_grade_exposure(file.string()), grade, 1e-9) << name;
        const size_t at = text.find("<LogAverage>");
        ASSERT_NE(at, std::string::npos) << text;
        if (l.params.op == "reinhard") {
            EXPECT_NEAR(std::stod(text.substr(at + 12)), lavg, 1e-6 * lavg);
        }
    }
    // No temporary left beside the grades
    for (const auto& e : fs::directory_iterator(grades))
        EXPECT_EQ(e.path().extension(), ".clf") << e.path();
    // A folder that cannot be made: one line naming it, non-zero exit, no grades
    const std::string blocker = dir + "/file";
    std::ofstream(blocker) << "x";
    const RunResult r = run(clean(quote(cli()) + " analyze " + quote(in) + " --write-grades " + quote(blocker + "/g")));
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.output.find("--write-grades: " + blocker + "/g"), std::string::npos) << r.output;
    // analyze without --json prints the viewer exposure of each look
    const RunResult t = run(clean(quote(cli()) + " analyze " + quote(in)));
    ASSERT_EQ(t.code, 0) << t.output;
    char line[128];
    std::snprintf(line, sizeof line, "exposure %+.4f stops", std::log2(0.18 / lavg));
    EXPECT_NE(t.output.find(std::string("Photographic key 0.18")), std::string::npos) << t.output;
    EXPECT_NE(t.output.find(line), std::string::npos) << line << "\n" << t.output;
}

// oiiotool with OTM_GRADES (environment, or the --ociodisplay context key) gives what the plugin
// gives, within 1 8-bit code, for every adaptive look; without it, the fixed default
TEST(Hosts, OiiotoolWithGradesMatchesThePluginEveryLook)
{
    if (!have("oiiotool"))
        GTEST_SKIP() << "oiiotool (openimageio-tools) is not installed";
    const std::string dir = temp_dir("hosts_grades"), in = dir + "/in.exr", grades = dir + "/shots/sh010";
    write_exr(in, make_scene("sunlit_interior", 96, 64), PixelDepth::Float);
    ASSERT_EQ(run(clean(quote(cli()) + " analyze " + quote(in) + " --write-grades " + quote(grades))).code, 0);
    const std::vector<std::string> looks = adaptive_looks();
    std::vector<std::string> outs, plain;
    for (const std::string& l : looks) {
        outs.push_back(dir + "/" + find_look(l).id + "_oiio.png");
        plain.push_back(dir + "/" + find_look(l).id + "_default.png");
    }
    oiiotool_views(in, looks, outs, "OTM_GRADES=" + quote(grades));
    oiiotool_views(in, looks, plain, "");
    for (size_t i = 0; i < looks.size(); ++i) {
        const std::string ref = dir + "/" + find_look(looks[i]).id + "_cli.png";
        cli_apply(in, looks[i], ref);
        const double d = worst_code_diff(outs[i], ref);
        EXPECT_LE(d, kOneCode) << looks[i] << ": " << d << " 8-bit codes";
        // The scene's log-average is 0.7 stops from 0.18: the default differs visibly
        EXPECT_GT(worst_code_diff(plain[i], ref), 3.0) << looks[i];
        std::printf("[ oiiotool ] %-30s with grades %.0f, without %.0f codes\n", looks[i].c_str(), d,
                    worst_code_diff(plain[i], ref));
    }
    // The context key/value form a host sets instead of the environment
    const std::string kv = dir + "/kv.png";
    const RunResult r = run(clean("oiiotool --colorconfig " + quote(config_path()) + " " + quote(in)
                                  + " --ociodisplay:key=OTM_GRADES:value=" + grades
                                  + " sRGB 'Photographic key 0.18' -d uint8 -o " + quote(kv)));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_LE(worst_code_diff(kv, dir + "/photographic_key_0p18_cli.png"), kOneCode);
    // A folder per shot: the config declares SHOT, so OTM_GRADES may name it
    const std::string shot = dir + "/shot.png";
    oiiotool_views(in, { names::kLandingView }, { shot }, "SHOT=sh010 OTM_GRADES='" + dir + "/shots/${SHOT}'");
    EXPECT_LE(worst_code_diff(shot, dir + "/photographic_key_0p18_cli.png"), kOneCode);
}

// The same on the real photographs: every adaptive look on StillLife (6.9 stops from the
// default), one look each on the others (a different one per image); primaries the host is told
TEST(Hosts, OiiotoolWithGradesMatchesThePluginOnRealImages)
{
    OTM_REQUIRE_SHARED_HDR();
    if (!have("oiiotool"))
        GTEST_SKIP() << "oiiotool (openimageio-tools) is not installed";
    const std::string dir = temp_dir("hosts_grades_real");
    const std::vector<std::string> looks = adaptive_looks();
    const std::vector<std::string> images = { "ScanLines/StillLife.exr", "ScanLines/Desk.exr",
                                              "ScanLines/CandleGlass.exr", "ScanLines/Carrots.exr",
                                              "Tiles/GoldenGate.exr", "ScanLines/Tree.exr" };
    for (size_t k = 0; k < images.size(); ++k) {
        const std::string in = shared_hdr() + "/" + images[k];
        const Image img = read_image(in);
        std::string space;
        if (img.chromaticities_from_file && !img.chromaticities.approx_equal(rec709_chromaticities(), 1e-3)) {
            if (img.chromaticities.approx_equal(ap0_chromaticities(), 1e-3))
                space = names::kACES2065;
            else if (img.chromaticities.approx_equal(acescg_chromaticities(), 1e-3))
                space = names::kACEScg;
            else {
                std::printf("[ skipped ] %s: custom primaries, no colour space of the config to tell oiiotool\n",
                            images[k].c_str());
                continue;
            }
        }
        const std::string grades = dir + "/g" + std::to_string(k);
        ASSERT_EQ(run(clean(quote(cli()) + " analyze " + quote(in) + " --write-grades " + quote(grades))).code, 0);
        const std::vector<std::string> these = k == 0 ? looks : std::vector<std::string>{ looks[(2 * k) % looks.size()] };
        std::vector<std::string> outs;
        for (const std::string& l : these)
            outs.push_back(dir + "/" + std::to_string(k) + "_" + find_look(l).id + "_oiio.png");
        oiiotool_views(in, these, outs, "OTM_GRADES=" + quote(grades), space);
        for (size_t i = 0; i < these.size(); ++i) {
            const std::string ref = dir + "/" + std::to_string(k) + "_" + find_look(these[i]).id + "_cli.png";
            cli_apply(in, these[i], ref);
            const double d = worst_code_diff(outs[i], ref);
            EXPECT_LE(d, kOneCode) << images[k] << " " << these[i] << ": " << d << " 8-bit codes";
            std::printf("[ oiiotool ] %-26s %-30s %.0f codes\n", images[k].c_str(), these[i].c_str(), d);
        }
    }
}

// The plugin and a grade never both apply: with OTM_GRADES pointing at another image's grades,
// the plugin's result is unchanged, and it says what it replaced
TEST(Plugin, MeasurementReplacesTheGradeInEffect)
{
    const std::string dir = temp_dir("plugin_grades"), in = dir + "/in.exr", other = dir + "/other.exr";
    const Image scene = make_scene("sunlit_interior", 64, 48);
    Image dark = scene;
    for (float& v : dark.rgba)
        v *= 1.0f / 64;  // 6 stops darker: its grades are 6 stops brighter
    write_exr(in, scene, PixelDepth::Float);
    write_exr(other, dark, PixelDepth::Float);
    const std::string grades = dir + "/g";
    ASSERT_EQ(run(clean(quote(cli()) + " analyze " + quote(other) + " --write-grades " + quote(grades))).code, 0);
    const double other_lavg = log_average(read_image(other)), lavg = log_average(read_image(in));
    const std::string look = "Photographic key 0.5";
    // In process: the config's context says OTM_GRADES=grades, as a host would set it
    unsetenv(kGradesVar);
    auto cfg = OCIO::Config::CreateFromFile(config_path().c_str())->createEditableCopy();
    cfg->addEnvironmentVar(kGradesVar, grades.c_str());
    plugin::LookProcessor with(cfg, look, names::kSceneLinear, names::kSRGBDisplay);
    plugin::LookProcessor without(OCIO::Config::CreateFromFile(config_path().c_str()), look, names::kSceneLinear,
                                  names::kSRGBDisplay);
    EXPECT_EQ(fs::path(with.grade_path()), fs::path(grades) / "photographic_key_0p5_grade.clf");
    EXPECT_NEAR(with.grade_exposure(), std::log2(0.5 / other_lavg), 2e-6);
    EXPECT_NEAR(without.grade_exposure(), std::log2(0.5 / 0.18), 1e-12);
    Image a = read_image(in), b = a;
    with.adapt(a);
    without.adapt(b);
    EXPECT_NEAR(with.exposure(), std::log2(0.5 / lavg), 2e-6);
    EXPECT_NEAR(with.dynamic_value(), std::log2(other_lavg / lavg), 2e-6);  // measured - grade
    EXPECT_DOUBLE_EQ(with.exposure(), without.exposure());
    with.apply(a);
    without.apply(b);
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    // The same scale in all, as grade x dynamic in two float factorings: equal within float
    // rounding (the grade applied twice would be 6 stops off)
    for (size_t i = 0; i < a.rgba.size(); ++i)
        ASSERT_NEAR(a.rgba[i], b.rgba[i], 2e-6) << i;
    // The CLI: OTM_GRADES in the environment changes nothing, and is reported
    const std::string p1 = dir + "/without.png", p2 = dir + "/with.png";
    cli_apply(in, look, p1);
    const RunResult r = run(clean("OTM_GRADES=" + quote(grades) + " " + quote(cli()) + " apply " + quote(in) + " -o "
                                  + quote(p2) + " --engine ocio --config " + quote(config_path()) + " --look "
                                  + quote(look)));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_LE(worst_code_diff(p1, p2), kOneCode);
    EXPECT_NE(r.output.find("OTM_GRADES is set: the plugin's measurement replaces the grade " + grades), std::string::npos)
        << r.output;
}

// Blender 3.4's view exposure, set to analyze's viewer_exposure_stops, reproduces the plugin's result
// through view "Photographic key 0.18"; so do the grade files with exposure 0
TEST(Hosts, BlenderViewExposureAndGradesMatchThePlugin)
{
    if (!have("blender"))
        GTEST_SKIP() << "blender is not installed (apt-get install blender)";
    const std::string dir = temp_dir("hosts_blender_exposure"), in = dir + "/in.exr", grades = dir + "/g";
    write_exr(in, make_scene("sunlit_interior", 96, 64), PixelDepth::Float);
    const std::string look = names::kLandingView;
    const nlohmann::json j = analyze_json(in, "--write-grades " + quote(grades));
    const double stops = j["looks"][look]["viewer_exposure_stops"].get<double>();
    ASSERT_GT(std::fabs(stops), 0.25);
    const std::string ref = dir + "/cli.png";
    cli_apply(in, look, ref);
    const auto blender = [&](const std::string& env, double exposure, const std::string& out) {
        char e[32];
        std::snprintf(e, sizeof e, "%.17g", exposure);
        const RunResult r = run(clean(env + " OCIO=" + quote(config_path()) + " blender -b --factory-startup --python "
                                      + quote(source_dir() + "/tests/py/blender_render.py") + " -- " + quote(in) + " "
                                      + quote(out) + " " + quote(look) + " " + e));
        ASSERT_EQ(r.code, 0) << r.output;
        ASSERT_NE(r.output.find("OTM saved"), std::string::npos) << r.output;
    };
    blender("", stops, dir + "/exposure.png");
    blender("OTM_GRADES=" + quote(grades), 0.0, dir + "/grades.png");
    blender("", 0.0, dir + "/default.png");
    const double de = worst_code_diff(dir + "/exposure.png", ref), dg = worst_code_diff(dir + "/grades.png", ref);
    std::printf("[ blender ] exposure %.4f stops: %.0f codes; grades: %.0f codes; default: %.0f codes\n", stops, de, dg,
                worst_code_diff(dir + "/default.png", ref));
    EXPECT_LE(de, kOneCode);
    EXPECT_LE(dg, kOneCode);
    EXPECT_GT(worst_code_diff(dir + "/default.png", ref), 3.0);
}

// A .blend saved with Blender's own config asks for its names: the colour spaces resolve to our
// aliases; view Filmic, which our config lacks, falls back to the landing view (look High
// Contrast to None)
TEST(Hosts, BlenderFileSavedWithBlendersConfigFindsOurNames)
{
    if (!have("blender"))
        GTEST_SKIP() << "blender is not installed (apt-get install blender)";
    const std::string dir = temp_dir("hosts_blender_names"), blend = dir + "/own.blend";
    const std::string script = quote(source_dir() + "/tests/py/blender_names.py");
    RunResult r = run(clean("blender -b --factory-startup --python " + script + " -- save " + quote(blend)));
    ASSERT_EQ(r.code, 0) << r.output;
    ASSERT_TRUE(fs::exists(blend)) << r.output;
    r = run(clean("OCIO=" + quote(config_path()) + " blender -b " + quote(blend) + " --python " + script + " -- load"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output.find("colorspace \""), std::string::npos) << "a colour space was not found:\n" << r.output;
    for (const char* m : { "OTM image data -> Raw", "OTM image colour -> sRGB Display", "OTM image aces -> ACES2065-1",
                           "OTM image acescg -> ACEScg", "OTM image xyz -> CIE XYZ D65" })
        EXPECT_NE(r.output.find(m), std::string::npos) << m << "\n" << r.output;
    EXPECT_NE(r.output.find(std::string("OTM view ") + names::kLandingView + " | look None | display sRGB"),
              std::string::npos)
        << r.output;
}

// config_blender.ocio serves Blender: a script sets Blender's own names (enum items, which our
// config's aliases are not), and a .blend saved with Blender's config finds each under its own name
TEST(Hosts, BlenderScriptsAndFilesFindBlendersNamesInTheBlenderConfig)
{
    if (!have("blender"))
        GTEST_SKIP() << "blender is not installed (apt-get install blender)";
    const std::string twin = source_dir() + "/ocio/" + blender_config_file();
    const std::string script = quote(source_dir() + "/tests/py/blender_names.py");
    const std::string names = " Non-Color Linear sRGB 'Linear ACES' 'Linear ACEScg' XYZ Raw";
    RunResult r = run(clean("OCIO=" + quote(twin) + " blender -b --factory-startup --python " + script + " -- script" + names));
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* n : { "Non-Color -> Non-Color | is_data True", "Linear -> Linear | is_data False",
                           "sRGB -> sRGB | is_data False", "Linear ACES -> Linear ACES", "Linear ACEScg -> Linear ACEScg",
                           "XYZ -> XYZ", "Raw -> Raw" })
        EXPECT_NE(r.output.find(std::string("OTM set ") + n), std::string::npos) << n << "\n" << r.output;
    EXPECT_EQ(r.output.find("OTM refused"), std::string::npos) << r.output;
    // The reason for the twin: under config.ocio the same script is refused 'Non-Color' (an alias)
    r = run(clean("OCIO=" + quote(config_path()) + " blender -b --factory-startup --python " + script + " -- script Non-Color"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("OTM refused Non-Color"), std::string::npos) << r.output;
    // A .blend saved with Blender's own config: every name as saved
    const std::string dir = temp_dir("hosts_blender_twin"), blend = dir + "/own.blend";
    r = run(clean("blender -b --factory-startup --python " + script + " -- save " + quote(blend)));
    ASSERT_EQ(r.code, 0) << r.output;
    r = run(clean("OCIO=" + quote(twin) + " blender -b " + quote(blend) + " --python " + script + " -- load"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output.find("colorspace \""), std::string::npos) << "a colour space was not found:\n" << r.output;
    for (const char* m : { "OTM image data -> Non-Color", "OTM image colour -> sRGB", "OTM image aces -> Linear ACES",
                           "OTM image acescg -> Linear ACEScg", "OTM image xyz -> XYZ" })
        EXPECT_NE(r.output.find(m), std::string::npos) << m << "\n" << r.output;
}

// ociodisplay under Xvfb: its exposure control (Ctrl+Up, +1/4 stop) set to analyze's
// viewer_exposure_stops gives the plugin's result, and so do the grade files (OTM_GRADES) at exposure 0.
// Its control moves in quarter stops, so the scene
// is scaled until its exposure is exactly 2 stops (8 presses).
TEST(Hosts, OciodisplayExposureMatchesThePlugin)
{
    const std::string dir = temp_dir("hosts_ociodisplay_exposure"), in = dir + "/in.exr", shot = dir + "/shot.png";
    Image scene = make_scene("sunlit_interior", 256, 192);
    // Bisect the scale k with log2(0.18 / L~w(k scene)) = 2 (Reinhard eq. 1 by hand)
    double lo = 1e-6, hi = 1.0;
    for (int it = 0; it < 200; ++it) {
        const double mid = std::sqrt(lo * hi);
        Image t = scene;
        for (float& v : t.rgba)
            v = float(v * mid);
        (std::log2(0.18 / log_average(t)) > 2.0 ? lo : hi) = mid;
        if (hi / lo < 1 + 1e-9)
            break;
    }
    for (size_t i = 0; i < scene.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c)
            scene.pixel(i)[c] = float(scene.pixel(i)[c] * lo);
    write_exr(in, scene, PixelDepth::Float);
    const nlohmann::json j = analyze_json(in);
    const double stops = j["looks"][names::kLandingView]["viewer_exposure_stops"].get<double>();
    ASSERT_NEAR(stops, 2.0, 1e-4);
    const RunResult r = run(clean("bash " + quote(source_dir() + "/scripts/ociodisplay_shot.sh") + " " + quote(in) + " "
                                  + quote(shot) + " " + quote(names::kLandingView) + " 8"));
    if (r.code == 77)
        GTEST_SKIP() << r.output;
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string ref_png = dir + "/cli.png";
    cli_apply(in, names::kLandingView, ref_png);
    const Image ref = read_image(ref_png);
    // The screenshot against the CLI's PNG: median and 90th percentile of |difference|
    const auto compare = [&](const std::string& png, const char* what) {
        const Image s = read_image(png);
        // The window: the bounding box of non-black pixels; the image is fitted into it, centred
        int x0 = s.width, y0 = s.height, x1 = -1, y1 = -1;
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x) {
                const float* p = s.pixel(size_t(y) * s.width + x);
                if (p[0] + p[1] + p[2] > 0)
                    x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
            }
        ASSERT_GT(x1, x0) << "empty screenshot";
        const double ww = x1 - x0 + 1, wh = y1 - y0 + 1;
        const double scale = std::min(ww / scene.width, wh / scene.height);
        const double ox = x0 + (ww - scene.width * scale) / 2, oy = y0 + (wh - scene.height * scale) / 2;
        std::vector<double> diff;
        for (int y = 1; y + 1 < scene.height; ++y)
            for (int x = 1; x + 1 < scene.width; ++x) {
                const int sx = int(ox + (x + 0.5) * scale), sy = int(oy + (y + 0.5) * scale);
                const float* p = s.pixel(size_t(sy) * s.width + sx);
                const float* q = ref.pixel(size_t(y) * scene.width + x);
                for (int c = 0; c < 3; ++c)
                    diff.push_back(std::fabs(p[c] - q[c]) * 255);
            }
        std::sort(diff.begin(), diff.end());
        const double median = diff[diff.size() / 2], p90 = diff[size_t(0.9 * double(diff.size()))];
        std::printf("[ ociodisplay ] %s: median %.2f, p90 %.2f 8-bit codes\n", what, median, p90);
        // As Config.OciodisplayScreenshotMatchesCpu (test_config.cpp): the magnified, bilinear 8-bit drawing holds the
        // median and the 90th percentile, not the maximum; 2 stops off would be tens of codes
        EXPECT_LE(median, 1.0) << what;
        EXPECT_LE(p90, 1.5) << what;
    };
    compare(shot, "exposure +2 stops (8 x Ctrl+Up)");
    // The grade files in ociodisplay: OTM_GRADES, exposure 0
    const std::string grades = dir + "/g", shot2 = dir + "/shot_grades.png";
    ASSERT_EQ(run(clean(quote(cli()) + " analyze " + quote(in) + " --write-grades " + quote(grades))).code, 0);
    const RunResult r2 = run(clean("OTM_GRADES=" + quote(grades) + " bash " + quote(source_dir() + "/scripts/ociodisplay_shot.sh")
                                   + " " + quote(in) + " " + quote(shot2) + " " + quote(names::kLandingView)));
    ASSERT_EQ(r2.code, 0) << r2.output;
    compare(shot2, "OTM_GRADES, exposure 0");
}

// An ACEScg EXR: OCIO hosts take it as Rec.709 (OIIO tags it "Linear"); the CLI says so, and
// says when --working-space contradicts its chromaticities attribute. Told the colour space,
// oiiotool with the grades matches the plugin.
TEST(Hosts, AcescgFileWarnsAndMatchesWhenTheHostIsTold)
{
    const std::string dir = temp_dir("hosts_acescg"), in = dir + "/in.exr", plain = dir + "/plain.exr";
    const Image scene = make_scene("sunlit_interior", 64, 48);
    WriteOptions wo;
    wo.depth = PixelDepth::Float;
    wo.write_alpha = false;
    wo.chromaticities = acescg_chromaticities();
    write_image(in, scene, wo);
    write_exr(plain, scene, PixelDepth::Float);
    RunResult r = run(clean(quote(cli()) + " analyze " + quote(in)));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("warning: " + in + ": its chromaticities attribute says ACES AP1 (ACEScg)"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("--iscolorspace ACEScg"), std::string::npos) << r.output;
    r = run(clean(quote(cli()) + " apply " + quote(in) + " -o " + quote(dir + "/o.png") + " --working-space rec709"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("but --working-space says rec709; the attribute wins"), std::string::npos) << r.output;
    r = run(clean(quote(cli()) + " analyze " + quote(plain)));
    EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
    if (!have("oiiotool"))
        GTEST_SKIP() << "oiiotool (openimageio-tools) is not installed";
    const std::string grades = dir + "/g";
    ASSERT_EQ(run(clean(quote(cli()) + " analyze " + quote(in) + " --write-grades " + quote(grades))).code, 0);
    const std::string told = dir + "/told.png", untold = dir + "/untold.png", ref = dir + "/cli.png";
    oiiotool_views(in, { names::kLandingView }, { told }, "OTM_GRADES=" + quote(grades), names::kACEScg);
    oiiotool_views(in, { names::kLandingView }, { untold }, "OTM_GRADES=" + quote(grades));
    cli_apply(in, names::kLandingView, ref);
    EXPECT_LE(worst_code_diff(told, ref), kOneCode);
    EXPECT_GT(worst_code_diff(untold, ref), 1.0);
}
