// Night rendering and "model only what the scene requires".
#include "engine/calibration.h"
#include "engine/tonemap.h"
#include "helpers.h"
#include "engine/auto.h"
#include "operators/night/acuity.h"
#include "operators/night/night.h"
#include "scenes/scenes.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

using namespace otm;
using namespace otm::test;

namespace {
const Decision& decision(const Recommendation& r, const std::string& name)
{
    for (const Decision& d : r.decisions)
        if (d.name == name)
            return d;
    throw Error("no decision " + name);
}

std::vector<std::string> lines_of(const std::string& text)
{
    std::vector<std::string> v;
    std::istringstream is(text);
    for (std::string l; std::getline(is, l);)
        v.push_back(l);
    return v;
}
}  // namespace

TEST(Night, ScotopicLuminanceByHand)
{
    // RGB (1,1,1) in Rec.709 is the D65 white: XYZ = (0.9504559, 1, 1.0890578)
    //   V = 1 * (1.33 (1 + (1 + 1.0890578) / 0.9504559) - 1.68)
    //     = 1.33 * (1 + 2.1979534) - 1.68 = 4.2532781 - 1.68 = 2.5732781
    const double V = scotopic_luminance(0.9504559, 1.0, 1.0890578);
    EXPECT_NEAR(V, 1.33 * (1.0 + 2.0890578 / 0.9504559) - 1.68, 1e-12);
    EXPECT_NEAR(V, 2.5732781, 1e-6);
    // A deep red (x > 1.33/1.68) has no scotopic response
    EXPECT_EQ(scotopic_luminance(1.0, 0.1, 0.0), 0.0);
    EXPECT_EQ(scotopic_luminance(0.0, 0.0, 0.0), 0.0);
    // Fully scotopic white becomes the blue-shifted grey (0.25, 0.25) of luminance V
    const Mat3 m = rgb_to_xyz(rec709_chromaticities()), inv = invert(m);
    double c[3] = { 1, 1, 1 };
    night_pixel(m, inv, 0.0, c);
    const Vec3 xyz = apply(m, { c[0], c[1], c[2] });
    EXPECT_NEAR(xyz[1], V, 1e-6);
    EXPECT_NEAR(xyz[0] / (xyz[0] + xyz[1] + xyz[2]), 0.25, 1e-9);
    EXPECT_NEAR(xyz[1] / (xyz[0] + xyz[1] + xyz[2]), 0.25, 1e-9);
    // Half way: the linear mix of the two
    double h[3] = { 0.3, 0.6, 0.1 };
    double s0[3] = { 0.3, 0.6, 0.1 };
    night_pixel(m, inv, 0.0, s0);
    night_pixel(m, inv, 0.5, h);
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(h[i], 0.5 * (i == 0 ? 0.3 : i == 1 ? 0.6 : 0.1) + 0.5 * s0[i], 1e-12);
}

TEST(Night, MesopicWeightIdentityInPhotopicAndContinuous)
{
    EXPECT_EQ(mesopic_weight(5.0), 1.0);
    EXPECT_EQ(mesopic_weight(1000.0), 1.0);
    EXPECT_EQ(mesopic_weight(0.005), 0.0);
    EXPECT_EQ(mesopic_weight(1e-6), 0.0);
    EXPECT_NEAR(mesopic_weight(std::sqrt(0.005 * 5.0)), 0.5, 1e-12);  // geometric middle
    // Continuous across both ends and monotone in between
    EXPECT_NEAR(mesopic_weight(5.0 * (1 - 1e-9)), 1.0, 1e-9);
    EXPECT_NEAR(mesopic_weight(0.005 * (1 + 1e-9)), 0.0, 1e-9);
    double prev = -1;
    for (double la = 1e-4; la < 100; la *= 1.1) {
        const double wgt = mesopic_weight(la);
        EXPECT_GE(wgt, prev);
        prev = wgt;
    }
    // Photopic: the night map is the identity
    const Mat3 m = rgb_to_xyz(rec709_chromaticities()), inv = invert(m);
    double c[3] = { 0.7, 0.2, 0.05 };
    night_pixel(m, inv, mesopic_weight(50.0), c);
    EXPECT_EQ(c[0], 0.7);
    EXPECT_EQ(c[1], 0.2);
    EXPECT_EQ(c[2], 0.05);
    // The night operator on a daylight image equals the photographic operator
    Image day = make_scene("overcast", 48, 32);
    Params night, photo;
    night.op = "night";
    const ToneResult a = tonemap_image(day, night, Display::Linear, resolve_calibration(day, std::nullopt), 1);
    const ToneResult b = tonemap_image(day, photo, Display::Linear, resolve_calibration(day, std::nullopt), 1);
    EXPECT_EQ(a.image.rgba, b.image.rgba);
}

TEST(Night, AcuityBlurAndSeededNoise)
{
    // La = 0.001 cd/m^2: acuity = 17.25 atan(1.4 * -3 + 0.35) + 25.72 = 17.25 atan(-3.85) + 25.72
    //   = 17.25 * -1.3166716 + 25.72 = -22.7125847 + 25.72 = 3.0074153 cycles/degree;
    //   640 px over 60 degrees: ppd = 10.666667, sigma = 10.666667 / (2 pi 3.0074153) = 0.5644890 px
    EXPECT_NEAR(visual_acuity(0.001), 3.0074153, 1e-6);
    EXPECT_NEAR(acuity_sigma_px(0.001, 640, 60.0), 0.5644890, 1e-6);
    Image img = make_scene("night_street", 64, 48);
    NightSpatialOptions o;
    o.la_nits = 100.0;  // photopic: sigma < 0.3 px, no blur
    Image same = img;
    EXPECT_FALSE(night_spatial(same, o).blurred);
    EXPECT_EQ(same.rgba, img.rgba);
    o.la_nits = 1e-4;
    o.fov_degrees = 10.0;  // a telephoto view of a dark scene: visible blur
    Image blurred = img;
    const NightSpatialReport r = night_spatial(blurred, o);
    EXPECT_TRUE(r.blurred);
    EXPECT_NE(blurred.rgba, img.rgba);
    // Noise: off by default, deterministic for a seed, different for another
    o.acuity = false;
    o.noise = 0.2;
    Image n1 = img, n2 = img, n3 = img;
    night_spatial(n1, o);
    o.nthreads = 1;
    night_spatial(n2, o);
    o.seed = 7;
    night_spatial(n3, o);
    EXPECT_EQ(n1.rgba, n2.rgba);  // any thread count
    EXPECT_NE(n1.rgba, n3.rgba);
    EXPECT_NE(n1.rgba, img.rgba);
}

TEST(Auto, BuiltInScenesGetDifferentDecisionsForTheExpectedReasons)
{
    const Recommendation night = recommend(make_scene("night_street", 320, 240));
    EXPECT_NE(night.vision, VisionClass::Photopic);
    EXPECT_TRUE(night.night);
    EXPECT_EQ(decision(night, "night").value, "yes");
    EXPECT_NE(decision(night, "night").reason.find("below the CIE 191:2010 photopic limit 5 cd/m^2"), std::string::npos);

    const Recommendation overcast = recommend(make_scene("overcast", 320, 240));
    EXPECT_EQ(decision(overcast, "tone_curve").value, "normalize");
    EXPECT_EQ(overcast.params.op, "normalize");
    EXPECT_FALSE(overcast.night);
    EXPECT_FALSE(overcast.bloom);
    EXPECT_EQ(decision(overcast, "burn_out").value, "no");

    const Recommendation sunlit = recommend(make_scene("sunlit_interior", 320, 240));
    EXPECT_EQ(decision(sunlit, "tone_curve").value, "photographic");
    EXPECT_EQ(decision(sunlit, "burn_out").value, "yes");
    EXPECT_EQ(sunlit.params.own<ReinhardOptions>().white_mode, WhiteMode::Auto);
    EXPECT_FALSE(sunlit.night);

    const Recommendation lights = recommend(make_scene("lights", 320, 240));
    EXPECT_TRUE(lights.bloom);
    EXPECT_EQ(decision(lights, "bloom").value, "yes");
    EXPECT_FALSE(lights.night);
    EXPECT_EQ(lights.bloom_options.radius, 4.0);  // 1 % of the 400 px diagonal
}

TEST(Auto, RealImagesDarkAndDaylightDiffer)
{
    OTM_REQUIRE_SHARED_HDR();
    const Recommendation candle = recommend(read_image(shared_hdr() + "/ScanLines/CandleGlass.exr"));
    const Recommendation tam = recommend(read_image(shared_hdr() + "/ScanLines/MtTamWest.exr"));
    EXPECT_TRUE(candle.night) << decision(candle, "night").reason;
    EXPECT_FALSE(tam.night) << decision(tam, "night").reason;
    EXPECT_NE(candle.params.op, tam.params.op);
    EXPECT_LT(candle.la_nits, tam.la_nits);
}

TEST(Auto, CliRunsOnlyWhatIsNeededAndWritesTheReport)
{
    const std::string dir = temp_dir("auto_cli");
    ASSERT_EQ(run(quote(cli()) + " scenes -o " + quote(dir) + " --size 160x120").code, 0);
    // Overcast: normalisation only, no bloom and no night model run
    RunResult r = run(quote(cli()) + " apply " + quote(dir + "/overcast.exr") + " -o " + quote(dir + "/o.png")
                      + " --operator auto --report " + quote(dir + "/o.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output.find("auto: bloom fft"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("auto: night acuity"), std::string::npos) << r.output;
    std::ifstream f(dir + "/o.json");
    std::stringstream js;
    js << f.rdbuf();
    nlohmann::json rep;
    ASSERT_NO_THROW(rep = nlohmann::json::parse(js.str())) << js.str();
    ASSERT_TRUE(rep.is_object()) << js.str();
    ASSERT_TRUE(rep.contains("operator"));
    EXPECT_EQ(rep["operator"], "normalize") << js.str();
    ASSERT_TRUE(rep.contains("bloom"));
    EXPECT_EQ(rep["bloom"], false);
    ASSERT_TRUE(rep.contains("night"));
    EXPECT_EQ(rep["night"], false);
    ASSERT_TRUE(rep.contains("decisions") && rep["decisions"].is_array()) << js.str();
    const nlohmann::json& ds = rep["decisions"];
    // What ran is exactly what was printed: one "auto: NAME VALUE REASON" line per decision of
    // the report, in order, then the summary line. A bloom or night step would add a line, so
    // the absent texts above are absent because nothing else ran, not because a message changed.
    const std::vector<std::string> lines = lines_of(r.output);
    // night, tone_curve, burn_out, local (normalisation has no key, and no local variant, so no
    // gradient decision), bloom (for the operator finally chosen), quality (not scored)
    ASSERT_EQ(ds.size(), 6u) << js.str();
    ASSERT_EQ(lines.size(), ds.size() + 1) << r.output;
    std::vector<std::string> names;
    for (size_t i = 0; i < ds.size(); ++i) {
        ASSERT_TRUE(ds[i].contains("name") && ds[i]["name"].is_string()) << ds[i].dump();
        ASSERT_TRUE(ds[i].contains("value") && ds[i]["value"].is_string()) << ds[i].dump();
        ASSERT_TRUE(ds[i].contains("reason") && ds[i]["reason"].is_string()) << ds[i].dump();
        const std::string name = ds[i]["name"], value = ds[i]["value"], reason = ds[i]["reason"];
        names.push_back(name);
        const std::string& l = lines[i];
        EXPECT_EQ(l.rfind("auto: " + name + " ", 0), 0u) << l;
        EXPECT_NE(l.find(" " + value + " "), std::string::npos) << l;
        ASSERT_GE(l.size(), reason.size()) << l;
        EXPECT_EQ(l.substr(l.size() - reason.size()), reason) << l;
        if (name == "bloom" || name == "night" || name == "local") {
            EXPECT_EQ(value, "no") << l;
        }
        if (name == "quality") {
            EXPECT_EQ(value, "not scored") << l;
        }
        if (name == "tone_curve") {
            EXPECT_EQ(value, "normalize") << l;
            EXPECT_EQ(reason.rfind("robust range p1..p99.9 is ", 0), 0u) << reason;
        }
    }
    EXPECT_EQ(names, (std::vector<std::string>{ "night", "tone_curve", "burn_out", "local", "bloom", "quality" }));
    EXPECT_EQ(lines.back(), "auto (normalize): " + dir + "/overcast.exr -> " + dir + "/o.png") << r.output;
    // Lights: bloom runs; night street: the night model runs
    r = run(quote(cli()) + " apply " + quote(dir + "/lights.exr") + " -o " + quote(dir + "/l.png") + " --operator auto");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("auto: bloom fft"), std::string::npos) << r.output;
    r = run(quote(cli()) + " apply " + quote(dir + "/night_street.exr") + " -o " + quote(dir + "/n.png") + " --operator auto");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("auto: night acuity"), std::string::npos) << r.output;
    // Sunlit interior: local adaptation runs (docs/local.md's rule)
    r = run(quote(cli()) + " apply " + quote(dir + "/sunlit_interior.exr") + " -o " + quote(dir + "/s.png") + " --operator auto");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("auto: local      yes"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("auto: local: Reinhard 2002 dodging-and-burning"), std::string::npos) << r.output;
    // analyze reports the same recommendation
    r = run(quote(cli()) + " analyze " + quote(dir + "/night_street.exr"));
    EXPECT_NE(r.output.find("night      yes"), std::string::npos) << r.output;
}
