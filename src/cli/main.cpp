// ocio-tonemap: one function per command (after pbrt-v4's cmd/ tools).
#include "ocio_tonemap/image_io.h"
#include "cli/args.h"
#include "ocio_tonemap/config.h"
#include "ocio_tonemap/naming.h"
#include "ocio_tonemap/auto.h"
#include "ocio_tonemap/bloom.h"
#include "ocio_tonemap/night.h"
#include "ocio_tonemap/local.h"
#include "ocio_tonemap/plugin.h"
#include "ocio_tonemap/image.h"
#include "ocio_tonemap/stats.h"
#include "ocio_tonemap/calibration.h"
#include "ocio_tonemap/tonemap.h"
#include "ocio_tonemap/registry.h"
#include "ocio_tonemap/pipeline.h"
#include "scenes/scenes.h"
#include "util/clock.h"
#include "util/format.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/strutil.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iostream>
#include <sstream>

namespace fs = std::filesystem;
using namespace otm;

namespace {

// The registry's operator names, e.g. "gamma, normalize, ward94, reinhard, night"
std::string operator_names(const char* sep)
{
    std::vector<std::string> names;
    for (const Operator* op : operators())
        names.push_back(op->name());
    return OIIO::Strutil::join(names, sep);
}

const char* kCommands = R"(usage: ocio-tonemap COMMAND [options]

commands:
  analyze IN [--json]                 image statistics and the operator they call for
  apply IN -o OUT [options]           tone-map one image
  list                                operators, their options and defaults
  bloom IN -o OUT --radius R [options] the lecture's bloom on scene-linear HDR (writes float EXR)
  scenes -o DIR [--size WxH]          write the built-in HDR scenes as EXR
  demo [--out DIR] [--size WxH]       every operator on every built-in scene, PNGs + contact sheet
  make-config DIR                     generate the OCIO config (config.ocio + luts/) into DIR
  help                                this text
)";

// Each command's own options; apply and bloom add every operator's (operator_options()). The
// parser, the usage text and the errors all come from these tables.
// Rows more than one command has
const OptionSpec kWorkingSpaceOption = { "--working-space", "rec709|acescg",
                                         "primaries of files without a chromaticities attribute [rec709]" };
const OptionSpec kForceOption = { "--force", "", "allow OUT to be the same file as IN" };

const OptionTable kApplyOwn = {
    { "-o", "OUT", "output image (PNG, TIFF, EXR, ...)" },
    { "--operator", "NAME|auto", "an operator below [the default operator]; auto: what 'analyze' recommends" },
    { "--report", "FILE", "with --operator auto: write the decisions and statistics as JSON" },
    { "--display", "srgb|gamma|linear", "output encoding [srgb; gamma for a display-encoding operator]" },
    { "--engine", "exact|ocio", "exact: the engine (double reference, float fast path); ocio: the config's look [exact]" },
    { "--config", "PATH", "OCIO config for --engine ocio [$OCIO, else the bundled ocio/config.ocio]" },
    { "--look", "NAME", "look for --engine ocio (see 'list')" },
    kWorkingSpaceOption,
    { "--gamut", "clip|scale|desaturate|none", "channels above 1 after the colour step [clip]; --engine ocio: clip, none" },
    { "--depth", "8|16|half|float", "output sample type [8 for PNG/JPEG, 16 for TIFF, float otherwise]" },
    kForceOption,
    { "--bloom-radius", "R", "bloom before tone mapping, radius in px [off]" },
    { "--bloom-method", "direct|fft|fast", "[fft]" },
    { "--bloom-mix", "A", "[1]" },
    { "--bloom-threshold", "T", "[none]" },
};
const OptionTable kBloomOwn = {
    { "-o", "OUT", "output image (EXR or HDR: scene-linear)" },
    { "--radius", "R", "kernel radius in px, [0, 4096] (lecture: 8, 32) [8]" },
    { "--method", "direct|fft|fast", "direct O(N r^2) reference, fft exact (double), fast (float) [fft]" },
    { "--mix", "A", "out = (1-A) I + A bloom(I), [0, 1] [1]" },
    { "--threshold", "T", "bloom only energy above T x display white of --operator [none]" },
    { "--operator", "NAME", "the operator whose display white --threshold uses [the default operator]" },
    kWorkingSpaceOption,
    { "--depth", "half|float", "output sample type [float]" },
    kForceOption,
};
const OptionTable kAnalyzeOwn = {
    { "--json", "", "statistics and the recommendation as JSON" },
    kWorkingSpaceOption,
};

OptionTable with_operator_options(OptionTable t)
{
    for (const OptionSpec& o : operator_options())
        if (std::none_of(t.begin(), t.end(), [&](const OptionSpec& x) { return x.flag == o.flag; }))
            t.push_back(o);
    return t;
}

const OptionTable& apply_table()
{
    static const OptionTable t = with_operator_options(kApplyOwn);
    return t;
}

const OptionTable& bloom_table()
{
    static const OptionTable t = with_operator_options(kBloomOwn);
    return t;
}

const OptionTable& analyze_table()
{
    // Of the operators' options, only those the measurement uses
    static const OptionTable t = [] {
        OptionTable v = kAnalyzeOwn;
        for (const OptionSpec& o : operator_options())
            if (o.flag == "--nits-per-unit" || o.flag == "--delta")
                v.push_back(o);
        return v;
    }();
    return t;
}

// The usage text: the commands, then each table
std::string usage()
{
    std::string u = std::string(kCommands) + "\napply options:\n" + usage_lines(kApplyOwn) + "\nbloom options:\n"
                    + usage_lines(kBloomOwn);
    for (size_t at; (at = u.find("[the default operator]")) != std::string::npos;)
        u.replace(at, 22, "[" + default_operator().name() + "]");
    return u + "\nanalyze options:\n" + usage_lines(analyze_table())
           + "\noperator options (apply; bloom, for --threshold):\n" + usage_lines(operator_options())
           + "\nenvironment:\n  OCIO                               the config for --engine ocio when --config is not given\n";
}

struct Options {
    bool auto_operator = false;
    Params params;
    Display display = Display::SRGB;
    bool display_given = false;
    WorkingSpace ws = WorkingSpace::Rec709;
    PixelDepth depth = PixelDepth::Auto;
};

Options parse_options(const Args& a)
{
    Options o;
    Params& p = o.params;
    if (auto op = a.str("--operator")) {
        const Operator* info = find_operator(*op);
        if (*op == "auto")
            o.auto_operator = true;
        else if (!info)
            throw Error("--operator: unknown operator '" + *op + "'; expected " + operator_names(", ") + " or auto");
        else
            p = info->defaults();
    }
    if (auto d = a.str("--display")) {
        o.display_given = true;
        if (*d == "srgb")
            o.display = Display::SRGB;
        else if (*d == "gamma")
            o.display = Display::Gamma;
        else if (*d == "linear")
            o.display = Display::Linear;
        else
            throw Error("--display: unknown display '" + *d + "'; expected srgb, gamma or linear");
    }
    if (!o.display_given && operator_info(p.op).is_display_encoding())
        o.display = Display::Gamma;
    if (auto e = a.str("--engine"); e && *e != "exact" && *e != "ocio")
        throw Error("--engine: unknown engine '" + *e + "'; expected exact or ocio");
    if (auto ws = a.str("--working-space")) {
        auto w = parse_working_space(*ws);
        if (!w)
            throw Error("--working-space: unknown space '" + *ws + "'; expected rec709 or acescg");
        o.ws = *w;
    }
    if (auto g = a.str("--gamut")) {
        if (*g == "clip")
            p.gamut = GamutPolicy::Clip;
        else if (*g == "scale")
            p.gamut = GamutPolicy::Scale;
        else if (*g == "desaturate")
            p.gamut = GamutPolicy::Desaturate;
        else if (*g == "none")
            p.gamut = GamutPolicy::None;
        else
            throw Error("--gamut: unknown policy '" + *g + "'; expected clip, scale, desaturate or none");
    }
    if (auto d = a.str("--depth")) {
        if (*d == "8")
            o.depth = PixelDepth::UInt8;
        else if (*d == "16")
            o.depth = PixelDepth::UInt16;
        else if (*d == "half")
            o.depth = PixelDepth::Half;
        else if (*d == "float")
            o.depth = PixelDepth::Float;
        else
            throw Error("--depth: unknown depth '" + *d + "'; expected 8, 16, half or float");
    }
    if (auto v = a.num("--gamma"))
        p.gamma = *v;
    if (auto v = a.num("--max-percentile"))
        p.max_percentile = *v;
    if (auto v = a.num("--ld-max"))
        p.ld_max = *v;
    if (auto v = a.num("--nits-per-unit"))
        p.nits_per_unit = *v;
    if (auto k = a.str("--key")) {
        p.key_auto = *k == "auto";
        if (!p.key_auto)
            p.key = *a.num("--key");
    }
    if (auto v = a.num("--delta"))
        p.delta = *v;
    if (auto w = a.str("--white")) {
        if (*w == "none")
            p.white_mode = WhiteMode::None;
        else if (*w == "max")
            p.white_mode = WhiteMode::Max;
        else if (*w == "auto")
            p.white_mode = WhiteMode::Auto;
        else {
            p.white_mode = WhiteMode::Value;
            p.white = *a.num("--white");
        }
    }
    p.per_channel = a.flag("--per-channel");
    if (auto v = a.num("--saturation"))
        p.saturation = *v;
    if (auto v = a.num("--night-weight"))
        p.night_weight = *v;
    if (auto v = a.num("--night-noise"))
        p.night_noise = *v;
    if (auto v = a.integer("--seed"))
        p.night_seed = unsigned(*v);
    if (auto v = a.num("--fov"))
        p.fov_degrees = *v;
    p.night_acuity = !a.flag("--no-acuity");
    p.local = a.flag("--local");
    if (auto v = a.integer("--scales"))
        p.local_scales = *v;
    if (auto v = a.num("--phi"))
        p.local_phi = *v;
    if (auto v = a.num("--epsilon"))
        p.local_epsilon = *v;
    if (auto r = a.str("--adapt-radius"))
        parse_adapt_radius(*r, p);
    validate(p);
    validate_local(p);
    return o;
}

// Reports bloom progress on stderr every 10 %, once a run has taken more than a second
std::function<void(double)> bloom_progress()
{
    const auto start = std::chrono::steady_clock::now();
    return [start, last = -1](double f) mutable {
        const int tenth = int(f * 10);
        if (tenth > last && seconds_since(start) > 1.0) {
            last = tenth;
            std::fprintf(stderr, "bloom: %d%%\n", tenth * 10);
        }
    };
}

BloomOptions parse_bloom(const Args& a, const std::string& prefix)
{
    BloomOptions b;
    if (auto r = a.num(prefix + "radius"))
        b.radius = *r;
    if (auto m = a.str(prefix + "method")) {
        auto pm = parse_bloom_method(*m);
        if (!pm)
            throw Error(prefix + "method: unknown method '" + *m + "'; expected direct, fft or fast");
        b.method = *pm;
    }
    if (auto m = a.num(prefix + "mix"))
        b.mix = *m;
    if (auto t = a.num(prefix + "threshold"))
        b.threshold = *t;
    b.progress = bloom_progress();
    validate(b);
    return b;
}

// The file's primaries win; otherwise the declared working space.
Image load(const std::string& path, WorkingSpace ws)
{
    Image img = read_image(path);
    if (!img.chromaticities_from_file)
        img.chromaticities = chromaticities_of(ws);
    return img;
}

nlohmann::ordered_json jnum(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }

nlohmann::ordered_json stats_json(const ImageStats& s, const std::vector<Figure>& figures)
{
    nlohmann::ordered_json j;
    j["width"] = s.width;
    j["height"] = s.height;
    j["pixel_count"] = s.pixel_count;
    j["log_average"] = jnum(s.log_average);
    j["delta"] = jnum(s.delta);
    j["min"] = jnum(s.min);
    j["max"] = jnum(s.max);
    j["mean"] = jnum(s.mean);
    j["p1"] = jnum(s.p1);
    j["p50"] = jnum(s.p50);
    j["p99"] = jnum(s.p99);
    j["p99_9"] = jnum(s.p999);
    j["dynamic_range_stops"] = jnum(s.dynamic_range_stops());
    j["dynamic_range_orders"] = jnum(s.dynamic_range_orders());
    j["robust_range_stops"] = jnum(s.robust_range_stops());
    j["nan_count"] = s.nan_count;
    j["inf_count"] = s.inf_count;
    j["nonpositive_count"] = s.nonpositive_count;
    j["negative_channel_count"] = s.negative_channel_count;
    for (const Figure& f : figures)
        j[f.key] = jnum(f.value);
    return j;
}

int cmd_analyze(int argc, char** argv)
{
    Args a(argc, argv, 2, analyze_table(), "analyze");
    if (a.positional.size() != 1)
        throw Error("analyze: expected one input file, got " + std::to_string(a.positional.size()));
    Options o = parse_options(a);
    const Image img = load(a.positional[0], o.ws);
    const Recommendation rec = recommend(img, o.params.nits_per_unit, o.params.delta);
    const ImageStats& s = rec.stats;
    if (a.flag("--json")) {
        nlohmann::ordered_json j = stats_json(s, rec.figures);
        j["recommendation"] = rec.to_json();
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    const Calibration& cal = rec.calibration;
    std::printf("%s: %d x %d, %s\n", a.positional[0].c_str(), s.width, s.height, img.source_format.c_str());
    std::printf("  log-average   %g (delta %g), %g cd/m^2 (%s)\n", s.log_average, s.delta,
                s.log_average * cal.nits_per_unit, cal.source.c_str());
    std::printf("  min / max     %g / %g (positive finite luminance)\n", s.min, s.max);
    std::printf("  p1 p50 p99    %g %g %g; p99.9 %g\n", s.p1, s.p50, s.p99, s.p999);
    std::printf("  range         %.2f stops, %.2f orders (robust p1..p99: %.2f stops)\n", s.dynamic_range_stops(),
                s.dynamic_range_orders(), s.robust_range_stops());
    std::printf("  NaN %llu, Inf %llu, Y<=0 %llu, negative channel %llu (of %llu pixels)\n",
                (unsigned long long)s.nan_count, (unsigned long long)s.inf_count,
                (unsigned long long)s.nonpositive_count, (unsigned long long)s.negative_channel_count,
                (unsigned long long)s.pixel_count);
    for (const Figure& f : rec.figures)
        std::printf("  %-13s %g (%s)\n", f.key.c_str(), f.value, f.label.c_str());
    std::printf("recommendation (apply --operator auto):\n");
    for (const Decision& d : rec.decisions)
        std::printf("  %-10s %-12s %s\n", d.name.c_str(), d.value.c_str(), d.reason.c_str());
    return 0;
}

std::string default_config()
{
    if (const char* env = std::getenv("OCIO"); env && *env)
        return env;
    return std::string(OTM_SOURCE_DIR) + "/ocio/config.ocio";
}

// The one input file and -o OUT of apply and bloom
std::pair<std::string, std::string> input_and_output(const Args& a, const std::string& cmd)
{
    if (a.positional.size() != 1)
        throw Error(cmd + ": expected one input file, got " + std::to_string(a.positional.size()));
    auto out = a.str("-o");
    if (!out)
        throw Error(cmd + ": -o OUT is required");
    return { a.positional[0], *out };
}

// --engine ocio: the config's look with the plugin's adaptive value
int apply_ocio(const Args& a, const Options& o, const std::string& in, const std::string& out)
{
    const auto look_name = a.str("--look");
    if (!look_name)
        throw Error("--look: required with --engine ocio; see 'ocio-tonemap list' for the looks");
    if (o.params.gamut == GamutPolicy::Scale || o.params.gamut == GamutPolicy::Desaturate)
        throw Error(std::string("--gamut: ") + (o.params.gamut == GamutPolicy::Scale ? "scale" : "desaturate")
                    + " is not available with --engine ocio (an OCIO display clips each channel); expected clip "
                      "or none, or --engine exact");
    if (o.auto_operator)
        throw Error("--operator: auto is not available with --engine ocio; expected --look NAME");
    const std::string config_path = a.str("--config").value_or(default_config());
    std::error_code ec;
    if (!fs::is_regular_file(config_path, ec))
        throw Error("--config: " + config_path + ": no such config file");
    OCIO::ConstConfigRcPtr config;
    try {
        config = OCIO::Config::CreateFromFile(config_path.c_str());
    } catch (const OCIO::Exception& e) {
        std::string m = e.what();
        std::replace(m.begin(), m.end(), '\n', ' ');
        throw Error("--config: " + config_path + ": cannot load (" + m + ")");
    }
    const LookDef look = recognise_look(config, *look_name);
    std::string dst = names::kDisplayLinear;
    if (!look.display_encoded) {
        if (o.display == Display::SRGB)
            dst = names::kSRGBDisplay;
        else if (o.display == Display::Gamma) {
            if (std::fabs(o.params.gamma - 2.2) < 1e-9)
                dst = names::kGamma22Display;
            else if (std::fabs(o.params.gamma - 1.8) < 1e-9)
                dst = names::kGamma18Display;
            else
                throw Error("--gamma: " + fmt_num(o.params.gamma)
                            + " has no display colour space in the config; expected 2.2 or 1.8 with --engine ocio");
        }
    }
    Image img = load(in, o.ws);
    // The config's looks work in Linear Rec.709
    if (!img.chromaticities.approx_equal(rec709_chromaticities(), 1e-5)) {
        const Mat3 m = rgb_to_rgb(img.chromaticities, rec709_chromaticities());
        for (size_t i = 0; i < img.pixel_count(); ++i) {
            float* p = img.pixel(i);
            const Vec3 v = apply(m, { p[0], p[1], p[2] });
            p[0] = float(v[0]), p[1] = float(v[1]), p[2] = float(v[2]);
        }
        img.chromaticities = rec709_chromaticities();
    }
    plugin::LookProcessor lp(config, look.name, names::kSceneLinear, dst);
    const plugin::Adaptation ad = lp.adapt(img, o.params.nits_per_unit);
    lp.apply(img);
    if (o.params.gamut != GamutPolicy::None)
        for (size_t i = 0; i < img.pixel_count(); ++i)
            for (int c = 0; c < 3; ++c) {
                float& v = img.pixel(i)[c];
                v = std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f);
            }
    WriteOptions w;
    w.depth = o.depth;
    w.force = a.flag("--force");
    w.chromaticities = rec709_chromaticities();
    write_image(out, img, w, in);
    std::fprintf(stderr, "ocio look '%s' (%s -> %s): %s -> %s\n", look.name.c_str(), names::kSceneLinear, dst.c_str(),
                 in.c_str(), out.c_str());
    std::fprintf(stderr, "  dynamic exposure %g stops; %s\n", lp.exposure(), ad.setup.explain.c_str());
    return 0;
}

// The --report FILE of apply --operator auto: its folder must exist before any work
void check_report_dir(const std::string& report)
{
    std::error_code ec;
    const fs::path p(report);
    if (!fs::is_directory(p.has_parent_path() ? p.parent_path() : fs::path("."), ec))
        throw Error("--report: " + report + ": directory does not exist");
}

int cmd_apply(int argc, char** argv)
{
    Args a(argc, argv, 2, apply_table());
    const auto [in, out] = input_and_output(a, "apply");
    Options o = parse_options(a);
    if (a.str("--engine").value_or("exact") == "ocio")
        return apply_ocio(a, o, in, out);
    if (a.has("--look") || a.has("--config"))
        throw Error("--look/--config: only with --engine ocio");
    if (a.has("--report") && !o.auto_operator)
        throw Error("--report: only with --operator auto");
    if (auto r = a.str("--report"))
        check_report_dir(*r);
    Image img = load(in, o.ws);
    // Choose the pipeline: the options given, or what the scene's statistics call for
    Pipeline pl;
    pl.tone = o.params;
    pl.display = o.display;
    if (a.has("--bloom-radius"))
        pl.bloom = parse_bloom(a, "--bloom-");
    std::optional<Recommendation> rec;
    std::optional<ToneResult> measured;  // auto has measured the scene already
    const char* prefix = "";
    if (o.auto_operator) {
        rec = recommend(img, o.params.nits_per_unit, o.params.delta);
        for (const Decision& d : rec->decisions)
            std::fprintf(stderr, "auto: %-10s %-12s %s\n", d.name.c_str(), d.value.c_str(), d.reason.c_str());
        // The policy picks the operator and its parameters; the user's other options stay
        Params t = rec->params;
        t.gamma = o.params.gamma;
        t.gamut = o.params.gamut;
        t.nits_per_unit = o.params.nits_per_unit;
        t.night_acuity = o.params.night_acuity;
        t.night_noise = o.params.night_noise;
        t.night_seed = o.params.night_seed;
        t.fov_degrees = o.params.fov_degrees;
        pl.tone = t;
        if (rec->bloom && !pl.bloom) {
            BloomOptions bo = rec->bloom_options;
            bo.progress = bloom_progress();
            pl.bloom = bo;
        }
        // Its statistics and setup serve the pipeline (the user's options above change neither,
        // but for the gamut policy the setup carries)
        measured = ToneResult{ {}, rec->stats, rec->setup, rec->calibration, luminance_weights(img.chromaticities) };
        measured->setup.gamut = t.gamut;
        prefix = "auto: ";
    }
    const PipelineResult r = run_pipeline(pl, std::move(img), measured ? &*measured : nullptr);
    for (const std::string& line : r.log)
        std::fprintf(stderr, "%s%s\n", prefix, line.c_str());
    WriteOptions w;
    w.depth = o.depth;
    w.force = a.flag("--force");
    w.chromaticities = rec709_chromaticities();
    write_image(out, r.tone.image, w, in);
    if (auto report = a.str("--report")) {
        std::ofstream f(*report);
        f << rec->json();
        if (!f)
            throw Error("--report: " + *report + ": cannot write");
    }
    if (o.auto_operator) {
        std::fprintf(stderr, "auto (%s): %s -> %s\n", operator_info(pl.tone.op).name().c_str(), in.c_str(), out.c_str());
        return 0;
    }
    std::fprintf(stderr, "%s: %s -> %s\n", operator_info(pl.tone.op).name().c_str(), in.c_str(), out.c_str());
    std::fprintf(stderr, "  %s\n", r.tone.setup.explain.c_str());
    return 0;
}

int cmd_bloom(int argc, char** argv)
{
    Args a(argc, argv, 2, bloom_table(), "bloom");
    const auto [in, out] = input_and_output(a, "bloom");
    if (!a.has("--radius"))
        throw Error("--radius: required; expected 0 <= radius <= 4096 pixels (the lecture uses 8 and 32)");
    const BloomOptions bo = parse_bloom(a, "--");
    Options o = parse_options(a);
    if (is_integer_format(out))
        throw Error(out + ": bloom writes scene-linear HDR; use .exr or .hdr");
    const Image img = load(in, o.ws);
    ToneSetup setup;
    if (bo.threshold)
        setup = measure(img, o.params).setup;
    Image result;
    BloomReport rep;
    bloom(result, img, bo, &setup, &rep);
    WriteOptions w;
    w.depth = o.depth == PixelDepth::Auto ? PixelDepth::Float : o.depth;
    w.force = a.flag("--force");
    w.chromaticities = img.chromaticities;
    w.white_luminance = img.white_luminance;
    write_image(out, result, w, in);
    std::fprintf(stderr, "%s: %s -> %s\n", rep.reason.c_str(), in.c_str(), out.c_str());
    return 0;
}

int cmd_list(int, char**)
{
    for (const Operator* op : operators()) {
        std::printf("%-10s %s\n", op->name().c_str(), op->summary().c_str());
        for (const auto& o : op->options())
            std::printf("    %-26s default %-10s range %-20s %s\n", o.flag.c_str(), o.default_value.c_str(),
                        o.range.c_str(), o.help.c_str());
    }
    std::printf("\nlooks in the OCIO config (%s):\n", config_name().c_str());
    for (const auto& l : all_looks())
        std::printf("    %s\n", l.name.c_str());
    return 0;
}

std::pair<int, int> parse_size(const Args& a, int w, int h)
{
    if (auto s = a.str("--size")) {
        int W = 0, H = 0;
        char x = 0, extra = 0;
        if (std::sscanf(s->c_str(), "%d%c%d%c", &W, &x, &H, &extra) != 3 || x != 'x' || W < 1 || H < 1
            || W > 16384 || H > 16384)
            throw Error("--size: '" + *s + "' is out of range; expected WxH with 1 <= W, H <= 16384");
        return { W, H };
    }
    return { w, h };
}

int cmd_scenes(int argc, char** argv)
{
    Args a(argc, argv, 2, { { "-o", "DIR", "output folder" }, { "--size", "WxH", "[640x480]" } }, "scenes");
    auto dir = a.str("-o");
    if (!dir)
        throw Error("scenes: -o DIR is required");
    auto [w, h] = parse_size(a, 640, 480);
    fs::create_directories(*dir);
    for (const auto& s : scene_list()) {
        const Image img = make_scene(s.name, w, h);
        WriteOptions wo;
        wo.depth = PixelDepth::Float;
        wo.white_luminance = img.white_luminance;
        wo.chromaticities = rec709_chromaticities();
        const std::string path = (fs::path(*dir) / (s.name + ".exr")).string();
        write_image(path, img, wo);
        std::printf("%s  (%s)\n", path.c_str(), s.description.c_str());
    }
    return 0;
}

// Label a tile; returns false where no font is installed
bool label(OIIO::ImageBuf& buf, int x, int y, const std::string& text)
{
    const float white[3] = { 1, 1, 1 };
    return OIIO::ImageBufAlgo::render_text(buf, x, y, text, 14, "DejaVuSans", white,
                                           OIIO::ImageBufAlgo::TextAlignX::Left,
                                           OIIO::ImageBufAlgo::TextAlignY::Top, 1);
}

// Pastes the RGB of `tile` into `sheet` with its top-left corner at (x, y)
void paste_tile(OIIO::ImageBuf& sheet, const Image& tile, int x, int y)
{
    const OIIO::ImageBuf src(OIIO::ImageSpec(tile.width, tile.height, 4, OIIO::TypeDesc::FLOAT),
                             const_cast<float*>(tile.rgba.data()));
    if (!OIIO::ImageBufAlgo::paste(sheet, x, y, 0, 0, src, OIIO::ROI(0, tile.width, 0, tile.height, 0, 1, 0, 3)))
        throw Error("contact sheet: cannot paste a tile (" + sheet.geterror() + ")");
}

int cmd_demo(int argc, char** argv)
{
    Args a(argc, argv, 2, { { "--out", "DIR", "[out]" }, { "--size", "WxH", "[320x240]" } }, "demo");
    const std::string dir = a.str("--out").value_or("out");
    auto [w, h] = parse_size(a, 320, 240);
    fs::create_directories(dir);
    const std::vector<LookDef> looks = all_looks();
    const int pad = 22;
    // One row per scene and look, a row with the lecture's bloom on the lights scene, and a row
    // of global against local adaptation on the sunlit interior
    OIIO::ImageBuf sheet(OIIO::ImageSpec(int(looks.size()) * w, int(scene_list().size() + 2) * (h + pad), 3,
                                         OIIO::TypeDesc::FLOAT));
    OIIO::ImageBufAlgo::zero(sheet);
    bool labelled = true;
    int row = 0;
    for (const auto& scene : scene_list()) {
        const Image img = make_scene(scene.name, w, h);
        const Calibration cal = resolve_calibration(img, std::nullopt);
        int col = 0;
        for (const LookDef& look : looks) {
            const Display d = look.display_encoded ? Display::Gamma : Display::SRGB;
            ToneResult r = tonemap_image(img, look.params, d, cal);
            const std::string path = (fs::path(dir) / (scene.name + "_" + look.id + ".png")).string();
            WriteOptions wo;
            wo.write_alpha = false;
            write_image(path, r.image, wo);
            paste_tile(sheet, r.image, col * w, row * (h + pad) + pad);
            labelled = label(sheet, col * w + 4, row * (h + pad) + 3, scene.name + " / " + look.name) && labelled;
            ++col;
        }
        ++row;
    }
    {
        const Image img = make_scene("lights", w, h);
        const LookDef& look = find_look("Photographic key 0.18");
        const Vec3 wts = luminance_weights(img.chromaticities);
        const ToneSetup setup = measure(img, look.params).setup;
        int col = 0;
        for (double r : { 0.0, 8.0, 32.0 }) {
            Image bloomed = img, out;
            if (r > 0) {
                BloomOptions bo;
                bo.radius = r;
                bo.mix = 0.3;  // the practical form: 30 % bloom over the image
                bloom(bloomed, img, bo, &setup);
            }
            apply_setup(out, bloomed, setup, wts, Display::SRGB, look.params.gamma);
            const std::string name = r > 0 ? "bloom_r" + fmt_num(r) : "bloom_none";
            WriteOptions wo;
            wo.write_alpha = false;
            write_image((fs::path(dir) / ("lights_" + name + ".png")).string(), out, wo);
            paste_tile(sheet, out, col * w, row * (h + pad) + pad);
            labelled = label(sheet, col * w + 4, row * (h + pad) + 3,
                             "lights / " + (r > 0 ? "bloom r = " + fmt_num(r) + " px, mix 0.3" : std::string("no bloom")))
                       && labelled;
            ++col;
        }
    }
    ++row;
    {
        const Image img = make_scene("sunlit_interior", w, h);
        int col = 0;
        for (const char* op : { "reinhard", "ward94" })
            for (bool local : { false, true }) {
                Pipeline pl;
                pl.tone = find_operator(op)->defaults();
                pl.tone.local = local;
                const PipelineResult r = run_pipeline(pl, Image(img));
                const std::string name = std::string(op) + (local ? "_local" : "_global");
                WriteOptions wo;
                wo.write_alpha = false;
                write_image((fs::path(dir) / ("sunlit_interior_" + name + ".png")).string(), r.tone.image, wo);
                paste_tile(sheet, r.tone.image, col * w, row * (h + pad) + pad);
                labelled = label(sheet, col * w + 4, row * (h + pad) + 3,
                                 "sunlit_interior / " + std::string(op) + (local ? " --local" : " global"))
                           && labelled;
                ++col;
            }
    }
    const std::string sheet_path = (fs::path(dir) / "contact_sheet.png").string();
    Image sheet_img = Image::make(sheet.spec().width, sheet.spec().height);
    if (!sheet.get_pixels(OIIO::ROI(0, sheet.spec().width, 0, sheet.spec().height, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT,
                          sheet_img.rgba.data(), 4 * sizeof(float)))
        throw Error(sheet_path + ": cannot assemble the contact sheet (" + sheet.geterror() + ")");
    WriteOptions wo;
    wo.write_alpha = false;
    write_image(sheet_path, sheet_img, wo);
    std::printf("wrote %zu tone-mapped PNGs (%zu scenes x %zu looks, 3 bloom radii, global and local adaptation) and the "
                "contact sheet:\n  %s\n",
                scene_list().size() * looks.size() + 7, scene_list().size(), looks.size(),
                fs::absolute(sheet_path).string().c_str());
    if (!labelled)
        std::printf("  (no labels: install fonts-dejavu-core for them)\n");
    return 0;
}

int cmd_make_config(int argc, char** argv)
{
    Args a(argc, argv, 2, {}, "make-config");
    if (a.positional.size() != 1)
        throw Error("make-config: expected one output folder");
    write_config(a.positional[0]);
    std::printf("%s: wrote %s/config.ocio\n", config_name().c_str(), a.positional[0].c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    if (argc < 2) {
        std::fputs(usage().c_str(), stderr);
        return 2;
    }
    const std::string cmd = argv[1];
    try {
        if (cmd == "analyze")
            return cmd_analyze(argc, argv);
        if (cmd == "apply")
            return cmd_apply(argc, argv);
        if (cmd == "bloom")
            return cmd_bloom(argc, argv);
        if (cmd == "list")
            return cmd_list(argc, argv);
        if (cmd == "scenes")
            return cmd_scenes(argc, argv);
        if (cmd == "demo")
            return cmd_demo(argc, argv);
        if (cmd == "make-config")
            return cmd_make_config(argc, argv);
        if (cmd == "help" || cmd == "--help" || cmd == "-h") {
            std::fputs(usage().c_str(), stdout);
            return 0;
        }
        std::fprintf(stderr, "ocio-tonemap: unknown command '%s'; see 'ocio-tonemap help'\n", cmd.c_str());
        return 2;
    } catch (const Error& e) {
        std::fprintf(stderr, "ocio-tonemap: %s\n", e.what());
        return 1;
    } catch (const OCIO_NAMESPACE::Exception& e) {
        std::fprintf(stderr, "ocio-tonemap: OpenColorIO: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ocio-tonemap: %s\n", e.what());
        return 1;
    }
}
