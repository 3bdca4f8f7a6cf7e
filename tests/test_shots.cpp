// Frame sequences and the two-pass workflow: patterns, frame lists, apply/analyze/plan on a
// small generated shot; the chunked farm run against the single run, bit for bit.
#include "helpers.h"
#include "io/sequence.h"
#include "engine/temporal.h"

#include "grades.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <functional>

using namespace otm;
using namespace otm::test;
namespace fs = std::filesystem;

namespace {

// Stops of a file's exposure against the formula: the attribute is a float (2^-24 relative of a
// few stops) and the log-average's float path is within kStatsFloatRel = 1e-6 (log2: 1.44e-6)
constexpr double kTol = 2e-6;
constexpr double kAttrTol = 1e-6;  // a float attribute against the plan's double
constexpr double kDelta = 1e-5;      // the log-average's default delta

// A constant grey frame of luminance y (Rec.709: R = G = B = y)
Image grey(double y, int w = 16, int h = 9)
{
    Image img = Image::make(w, h);
    for (size_t i = 0; i < img.pixel_count(); ++i) {
        float* p = img.pixel(i);
        p[0] = p[1] = p[2] = float(y);
        p[3] = 1;
    }
    return img;
}

// The exposure target of a constant frame for Reinhard's key 0.18: log2(0.18 / (delta + y))
double target(double y) { return std::log2(0.18 / (kDelta + double(float(y)))); }

void write_frame(const std::string& path, double y) { write_exr(path, grey(y), PixelDepth::Float); }

nlohmann::json read_json(const std::string& path)
{
    std::ifstream f(path);
    nlohmann::json j;
    f >> j;
    return j;
}

std::vector<float> pixels(const std::string& path)
{
    OIIO::ImageBuf b(path);
    b.read(0, 0, true, OIIO::TypeFloat);
    std::vector<float> v(size_t(b.spec().image_pixels()) * size_t(b.nchannels()));
    b.get_pixels(b.roi(), OIIO::TypeFloat, v.data());
    return v;
}

double attr(const std::string& path, const char* name)
{
    OIIO::ImageBuf b(path);
    b.init_spec(path, 0, 0);
    return b.spec().get_float_attribute(name, NAN);
}

}  // namespace

TEST(Shots, Patterns)
{
    const auto p = parse_frame_pattern("dir/shot.####.exr");
    ASSERT_TRUE(p);
    EXPECT_EQ(frame_path(*p, 1001), "dir/shot.1001.exr");
    EXPECT_EQ(frame_path(*p, 7), "dir/shot.0007.exr");
    EXPECT_EQ(frame_path(*parse_frame_pattern("shot.%04d.exr"), 42), "shot.0042.exr");
    EXPECT_EQ(frame_path(*parse_frame_pattern("shot.#.exr"), 42), "shot.0042.exr");  // oiiotool: # is 4 digits
    EXPECT_EQ(frame_path(*parse_frame_pattern("shot.@@@.exr"), 42), "shot.042.exr");
    EXPECT_EQ(frame_path(*parse_frame_pattern("shot.%d.exr"), -3), "shot.-3.exr");
    EXPECT_FALSE(parse_frame_pattern("take#2/shot.exr"));  // only the file name holds a field
    EXPECT_FALSE(parse_frame_pattern("plain.exr"));
    EXPECT_THROW(parse_frame_pattern("s.##.%04d.exr"), Error);
}

TEST(Shots, FrameLists)
{
    EXPECT_EQ(parse_frame_list("1001-1005x2"), (std::vector<int>{ 1001, 1003, 1005 }));
    EXPECT_EQ(parse_frame_list("1001,1005,1010-1012"), (std::vector<int>{ 1001, 1005, 1010, 1011, 1012 }));
    EXPECT_EQ(parse_frame_list("3-1"), (std::vector<int>{ 3, 2, 1 }));
    try {
        parse_frame_list("1001-");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "--frames: '1001-' is not a frame list; expected frames such as 1001-1100, "
                                         "1001-1100x2 or 1001,1005,1010-1020");
    }
    EXPECT_THROW(parse_frame_list("1-3,2"), Error);  // a frame twice
    // Checked from the ranges before any list is built: a frame beyond 32 bits, a step of 0, a
    // count above kMaxFrames (1-2000000000: 2e9 frames)
    auto error = [](const std::string& spec) {
        try {
            parse_frame_list(spec);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(error("99999999999"),
              "--frames: '99999999999': frame 99999999999 is out of range; expected -2147483647 <= frame <= 2147483647");
    EXPECT_EQ(error("1-10x0"), "--frames: '1-10x0': step 0 is out of range; expected a step >= 1");
    EXPECT_EQ(error("1-2000000000"), "--frames: '1-2000000000' has 2000000000 frames; expected at most 1000000");
    EXPECT_EQ(parse_frame_list("1-2000000x2").size(), kMaxFrames);  // exactly the limit
    EXPECT_EQ(parse_frame_list("-3--1"), (std::vector<int>{ -3, -2, -1 }));
    EXPECT_EQ(parse_frame_list("1-10y3"), (std::vector<int>{ 2, 3, 5, 6, 8, 9 }));
    EXPECT_THROW(parse_frame_list("a"), Error);
    EXPECT_EQ(frames_text({ 1005, 1001, 1002, 1003, 1007, 1008 }), "1001-1003, 1005, 1007-1008");
    const std::string d = temp_dir("shots_cuts");
    std::ofstream(d + "/cuts.txt") << "# cuts\n1010, 1020\n1030 # the last\n";
    EXPECT_EQ(read_cut_list(d + "/cuts.txt"), (std::vector<int>{ 1010, 1020, 1030 }));
    std::ofstream(d + "/bad.txt") << "1010 x12\n";
    EXPECT_THROW(read_cut_list(d + "/bad.txt"), Error);
}

TEST(Shots, MissingFramesFailBeforeAnyWork)
{
    const std::string d = temp_dir("shots_missing");
    for (int f : { 1, 2, 4 })
        write_frame(d + "/in." + std::to_string(f) + ".exr", 0.18);
    const RunResult r = run(cli() + " apply " + quote(d + "/in.%d.exr") + " --frames 1-4 -o " + quote(d + "/out.%d.png"));
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("frame 3 of 1-4 is missing; use --skip-missing to skip them"), std::string::npos) << r.output;
    for (int f : { 1, 2, 3, 4 })
        EXPECT_FALSE(fs::exists(d + "/out." + std::to_string(f) + ".png")) << f;
    const RunResult s = run(cli() + " apply " + quote(d + "/in.%d.exr") + " --frames 1-4 --skip-missing --temporal none -o "
                            + quote(d + "/out.%d.png"));
    EXPECT_EQ(s.code, 0) << s.output;
    EXPECT_TRUE(fs::exists(d + "/out.4.png"));
    EXPECT_FALSE(fs::exists(d + "/out.3.png"));
    // Sequence options need a pattern; a sequence needs an output pattern
    EXPECT_EQ(run(cli() + " apply " + quote(d + "/in.1.exr") + " --frames 1-4 -o " + quote(d + "/x.png")).code, 2);
    const RunResult o = run(cli() + " apply " + quote(d + "/in.%d.exr") + " --frames 1-2 -o " + quote(d + "/x.png"));
    EXPECT_EQ(o.code, 2);
    EXPECT_NE(o.output.find("-o: " + d + "/x.png: a sequence needs an output pattern"), std::string::npos) << o.output;
}

TEST(Shots, PerFrameIsTheSingleImageRun)
{
    const std::string d = temp_dir("shots_perframe");
    write_frame(d + "/in.0001.exr", 0.1);
    write_frame(d + "/in.0002.exr", 0.4);
    ASSERT_EQ(run(cli() + " apply " + quote(d + "/in.####.exr") + " --temporal none -o " + quote(d + "/seq.####.exr")).code, 0);
    for (const char* f : { "0001", "0002" }) {
        ASSERT_EQ(run(cli() + " apply " + quote(d + "/in." + f + ".exr") + " -o " + quote(d + "/one." + f + ".exr")).code, 0);
        EXPECT_EQ(pixels(d + "/seq." + f + ".exr"), pixels(d + "/one." + f + ".exr")) << f;
    }
}

TEST(Shots, CausalFollowsTheFormulaAndCutsRestart)
{
    // Frames 1-3 at y = 0.18, 4 at 0.09 (one stop darker: the exposure rises), 5 at 1.44
    // (a 4-stop jump: a cut). --fps 12, --adapt-up 0.5: k = 1 - exp(-1 / 6)
    const std::string d = temp_dir("shots_causal");
    const double ys[] = { 0.18, 0.18, 0.18, 0.09, 1.44 };
    for (int i = 0; i < 5; ++i)
        write_frame(d + "/in." + std::to_string(i + 1) + ".exr", ys[i]);
    const RunResult r = run(cli() + " apply " + quote(d + "/in.%d.exr") + " --frames 1-5 --temporal causal --fps 12 "
                            "--adapt-up 0.5 --adapt-down 0.25 -o " + quote(d + "/out.%d.exr"));
    ASSERT_EQ(r.code, 0) << r.output;
    const double k = 1 - std::exp(-1.0 / 6);
    EXPECT_NEAR(attr(d + "/out.3.exr", "ocio-tonemap:scale_stops"), target(0.18), kTol);
    EXPECT_NEAR(attr(d + "/out.4.exr", "ocio-tonemap:scale_stops"), target(0.18) + (target(0.09) - target(0.18)) * k,
                kTol);
    EXPECT_NEAR(attr(d + "/out.5.exr", "ocio-tonemap:scale_stops"), target(1.44), kTol);  // the cut: no fade
}

// A frame whose every pixel is NaN (or Inf) carries no measurement (docs/shots.md): its target is
// null, it makes no cut, and the adapted exposure holds through it (causal: frame 2 keeps frame
// 1's value, frame 3 takes one step from it, k = 1 - exp(-1 / 24) at the default --adapt-up 1 s)
TEST(Shots, AFrameWithoutFinitePixelsCarriesNoMeasurement)
{
    const std::string d = temp_dir("shots_nan");
    write_frame(d + "/in.1.exr", 0.18);
    write_frame(d + "/in.2.exr", std::nan(""));
    write_frame(d + "/in.3.exr", 0.09);
    RunResult r = run(cli() + " analyze " + quote(d + "/in.%d.exr") + " --frames 1-3 --stats-dir " + quote(d + "/stats"));
    ASSERT_EQ(r.code, 0) << r.output;
    const nlohmann::json f2 = read_json(d + "/stats/frame_2.json");
    EXPECT_TRUE(f2["target"]["scale_stops"].is_null()) << f2["target"].dump();
    EXPECT_EQ(f2["stats"]["nan_count"].get<uint64_t>(), 16u * 9u);
    // The photographic curve at its defaults needs no percentiles: null, not 0; Normalize's
    // measurement has them (a grey frame: every percentile is its luminance)
    const nlohmann::json f1 = read_json(d + "/stats/frame_1.json");
    for (const char* k : { "p1", "p50", "p99", "p99_9", "robust_range_stops" })
        EXPECT_TRUE(f1["stats"][k].is_null()) << k << " " << f1["stats"].dump();
    ASSERT_EQ(run(cli() + " analyze " + quote(d + "/in.%d.exr") + " --frames 1 --operator normalize --stats-dir "
                  + quote(d + "/nstats")).code, 0);
    const nlohmann::json n1 = read_json(d + "/nstats/frame_1.json");
    for (const char* k : { "p1", "p50", "p99", "p99_9" })
        EXPECT_NEAR(n1["stats"][k].get<double>(), 0.18, 1e-6) << k;
    r = run(cli() + " plan " + quote(d + "/stats") + " -o " + quote(d + "/plan.json") + " --temporal causal");
    ASSERT_EQ(r.code, 0) << r.output;
    const nlohmann::json plan = read_json(d + "/plan.json");
    ASSERT_EQ(plan["frames"].size(), 3u);
    EXPECT_TRUE(plan["frames"][0]["cut"].get<bool>());
    EXPECT_FALSE(plan["frames"][1]["cut"].get<bool>());
    EXPECT_FALSE(plan["frames"][2]["cut"].get<bool>());
    EXPECT_NEAR(plan["frames"][1]["planned"]["scale_stops"].get<double>(), target(0.18), kTol);
    // Frame 3 is one stop darker than 1 (the exposure rises: 1 s)
    const double k = 1 - std::exp(-1.0 / 24);
    EXPECT_NEAR(plan["frames"][2]["planned"]["scale_stops"].get<double>(),
                target(0.18) + (target(0.09) - target(0.18)) * k, kTol);
}

TEST(Shots, FpsFromTheFile)
{
    // framesPerSecond 48 on the first frame: one frame is 1/48 s
    const std::string d = temp_dir("shots_fps");
    for (int i = 1; i <= 2; ++i) {
        OIIO::ImageSpec spec(4, 4, 3, OIIO::TypeFloat);
        const int fps[2] = { 48, 1 };
        spec.attribute("FramesPerSecond", OIIO::TypeRational, fps);
        OIIO::ImageBuf b(spec);
        const float v = i == 1 ? 0.18f : 0.09f;
        const float c[3] = { v, v, v };
        OIIO::ImageBufAlgo::fill(b, c);
        ASSERT_TRUE(b.write(d + "/in." + std::to_string(i) + ".exr"));
    }
    EXPECT_EQ(file_fps(d + "/in.1.exr"), 48.0);
    ASSERT_EQ(run(cli() + " apply " + quote(d + "/in.%d.exr") + " --temporal causal --adapt-up 1 -o "
                  + quote(d + "/out.%d.exr")).code, 0);
    const double k = 1 - std::exp(-1.0 / 48);
    EXPECT_NEAR(attr(d + "/out.2.exr", "ocio-tonemap:scale_stops"), target(0.18) + (target(0.09) - target(0.18)) * k,
                kTol);
}

TEST(Shots, ChunkedFarmRunIsBitIdenticalToTheSingleRun)
{
    // 12 frames with a noisy brightness, a ramp and a cut at frame 1009
    const std::string d = temp_dir("shots_farm");
    for (int f = 1001; f <= 1012; ++f) {
        Image img = grey(0.18);
        for (size_t i = 0; i < img.pixel_count(); ++i) {
            const float v = float((f < 1009 ? 0.1 : 1.6) * (1 + 0.05 * (f % 3)) * (1 + 0.3 * double((i * 7 + size_t(f)) % 11) / 11));
            img.pixel(i)[0] = v, img.pixel(i)[1] = 0.9f * v, img.pixel(i)[2] = 1.1f * v;
        }
        write_exr(d + "/shot." + std::to_string(f) + ".exr", img, PixelDepth::Half);
    }
    const std::string seq = quote(d + "/shot.####.exr");
    const std::string opts = " --temporal centered --adapt-up 0.2 --adapt-down 0.1 --key 0.25";
    // The single run
    RunResult r = run(cli() + " apply " + seq + " --frames 1001-1012" + opts + " -o " + quote(d + "/one.####.exr"));
    ASSERT_EQ(r.code, 0) << r.output;
    // Analyze in two chunks, the second first (any order, any machine), and one re-run
    for (const char* chunk : { "1007-1012", "1001-1006", "1004-1006" }) {
        r = run(cli() + " analyze " + seq + " --frames " + chunk + " --key 0.25 --stats-dir " + quote(d + "/stats"));
        ASSERT_EQ(r.code, 0) << r.output;
    }
    r = run(cli() + " plan " + quote(d + "/stats") + " -o " + quote(d + "/plan.json") + " --temporal centered "
            "--adapt-up 0.2 --adapt-down 0.1 --write-grades " + quote(d + "/grades"));
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* chunk : { "1009-1012", "1001-1008" }) {
        r = run(cli() + " apply " + seq + " --frames " + chunk + " --key 0.25 --plan " + quote(d + "/plan.json") + " -o "
                + quote(d + "/farm.####.exr"));
        ASSERT_EQ(r.code, 0) << r.output;
    }
    const nlohmann::json plan = read_json(d + "/plan.json");
    ASSERT_EQ(plan["frames"].size(), 12u);
    for (int f = 1001; f <= 1012; ++f) {
        const std::string n = std::to_string(f);
        EXPECT_EQ(pixels(d + "/farm." + n + ".exr"), pixels(d + "/one." + n + ".exr")) << f;
        const auto& e = plan["frames"][size_t(f - 1001)];
        EXPECT_EQ(e["cut"].get<bool>(), f == 1001 || f == 1009) << f;
        EXPECT_NEAR(attr(d + "/farm." + n + ".exr", "ocio-tonemap:scale_stops"),
                    e["planned"]["scale_stops"].get<double>(), kAttrTol);
    }
    // One grade folder per frame: each grade is a look's planned exposure (a curve look's curve
    // beside its grade: tests/test_curve_look.cpp)
    for (int i : { 0, 8, 11 }) {
        const auto& looks = plan["frames"][size_t(i)]["looks"];
        ASSERT_FALSE(looks.empty());
        int n = 0;
        for (const auto& e : fs::directory_iterator(d + "/grades/" + std::to_string(1001 + i))) {
            const std::string file = e.path().filename().string();
            if (file.size() > 10 && file.substr(file.size() - 10) == "_curve.clf")
                continue;
            const double x = read_grade_exposure(e.path().string());
            bool found = false;
            for (const auto& v : looks)
                found = found || (v["scale_stops"].is_number() && std::fabs(v["scale_stops"].get<double>() - x) < kTol);
            EXPECT_TRUE(found) << e.path();
            ++n;
        }
        EXPECT_EQ(size_t(n), looks.size());
    }
    // The stock-host render of the whole shot in one command (docs/shots.md): oiiotool's --frames
    // puts each frame's number into the grade folder (OTM_GRADES=DIR/#), so frame F is frame F
    // rendered alone with DIR/F, and not with another frame's grades
    if (run("command -v oiiotool >/dev/null").code == 0) {
        const std::string g = d + "/grades";
        auto host = [&](const std::string& frames, const std::string& in, const std::string& grades, const std::string& out) {
            return run("env -u OTM_GRADES oiiotool " + frames + "--colorconfig " + quote(config_path()) + " " + quote(in)
                       + " --ociodisplay:key=OTM_GRADES:value=" + quote(grades)
                       + " sRGB 'Photographic key 0.18' -d uint8 -o " + quote(out));
        };
        r = host("--frames 1001-1012 ", d + "/shot.#.exr", g + "/#", d + "/host.#.png");
        ASSERT_EQ(r.code, 0) << r.output;
        for (const char* f : { "1001", "1009", "1012" }) {
            r = host("", d + "/shot." + f + ".exr", g + "/" + f, d + "/alone." + f + ".png");
            ASSERT_EQ(r.code, 0) << r.output;
            EXPECT_EQ(pixels(d + "/host." + f + ".png"), pixels(d + "/alone." + f + ".png")) << f;
        }
        r = host("", d + "/shot.1009.exr", g + "/1001", d + "/wrong.1009.png");
        ASSERT_EQ(r.code, 0) << r.output;
        EXPECT_NE(pixels(d + "/host.1009.png"), pixels(d + "/wrong.1009.png"));
        // The shot through the look from the plan, with our tool and no grade files: the stock
        // host's frames within one 8-bit code (its own rounding), each frame at its planned value
        r = run("env -u OTM_GRADES " + cli() + " apply " + seq + " --frames 1001-1012 --engine ocio --look "
                "'Photographic key 0.18' --config " + quote(config_path()) + " --plan " + quote(d + "/plan.json")
                + " -o " + quote(d + "/look.####.png"));
        ASSERT_EQ(r.code, 0) << r.output;
        for (int f = 1001; f <= 1012; ++f) {
            const std::string n = std::to_string(f);
            const std::vector<float> ours = pixels(d + "/look." + n + ".png"), theirs = pixels(d + "/host." + n + ".png");
            ASSERT_EQ(ours.size(), theirs.size());
            double worst = 0;
            for (size_t i = 0; i < ours.size(); ++i)
                worst = std::max(worst, std::fabs(double(ours[i]) - double(theirs[i])));
            EXPECT_LE(worst, 1.0 / 255 + 1e-6) << f;
        }
        // A chunk of it as EXR, which keeps the planned value (a PNG keeps only text attributes)
        r = run("env -u OTM_GRADES " + cli() + " apply " + seq + " --frames 1008-1010 --engine ocio --look "
                "'Photographic key 0.18' --config " + quote(config_path()) + " --plan " + quote(d + "/plan.json")
                + " -o " + quote(d + "/look.####.exr"));
        ASSERT_EQ(r.code, 0) << r.output;
        for (int f = 1008; f <= 1010; ++f)
            EXPECT_NEAR(attr(d + "/look." + std::to_string(f) + ".exr", "ocio-tonemap:scale_stops"),
                        plan["frames"][size_t(f - 1001)]["looks"]["Photographic key 0.18"]["scale_stops"].get<double>(),
                        kAttrTol) << f;
    }
    // No fade across the cut: frames 1009-1012 planned alone get the same values, to the bit
    r = run(cli() + " analyze " + seq + " --frames 1009-1012 --key 0.25 --stats-dir " + quote(d + "/stats2"));
    ASSERT_EQ(r.code, 0) << r.output;
    r = run(cli() + " plan " + quote(d + "/stats2") + " -o " + quote(d + "/plan2.json") + " --temporal centered "
            "--adapt-up 0.2 --adapt-down 0.1");
    ASSERT_EQ(r.code, 0) << r.output;
    const nlohmann::json plan2 = read_json(d + "/plan2.json");
    for (size_t i = 0; i < 4; ++i)
        EXPECT_EQ(plan2["frames"][i]["planned"]["scale_stops"], plan["frames"][8 + i]["planned"]["scale_stops"]);
    // 0.2's files (version 1, where log2 of the scale was "exposure_stops") still read: a version-1
    // plan renders the frames bit-identically, and version-1 stats plan the same shot
    auto to_v1 = [](nlohmann::json j) {
        j["version"] = 1;
        auto old_key = [](nlohmann::json& o) {
            o["exposure_stops"] = o["scale_stops"];
            o.erase("scale_stops");
        };
        for (auto& e : j["frames"]) {
            old_key(e["planned"]);
            old_key(e["target"]);
            for (auto& [name, v] : e["looks"].items())
                v = v["scale_stops"];
        }
        return j;
    };
    {
        std::ofstream(d + "/plan_v1.json") << to_v1(plan).dump(2);
        r = run(cli() + " apply " + seq + " --frames 1009-1012 --key 0.25 --plan " + quote(d + "/plan_v1.json") + " -o "
                + quote(d + "/v1.####.exr"));
        ASSERT_EQ(r.code, 0) << r.output;
        for (int f = 1009; f <= 1012; ++f)
            EXPECT_EQ(pixels(d + "/v1." + std::to_string(f) + ".exr"), pixels(d + "/one." + std::to_string(f) + ".exr")) << f;
        // ... and through a look: its looks were bare numbers in version 1
        for (const char* v : { "plan.json", "plan_v1.json" }) {
            r = run("env -u OTM_GRADES " + cli() + " apply " + seq + " --frames 1008-1009 --engine ocio --look "
                    "'Photographic key 0.18' --config " + quote(config_path()) + " --plan " + quote(d + "/" + v) + " -o "
                    + quote(d + "/" + v + ".####.exr"));
            ASSERT_EQ(r.code, 0) << r.output;
        }
        for (const char* f : { "1008", "1009" })
            EXPECT_EQ(pixels(d + "/plan_v1.json." + f + ".exr"), pixels(d + "/plan.json." + f + ".exr")) << f;
        fs::create_directories(d + "/stats_v1");
        for (int f = 1009; f <= 1012; ++f) {
            nlohmann::json j = read_json(d + "/stats2/frame_" + std::to_string(f) + ".json");
            j["version"] = 1;
            j["target"]["exposure_stops"] = j["target"]["scale_stops"];
            j["target"].erase("scale_stops");
            for (auto& [name, v] : j["looks"].items()) {
                v["exposure_stops"] = v["scale_stops"];
                v.erase("scale_stops");
            }
            std::ofstream(d + "/stats_v1/frame_" + std::to_string(f) + ".json") << j.dump(2);
        }
        r = run(cli() + " plan " + quote(d + "/stats_v1") + " -o " + quote(d + "/plan_from_v1.json") + " --temporal centered "
                "--adapt-up 0.2 --adapt-down 0.1");
        ASSERT_EQ(r.code, 0) << r.output;
        const nlohmann::json p1 = read_json(d + "/plan_from_v1.json");
        EXPECT_EQ(p1["version"], 2);
        EXPECT_EQ(p1["frames"], plan2["frames"]);
    }
    // A plan made for other options is refused, naming both
    r = run(cli() + " apply " + seq + " --frames 1001-1002 --key 0.18 --plan " + quote(d + "/plan.json") + " -o "
            + quote(d + "/bad.####.exr"));
    EXPECT_EQ(r.code, 2);  // options that do not match the plan: a command-line mistake
    EXPECT_NE(r.output.find("--plan: " + d + "/plan.json: planned for"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(d + "/bad.1001.exr"));
}

// A shot through a look of the config (--engine ocio): per frame it is the single-image run; with
// the temporal model the look's own scale adapts (the formula; `plan`'s value for the look)
TEST(Shots, ThroughALook)
{
    const std::string d = temp_dir("shots_look");
    const double ys[] = { 0.18, 0.18, 0.18, 0.09, 1.44 };
    for (int i = 0; i < 5; ++i)
        write_frame(d + "/in." + std::to_string(i + 1) + ".exr", ys[i]);
    const std::string seq = quote(d + "/in.%d.exr");
    const std::string look = " --engine ocio --look 'Photographic key 0.18' --config " + quote(config_path());
    const std::string env = "env -u OTM_GRADES ";
    RunResult r = run(env + cli() + " apply " + seq + " --frames 1-5 --temporal none" + look + " -o " + quote(d + "/per.%d.exr"));
    ASSERT_EQ(r.code, 0) << r.output;
    for (int f = 1; f <= 5; ++f) {
        const std::string n = std::to_string(f);
        r = run(env + cli() + " apply " + quote(d + "/in." + n + ".exr") + look + " -o " + quote(d + "/one." + n + ".exr"));
        ASSERT_EQ(r.code, 0) << r.output;
        EXPECT_EQ(pixels(d + "/per." + n + ".exr"), pixels(d + "/one." + n + ".exr")) << f;
        EXPECT_NEAR(attr(d + "/per." + n + ".exr", "ocio-tonemap:scale_stops"), target(ys[f - 1]), kTol) << f;
    }
    // Causal, as CausalFollowsTheFormulaAndCutsRestart: frame 4 one step toward its target, 5 a cut
    r = run(env + cli() + " apply " + seq + " --frames 1-5 --temporal causal --fps 12 --adapt-up 0.5 --adapt-down 0.25"
            + look + " -o " + quote(d + "/causal.%d.exr"));
    ASSERT_EQ(r.code, 0) << r.output;
    const double k = 1 - std::exp(-1.0 / 6);
    EXPECT_NEAR(attr(d + "/causal.3.exr", "ocio-tonemap:scale_stops"), target(0.18), kTol);
    EXPECT_NEAR(attr(d + "/causal.4.exr", "ocio-tonemap:scale_stops"),
                target(0.18) + (target(0.09) - target(0.18)) * k, kTol);
    EXPECT_NEAR(attr(d + "/causal.5.exr", "ocio-tonemap:scale_stops"), target(1.44), kTol);
    // Centered: the value `plan` gives the look from the frames' statistics
    r = run(env + cli() + " analyze " + seq + " --frames 1-5 --stats-dir " + quote(d + "/stats") + " --config "
            + quote(config_path()));
    ASSERT_EQ(r.code, 0) << r.output;
    r = run(cli() + " plan " + quote(d + "/stats") + " -o " + quote(d + "/plan.json") + " --temporal centered --fps 12");
    ASSERT_EQ(r.code, 0) << r.output;
    r = run(env + cli() + " apply " + seq + " --frames 1-5 --temporal centered --fps 12" + look + " -o "
            + quote(d + "/centered.%d.exr"));
    ASSERT_EQ(r.code, 0) << r.output;
    r = run(env + cli() + " apply " + seq + " --frames 2-4 --plan " + quote(d + "/plan.json") + look + " -o "
            + quote(d + "/planned.%d.exr"));
    ASSERT_EQ(r.code, 0) << r.output;
    const nlohmann::json plan = read_json(d + "/plan.json");
    for (int f = 1; f <= 5; ++f) {
        const std::string n = std::to_string(f);
        const double want = plan["frames"][size_t(f - 1)]["looks"]["Photographic key 0.18"]["scale_stops"].get<double>();
        EXPECT_NEAR(attr(d + "/centered." + n + ".exr", "ocio-tonemap:scale_stops"), want, kAttrTol) << f;
        if (f >= 2 && f <= 4)
            EXPECT_EQ(pixels(d + "/planned." + n + ".exr"), pixels(d + "/centered." + n + ".exr")) << f;
    }
    EXPECT_GT(std::fabs(attr(d + "/centered.4.exr", "ocio-tonemap:scale_stops") - target(0.09)), 0.01);  // adapted
    // Mistakes: no --look, bloom, a plan without the look
    auto expect = [](const RunResult& r, int code, const std::string& text) {
        EXPECT_EQ(r.code, code) << r.output;
        EXPECT_NE(r.output.find(text), std::string::npos) << r.output;
    };
    expect(run(cli() + " apply " + seq + " --engine ocio -o " + quote(d + "/x.%d.exr")), 2,
           "ocio-tonemap: --look: required with --engine ocio");
    expect(run(cli() + " apply " + seq + look + " --bloom-radius 8 -o " + quote(d + "/x.%d.exr")), 2,
           "ocio-tonemap: --bloom-radius: not with --engine ocio (bloom is a spatial step OCIO cannot run)");
    expect(run(cli() + " apply " + seq + " --look Normalize -o " + quote(d + "/x.%d.exr")), 2,
           "ocio-tonemap: --look: only with --engine ocio");
    // A forged plan through the look: exit 1 and the whole one-line message
    auto forged = [&](const std::string& name, const std::function<void(nlohmann::json&)>& change, const std::string& why) {
        nlohmann::json j = plan;
        change(j);
        std::ofstream(d + "/" + name) << j.dump();
        expect(run(env + cli() + " apply " + seq + " --frames 1-2 --plan " + quote(d + "/" + name) + look + " -o "
                   + quote(d + "/x.%d.exr")),
               1, "ocio-tonemap: --plan: " + d + "/" + name + ": " + why + "\n");
    };
    forged("bare.json", [](nlohmann::json& j) { for (auto& e : j["frames"]) e["looks"] = nlohmann::json::object(); },
           "plans no look 'Photographic key 0.18'; it plans none (its stats folder was made without a config)");
    forged("other.json",
           [](nlohmann::json& j) {
               for (auto& e : j["frames"])
                   e["looks"] = { { "Normalize", e["looks"]["Normalize"] }, { "Ward 1994", e["looks"]["Ward 1994"] } };
           },
           "plans no look 'Photographic key 0.18'; its looks: Normalize, Ward 1994");
    forged("far.json", [](nlohmann::json& j) { j["frames"][1]["looks"]["Photographic key 0.18"]["scale_stops"] = 127; },
           "frame 2: looks: Photographic key 0.18: scale_stops: 127 is out of range; expected -126 <= stops <= 126 "
           "(2^126: beyond it the float scale overflows or flushes to 0)");
    EXPECT_FALSE(fs::exists(d + "/x.1.exr"));
}

TEST(Shots, BadInputIsOneLineNamingTheProblem)
{
    const std::string d = temp_dir("shots_bad");
    for (int f = 1; f <= 3; ++f)
        write_frame(d + "/in." + std::to_string(f) + ".exr", 0.18 * f);
    const std::string seq = quote(d + "/in.%d.exr");
    auto expect = [](const RunResult& r, int code, const std::string& text) {
        EXPECT_EQ(r.code, code) << r.output;
        EXPECT_NE(r.output.find(text), std::string::npos) << r.output;
    };
    expect(run(cli() + " apply " + seq + " --temporal forward -o " + quote(d + "/o.%d.exr")), 2,
           "--temporal: unknown mode 'forward'; expected none, causal or centered");
    expect(run(cli() + " apply " + seq + " --adapt-up -2 -o " + quote(d + "/o.%d.exr")), 2,
           "--adapt-up: -2 is out of range; expected 0 <= seconds <= 3600");
    expect(run(cli() + " apply " + seq + " --operator auto -o " + quote(d + "/o.%d.exr")), 2,
           "--operator: auto is not available for a sequence");
    expect(run(cli() + " analyze " + quote(d + "/in.1.exr") + " --key 0.3"), 2,
           "--key: only with a frame pattern IN and --stats-dir");
    expect(run(cli() + " plan " + quote(d) + " -o " + quote(d + "/plan.json")), 1, "no frame_N.json files");
    // Frames measured with different options do not make one plan
    ASSERT_EQ(run(cli() + " analyze " + seq + " --frames 1-2 --stats-dir " + quote(d + "/stats")).code, 0);
    ASSERT_EQ(run(cli() + " analyze " + seq + " --frames 3 --key 0.3 --stats-dir " + quote(d + "/stats")).code, 0);
    expect(run(cli() + " plan " + quote(d + "/stats") + " -o " + quote(d + "/plan.json")), 1,
           "expected one operator and options for the shot");
    EXPECT_FALSE(fs::exists(d + "/plan.json"));
    // A chunk outside the plan
    ASSERT_EQ(run(cli() + " analyze " + seq + " --frames 3 --stats-dir " + quote(d + "/stats")).code, 0);
    ASSERT_EQ(run(cli() + " plan " + quote(d + "/stats") + " -o " + quote(d + "/plan.json") + " --frames 1-2").code, 2);
    ASSERT_EQ(run(cli() + " plan " + quote(d + "/stats") + " -o " + quote(d + "/plan.json")).code, 0);
    write_frame(d + "/in.4.exr", 0.5);
    expect(run(cli() + " apply " + seq + " --frames 3-4 --plan " + quote(d + "/plan.json") + " -o " + quote(d + "/o.%d.exr")),
           1, "plan.json: no frame 4; it plans 1-3");
    EXPECT_FALSE(fs::exists(d + "/o.3.exr"));
    // A cut list with a bad token
    std::ofstream(d + "/cuts.txt") << "2 two\n";
    expect(run(cli() + " apply " + seq + " --frames 1-3 --cuts " + quote(d + "/cuts.txt") + " -o " + quote(d + "/o.%d.exr")), 1,
           "--cuts: " + d + "/cuts.txt: 'two' is not a frame number");
}
