// ocio-tonemap: one function per command (after pbrt-v4's cmd/ tools).
#include "io/image_io.h"
#include "options/args.h"
#include "cli/progress.h"
#include "config_builder.h"
#include "grades.h"
#include "naming.h"
#include "engine/auto.h"
#include "filters/bloom.h"
#include "operators/night/acuity.h"
#include "engine/local.h"
#include "plugin.h"
#include "core/image.h"
#include "core/stats.h"
#include "engine/stats_json.h"
#include "engine/calibration.h"
#include "engine/tonemap.h"
#include "operators/registry.h"
#include "engine/pipeline.h"
#include "core/encoding.h"
#include "merge.h"
#include "io/bands.h"
#include "fs/output_file.h"
#include "io/banded.h"
#include "io/preflight.h"
#include "io/sequence.h"
#include "engine/temporal.h"
#include "io/write_to.h"
#include "scenes/scenes.h"
#include "util/clock.h"
#include "util/format.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/strutil.h>
#include <OpenEXR/OpenEXRConfig.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iostream>
#include <sstream>
#include <unistd.h>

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

const char* kCommands = R"(usage: ocio-tonemap [-v|-q] [--progress] COMMAND [options]
       ocio-tonemap COMMAND --help        one command's options
       ocio-tonemap --version

commands:
  analyze IN [--json] [--look NAME]   image statistics, the operator they call for, a look's exposure
  apply IN -o OUT [options]           tone-map one image, or a sequence (shot.%04d.exr --frames 1001-1100)
  plan DIR -o PLAN [options]          a shot's temporal adaptation from 'analyze SEQ --stats-dir DIR'
  list                                operators, their options and defaults
  bloom IN -o OUT --radius R [options] the lecture's bloom on scene-linear HDR (writes EXR)
  scenes -o DIR [--size WxH]          write the built-in HDR scenes as EXR
  demo [--out DIR] [--size WxH]       every operator on every built-in scene, PNGs + contact sheet
  make-config DIR                     generate the OCIO config (config.ocio, luts/, grades/) into DIR
  make-config DIR --base CONFIG       CONFIG (a studio's config) plus our looks and views, into DIR
  help [COMMAND]                      this text, or one command's

global options (before or after the command):
  -v, --verbose                       more output: the file's layout, each step
  -q, --quiet                         only warnings and errors
  --progress                          progress on stderr even when it is not a terminal

exit status: 0 done, 1 runtime error (a file, the data), 2 usage error (a command or option)
)";

// Global output level and progress (-v, -q, --progress)
int g_verbosity = 1;  // 0 quiet, 1 normal, 2 verbose
bool g_progress_forced = false;

// Informational lines on stderr (not with -q)
void info(const std::string& line)
{
    if (g_verbosity >= 1)
        std::fprintf(stderr, "%s\n", line.c_str());
}
// Warnings: always
void warn(const std::string& line) { std::fprintf(stderr, "ocio-tonemap: warning: %s\n", line.c_str()); }

bool progress_enabled() { return g_verbosity >= 1 && (g_progress_forced || isatty(2)); }

// Each command's own options; apply and bloom add every operator's (operator_options()). The
// parser, the usage text and the errors all come from these tables.
// Rows more than one command has
const OptionSpec kWorkingSpaceOption = { "--working-space", "rec709|acescg",
                                         "primaries of files without a chromaticities attribute [rec709]" };
const OptionSpec kForceOption = { "--force", "", "allow OUT to be the same file as IN" };
// Which pixels of a multi-part, multi-view or layered file to process
const OptionSpec kPartOption = { "--part", "NAME|INDEX", "the part of a multi-part EXR to process; the others pass through" };
const OptionSpec kViewOption = { "--view", "NAME", "the view of a multi-view (stereo) EXR; the others pass through" };
const OptionSpec kLayerOption = { "--layer", "NAME", "colour channels NAME.R, NAME.G, NAME.B[, NAME.A] [R, G, B, A]" };
const OptionSpec kCompressionOption = { "--compression", "NAME[:LEVEL]",
                                        "EXR compression: none, rle, zips, zip, piz, pxr24, b44, b44a, dwaa, dwab "
                                        "[the EXR input's, else zip]" };
const OptionSpec kMaxMemoryOption = { "--max-memory", "SIZE",
                                      "refuse inputs whose working memory exceeds SIZE (e.g. 16G) [this machine's memory]" };

const OptionTable kMakeConfigOwn = {
    { "--base", "CONFIG", "a studio's config (a file; ocio:// names need OCIO 2.2+) to add our looks and views to" },
    { "--rename", "", "with --base: add ours as 'NAME 2' where the base has a name of ours [a clash is an error]" },
};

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
    { "--depth", "8|16|half|float", "output sample type [8 for PNG/JPEG, 16 for TIFF; EXR: the EXR input's, else float]" },
    kCompressionOption,
    kForceOption,
    kPartOption,
    kViewOption,
    kLayerOption,
    kMaxMemoryOption,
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
    { "--depth", "half|float", "output sample type [EXR: the EXR input's, else float]" },
    kCompressionOption,
    kForceOption,
    kPartOption,
    kViewOption,
    kLayerOption,
    kMaxMemoryOption,
};
const OptionTable kAnalyzeOwn = {
    { "--json", "", "statistics, the recommendation and each adaptive look's scale and viewer exposure as JSON" },
    { "--write-grades", "DIR", "write each adaptive look's grade for this image into DIR (OTM_GRADES=DIR)" },
    { "--look", "NAME", "also measure for this look of --config: its statistics and exposure_stops" },
    { "--config", "PATH", "the config whose looks are measured [$OCIO, else the bundled ocio/config.ocio]" },
    kWorkingSpaceOption,
    kPartOption,
    kViewOption,
    kLayerOption,
    kMaxMemoryOption,
};
// Frame sequences (apply, analyze): IN is a pattern, shot.%04d.exr or shot.####.exr
const OptionTable kShotOptions = {
    { "--frames", "LIST", "frames of a pattern IN (shot.%04d.exr, shot.####.exr): 1001-1100, 1001-1100x2, 1001,1005,1010-1020 [the files present]" },
    { "--skip-missing", "", "skip missing frames of --frames, with a warning [a missing frame is an error]" },
    { "--fps", "FPS", "frames per second, (0, 1000] [the first frame's framesPerSecond, else 24]" },
};
// The temporal model (apply SEQ, plan)
const OptionTable kTemporalOptions = {
    { "--temporal", "none|causal|centered", "adaptation over time: per frame, causal (previews), centered (zero-phase, final renders) [centered]" },
    { "--adapt-up", "S", "time constant, seconds, when the exposure rises (the scene got darker), [0, 3600] [1, Unity HDRP]" },
    { "--adapt-down", "S", "time constant, seconds, when the exposure falls (the scene got brighter), [0, 3600] [0.333, Unity HDRP]" },
    { "--cut-threshold", "STOPS", "a jump of a frame's exposure target above STOPS is a cut: adaptation restarts, > 0 or inf [1.5]" },
    { "--cuts", "FILE", "frame numbers that start a new shot (cuts), separated by spaces, commas or lines" },
};
const OptionTable kPlanOwn = [] {
    OptionTable t = { { "-o", "PLAN", "the plan: per-frame exposures (JSON) for 'apply SEQ --plan PLAN'" } };
    t.insert(t.end(), kTemporalOptions.begin(), kTemporalOptions.end());
    t.push_back({ "--fps", "FPS", "frames per second, (0, 1000] [the frames' framesPerSecond, else 24]" });
    t.push_back({ "--write-grades", "DIR", "one grade folder per frame, DIR/FRAME (OTM_GRADES=DIR/FRAME in stock OCIO hosts)" });
    t.push_back({ "--config", "PATH", "the config whose looks --write-grades names [$OCIO, else the bundled ocio/config.ocio]" });
    return t;
}();
OptionTable concat(OptionTable a, const OptionTable& b)
{
    a.insert(a.end(), b.begin(), b.end());
    return a;
}
// apply's own options, sequences included
const OptionTable& apply_own()
{
    static const OptionTable t = concat(concat(concat(kApplyOwn, kShotOptions), kTemporalOptions),
                                        { { "--plan", "PLAN", "a sequence's exposures from 'plan': render any --frames of the shot alone" } });
    return t;
}
const OptionTable kScenesOwn = { { "-o", "DIR", "output folder" }, { "--size", "WxH", "[640x480]" }, kMaxMemoryOption };
const OptionTable kDemoOwn = { { "--out", "DIR", "[out]" }, { "--size", "WxH", "[320x240]" }, kMaxMemoryOption };

OptionTable with_operator_options(OptionTable t)
{
    for (const OptionSpec& o : operator_options())
        if (std::none_of(t.begin(), t.end(), [&](const OptionSpec& x) { return x.flag == o.flag; }))
            t.push_back(o);
    return t;
}

const OptionTable& apply_table()
{
    static const OptionTable t = with_operator_options(apply_own());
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
        // A sequence's --stats-dir records the targets of the operator 'apply' will use
        v = concat(v, kShotOptions);
        v.push_back({ "--stats-dir", "DIR", "with a frame pattern IN: one statistics file per frame into DIR, for 'plan'" });
        v.push_back({ "--operator", "NAME", "with --stats-dir: the operator (and its options below) apply will use [the default operator]" });
        return with_operator_options(v);
    }();
    return t;
}

// The usage text: the commands, then each table
std::string with_default_operator(std::string u)
{
    for (size_t at; (at = u.find("[the default operator]")) != std::string::npos;)
        u.replace(at, 22, "[" + default_operator().name() + "]");
    return u;
}

const char* kEnvironment = "\nenvironment:\n  OCIO                               the config for --engine ocio when --config is not given\n";

std::string usage()
{
    return with_default_operator(std::string(kCommands) + "\napply options:\n" + usage_lines(apply_own()) + "\nplan options:\n" + usage_lines(kPlanOwn)
                                 + "\nbloom options:\n" + usage_lines(kBloomOwn) + "\nanalyze options:\n"
                                 + usage_lines(analyze_table()) + "\noperator options (apply; bloom, for --threshold):\n"
                                 + usage_lines(operator_options()) + kEnvironment);
}

// One command's usage: what it does and its options only ("" for an unknown command)
std::string command_usage(const std::string& cmd)
{
    struct Doc {
        const char* name;
        const char* synopsis;
        const char* summary;
        const OptionTable* table;
        bool operator_options;
    };
    static const OptionTable none;
    const Doc docs[] = {
        { "analyze", "analyze IN [options]", "image statistics and the operator they call for", &analyze_table(), false },
        { "apply", "apply IN -o OUT [options]", "tone-map one image, or a sequence (IN and OUT frame patterns)", &apply_own(), true },
        { "plan", "plan DIR -o PLAN [options]", "the temporal model over a shot's per-frame statistics (analyze SEQ --stats-dir DIR)", &kPlanOwn, false },
        { "list", "list", "operators, their options and defaults, and the config's looks", &none, false },
        { "bloom", "bloom IN -o OUT --radius R [options]", "the lecture's bloom on scene-linear HDR (EXR or HDR out)",
          &kBloomOwn, true },
        { "scenes", "scenes -o DIR [options]", "write the built-in HDR scenes as EXR", &kScenesOwn, false },
        { "demo", "demo [options]", "every operator on every built-in scene: PNGs and a contact sheet", &kDemoOwn, false },
        { "make-config", "make-config DIR [--base CONFIG [--rename]]",
          "generate the OCIO config (config.ocio + luts/) into DIR; with --base, CONFIG plus our looks and views",
          &kMakeConfigOwn, false },
        { "help", "help [COMMAND]", "the usage of every command, or of one", &none, false },
    };
    for (const Doc& d : docs)
        if (cmd == d.name) {
            std::string u = std::string("usage: ocio-tonemap ") + d.synopsis + "\n  " + d.summary + "\n";
            if (!d.table->empty())
                u += "\noptions:\n" + usage_lines(*d.table);
            if (d.operator_options)
                u += "\noperator options:\n" + usage_lines(operator_options());
            u += "\nglobal options: -v|--verbose, -q|--quiet, --progress, -h|--help\n";
            if (cmd == "apply")
                u += kEnvironment;
            return with_default_operator(u);
        }
    return "";
}

std::string version_text()
{
    return "ocio-tonemap " + project_version() + " (OpenColorIO " + OCIO::GetVersion() + ", OpenImageIO "
           + OIIO_VERSION_STRING + " [runtime " + std::to_string(OIIO::openimageio_version() / 10000) + "."
           + std::to_string(OIIO::openimageio_version() / 100 % 100) + "."
           + std::to_string(OIIO::openimageio_version() % 100) + "], OpenEXR " + OPENEXR_VERSION_STRING + ")\n";
}

// The command line as an option source for the operators (Operator::set_options)
struct ArgValues final : OptionValues {
    explicit ArgValues(const Args& a) : a(a) {}
    std::optional<std::string> text(const std::string& flag) const override { return a.str(flag); }
    bool given(const std::string& flag) const override { return a.flag(flag); }
    const Args& a;
};

struct Options {
    bool auto_operator = false;
    Params params;
    std::vector<Params> auto_given;  // under auto: each operator's defaults with the options given
    Display display = Display::SRGB;
    bool display_given = false;
    WorkingSpace ws = WorkingSpace::Rec709;
    bool ws_given = false;
    PixelDepth depth = PixelDepth::Auto;
};

Options parse_options_unchecked(const Args& a)
{
    Options o;
    Params& p = o.params;
    if (auto op = a.str("--operator")) {
        const Operator* info = find_operator(*op);
        if (*op == "auto")
            o.auto_operator = true;
        else if (!info)
            throw UsageError("--operator: unknown operator '" + *op + "'; expected " + operator_names(", ") + " or auto");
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
            throw UsageError("--display: unknown display '" + *d + "'; expected srgb, gamma or linear");
    }
    if (!o.display_given && operator_info(p.op).is_display_encoding())
        o.display = Display::Gamma;
    if (auto e = a.str("--engine"); e && *e != "exact" && *e != "ocio")
        throw UsageError("--engine: unknown engine '" + *e + "'; expected exact or ocio");
    if (auto ws = a.str("--working-space")) {
        auto w = parse_working_space(*ws);
        if (!w)
            throw UsageError("--working-space: unknown space '" + *ws + "'; expected rec709 or acescg");
        o.ws = *w;
        o.ws_given = true;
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
            throw UsageError("--gamut: unknown policy '" + *g + "'; expected clip, scale, desaturate or none");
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
            throw UsageError("--depth: unknown depth '" + *d + "'; expected 8, 16, half or float");
    }
    // The shared options and the operator's own, each read by the code that uses it; under
    // auto, every operator reads the command line (for its validation and keep_under_auto)
    const ArgValues values(a);
    set_options(values, p);
    validate(p);
    std::vector<std::string> read = values.read();
    if (o.auto_operator)
        for (const Operator* op : operators()) {
            Params q = op->defaults();
            const ArgValues mine(a);
            op->set_options(mine, q);
            op->validate(q);
            read.insert(read.end(), mine.read().begin(), mine.read().end());
            o.auto_given.push_back(std::move(q));
        }
    // An operator option that no one read belongs to another operator
    try {
        refuse_unread_options(values, read, operator_info(p.op).name());
    } catch (const Error& e) {
        throw UsageError(std::string(e.what()) + "; see 'ocio-tonemap help'");
    }
    if (auto m = a.str("--max-memory")) {
        const auto bytes = parse_memory_size(*m);
        if (!bytes)
            throw Error("--max-memory: '" + *m + "' is not a size; expected a positive number of bytes with an optional "
                        "K, M, G or T suffix, e.g. 16G");
        set_max_memory(*bytes);
    }
    return o;
}

Options parse_options(const Args& a)
{
    return as_usage([&] { return parse_options_unchecked(a); });
}

std::unique_ptr<Progress> g_progress;  // set by main
std::string g_command_line;            // for the output's ocio-tonemap:command

// Starts a step of the progress report
void step(const std::string& what)
{
    if (g_progress)
        g_progress->step(what);
}

// Bloom's fraction done, for the progress report
std::function<void(double)> bloom_progress()
{
    return g_progress ? g_progress->fraction() : std::function<void(double)>{};
}

BloomOptions parse_bloom(const Args& a, const std::string& prefix)
{
    BloomOptions b;
    if (auto r = a.num(prefix + "radius"))
        b.radius = *r;
    if (auto m = a.str(prefix + "method")) {
        auto pm = parse_bloom_method(*m);
        if (!pm)
            throw UsageError(prefix + "method: unknown method '" + *m + "'; expected direct, fft or fast");
        b.method = *pm;
    }
    if (auto m = a.num(prefix + "mix"))
        b.mix = *m;
    if (auto t = a.num(prefix + "threshold"))
        b.threshold = *t;
    b.progress = bloom_progress();
    try {
        validate(b);
    } catch (const Error& e) {
        // validate() names the bloom command's options; apply's are --bloom-*
        std::string m = e.what();
        if (prefix != "--" && m.rfind("--", 0) == 0)
            m = prefix + m.substr(2);
        throw UsageError(m);
    }
    return b;
}

ReadOptions read_options(const Args& a)
{
    ReadOptions r;
    r.part = a.str("--part").value_or("");
    r.view = a.str("--view").value_or("");
    r.layer = a.str("--layer").value_or("");
    return r;
}

// One line per fact of the file's layout, for analyze and -v
std::vector<std::string> layout_lines(const FileInfo& f)
{
    std::vector<std::string> v;
    auto window = [](int x, int y, int w, int h) {
        return std::to_string(w) + "x" + std::to_string(h) + " at " + std::to_string(x) + "," + std::to_string(y);
    };
    v.push_back("data window   " + window(f.data_x, f.data_y, f.data_width, f.data_height)
                + " (the statistics are of these pixels)");
    v.push_back("display window " + window(f.display_x, f.display_y, f.display_width, f.display_height));
    v.push_back("colour        " + OIIO::Strutil::join(f.color_channels, ",") + " " + f.pixel_type
                + (f.compression.empty() ? "" : ", " + f.compression)
                + (f.tile_width ? ", tiles " + std::to_string(f.tile_width) + "x" + std::to_string(f.tile_height) : "")
                + (f.mip_levels > 1 ? ", " + std::to_string(f.mip_levels) + " mip levels" : ""));
    if (f.parts > 1)
        v.push_back("part          " + std::to_string(f.part) + (f.part_name.empty() ? "" : " '" + f.part_name + "'")
                    + " of " + std::to_string(f.parts));
    if (!f.view.empty())
        v.push_back("view          " + f.view);
    if (!f.passthrough_channels.empty())
        v.push_back("pass-through  " + OIIO::Strutil::join(f.passthrough_channels, ",") + " (untouched)");
    if (f.parts > 1)
        v.push_back("other parts   " + std::to_string(f.parts - 1) + " (untouched)");
    v.push_back("attributes    " + std::to_string(f.attribute_count));
    for (const std::string& n : f.notes)
        v.push_back("note          " + n);
    return v;
}

// The file's primaries win; otherwise the declared working space.
// The input policy of an image read from `path` (`header`: the image, or a banded frame's
// header): warns once about its primaries and its samples, and returns what every band of it
// (or the whole image) gets before any step
BandPrepare input_policy(const std::string& path, const InputInfo& input, const Image& header, WorkingSpace ws,
                         bool ws_given)
{
    std::fputs(primaries_warning(path, header, ws_given ? std::optional<WorkingSpace>(ws) : std::nullopt, false).c_str(),
               stderr);
    // Integer samples (PNG, JPEG, 8/16-bit TIFF) are display-encoded: decoded with the sRGB curve
    // (IEC 61966-2-1) to linear [0, 1], unless the file says it is linear
    const std::string cs = OIIO::Strutil::lower(input.color_space);
    const bool decode =
        input.integer_samples && cs != "linear" && cs.find("lin") != 0 && cs.find("scene_linear") == std::string::npos;
    if (decode)
        warn(path + ": " + std::to_string(input.bits) + "-bit integer samples, read as sRGB-encoded and decoded to "
             "linear [0, 1]; tone mapping is for scene-linear HDR (EXR, HDR, PFM)");
    const Chromaticities primaries = header.chromaticities_from_file ? header.chromaticities : chromaticities_of(ws);
    return [decode, primaries](Image& img) {
        if (decode)
            for (size_t i = 0; i < img.pixel_count(); ++i)
                for (int c = 0; c < 3; ++c) {
                    float& v = img.pixel(i)[c];
                    v = float(srgb_decode(double(v)));
                }
        img.chromaticities = primaries;
    };
}

// The layout lines (-v) or notes of what was read
void report_layout(const std::string& path, const Image& img)
{
    if (auto f = file_info(img)) {
        if (g_verbosity >= 2)
            for (const std::string& l : layout_lines(*f))
                std::fprintf(stderr, "%s: %s\n", path.c_str(), l.c_str());
        else
            for (const std::string& n : f->notes)
                info(n);
    }
}

Image load(const std::string& path, WorkingSpace ws, bool ws_given, const ReadOptions& ro = {})
{
    step("reading " + path);
    const InputInfo input = preflight_input(path);
    Image img = read_preflighted_image(path, ro);  // io/preflight.h: the header is probed once
    input_policy(path, input, img, ws, ws_given)(img);
    report_layout(path, img);
    step("working on " + path);
    return img;
}

// -o OUT's sample type, compression and same-file rule
WriteOptions write_options(const Args& a, PixelDepth depth)
{
    WriteOptions w;
    w.depth = depth;
    w.force = a.flag("--force");
    if (auto c = a.str("--compression"))
        w.compression = as_usage([&] { return parse_compression(*c); });
    return w;
}

// What made the output, so that a shot can be re-rendered identically
void add_provenance(WriteOptions& w, const ToneResult& t, const Params& p)
{
    w.attributes.push_back({ "Software", "ocio-tonemap " + project_version() });
    w.attributes.push_back({ "ocio-tonemap:command", g_command_line });
    if (!t.setup.op)
        return;
    w.attributes.push_back({ "ocio-tonemap:operator", t.setup.op->name() });
    nlohmann::json j = nlohmann::json::object();
    t.setup.op->params_to_json(p, j);
    w.attributes.push_back({ "ocio-tonemap:params", j.dump() });
    if (j.contains("key") && j["key"].is_number())
        w.attributes.push_back({ "ocio-tonemap:key", j["key"].get<double>() });
    w.attributes.push_back({ "ocio-tonemap:scale", t.setup.scale });
    w.attributes.push_back({ "ocio-tonemap:exposure_stops", std::log2(t.setup.scale) });
    if (std::isfinite(t.stats.log_average))
        w.attributes.push_back({ "ocio-tonemap:log_average", t.stats.log_average });
    if (std::isfinite(t.setup.white))
        w.attributes.push_back({ "ocio-tonemap:white", t.setup.white });
}

// oiio:ColorSpace of a display encoding
std::string display_color_space(Display d, double gamma)
{
    return d == Display::SRGB ? "sRGB" : d == Display::Linear ? "Linear" : "Gamma" + fmt_num(gamma);
}

// Writes OUT (not yet committed) and says what of the input it could not hold
// The pipeline's output is display-referred: Rec.709 primaries, the display's colour space tag,
// and the provenance of `t`
void display_output(WriteOptions& w, const Pipeline& pl, const ToneResult& t)
{
    w.chromaticities = rec709_chromaticities();
    w.display_referred = true;
    w.color_space = display_color_space(pl.display, pl.tone.gamma);
    add_provenance(w, t, pl.tone);
}

void write_output(OutputFile& out, const Image& img, const WriteOptions& w)
{
    step("writing " + out.target());
    for (const std::string& n : write_image(out, img, w))
        warn(n);
    if (g_progress)
        g_progress->done();
}

std::string default_config();
struct LoadedConfig {
    OCIO::ConstConfigRcPtr config;
    std::string path, source;  // source: --config, $OCIO or bundled config
};
LoadedConfig load_config(const Args& a);
LookDef recognise(const LoadedConfig& c, const std::string& look);

// The config's looks work in Linear Rec.709
void to_rec709(Image& img) { convert_primaries(img, rec709_chromaticities()); }

// analyze --look: what apply --engine ocio --look sets, and the statistics it came from
nlohmann::ordered_json look_json(const Args& a, const Options& o, Image img)
{
    const LoadedConfig cfg = load_config(a);
    const LookDef look = recognise(cfg, *a.str("--look"));
    to_rec709(img);
    if (!look.adaptive())
        return look_measurement_json(look, {}, 0.0);
    // The value to set on the look's dynamic property: the look's exposure minus its grade's
    return look_measurement_json(look, plugin::measure(img, look, o.params.nits_per_unit),
                                 grade_in_effect(cfg.config, look.name).exposure);
}

std::optional<FramePattern> sequence_input(const Args& a, const std::string& cmd);
int analyze_shot(const Args& a, const FramePattern& pattern);
int apply_shot(const Args& a, const FramePattern& pattern);

int cmd_analyze(int argc, char** argv)
{
    Args a(argc, argv, 2, analyze_table(), "analyze");
    if (const auto seq = sequence_input(a, "analyze"))
        return analyze_shot(a, *seq);
    if (a.positional.size() != 1)
        throw UsageError("analyze: expected one input file, got " + std::to_string(a.positional.size()));
    Options o = parse_options(a);
    const Image img = load(a.positional[0], o.ws, o.ws_given, read_options(a));
    const Recommendation rec = recommend(img, o.params.nits_per_unit, o.params.delta);
    const ImageStats& s = rec.stats;
    const std::optional<FileInfo> fi = file_info(img);
    // --look first: a wrong look or config fails before anything is printed
    const nlohmann::ordered_json look = a.has("--look") ? look_json(a, o, img) : nlohmann::ordered_json();
    // Each adaptive look of the config, as the plugin measures it (grades.h)
    // (an explicit --config must load; a $OCIO that does not only loses the looks, with a warning)
    std::vector<LookGrade> grades;
    try {
        grades = measure_grades(load_config(a).config, img, o.params.nits_per_unit);
    } catch (const Error& e) {
        if (a.has("--config") || a.has("--write-grades"))
            throw;
        warn(std::string(e.what()) + "; no looks measured");
    }
    std::fputs(primaries_warning(a.positional[0], img, std::nullopt, true).c_str(), stderr);
    if (auto dir = a.str("--write-grades"))
        for (const std::string& f : write_grades(*dir, grades, a.positional[0]))
            info("wrote " + f);
    if (a.flag("--json")) {
        nlohmann::ordered_json j = stats_json(s, rec.figures);
        if (fi) {
            nlohmann::ordered_json f;
            f["part"] = fi->part;
            f["parts"] = fi->parts;
            f["part_name"] = fi->part_name;
            f["view"] = fi->view;
            f["data_window"] = { fi->data_x, fi->data_y, fi->data_width, fi->data_height };
            f["display_window"] = { fi->display_x, fi->display_y, fi->display_width, fi->display_height };
            f["colour_channels"] = fi->color_channels;
            f["passthrough_channels"] = fi->passthrough_channels;
            f["pixel_type"] = fi->pixel_type;
            f["compression"] = fi->compression;
            f["tile_size"] = { fi->tile_width, fi->tile_height };
            f["mip_levels"] = fi->mip_levels;
            f["attribute_count"] = fi->attribute_count;
            f["notes"] = fi->notes;
            j["file"] = f;
        }
        j["recommendation"] = rec.to_json();
        if (a.has("--look"))
            j["look"] = look;
        nlohmann::ordered_json looks = nlohmann::ordered_json::object();
        for (const LookGrade& g : grades)
            looks[g.look.name] = { { "exposure_stops", json_number(g.viewer_exposure()) },
                                   { "scale", json_number(g.adaptation.setup.scale) },
                                   { "grade_exposure_stops", json_number(g.adaptation.exposure) },
                                   { "grade_file", grade_file(g.look) } };
        j["looks"] = looks;
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    const Calibration& cal = rec.calibration;
    std::printf("%s: %d x %d, %s\n", a.positional[0].c_str(), s.width, s.height, img.source_format.c_str());
    if (fi)
        for (const std::string& l : layout_lines(*fi))
            std::printf("  %s\n", l.c_str());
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
    if (a.has("--look"))
        std::printf("look '%s' (%s): exposure %.17g stops\n", look["name"].get<std::string>().c_str(),
                    look["operator"].get<std::string>().c_str(), look["exposure_stops"].get<double>());
    std::printf("adaptive looks in OCIO hosts (viewer exposure with the neutral grades, or OTM_GRADES=DIR of "
                "analyze --write-grades DIR):\n");
    for (const LookGrade& g : grades)
        std::printf("  %-30s exposure %+.4f stops  (scale %g)\n", g.look.name.c_str(), g.viewer_exposure(),
                    g.adaptation.setup.scale);
    return 0;
}

// $OCIO; else the installed config beside this executable (PREFIX/bin/ocio-tonemap ->
// PREFIX/share/ocio-tonemap/ocio, so a moved install keeps working); else the source tree's
std::string default_config()
{
    if (const char* env = std::getenv("OCIO"); env && *env)
        return env;
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const fs::path installed = exe.parent_path().parent_path() / "share" / "ocio-tonemap" / "ocio" / "config.ocio";
        if (fs::is_regular_file(installed, ec))
            return installed.string();
    }
    return std::string(OTM_SOURCE_DIR) + "/ocio/config.ocio";
}

LoadedConfig load_config(const Args& a)
{
    LoadedConfig c;
    c.path = a.str("--config").value_or(default_config());
    // Errors name where the config came from: --config, $OCIO, or the bundled one
    const char* env = std::getenv("OCIO");
    c.source = a.has("--config") ? "--config" : (env && *env ? "$OCIO" : "bundled config");
    c.config = load_config_file(c.path, c.source);
    return c;
}

LookDef recognise(const LoadedConfig& c, const std::string& look)
{
    try {
        return recognise_look(c.config, look);
    } catch (const Error& e) {
        const std::string m = e.what();
        if (m.rfind("--config: ", 0) == 0)  // about the config: name its file
            throw Error(c.source + ": " + c.path + ":"
                        + m.substr(std::min(m.size(), 10 + std::strlen(c.config->getName()))));
        throw;
    }
}

// The one input file and -o OUT of apply and bloom
std::pair<std::string, std::string> input_and_output(const Args& a, const std::string& cmd)
{
    if (a.positional.size() != 1)
        throw UsageError(cmd + ": expected one input file, got " + std::to_string(a.positional.size()));
    auto out = a.str("-o");
    if (!out)
        throw UsageError(cmd + ": -o OUT is required");
    return { a.positional[0], *out };
}

// --engine ocio: the config's look with the plugin's adaptive value
int apply_ocio(const Args& a, const Options& o, const std::string& in, OutputFile& out_file)
{
    const std::string out = out_file.target();
    const auto look_name = a.str("--look");
    if (!look_name)
        throw UsageError("--look: required with --engine ocio; see 'ocio-tonemap list' for the looks");
    if (o.params.gamut == GamutPolicy::Scale || o.params.gamut == GamutPolicy::Desaturate)
        throw UsageError(std::string("--gamut: ") + (o.params.gamut == GamutPolicy::Scale ? "scale" : "desaturate")
                    + " is not available with --engine ocio (an OCIO display clips each channel); expected clip "
                      "or none, or --engine exact");
    if (o.auto_operator)
        throw UsageError("--operator: auto is not available with --engine ocio; expected --look NAME");
    const LoadedConfig cfg = load_config(a);
    const OCIO::ConstConfigRcPtr config = cfg.config;
    const LookDef look = recognise(cfg, *look_name);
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
                throw UsageError("--gamma: " + fmt_num(o.params.gamma)
                            + " has no display colour space in the config; expected 2.2 or 1.8 with --engine ocio");
        }
    }
    Image img = load(in, o.ws, o.ws_given, read_options(a));
    to_rec709(img);
    plugin::LookProcessor lp(config, look.name, names::kSceneLinear, dst);
    const plugin::Adaptation ad = lp.adapt(img, o.params.nits_per_unit);
    lp.apply(img);
    if (o.params.gamut != GamutPolicy::None)
        for (size_t i = 0; i < img.pixel_count(); ++i)
            for (int c = 0; c < 3; ++c) {
                float& v = img.pixel(i)[c];
                v = std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f);
            }
    WriteOptions w = write_options(a, o.depth);
    w.chromaticities = rec709_chromaticities();
    w.display_referred = true;
    w.color_space = look.display_encoded ? "Gamma" + fmt_num(look.params.gamma)
                                         : display_color_space(o.display, o.params.gamma);
    ToneResult t;
    t.setup = ad.setup;
    t.stats = ad.stats;
    add_provenance(w, t, look.params);
    w.attributes.push_back({ "ocio-tonemap:look", look.name });
    write_output(out_file, img, w);
    out_file.commit();
    info("ocio look '" + look.name + "' (" + names::kSceneLinear + " -> " + dst + "): " + in + " -> " + out);
    info("  dynamic exposure " + fmt_num(lp.exposure()) + " stops; " + ad.setup.explain);
    if (const char* g = std::getenv(kGradesVar); g && *g && lp.is_adaptive())
        info("  " + std::string(kGradesVar) + " is set: the plugin's measurement replaces the grade " + lp.grade_path()
             + " (" + fmt_num(lp.grade_exposure()) + " stops)");
    return 0;
}

// `apply` on a frame above --max-memory: run_pipeline's steps in two reads of the file, a band
// of rows at a time (io/banded.h), into the same file the whole frame would give
int apply_in_bands(const Pipeline& pl, const std::string& in, const InputInfo& input, const Options& o,
                   const ReadOptions& ro, WriteOptions w, OutputTransaction& tx, OutputFile& image_file)
{
    step("reading " + in + " in bands");
    BandReader reader(in, ro);
    const Image& header = reader.header();
    const BandPrepare prepare = input_policy(in, input, header, o.ws, o.ws_given);
    report_layout(in, header);
    // Bands of about an eighth of the limit (at most 256 MiB), and never above it with the
    // statistics' 4 bytes per pixel for the percentiles
    const uint64_t width = uint64_t(header.width), bpp = reader.bytes_per_pixel();
    const uint64_t band_target = std::min<uint64_t>(max_memory() / 8, uint64_t(256) << 20);
    const int rows = std::min(header.height, reader.band_rows(int(std::min<uint64_t>(uint64_t(header.height),
                                                                                     band_target / (width * bpp) + 1))));
    const bool percentiles = stats_options(pl.tone).percentiles;
    const uint64_t need = uint64_t(rows) * width * bpp
                          + (percentiles ? uint64_t(4) * width * uint64_t(header.height) : 0);
    if (need > max_memory())
        throw Error(in + ": even in bands of " + std::to_string(rows) + " rows, " + std::to_string(header.width) + " x "
                    + std::to_string(header.height) + " pixels need about " + format_bytes(need)
                    + " of working memory, above the limit of " + format_bytes(max_memory()) + "; pass --max-memory "
                    + format_size_option(need) + " to allow it");
    step("measuring " + in);
    const ToneResult m = measure_banded(pl, reader, rows, prepare);
    display_output(w, pl, m);
    step("tone-mapping " + in);
    BandWriter writer(image_file, header, w);
    apply_banded(pl, m, reader, rows, prepare, writer);
    for (const std::string& n : writer.close())
        warn(n);
    if (g_progress)
        g_progress->done();
    tx.commit();
    info(operator_info(pl.tone.op).name() + ": " + in + " -> " + image_file.target());
    info("  " + m.setup.explain);
    info("  " + format_bytes(input.working_bytes) + " whole is above --max-memory " + format_bytes(max_memory())
         + ": read twice in bands of " + std::to_string(rows) + " rows (" + format_bytes(need) + ")");
    return 0;
}

int cmd_apply(int argc, char** argv)
{
    Args a(argc, argv, 2, apply_table(), "apply");
    if (const auto seq = sequence_input(a, "apply"))
        return apply_shot(a, *seq);
    const auto [in, out] = input_and_output(a, "apply");
    Options o = parse_options(a);
    if (a.has("--report") && !o.auto_operator)
        throw UsageError("--report: only with --operator auto");
    if (const std::string d = depth_problem(out, o.depth); !d.empty())
        throw UsageError(d);
    WriteOptions w = write_options(a, o.depth);
    // Every output is checked before the work, and committed together after it
    OutputTransaction tx;
    OutputFile& image_file = tx.add(out, { in }, a.flag("--force"));
    OutputFile* report_file = a.has("--report") ? &tx.add(*a.str("--report"), { in }, false, "--report") : nullptr;
    if (a.str("--engine").value_or("exact") == "ocio")
        return apply_ocio(a, o, in, image_file);
    if (a.has("--look") || a.has("--config"))
        throw UsageError(std::string(a.has("--look") ? "--look" : "--config") + ": only with --engine ocio");
    if (a.has("--bloom-radius") == false)
        for (const char* b : { "--bloom-method", "--bloom-mix", "--bloom-threshold" })
            if (a.has(b))
                throw UsageError(std::string(b) + ": only with --bloom-radius R");
    // Choose the pipeline: the options given, or what the scene's statistics call for
    Pipeline pl;
    pl.tone = o.params;
    pl.display = o.display;
    if (a.has("--bloom-radius"))
        pl.bloom = parse_bloom(a, "--bloom-");
    // A frame above --max-memory is tone-mapped in bands, where no step needs it whole
    if (const InputInfo input = preflight_input(in, false); input.working_bytes > max_memory()) {
        const std::string why = o.auto_operator ? "--operator auto (its policy measures the whole frame)"
                                                : banded_obstacle(pl);
        if (!why.empty())
            throw Error(memory_limit_error(in, input) + "; a frame above the limit is tone-mapped in bands, but not with "
                        + why);
        return apply_in_bands(pl, in, input, o, read_options(a), w, tx, image_file);
    }
    Image img = load(in, o.ws, o.ws_given, read_options(a));
    std::optional<Recommendation> rec;
    std::optional<ToneResult> measured;  // auto has measured the scene already
    const char* prefix = "";
    if (o.auto_operator) {
        rec = recommend(img, o.params.nits_per_unit, o.params.delta);
        for (const Decision& d : rec->decisions) {
            char line[512];
            std::snprintf(line, sizeof line, "auto: %-10s %-12s %s", d.name.c_str(), d.value.c_str(), d.reason.c_str());
            info(line);
        }
        // The policy picks the operator and its parameters; the user's other options stay
        Params t = rec->params;
        t.gamma = o.params.gamma;
        t.gamut = o.params.gamut;
        t.nits_per_unit = o.params.nits_per_unit;
        t.fov_degrees = o.params.fov_degrees;
        for (const Params& given : o.auto_given)
            if (given.op == t.op)
                operator_info(t.op).keep_under_auto(given, t);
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
    step("tone-mapping " + in);
    const PipelineResult r = run_pipeline(pl, std::move(img), measured ? &*measured : nullptr);
    for (const std::string& line : r.log)
        info(prefix + line);
    display_output(w, pl, r.tone);
    write_output(image_file, r.tone.image, w);
    if (report_file)
        report_file->write(rec->json());
    tx.commit();
    if (o.auto_operator) {
        info("auto (" + operator_info(pl.tone.op).name() + "): " + in + " -> " + out);
        return 0;
    }
    info(operator_info(pl.tone.op).name() + ": " + in + " -> " + out);
    info("  " + r.tone.setup.explain);
    return 0;
}

int cmd_bloom(int argc, char** argv)
{
    Args a(argc, argv, 2, bloom_table(), "bloom");
    const auto [in, out] = input_and_output(a, "bloom");
    if (!a.has("--radius"))
        throw UsageError("--radius: required; expected 0 <= radius <= 4096 pixels (the lecture uses 8 and 32)");
    const BloomOptions bo = parse_bloom(a, "--");
    Options o = parse_options(a);
    if (is_integer_format(out))
        throw UsageError(out + ": bloom writes scene-linear HDR; use .exr or .hdr");
    if (const std::string d = depth_problem(out, o.depth); !d.empty())
        throw UsageError(d);
    WriteOptions w = write_options(a, o.depth);
    OutputFile out_file(out, { in }, a.flag("--force"));
    const Image img = load(in, o.ws, o.ws_given, read_options(a));
    ToneSetup setup;
    if (bo.threshold)
        setup = measure(img, o.params).setup;
    Image result;
    BloomReport rep;
    step("bloom " + in);
    bloom(result, img, bo, display_to_scene(setup), &rep);
    w.chromaticities = img.chromaticities;
    w.white_luminance = img.white_luminance;
    w.attributes.push_back({ "Software", "ocio-tonemap " + project_version() });
    w.attributes.push_back({ "ocio-tonemap:command", g_command_line });
    write_output(out_file, result, w);
    out_file.commit();
    info(rep.reason + ": " + in + " -> " + out);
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
            throw UsageError("--size: '" + *s + "' is out of range; expected WxH with 1 <= W, H <= 16384");
        return { W, H };
    }
    return { w, h };
}

// The output folder of scenes and demo, created where missing
void make_folder(const std::string& option, const std::string& dir)
{
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
        throw Error(option + ": " + dir + ": cannot create the folder (" + (ec ? ec.message() : "not a directory") + ")");
}

// --max-memory for scenes and demo, and the frames' working memory against it (the scene, the
// tone-mapped frame, the bloom's buffers: estimate_working_bytes)
void check_frame_memory(const Args& a, int w, int h)
{
    if (auto m = a.str("--max-memory")) {
        const auto bytes = parse_memory_size(*m);
        if (!bytes)
            throw UsageError("--max-memory: '" + *m + "' is not a size; expected a positive number of bytes with an optional "
                        "K, M, G or T suffix, e.g. 16G");
        set_max_memory(*bytes);
    }
    const uint64_t need = estimate_working_bytes(uint64_t(w), uint64_t(h), 16);
    if (need > max_memory())
        throw Error("--size: " + std::to_string(w) + "x" + std::to_string(h) + " frames need about " + format_bytes(need)
                    + " of working memory, above the limit of " + format_bytes(max_memory())
                    + "; pass a smaller --size, or --max-memory " + format_size_option(need) + " to allow it");
}

int cmd_scenes(int argc, char** argv)
{
    Args a(argc, argv, 2, kScenesOwn, "scenes");
    auto dir = a.str("-o");
    if (!dir)
        throw UsageError("scenes: -o DIR is required");
    auto [w, h] = parse_size(a, 640, 480);
    check_frame_memory(a, w, h);
    make_folder("-o", *dir);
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

// Pastes the RGB of `tile`, resized to tw x th, into `sheet` with its top-left corner at (x, y)
void paste_tile(OIIO::ImageBuf& sheet, const Image& tile, int x, int y, int tw, int th)
{
    const OIIO::ImageBuf src(OIIO::ImageSpec(tile.width, tile.height, 4, OIIO::TypeDesc::FLOAT),
                             const_cast<float*>(tile.rgba.data()));
    OIIO::ImageBuf small;
    const bool resize = tw != tile.width || th != tile.height;
    if (resize && !OIIO::ImageBufAlgo::resize(small, src, "", 0, OIIO::ROI(0, tw, 0, th, 0, 1, 0, 4)))
        throw Error("contact sheet: cannot resize a tile (" + small.geterror() + ")");
    if (!OIIO::ImageBufAlgo::paste(sheet, x, y, 0, 0, resize ? small : src, OIIO::ROI(0, tw, 0, th, 0, 1, 0, 3)))
        throw Error("contact sheet: cannot paste a tile (" + sheet.geterror() + ")");
}

// The contact sheet's tile for a w x h frame: the frame itself up to 640 x 480, else scaled to fit
std::pair<int, int> sheet_tile(int w, int h)
{
    const double s = std::min({ 1.0, 640.0 / w, 480.0 / h });
    return { std::max(1, int(std::lround(w * s))), std::max(1, int(std::lround(h * s))) };
}

int cmd_demo(int argc, char** argv)
{
    Args a(argc, argv, 2, kDemoOwn, "demo");
    const std::string dir = a.str("--out").value_or("out");
    auto [w, h] = parse_size(a, 320, 240);
    check_frame_memory(a, w, h);
    make_folder("--out", dir);
    const auto [tw, th] = sheet_tile(w, h);
    const std::vector<LookDef> looks = all_looks();
    const int pad = 22;
    // One row per scene and look, a row with the lecture's bloom on the lights scene, and a row
    // of global against local adaptation on the sunlit interior
    OIIO::ImageBuf sheet(OIIO::ImageSpec(int(looks.size()) * tw, int(scene_list().size() + 2) * (th + pad), 3,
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
            paste_tile(sheet, r.image, col * tw, row * (th + pad) + pad, tw, th);
            labelled = label(sheet, col * tw + 4, row * (th + pad) + 3, scene.name + " / " + look.name) && labelled;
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
                bloom(bloomed, img, bo, display_to_scene(setup));
            }
            apply_setup(out, bloomed, setup, wts, Display::SRGB, look.params.gamma);
            const std::string name = r > 0 ? "bloom_r" + fmt_num(r) : "bloom_none";
            WriteOptions wo;
            wo.write_alpha = false;
            write_image((fs::path(dir) / ("lights_" + name + ".png")).string(), out, wo);
            paste_tile(sheet, out, col * tw, row * (th + pad) + pad, tw, th);
            labelled = label(sheet, col * tw + 4, row * (th + pad) + 3,
                             "lights / " + (r > 0 ? "bloom r = " + fmt_num(r) + " px, mix 0.3" : std::string("no bloom")))
                       && labelled;
            ++col;
        }
    }
    ++row;
    {
        const Image img = make_scene("sunlit_interior", w, h);
        int col = 0;
        // Every operator with a local variant, global and local
        for (const Operator* op : operators())
            for (bool local : { false, true }) {
                if (!op->has_local())
                    continue;
                Pipeline pl;
                pl.tone = op->defaults();
                pl.tone.local = local;
                const PipelineResult r = run_pipeline(pl, Image(img));
                const std::string name = op->name() + (local ? "_local" : "_global");
                WriteOptions wo;
                wo.write_alpha = false;
                write_image((fs::path(dir) / ("sunlit_interior_" + name + ".png")).string(), r.tone.image, wo);
                paste_tile(sheet, r.tone.image, col * tw, row * (th + pad) + pad, tw, th);
                labelled = label(sheet, col * tw + 4, row * (th + pad) + 3,
                                 "sunlit_interior / " + op->name() + (local ? " --local" : " global"))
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
                scene_list().size() * looks.size() + 3
                    + 2 * size_t(std::count_if(operators().begin(), operators().end(),
                                               [](const Operator* op) { return op->has_local(); })),
                scene_list().size(), looks.size(),
                fs::absolute(sheet_path).string().c_str());
    if (!labelled)
        std::printf("  (no labels: install fonts-dejavu-core for them)\n");
    return 0;
}

int make_merged_config(const std::string& dir, const std::string& base, bool rename)
{
    MergeOptions o;
    o.rename = rename;
    const MergedConfig m = write_merged_config(dir, base, o);
    std::printf("%s: wrote %s/config.ocio\n", m.config->getName(), dir.c_str());
    info(merge_summary(m));
    return 0;
}

int cmd_make_config(int argc, char** argv)
{
    Args a(argc, argv, 2, kMakeConfigOwn, "make-config");
    if (a.positional.size() != 1)
        throw UsageError("make-config: expected one output folder");
    if (a.flag("--rename") && !a.has("--base"))
        throw UsageError("--rename: only with --base");
    if (auto base = a.str("--base"))
        return make_merged_config(a.positional[0], *base, a.flag("--rename"));
    write_config(a.positional[0]);
    std::printf("%s: wrote %s/config.ocio\n", config_name().c_str(), a.positional[0].c_str());
    return 0;
}

// An error as one line: line breaks and the indentation after them become one space
std::string one_line(const std::string& m)
{
    std::string s;
    for (char c : m) {
        const bool ws = c == '\n' || c == '\r' || c == '\t' || c == ' ';
        if (ws && (s.empty() || s.back() == ' '))
            continue;
        s += ws ? ' ' : c;
    }
    while (!s.empty() && s.back() == ' ')
        s.pop_back();
    return s;
}

// ---- Shots: frame sequences, temporal adaptation, the two-pass farm workflow (docs/shots.md) ----

// The stats-dir file of one frame
std::string frame_stats_file(const std::string& dir, int frame)
{
    return (fs::path(dir) / ("frame_" + std::to_string(frame) + ".json")).string();
}

// A frame pattern IN, when the command was given one; the shot-only options are refused for a
// single image. A file that exists as named is a single image even with '#' or '%' in its name.
std::optional<FramePattern> sequence_input(const Args& a, const std::string& cmd)
{
    std::optional<FramePattern> p;
    std::error_code ec;
    if (a.positional.size() == 1 && !fs::is_regular_file(a.positional[0], ec))
        p = as_usage([&] { return parse_frame_pattern(a.positional[0], "IN"); });
    if (!p) {
        OptionTable only = concat(kShotOptions, { { "--stats-dir", "", "" }, { "--plan", "", "" } });
        if (cmd == "apply")
            only = concat(only, kTemporalOptions);
        for (const OptionSpec& s : only)
            if (a.has(s.flag) || a.flag(s.flag))
                throw UsageError(s.flag + ": only with a frame pattern IN (e.g. shot.%04d.exr or shot.####.exr)");
        if (cmd == "analyze")
            for (const OptionSpec& s : with_operator_options({ { "--operator", "", "" } }))
                if (s.flag != "--nits-per-unit" && s.flag != "--delta" && (a.has(s.flag) || a.flag(s.flag)))
                    throw UsageError(s.flag + ": only with a frame pattern IN and --stats-dir");
    }
    return p;
}

// The frames of a shot: --frames, else the files present; missing frames are an error before
// any work unless --skip-missing
struct Shot {
    FramePattern pattern;
    std::vector<int> frames;
    std::vector<std::string> files;
};

Shot resolve_shot(const Args& a, const FramePattern& p)
{
    Shot s{ p, {}, {} };
    if (auto spec = a.str("--frames"))
        s.frames = as_usage([&] { return parse_frame_list(*spec); });
    else {
        s.frames = scan_frames(p);
        if (s.frames.empty())
            throw Error(p.text + ": no files match the pattern; expected files such as " + frame_path(p, 1001)
                        + " (or give --frames)");
    }
    std::sort(s.frames.begin(), s.frames.end());
    std::vector<int> present, missing;
    std::error_code ec;
    for (int f : s.frames)
        (fs::is_regular_file(frame_path(p, f), ec) ? present : missing).push_back(f);
    if (!missing.empty()) {
        const std::string what = p.text + ": frame" + (missing.size() > 1 ? "s " : " ") + frames_text(missing)
                                 + " of " + frames_text(s.frames) + (missing.size() > 1 ? " are" : " is") + " missing";
        if (!a.flag("--skip-missing") || present.empty())
            throw Error(what + (present.empty() ? "" : "; use --skip-missing to skip them"));
        warn(what + ": skipped (--skip-missing)");
    }
    s.frames = present;
    for (int f : s.frames)
        s.files.push_back(frame_path(p, f));
    return s;
}

// --fps, else the first frame's framesPerSecond attribute, else 24
double shot_fps(const Args& a, const std::string& first_file, std::optional<double> recorded = std::nullopt)
{
    if (auto v = a.num("--fps"))
        return *v;
    if (!first_file.empty())
        recorded = file_fps(first_file);
    return recorded && *recorded > 0 && *recorded <= temporal::kMaxFps ? *recorded : temporal::kDefaultFps;
}

temporal::Options parse_temporal(const Args& a, double fps)
{
    temporal::Options t;
    if (auto m = a.str("--temporal"); m && !temporal::parse_mode(*m, t.mode))
        throw UsageError("--temporal: unknown mode '" + *m + "'; expected none, causal or centered");
    if (auto v = a.num("--adapt-up"))
        t.adapt_up = *v;
    if (auto v = a.num("--adapt-down"))
        t.adapt_down = *v;
    if (auto v = a.num("--cut-threshold"))
        t.cut_threshold = *v;
    t.fps = fps;
    as_usage([&] { temporal::validate(t); });
    return t;
}

// Indices into `frames` of the --cuts list's frames (frames not in the shot are ignored)
std::vector<size_t> cut_indices(const Args& a, const std::vector<int>& frames)
{
    std::vector<size_t> out;
    if (auto f = a.str("--cuts"))
        for (int c : read_cut_list(*f)) {
            const auto it = std::find(frames.begin(), frames.end(), c);
            if (it != frames.end())
                out.push_back(size_t(it - frames.begin()));
        }
    return out;
}

// The operator and its parameters, as a plan and a stats file record them
nlohmann::ordered_json operator_json(const Params& p)
{
    nlohmann::json j = nlohmann::json::object();
    operator_info(p.op).params_to_json(p, j);
    return { { "operator", operator_info(p.op).name() }, { "params", j } };
}

nlohmann::ordered_json temporal_json(const temporal::Options& t)
{
    return { { "mode", temporal::mode_name(t.mode) }, { "adapt_up_s", t.adapt_up }, { "adapt_down_s", t.adapt_down },
             { "cut_threshold_stops", json_number(t.cut_threshold) }, { "fps", t.fps } };
}

// A frame's statistics and targets: what apply measures, before the temporal model
ToneResult measure_frame(const Image& img, const Params& p)
{
    return measure(img, p);
}

void refuse_for_sequence(const Args& a, std::initializer_list<const char*> flags, const std::string& why)
{
    for (const char* f : flags)
        if (a.has(f) || a.flag(f))
            throw UsageError(std::string(f) + ": " + why);
}

nlohmann::json read_json_file(const std::string& path, const std::string& label, const std::string& format)
{
    std::ifstream f(path);
    if (!f)
        throw Error(label + ": " + path + ": cannot read");
    nlohmann::json j;
    try {
        f >> j;
    } catch (const std::exception& e) {
        throw Error(label + ": " + path + ": not JSON (" + one_line(e.what()) + ")");
    }
    if (!j.is_object() || j.value("format", "") != format)
        throw Error(label + ": " + path + ": not an " + format + " file");
    return j;
}

int analyze_shot(const Args& a, const FramePattern& pattern)
{
    refuse_for_sequence(a, { "--look", "--write-grades" },
                        "not for a sequence; use 'plan DIR --write-grades DIR' for per-frame grades");
    Options o = parse_options(a);
    if (o.auto_operator)
        throw UsageError("--operator: auto is not available for a sequence (the operator must stay the same from "
                         "frame to frame); expected an operator name");
    const Shot shot = resolve_shot(a, pattern);
    const auto dir = a.str("--stats-dir");
    if (dir)
        make_folder("--stats-dir", *dir);
    OCIO::ConstConfigRcPtr config;
    try {
        config = load_config(a).config;
    } catch (const Error& e) {
        if (a.has("--config"))
            throw;
        warn(std::string(e.what()) + "; no looks measured");
    }
    nlohmann::ordered_json all = nlohmann::ordered_json::array();
    if (!dir && !a.flag("--json"))
        std::printf("%-8s %-14s %-14s %s\n", "frame", "log-average", "exposure", "(stops: log2 of the scale)");
    for (size_t i = 0; i < shot.frames.size(); ++i) {
        const int f = shot.frames[i];
        const std::string& file = shot.files[i];
        const Image img = load(file, o.ws, o.ws_given, read_options(a));
        const ToneResult m = measure_frame(img, o.params);
        const temporal::Target t = temporal::target_of(m.setup);
        nlohmann::ordered_json j;
        j["format"] = "ocio-tonemap-frame-stats";
        j["version"] = 1;
        j["frame"] = f;
        j["file"] = file;
        const auto fps = file_fps(file);
        j["fps"] = fps ? nlohmann::ordered_json(*fps) : nlohmann::ordered_json();
        const nlohmann::ordered_json op = operator_json(o.params);
        j["operator"] = op["operator"];
        j["params"] = op["params"];
        j["target"] = target_json(t);
        nlohmann::ordered_json looks = nlohmann::ordered_json::object();
        if (config)
            for (const LookGrade& g : measure_grades(config, img, o.params.nits_per_unit))
                looks[g.look.name] = { { "exposure_stops", json_number(g.adaptation.exposure) },
                                       { "viewer_exposure_stops", json_number(g.viewer_exposure()) } };
        j["looks"] = looks;
        j["stats"] = stats_json(m.stats, {});
        if (dir) {
            const std::string path = frame_stats_file(*dir, f);
            write_file_guarded(path, j.dump(2) + "\n", shot.files, "--stats-dir");
            info("frame " + std::to_string(f) + " (" + std::to_string(i + 1) + "/" + std::to_string(shot.frames.size())
                 + "): " + file + " -> " + path);
        } else if (a.flag("--json"))
            all.push_back(j);
        else
            std::printf("%-8d %-14.6g %+-14.6f\n", f, m.stats.log_average, t.exposure);
    }
    if (!dir && a.flag("--json"))
        std::cout << all.dump(2) << "\n";
    return 0;
}

// plan DIR -o PLAN: the temporal model over a stats folder
int cmd_plan(int argc, char** argv)
{
    Args a(argc, argv, 2, kPlanOwn, "plan");
    if (a.positional.size() != 1)
        throw UsageError("plan: expected one statistics folder (of 'analyze SEQ --stats-dir DIR'), got "
                         + std::to_string(a.positional.size()));
    const auto out = a.str("-o");
    if (!out)
        throw UsageError("plan: -o PLAN.json is required");
    const std::string dir = a.positional[0];
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw Error(dir + ": not a folder; expected the --stats-dir of 'analyze SEQ'");
    // Every frame_N.json, in frame order
    std::vector<std::pair<int, std::string>> files;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        const std::string n = e.path().filename().string();
        int f = 0;
        char tail[8] = {};
        if (std::sscanf(n.c_str(), "frame_%d.%7s", &f, tail) == 2 && std::string(tail) == "json"
            && n == "frame_" + std::to_string(f) + ".json")
            files.emplace_back(f, e.path().string());
    }
    if (files.empty())
        throw Error(dir + ": no frame_N.json files; expected the --stats-dir of 'analyze SEQ --stats-dir DIR'");
    std::sort(files.begin(), files.end());
    OutputTransaction tx;
    std::vector<std::string> inputs;
    for (const auto& f : files)
        inputs.push_back(f.second);
    OutputFile& plan_file = tx.add(*out, inputs, false, "-o");
    std::vector<int> frames;
    std::vector<temporal::Target> targets;
    std::vector<nlohmann::json> stats;
    nlohmann::json op;
    std::optional<double> recorded_fps;
    for (const auto& [f, path] : files) {
        nlohmann::json j = read_json_file(path, dir, "ocio-tonemap-frame-stats");
        if (!j.contains("frame") || j["frame"] != f)
            throw Error(path + ": its frame is not " + std::to_string(f));
        const nlohmann::json this_op = { { "operator", j.value("operator", "") }, { "params", j.value("params", nlohmann::json()) } };
        if (op.is_null())
            op = this_op;
        else if (this_op != op)
            throw Error(path + ": measured for " + this_op.dump() + ", frame " + std::to_string(frames.front())
                        + " for " + op.dump() + "; expected one operator and options for the shot (re-run analyze)");
        if (!recorded_fps && j.contains("fps") && j["fps"].is_number())
            recorded_fps = j["fps"].get<double>();
        frames.push_back(f);
        targets.push_back(target_from_json(j["target"], path));
        stats.push_back(std::move(j));
    }
    const temporal::Options t = parse_temporal(a, shot_fps(a, "", recorded_fps));
    const std::vector<temporal::Planned> planned = temporal::plan(targets, t, cut_indices(a, frames), frames);
    // Each adaptive look's exposure, with the same model and the shot's cuts
    std::map<std::string, std::vector<temporal::Target>> looks;
    for (size_t i = 0; i < stats.size(); ++i)
        if (stats[i].contains("looks") && stats[i]["looks"].is_object())
            for (auto it = stats[i]["looks"].begin(); it != stats[i]["looks"].end(); ++it) {
                auto& v = looks[it.key()];
                v.resize(stats.size());
                if (it.value().contains("exposure_stops") && it.value()["exposure_stops"].is_number())
                    v[i].exposure = it.value()["exposure_stops"].get<double>();
            }
    std::vector<size_t> cuts;
    for (size_t i = 0; i < planned.size(); ++i)
        if (planned[i].cut)
            cuts.push_back(i);
    temporal::Options lt = t;
    lt.cut_threshold = kInf;  // the shot's cuts, not each look's own
    std::map<std::string, std::vector<temporal::Planned>> look_plans;
    for (const auto& [name, v] : looks)
        look_plans[name] = temporal::plan(v, lt, cuts, frames);
    nlohmann::ordered_json j;
    j["format"] = "ocio-tonemap-plan";
    j["version"] = 1;
    j["operator"] = op["operator"];
    j["params"] = op["params"];
    j["temporal"] = temporal_json(t);
    nlohmann::ordered_json fr = nlohmann::ordered_json::array();
    for (size_t i = 0; i < frames.size(); ++i) {
        nlohmann::ordered_json e;
        e["frame"] = frames[i];
        e["cut"] = planned[i].cut;
        e["planned"] = target_json(planned[i].value);
        e["target"] = target_json(targets[i]);
        nlohmann::ordered_json lj = nlohmann::ordered_json::object();
        for (const auto& [name, p] : look_plans)
            lj[name] = json_number(p[i].value.exposure);
        e["looks"] = lj;
        fr.push_back(e);
    }
    j["frames"] = fr;
    // --write-grades DIR: DIR/<frame>/<look>_grade.clf, for OTM_GRADES=DIR/<frame> in stock hosts
    if (auto gdir = a.str("--write-grades")) {
        const LoadedConfig cfg = load_config(a);
        make_folder("--write-grades", *gdir);
        for (size_t i = 0; i < frames.size(); ++i) {
            const std::string fdir = (fs::path(*gdir) / std::to_string(frames[i])).string();
            make_folder("--write-grades", fdir);
            for (const auto& [name, p] : look_plans) {
                const double e = p[i].value.exposure;
                if (!std::isfinite(e))
                    continue;
                const LookDef look = recognise(cfg, name);
                const std::string desc = "Grade of look '" + name + "' for frame " + std::to_string(frames[i])
                                         + ": scale 2^" + fmt_num(e) + ", " + temporal::mode_name(t.mode)
                                         + " temporal adaptation by ocio-tonemap plan. Read through $" + kGradesVar + ".";
                tx.add((fs::path(fdir) / grade_file(look)).string(), inputs, false, "--write-grades")
                    .write(grade_clf_text(grade_transform(look, e, desc)));
            }
        }
    }
    plan_file.write(j.dump(2) + "\n");
    tx.commit();
    size_t ncuts = cuts.size();
    info("plan: " + std::to_string(frames.size()) + " frames (" + frames_text(frames) + "), "
         + temporal::mode_name(t.mode) + ", " + fmt_num(t.fps) + " fps, " + std::to_string(ncuts) + " cut"
         + (ncuts == 1 ? "" : "s") + " -> " + *out);
    return 0;
}

// apply SEQ -o OUTSEQ: per frame, or with the temporal model (two passes: measure every frame,
// plan, render), or from a plan (any chunk of a shot, as the whole-shot run renders it)
int apply_shot(const Args& a, const FramePattern& pattern)
{
    const auto out = a.str("-o");
    if (!out)
        throw UsageError("apply: -o OUT is required (a pattern, e.g. out.%04d.png or out.####.png)");
    const auto out_pattern = as_usage([&] { return parse_frame_pattern(*out, "-o"); });
    if (!out_pattern)
        throw UsageError("-o: " + *out + ": a sequence needs an output pattern, e.g. out.%04d.png or out.####.png");
    refuse_for_sequence(a, { "--report", "--look", "--config" }, "not available for a sequence");
    if (a.str("--engine").value_or("exact") != "exact")
        throw UsageError("--engine: " + *a.str("--engine") + " is not available for a sequence; expected exact");
    Options o = parse_options(a);
    if (o.auto_operator)
        throw UsageError("--operator: auto is not available for a sequence (the operator must stay the same from "
                         "frame to frame); expected an operator name");
    if (!a.has("--bloom-radius"))
        refuse_for_sequence(a, { "--bloom-method", "--bloom-mix", "--bloom-threshold" }, "only with --bloom-radius R");
    if (a.has("--plan"))
        refuse_for_sequence(a, { "--temporal", "--adapt-up", "--adapt-down", "--cut-threshold", "--cuts", "--fps" },
                            "not with --plan (the plan holds the temporal model's result)");
    const Shot shot = resolve_shot(a, pattern);
    if (const std::string d = depth_problem(frame_path(*out_pattern, shot.frames.front()), o.depth); !d.empty())
        throw UsageError(d);
    Pipeline pl;
    pl.tone = o.params;
    pl.display = o.display;
    if (a.has("--bloom-radius"))
        pl.bloom = parse_bloom(a, "--bloom-");
    // Every output is checked before the work, and all are committed together after it
    OutputTransaction tx;
    std::vector<OutputFile*> outs;
    for (int f : shot.frames)
        outs.push_back(&tx.add(frame_path(*out_pattern, f), shot.files, a.flag("--force")));
    const size_t n = shot.frames.size();
    const std::vector<size_t> cuts = a.has("--plan") ? std::vector<size_t>{} : cut_indices(a, shot.frames);
    std::vector<temporal::Target> planned;
    std::optional<temporal::Adapter> causal;
    std::map<size_t, bool> listed_cuts;
    std::string how = "per frame";
    if (auto plan_path = a.str("--plan")) {
        const nlohmann::json j = read_json_file(*plan_path, "--plan", "ocio-tonemap-plan");
        const nlohmann::ordered_json mine = operator_json(o.params);
        const nlohmann::json theirs = { { "operator", j.value("operator", "") },
                                        { "params", j.value("params", nlohmann::json()) } };
        if (nlohmann::json(mine) != theirs)
            throw Error("--plan: " + *plan_path + ": planned for " + theirs.dump() + ", this command's operator is "
                        + nlohmann::json(mine).dump() + "; expected the options given to 'analyze --stats-dir'");
        std::map<int, temporal::Target> by_frame;
        if (j.contains("frames") && j["frames"].is_array())
            for (const auto& e : j["frames"])
                if (e.contains("frame") && e["frame"].is_number_integer())
                    by_frame[e["frame"].get<int>()] = target_from_json(e.value("planned", nlohmann::json()), *plan_path);
        std::vector<int> absent;
        for (int f : shot.frames) {
            const auto it = by_frame.find(f);
            if (it == by_frame.end())
                absent.push_back(f);
            else
                planned.push_back(it->second);
        }
        if (!absent.empty())
            throw Error("--plan: " + *plan_path + ": no frame " + frames_text(absent) + "; it plans "
                        + frames_text([&] { std::vector<int> v; for (auto& kv : by_frame) v.push_back(kv.first); return v; }()));
        how = "plan " + *plan_path;
    } else {
        const temporal::Options t = parse_temporal(a, shot_fps(a, shot.files.front()));
        if (t.mode == temporal::Mode::Causal) {
            // One pass: the streaming adapter, as plan()'s forward pass runs it
            causal.emplace(t);
            for (size_t c : cuts)
                listed_cuts[c] = true;
            how = "causal temporal adaptation, " + fmt_num(t.fps) + " fps";
        } else if (t.mode == temporal::Mode::Centered) {
            std::vector<temporal::Target> targets;
            for (size_t i = 0; i < n; ++i) {
                step("measuring frame " + std::to_string(shot.frames[i]));
                const Image img = load(shot.files[i], o.ws, o.ws_given, read_options(a));
                targets.push_back(temporal::target_of(measure_frame(img, pl.tone).setup));
                info("measured frame " + std::to_string(shot.frames[i]) + " (" + std::to_string(i + 1) + "/"
                     + std::to_string(n) + "): exposure target " + fmt_num(targets.back().exposure) + " stops");
            }
            for (const temporal::Planned& p : temporal::plan(targets, t, cuts, shot.frames))
                planned.push_back(p.value);
            how = temporal::mode_name(t.mode) + " temporal adaptation, " + fmt_num(t.fps) + " fps";
        }
    }
    for (size_t i = 0; i < n; ++i) {
        Image img = load(shot.files[i], o.ws, o.ws_given, read_options(a));
        ToneResult m = measure_frame(img, pl.tone);
        if (causal) {
            const double dt = i ? (double(shot.frames[i]) - double(shot.frames[i - 1])) / causal->options().fps : 0.0;
            temporal::apply_target(m.setup, causal->update(temporal::target_of(m.setup), dt, listed_cuts.count(i)));
        } else if (!planned.empty())
            temporal::apply_target(m.setup, planned[i]);
        step("tone-mapping " + shot.files[i]);
        const PipelineResult r = run_pipeline(pl, std::move(img), &m);
        for (const std::string& line : r.log)
            info(line);
        WriteOptions w = write_options(a, o.depth);
        display_output(w, pl, r.tone);
        write_output(*outs[i], r.tone.image, w);
        info("frame " + std::to_string(shot.frames[i]) + " (" + std::to_string(i + 1) + "/" + std::to_string(n)
             + "): " + shot.files[i] + " -> " + outs[i]->target() + ", exposure " + fmt_num(std::log2(r.tone.setup.scale))
             + " stops");
    }
    tx.commit();
    info(operator_info(pl.tone.op).name() + ": " + std::to_string(n) + " frames, " + how + ": " + pattern.text + " -> "
         + *out);
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    // Global options, before or after the command
    std::vector<char*> args;
    bool version = false, help = false;
    for (int i = 0; i < argc; ++i) {
        const std::string w = argv[i];
        if (i > 0 && (w == "-q" || w == "--quiet"))
            g_verbosity = 0;
        else if (i > 0 && (w == "-v" || w == "--verbose"))
            g_verbosity = 2;
        else if (i > 0 && w == "--progress")
            g_progress_forced = true;
        else if (i > 0 && w == "--version")
            version = true;
        else if (i > 1 && (w == "-h" || w == "--help"))
            help = true;
        else
            args.push_back(argv[i]);
    }
    for (int i = 0; i < argc; ++i)
        g_command_line += (i ? " " : "") + std::string(argv[i]);
    argc = int(args.size());
    argv = args.data();
    if (version) {
        std::fputs(version_text().c_str(), stdout);
        return 0;
    }
    if (argc < 2) {
        std::fputs(usage().c_str(), stderr);
        return 2;
    }
    const std::string cmd = argv[1];
    if (cmd == "help" || cmd == "--help" || cmd == "-h") {
        if (argc > 2) {
            const std::string u = command_usage(argv[2]);
            if (u.empty()) {
                std::fprintf(stderr, "ocio-tonemap: help: unknown command '%s'; see 'ocio-tonemap help'\n", argv[2]);
                return 2;
            }
            std::fputs(u.c_str(), stdout);
            return 0;
        }
        std::fputs(usage().c_str(), stdout);
        return 0;
    }
    if (help) {
        const std::string u = command_usage(cmd);
        if (!u.empty()) {
            std::fputs(u.c_str(), stdout);
            return 0;
        }
    }
    g_progress = std::make_unique<Progress>(progress_enabled());
    try {
        if (cmd == "analyze")
            return cmd_analyze(argc, argv);
        if (cmd == "apply")
            return cmd_apply(argc, argv);
        if (cmd == "bloom")
            return cmd_bloom(argc, argv);
        if (cmd == "plan")
            return cmd_plan(argc, argv);
        if (cmd == "list")
            return cmd_list(argc, argv);
        if (cmd == "scenes")
            return cmd_scenes(argc, argv);
        if (cmd == "demo")
            return cmd_demo(argc, argv);
        if (cmd == "make-config")
            return cmd_make_config(argc, argv);
        std::fprintf(stderr, "ocio-tonemap: unknown command '%s'; see 'ocio-tonemap help'\n", cmd.c_str());
        return 2;
    } catch (const UsageError& e) {
        std::fprintf(stderr, "ocio-tonemap: %s\n", e.what());
        return 2;
    } catch (const Error& e) {
        std::fprintf(stderr, "ocio-tonemap: %s\n", one_line(e.what()).c_str());
        return 1;
    } catch (const OCIO_NAMESPACE::Exception& e) {
        std::fprintf(stderr, "ocio-tonemap: OpenColorIO: %s\n", one_line(e.what()).c_str());
        return 1;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "ocio-tonemap: %s: out of memory; try a smaller image or --size, or free memory\n",
                     cmd.c_str());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ocio-tonemap: %s\n", one_line(e.what()).c_str());
        return 1;
    }
}
